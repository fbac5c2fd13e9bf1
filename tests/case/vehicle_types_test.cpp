// [[vehicles]] type = "...": built vehicles from case files (docs/case-format.md, "Built
// vehicles"): the keys reach the builders, a counted railcar is the same vehicle as its cars
// listed one by one, and bad input names its key.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "vbi/case/load_case.hpp"
#include "vbi/simulate/vehicle_bridge_model.hpp"
#include "vbi/simulate/vehicle_bridge_system.hpp"

namespace vbi {
namespace {

constexpr const char* bridge = R"(
[beam]
elements_per_span = 4
supports = ["pinned", "roller"]

[beam.section]
EI = "8.0e10 N m^2"
E = "35 GPa"
A = "8 m^2"
mass_per_length = "25000 kg/m"

[[beam.spans]]
length = "20 m"

[beam.reduction]
modes = 3

[integrator]
method = "alpha"
rtol = 1e-3
atol = 1e-3

[output]
t_end = "0.3 s"
)";

constexpr const char* car_keys = R"(
body_mass = "47800 kg"
body_pitch_inertia = "1957888 kg m^2"
bogie_mass = "3500 kg"
bogie_pitch_inertia = "1715 kg m^2"
wheelset_mass = "1800 kg"
bogie_spacing = "17.375 m"
axle_spacing = "2.5 m"
primary_stiffness = "2400 kN/m"
primary_damping = "20 kN s/m"
secondary_stiffness = "700 kN/m"
secondary_damping = "40 kN s/m"
length = "24.775 m"
)";

std::string railcar_case(int count) {
  return std::string(bridge) + R"(
[[vehicles]]
name = "coach"
type = "railcar"
start = "-1 m"
speed = "250 km/h"
radius = "0.46 m"
count = )" + std::to_string(count) +
         car_keys;
}

std::string train_case(int cars) {
  std::string text = std::string(bridge) + R"(
[[vehicles]]
name = "coach"
type = "train"
start = "-1 m"
speed = "250 km/h"
radius = "0.46 m"
)";
  for (int k = 0; k < cars; ++k) text += std::string("[[vehicles.cars]]") + car_keys;
  return text;
}

// Mid-span deflection and the second coach's leading wheel force, for two counted coaches.
constexpr const char* two_coach_probes = R"(
[[probes]]
name = "midspan"
x = "10 m"
[[probes]]
name = "car2_axle1"
quantity = "contact_force"
vehicle = "coach"
wheel = "car2.wheelset1"
)";

std::string error_of(const std::string& text) {
  try {
    (void)load_case_from_string(text, "case.toml");
  } catch (const CaseError& e) {
    return e.what();
  }
  return "no error";
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(VehicleTypes, RailcarKeysReachTheBuilder) {
  const CaseSpec spec = load_case_from_string(railcar_case(1), "case.toml");
  ASSERT_TRUE(spec.vehicles);
  ASSERT_EQ(spec.vehicles->vehicles.size(), 1U);
  const VehicleSpec& v = spec.vehicles->vehicles[0];
  EXPECT_EQ(v.name, "coach");
  ASSERT_EQ(v.model.bodies.size(), 7U);
  EXPECT_EQ(v.model.bodies[0].name, "body");
  EXPECT_EQ(v.model.bodies[0].mass_kg, 47800.0);
  EXPECT_EQ(v.model.bodies[3].name, "wheelset1");
  EXPECT_EQ(v.wheels.size(), 4U);
  // The leading axle at start; its Hertz wheel (steel on steel, R = 0.46 m) pressed by its load.
  EXPECT_EQ(v.initial.q[mbd::coordinate_index(3, mbd::Coordinate::X)], -1.0);
  EXPECT_TRUE(std::holds_alternative<HertzContact>(v.wheels[0].law));
  EXPECT_NEAR(v.speed_m_per_s, 250.0 / 3.6, 1e-12);
  // Secondary: two halves of 350 kN/m per bogie (the suspension pair).
  double secondary = 0.0;
  for (const auto& s : v.model.forces.springs) {
    if (s.name.rfind("front_bogie_secondary", 0) == 0) secondary += s.stiffness_N_per_m;
  }
  EXPECT_EQ(secondary, 700e3);
}

TEST(VehicleTypes, RailcarCountEqualsTheSameCarsGivenOneByOne) {
  const CaseSpec counted = load_case_from_string(railcar_case(3), "a.toml");
  const CaseSpec listed = load_case_from_string(train_case(3), "b.toml");
  // One vehicle per car (the cars do not interact), named by the car.
  ASSERT_EQ(counted.vehicles->vehicles.size(), 3U);
  ASSERT_EQ(listed.vehicles->vehicles.size(), 3U);
  for (std::size_t k = 0; k < 3; ++k) {
    const VehicleSpec& a = counted.vehicles->vehicles[k];
    const VehicleSpec& b = listed.vehicles->vehicles[k];
    EXPECT_EQ(a.name, "coach.car" + std::to_string(k + 1));
    EXPECT_EQ(a.name, b.name);
    ASSERT_EQ(a.model.bodies.size(), 7U);
    EXPECT_EQ(a.initial.q, b.initial.q);  // bit for bit
    ASSERT_EQ(a.model.forces.springs.size(), b.model.forces.springs.size());
    for (std::size_t i = 0; i < a.model.forces.springs.size(); ++i) {
      EXPECT_EQ(a.model.forces.springs[i].free_length_m, b.model.forces.springs[i].free_length_m);
    }
    // Car k's leading axle is k lengths behind the start (1e-12 m: rounding of the sums).
    EXPECT_NEAR(a.initial.q[mbd::coordinate_index(3, mbd::Coordinate::X)], -1.0 - 24.775 * static_cast<double>(k), 1e-12);
  }
  // And they run the same, to the last bit.
  const auto beam_a = std::make_shared<const BeamModel>(BeamModel::build(counted.beam));
  const auto beam_b = std::make_shared<const BeamModel>(BeamModel::build(listed.beam));
  const RunSummary ra = run_vehicle_simulation(make_vehicle_simulation(counted, beam_a), nullptr);
  const RunSummary rb = run_vehicle_simulation(make_vehicle_simulation(listed, beam_b), nullptr);
  ASSERT_EQ(ra.status, RunStatus::Ok) << ra.message;
  ASSERT_EQ(ra.probes.size(), rb.probes.size());
  for (std::size_t i = 0; i < ra.probes.size(); ++i) {
    EXPECT_EQ(ra.probes[i].min.value, rb.probes[i].min.value);
    EXPECT_EQ(ra.probes[i].max.value, rb.probes[i].max.value);
  }
}

// A train's equal cars share one built VehicleModel (bodies, joints, suspension, wheels, the
// partition), each starting where it stands; a car that differs gets its own. The shipped ICE 3
// has two kinds of car under its eight (47.8 t and 41.2 t bodies: the power cars differ from
// the coaches only in length and overhang, which place a car and are not in its model).
TEST(VehicleTypes, EqualCarsOfATrainShareOneVehicleModel) {
  const CaseSpec counted = load_case_from_string(railcar_case(3), "a.toml");
  const auto beam = std::make_shared<const BeamModel>(BeamModel::build(counted.beam));
  const VehicleBridgeModel same(make_vehicle_simulation(counted, beam));
  ASSERT_EQ(same.vehicle_count(), 3U);
  EXPECT_EQ(same.distinct_vehicle_models(), 1U);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(same.vehicle_model_pointer(k), same.vehicle_model_pointer(0));
    // Its own start: the leading axle k lengths behind the first (1e-12 m: rounding of the sums).
    EXPECT_NEAR(same.initial_state(k).q[mbd::coordinate_index(3, mbd::Coordinate::X)],
                -1.0 - 24.775 * static_cast<double>(k), 1e-12);
  }

  const std::string heavier = replace(car_keys, "47800 kg", "48800 kg");
  const std::string text = std::string(bridge) + R"(
[[vehicles]]
name = "mixed"
type = "train"
start = "-1 m"
speed = "250 km/h"
radius = "0.46 m"
[[vehicles.cars]])" + car_keys + "[[vehicles.cars]]" + heavier + "[[vehicles.cars]]" + car_keys;
  const CaseSpec mixed_case = load_case_from_string(text, "b.toml");
  const VehicleBridgeModel mixed(make_vehicle_simulation(mixed_case, beam));
  EXPECT_EQ(mixed.distinct_vehicle_models(), 2U);
  EXPECT_EQ(mixed.vehicle_model_pointer(2), mixed.vehicle_model_pointer(0));
  EXPECT_NE(mixed.vehicle_model_pointer(1), mixed.vehicle_model_pointer(0));
  EXPECT_EQ(mixed.vehicle(1).model.bodies[0].mass_kg, 48800.0);

  const CaseSpec ice3 = load_case(std::string(VBI_SOURCE_DIR) + "/cases/trains/ice3.toml");
  const auto ice3_beam = std::make_shared<const BeamModel>(BeamModel::build(ice3.beam));
  const VehicleBridgeModel train(make_vehicle_simulation(ice3, ice3_beam));
  ASSERT_EQ(train.vehicle_count(), 8U);
  EXPECT_EQ(train.distinct_vehicle_models(), 2U);
}

// After an event of one car (its wheels onto the deck), the structured Newton solve retakes
// that car's Jacobian only and keeps the others' (VehicleBridgeSystem::mark_stale_jacobians).
// The Newton matrix is an iteration matrix: the answer must stay the converged one. Two coaches
// cross, the second entering while the first is on the deck; the reference is the dense
// difference-quotient Jacobian of the whole system, retaken at every setup. Both at rtol = atol
// = 1e-6. Measured: the deflection's peak 1.8e-6 apart, the contact force's 1.4e-5 (its peak at
// the wheel's entry converges slowest); retaking every car's Jacobian instead moves them by 2e-8.
// Bound 1e-4 of each probe's peak: a hundred times rtol, the global error such a run may
// gather over its ~10⁴ steps. (A kept block that no longer fits, of the wrong size or with the
// wrong wheels on the deck, stalls the Newton iteration and fails the run or the status check.)
TEST(VehicleTypes, KeptJacobiansOfCarsAnEventDidNotTouchGiveTheDenseSolvesAnswer) {
  const CaseSpec c = load_case_from_string(railcar_case(2) + two_coach_probes, "two.toml");
  const auto beam = std::make_shared<const BeamModel>(BeamModel::build(c.beam));
  VehicleSimulationSpec structured = make_vehicle_simulation(c, beam);
  structured.t_end_s = 0.7;  // car 2 enters at 0.36 s with car 1 on the deck; car 1 leaves at 0.6 s
  structured.integrator.rtol = 1e-6;
  structured.integrator.atol = 1e-6;
  VehicleSimulationSpec dense = structured;
  dense.integrator.linear = LinearSolverKind::DenseDifferenceQuotient;
  ASSERT_EQ(structured.integrator.linear, LinearSolverKind::SystemProvided);
  const RunSummary a = run_vehicle_simulation(structured, nullptr);
  const RunSummary b = run_vehicle_simulation(dense, nullptr);
  ASSERT_EQ(a.status, RunStatus::Ok) << a.message;
  ASSERT_EQ(b.status, RunStatus::Ok) << b.message;
  ASSERT_EQ(a.probes.size(), 2U);
  for (std::size_t i = 0; i < 2; ++i) {
    const double peak = std::max(std::abs(b.probes[i].max.value), std::abs(b.probes[i].min.value));
    EXPECT_NEAR(a.probes[i].max.value, b.probes[i].max.value, 1e-4 * peak) << "probe " << i;
    EXPECT_NEAR(a.probes[i].min.value, b.probes[i].min.value, 1e-4 * peak) << "probe " << i;
  }
}

// What a run reports must not change what it computes: the configuration solves start from
// the last accepted step (PartitionedDynamics::anchor_warm_start), not from the last
// evaluation, so more probes (an acceleration probe refines its extremes, a body probe solves
// its car) and more history samples leave every other result unchanged to the last bit. Before
// this rule the 3-span case took 2 020 or 2 196 steps depending on whether a refined extreme
// asked if the deck was loaded, and the two coaches below fail it.
TEST(VehicleTypes, WhatARunReportsChangesNothingItComputes) {
  const auto check = [](const std::string& name, const std::string& shipped, const std::string& more_samples,
                        const std::string& extra_probes) {
    const CaseSpec a = load_case_from_string(shipped, "a.toml");
    const CaseSpec b = load_case_from_string(more_samples + extra_probes, "b.toml");
    const auto run = [](const CaseSpec& c) {
      const auto beam = std::make_shared<const BeamModel>(BeamModel::build(c.beam));
      return run_vehicle_simulation(make_vehicle_simulation(c, beam), nullptr);
    };
    const RunSummary ra = run(a), rb = run(b);
    ASSERT_EQ(ra.status, RunStatus::Ok) << name << ": " << ra.message;
    ASSERT_EQ(rb.status, RunStatus::Ok) << name << ": " << rb.message;
    ASSERT_EQ(rb.probes.size(), ra.probes.size() + 2) << name;
    EXPECT_EQ(ra.stats.steps, rb.stats.steps) << name;
    for (std::size_t i = 0; i < ra.probes.size(); ++i) {
      EXPECT_EQ(ra.probes[i].max.value, rb.probes[i].max.value) << name << " probe " << i;
      EXPECT_EQ(ra.probes[i].max.t_s, rb.probes[i].max.t_s) << name << " probe " << i;
      EXPECT_EQ(ra.probes[i].min.value, rb.probes[i].min.value) << name << " probe " << i;
      EXPECT_EQ(ra.probes[i].min.t_s, rb.probes[i].min.t_s) << name << " probe " << i;
    }
  };
  std::ifstream in(std::string(VBI_SOURCE_DIR) + "/cases/bridge_3span_vehicle.toml");
  std::stringstream text;
  text << in.rdbuf();
  const std::string half_car = text.str();
  check("3-span half car", half_car, replace(half_car, "after_exit = \"0.5 s\"", "after_exit = \"0.5 s\"\nsamples = 1733"),
        R"(
[[probes]]
name = "extra_acc"
quantity = "acceleration"
x = "7 m"
[[probes]]
name = "extra_body"
quantity = "ay"
body = "sprung"
)");
  const std::string coaches = replace(railcar_case(2), "t_end = \"0.3 s\"", "t_end = \"0.7 s\"") + two_coach_probes;
  check("two coaches", coaches, replace(coaches, "t_end = \"0.7 s\"", "t_end = \"0.7 s\"\nsamples = 1733"),
        R"(
[[probes]]
name = "extra_acc"
quantity = "acceleration"
x = "7 m"
[[probes]]
name = "extra_body"
quantity = "ay"
vehicle = "coach"
body = "car1.body"
)");
}

TEST(VehicleTypes, BodiesOfACountedRailcarAreProbedByCar) {
  const std::string text = railcar_case(2) + R"(
[[probes]]
name = "rear_body"
quantity = "ay"
vehicle = "coach"
body = "car2.body"
[[probes]]
name = "rear_lead_force"
quantity = "contact_force"
wheel = "car2.wheelset1"
[[probes]]
name = "link"
quantity = "reaction_x"
vehicle = "coach"
joint = "car2.wheelset3_link"
)";
  const CaseSpec spec = load_case_from_string(text, "case.toml");
  const auto& probes = spec.vehicles->probes;
  ASSERT_EQ(probes.size(), 3U);
  EXPECT_EQ(probes[0].vehicle, 1U);  // the second car
  EXPECT_EQ(probes[0].body.body, 0);
  EXPECT_EQ(probes[1].vehicle, 1U);
  EXPECT_EQ(probes[1].wheel, 0U);
  EXPECT_EQ(probes[2].vehicle, 1U);
  const auto& joints = spec.vehicles->vehicles[1].model.constraints;
  ASSERT_LT(probes[2].body.joint, joints.size());
  EXPECT_EQ(mbd::name_of(joints[probes[2].body.joint]), "wheelset3_link");
  EXPECT_EQ(probes[2].body.body, 5);  // wheelset3, the body the link pulls (body_i)
}

TEST(VehicleTypes, ProbesNameTheVehicleBeforeTheBody) {
  // body = "<vehicle>.<body>" without a `vehicle` key, beside a first vehicle of its own.
  std::string text = railcar_case(2);
  text = replace(text, "[[vehicles]]\nname = \"coach\"", R"([[vehicles]]
name = "lead"
type = "quarter_car"
start = "30 m"
speed = "250 km/h"
radius = "0.3 m"
stiffness = "160 kN/m"
sprung_mass = "250 kg"
unsprung_mass = "40 kg"
suspension_stiffness = "16 kN/m"

[[vehicles]]
name = "coach")");
  text += R"(
[[probes]]
name = "rear_body"
quantity = "ay"
body = "coach.car2.body"
[[probes]]
name = "rear_lead_force"
quantity = "contact_force"
wheel = "coach.car2.wheelset1"
[[probes]]
name = "lead_body"
quantity = "y"
body = "body"
)";
  const CaseSpec spec = load_case_from_string(text, "case.toml");
  const auto& probes = spec.vehicles->probes;
  ASSERT_EQ(spec.vehicles->vehicles.size(), 3U);  // the quarter car and the coach's two cars
  ASSERT_EQ(probes.size(), 3U);
  EXPECT_EQ(probes[0].vehicle, 2U);
  EXPECT_EQ(probes[0].body.body, 0);
  EXPECT_EQ(probes[1].vehicle, 2U);
  EXPECT_EQ(probes[1].wheel, 0U);
  EXPECT_EQ(probes[2].vehicle, 0U);  // the first vehicle's, as before
  EXPECT_NE(error_of(replace(text, "body = \"coach.car2.body\"", "body = \"coach.car3.body\"")).find("car3.body"),
            std::string::npos);
}

TEST(VehicleTypes, ABrakedRailcarLocksEachWheelsetToItsBogie) {
  const std::string text = replace(railcar_case(1), "radius = \"0.46 m\"",
                                   "radius = \"0.46 m\"\nbraking = \"locked\"\nfriction = 0.15\n");
  const CaseSpec spec = load_case_from_string(text, "case.toml");
  const VehicleSpec& v = spec.vehicles->vehicles[0];
  ASSERT_EQ(v.wheels.size(), 4U);
  for (std::size_t w = 0; w < 4; ++w) {
    EXPECT_EQ(v.wheels[w].traction, WheelTraction::Locked);
    EXPECT_EQ(v.wheels[w].friction_coefficient, 0.15);
    EXPECT_EQ(v.wheels[w].mount, w < 2 ? 1 : 2);  // front_bogie, rear_bogie
  }
}

TEST(VehicleTypes, QuarterHalfCarAndSprungMassLoad) {
  const std::string quarter = std::string(bridge) + R"(
[[vehicles]]
type = "quarter_car"
speed = "20 m/s"
radius = "0.3 m"
stiffness = "160 kN/m"
sprung_mass = "250 kg"
unsprung_mass = "40 kg"
suspension_stiffness = "16 kN/m"
suspension_damping = "1 kN s/m"
)";
  const CaseSpec q = load_case_from_string(quarter, "q.toml");
  EXPECT_EQ(q.vehicles->vehicles[0].model.bodies.size(), 2U);
  EXPECT_TRUE(std::holds_alternative<LinearContact>(q.vehicles->vehicles[0].wheels[0].law));  // the tyre

  const std::string half = std::string(bridge) + R"(
[[vehicles]]
type = "half_car"
speed = "20 m/s"
radius = "0.3 m"
stiffness = "350 kN/m"
body_mass = "1200 kg"
body_pitch_inertia = "1800 kg m^2"
wheelbase = "2.7 m"
centre_of_mass = "1.1 m"
unsprung_mass = ["80 kg", "70 kg"]
suspension_stiffness = "35 kN/m"
)";
  const CaseSpec h = load_case_from_string(half, "h.toml");
  const VehicleSpec& hv = h.vehicles->vehicles[0];
  ASSERT_EQ(hv.model.bodies.size(), 3U);
  EXPECT_EQ(hv.model.bodies[1].mass_kg, 80.0);
  EXPECT_EQ(hv.model.bodies[2].mass_kg, 70.0);

  const std::string sprung = std::string(bridge) + R"(
[[vehicles]]
type = "sprung_mass"
speed = "100 km/h"
radius = "0.5 m"
mass = "5750 kg"
suspension_stiffness = "1595 kN/m"
)";
  const CaseSpec s = load_case_from_string(sprung, "s.toml");
  EXPECT_TRUE(is_rigid(s.vehicles->vehicles[0].wheels[0].law));  // Yang & Yau's continuous contact
}

TEST(VehicleTypes, BadInputNamesTheKey) {
  const std::string base = railcar_case(1);
  EXPECT_NE(error_of(replace(base, "body_mass = \"47800 kg\"\n", "")).find("body_mass"), std::string::npos);
  const std::string spacing = error_of(replace(base, "axle_spacing = \"2.5 m\"", "axle_spacing = \"18 m\""));
  EXPECT_NE(spacing.find("vehicles[0].axle_spacing"), std::string::npos) << spacing;
  const std::string type = error_of(replace(base, "type = \"railcar\"", "type = \"railcr\""));
  EXPECT_NE(type.find("railcar"), std::string::npos) << type;
  const std::string count = error_of(replace(railcar_case(2), "length = \"24.775 m\"\n", ""));
  EXPECT_NE(count.find("length"), std::string::npos) << count;
  const std::string bodies = error_of(base + "[[vehicles.bodies]]\nname = \"x\"\nmass = 1\ninertia = 1\n");
  EXPECT_NE(bodies.find("only for type = \"multibody\""), std::string::npos) << bodies;
  const std::string mount = error_of(replace(base, "radius = \"0.46 m\"", "radius = \"0.46 m\"\nbraking = \"locked\"\nfriction = 0.3\nmount = \"body\""));
  EXPECT_NE(mount.find("vehicles[0].mount"), std::string::npos) << mount;
}

}  // namespace
}  // namespace vbi

namespace vbi {
namespace {

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(VehicleTypes, SprungMassBuilderReproducesTheYangYauCaseByHand) {
  // cases/yang_yau_1997.toml writes Yang & Yau's sprung mass body by body (checked there against
  // an independent 40-mode solution); type = "sprung_mass" builds the same bodies, joints and
  // spring. They differ in the spring's free length, which the case rounds to 7 digits
  // (0.5353531 m for 0.5 m + M g / k = 0.53535307 m): a preload 0.05 N off the 56 kN weight, 1e-6
  // of it, and in the light wheel's spin inertia, which nothing loads.
  const std::string path = std::string(VBI_SOURCE_DIR) + "/cases/yang_yau_1997.toml";
  const std::string by_hand = file_text(path);
  const auto from = by_hand.find("[[vehicles]]"), to = by_hand.find("[integrator]");
  ASSERT_NE(from, std::string::npos);
  ASSERT_NE(to, std::string::npos);
  const std::string built = by_hand.substr(0, from) + R"([[vehicles]]
name = "car"
type = "sprung_mass"
start = "0 m"
speed = "100 km/h"
radius = "0.5 m"
mass = "5750 kg"
suspension_stiffness = "1595 kN/m"
wheel_mass = "0.1 kg"

)" + by_hand.substr(to);
  // The paper's Adams method at rtol 1e-7 (the bound below is derived for it).
  const std::vector<std::string> adams{"integrator.method=\"adams\"", "integrator.rtol=1e-7", "integrator.atol=1e-7"};
  const CaseSpec a = load_case(path, adams), b = load_case_from_string(built, "built.toml", adams);
  const auto beam_a = std::make_shared<const BeamModel>(BeamModel::build(a.beam));
  const auto beam_b = std::make_shared<const BeamModel>(BeamModel::build(b.beam));
  const RunSummary ra = run_vehicle_simulation(make_vehicle_simulation(a, beam_a), nullptr);
  const RunSummary rb = run_vehicle_simulation(make_vehicle_simulation(b, beam_b), nullptr);
  ASSERT_EQ(rb.status, RunStatus::Ok) << rb.message;
  ASSERT_EQ(ra.probes.size(), 2U);
  ASSERT_EQ(rb.probes.size(), 2U);
  for (std::size_t i = 0; i < 2; ++i) {
    SCOPED_TRACE(ra.probes[i].probe.name);
    // 1e-5 of the probe's peak: the preload's 1e-6 and the integrator's tolerance (rtol = atol =
    // 1e-7 of the natural scales) on two runs whose step sequences differ (measured: 2e-6 of the
    // peak, on the mid-span's upswing after the exit).
    const double peak = std::max(std::abs(ra.probes[i].min.value), std::abs(ra.probes[i].max.value));
    EXPECT_NEAR(rb.probes[i].min.value, ra.probes[i].min.value, 1e-5 * peak);
    EXPECT_NEAR(rb.probes[i].max.value, ra.probes[i].max.value, 1e-5 * peak);
  }
}

}  // namespace
}  // namespace vbi

namespace vbi {
namespace {

// Mid-span deflection of a simply supported beam under a unit load at a (Euler-Bernoulli).
double midspan_influence(double a, double L, double EI) {
  if (a < 0.0 || a > L) return 0.0;
  const double b = a <= 0.5 * L ? a : L - a;
  return b * (3.0 * L * L - 4.0 * b * b) / (48.0 * EI);
}

TEST(VehicleTypes, RailcarCrawlingOverTheDeckDeflectsItAsItsFourStaticAxleLoads) {
  // A symmetric railcar at 1 m/s over the 20 m deck: each axle carries a quarter of the car's
  // weight, and the deepest mid-span deflection is the largest over the car's positions of
  // Σ P δ_mid(x_axle) (closed form, scanned every 0.5 mm). Hermite elements give exact nodal
  // deflections under point loads, and mid-span is a node.
  std::string text = replace(railcar_case(1), "speed = \"250 km/h\"", "speed = \"1 m/s\"");
  text = replace(text, "t_end = \"0.3 s\"", "after_exit = \"0.1 s\"");
  text = replace(text, "[beam.reduction]\nmodes = 3\n", "");
  text = replace(text, "rtol = 1e-3\natol = 1e-3", "rtol = 1e-4\natol = 1e-4");
  text += "[[probes]]\nname = \"midspan\"\nx = \"10 m\"\n";
  const CaseSpec spec = load_case_from_string(text, "crawl.toml");
  const auto beam = std::make_shared<const BeamModel>(BeamModel::build(spec.beam));
  const RunSummary r = run_vehicle_simulation(make_vehicle_simulation(spec, beam), nullptr);
  ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
  const double L = 20.0, EI = 8.0e10, g = 9.80665;
  const double P = (47800.0 + 2 * 3500.0 + 4 * 1800.0) * g / 4.0;
  const double axles[4] = {0.0, -2.5, -17.375, -19.875};  // behind the leading axle
  double deepest = 0.0;
  for (double s = 0.0; s < L + 20.0; s += 5e-4) {
    double w = 0.0;
    for (double a : axles) w += P * midspan_influence(s + a, L, EI);
    deepest = std::max(deepest, w);
  }
  // 5e-4: the dynamic increment of a load crawling at v / (2 f₁ L) = 3.5e-3 and the integrator's
  // rtol = 1e-4 (measured: 1.0e-4).
  EXPECT_NEAR(-r.probes[0].min.value / deepest, 1.0, 5e-4);
}

}  // namespace
}  // namespace vbi
