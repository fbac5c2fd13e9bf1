// The modal train model (vbi/simulate/modal_train.hpp): linear railcars on the beam's lowest
// modes, Newmark at a fixed step. Its beam side against the exact method (the same axle loads
// held constant), its statics against the lever rule, its quasi-static limit against the
// influence line, its step and mode count against finer ones, the car bodies' response. The
// interaction itself against the multibody vehicle runs: tests/rail/rail_interaction_test.cpp.
//
// The deck is cases/rail_ss_20m.toml's (20 m, EI = 8e10 N m², 25 t/m: f₁ = 7.07 Hz, ζ = 1 % at
// modes 1 and 3); the cars are ICE 3 intermediate cars (cases/trains/ice3.toml), whose regular
// spacing D = 24.775 m puts the deck's resonances at v = f₁ D / i: 175, 87.6, 58.4 m/s.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "vbi/simulate/exact_moving_load.hpp"
#include "vbi/simulate/modal_train.hpp"
#include "vbi/simulate/run.hpp"

namespace vbi {
namespace {

constexpr double g = 9.80665;
constexpr double deck_L = 20.0, f1_Hz = 7.0735;  // f₁ of the 10-element deck (the continuum's 7.07 Hz)
constexpr double car_D = 24.775;

std::shared_ptr<const BeamModel> rail_deck() {
  BeamDescription d;
  d.spans = {{deck_L, {8.0e10, 35e9 * 8.0, 25000.0}}};
  d.elements_per_span = 10;
  d.supports = {{SupportKind::Pinned, {}}, {SupportKind::Roller, {}}};
  d.modal_damping = ModalDampingRatios{1, 3, 0.01, 0.01};
  return std::make_shared<const BeamModel>(BeamModel::build(d));
}

RailcarParameters ice3_car(int k) {
  RailcarParameters p;
  p.name = fmt::format("car{}", k);
  p.body_mass_kg = 47800.0;
  p.body_pitch_inertia_kg_m2 = 1957888.0;
  p.bogie_mass_kg = 3500.0;
  p.bogie_pitch_inertia_kg_m2 = 1715.0;
  p.wheelset_mass_kg = 1800.0;
  p.bogie_spacing_m = 17.375;
  p.axle_spacing_m = 2.5;
  p.primary_stiffness_N_per_m = 2.4e6;
  p.primary_damping_N_s_per_m = 2.0e4;
  p.secondary_stiffness_N_per_m = 7.0e5;
  p.secondary_damping_N_s_per_m = 4.0e4;
  p.length_m = car_D;
  return p;
}

/// `cars` ICE 3 cars on Hertz wheels (steel on steel, R = 0.46 m: K_H of the case files' default materials, Park & Park's Table 2).
ModalTrainSpec ice3_train(int cars) {
  ModalTrainSpec s;
  s.beam = rail_deck();
  for (int k = 1; k <= cars; ++k) s.cars.push_back(ice3_car(k));
  s.contact = HertzContact{hertz_constant(206.0e9, 0.29, 205.6e9, 0.30, 0.46)};
  s.deck_x_m = {10.0};
  s.acceleration_cutoff_Hz = 64.0;  // modes 1-3, as the rail check's max(30 Hz, 1.5 f₁, f₃)
  s.after_exit_s = 0.3;
  return s;
}

/// The same axle loads, the same speed and the same window as moving forces by the exact method.
RunSummary exact_run(const ModalTrainModel& model, double v) {
  const ModalTrainSpec& m = model.spec();
  SimulationSpec e;
  e.beam = m.beam;  // shared
  e.integrator.method = IntegrationMethod::Exact;
  e.load.kind = MovingSystemKind::Forces;
  e.load.path = {-m.lead_in_m, v, 0.0};
  for (const TrainAxle& a : model.static_axle_loads()) e.load.forces.push_back({-a.behind_first_m, a.force_N});
  e.probes = {{"defl", ProbeQuantity::Deflection, 10.0, 0.0}, {"acc", ProbeQuantity::Acceleration, 10.0, m.acceleration_cutoff_Hz}};
  e.t_end_s = static_cast<double>(model.steps_at(v)) * model.time_step_s();
  e.output_interval_s = e.t_end_s;
  return run_exact(e, nullptr);
}

double peak(const ProbeSummary& p) { return std::max(std::abs(p.max.value), std::abs(p.min.value)); }

TEST(ModalTrain, StaticAxleLoadsAreTheCarsWeightByTheLeverRule) {
  // A car whose body sits 5.448 m behind its front bogie of 18.7 m (the Eurostar EC1's layout):
  // the front bogie takes (18.7 − 5.448) / 18.7 of the body, the rear the rest; each wheelset half
  // its bogie's share and bogie, and its own weight.
  ModalTrainSpec s = ice3_train(1);
  RailcarParameters& p = s.cars.front();
  p.bogie_spacing_m = 18.7;
  p.centre_of_mass_m = 5.448;
  p.length_m = 0.0;
  const ModalTrainModel model(s);
  const auto& loads = model.static_axle_loads();
  ASSERT_EQ(loads.size(), 4u);
  const double front = 0.5 * (p.body_mass_kg * g * (18.7 - 5.448) / 18.7 + p.bogie_mass_kg * g) + p.wheelset_mass_kg * g;
  const double rear = 0.5 * (p.body_mass_kg * g * 5.448 / 18.7 + p.bogie_mass_kg * g) + p.wheelset_mass_kg * g;
  const double expected[4] = {front, front, rear, rear};
  const double behind[4] = {0.0, 2.5, 18.7, 18.7 + 2.5};
  double total = 0.0;
  for (std::size_t j = 0; j < 4; ++j) {
    EXPECT_NEAR(loads[j].force_N, expected[j], 1e-12 * expected[j]) << j;  // the same arithmetic, rounding apart
    EXPECT_NEAR(loads[j].behind_first_m, behind[j], 1e-12) << j;
    total += loads[j].force_N;
  }
  const double weight = (p.body_mass_kg + 2 * p.bogie_mass_kg + 4 * p.wheelset_mass_kg) * g;
  EXPECT_NEAR(total, weight, 1e-12 * weight);
  EXPECT_NEAR(model.length_m(), 18.7 + 2.5, 1e-12);
}

TEST(ModalTrain, HeldWheelForcesCrossTheModalDeckAsTheExactMethodsMovingForces) {
  // With the wheel forces held at their static values the model is the beam alone under moving
  // forces: modes, shape functions, damping, cut-off, static correction and Newmark's step,
  // against the exact method's closed form of the same FE beam. At the resonances 58.4 and
  // 87.6 m/s and off them.
  ModalTrainSpec s = ice3_train(2);
  const ModalTrainModel dynamic(s);
  s.vehicle_dynamics = false;
  s.time_step_s = dynamic.time_step_s();  // the step the interaction runs take (0.16 ms here)
  s.mode_cutoff_Hz = 1.5 * dynamic.highest_wheel_hop_Hz();  // and their modes
  const ModalTrainModel held(s);
  ASSERT_EQ(held.modes_kept(), dynamic.modes_kept());
  ASSERT_EQ(held.modes_counted(), 3);
  double worst_defl = 0.0, worst_acc = 0.0;
  for (const double v : {40.0, f1_Hz * car_D / 3, f1_Hz * car_D / 2, 110.0}) {
    const ModalTrainResult r = held.run(v);
    ASSERT_EQ(r.status, ModalTrainStatus::Ok);
    const RunSummary e = exact_run(held, v);
    ASSERT_EQ(e.status, RunStatus::Ok) << e.message;
    const double defl = peak(e.probes[0]), acc = peak(e.probes[1]);
    // Deflection: the kept modes plus the static correction are the FE beam's static response
    // exactly; what is left is Newmark's O((ω dt)²) on the dynamic part: 1e-4 (measured 8.1e-6).
    EXPECT_NEAR(r.deflection_m[0], defl, 1e-4 * defl) << v;
    // Acceleration (modes 1-3): the step's error on the third mode, (ω₃ dt)² / 12 = 0.3 % of its
    // phase, and the parabola between samples: 1 % (measured 0.25 %).
    EXPECT_NEAR(r.acceleration_m_per_s2[0], acc, 0.01 * acc) << v;
    worst_defl = std::max(worst_defl, std::abs(r.deflection_m[0] / defl - 1));
    worst_acc = std::max(worst_acc, std::abs(r.acceleration_m_per_s2[0] / acc - 1));
  }
  ::testing::Test::RecordProperty("deflection_error", fmt::format("{:.2e}", worst_defl));
  ::testing::Test::RecordProperty("acceleration_error", fmt::format("{:.2e}", worst_acc));
}

TEST(ModalTrain, CrawlingTrainDeflectsTheDeckAsItsStaticLoadsOnTheInfluenceLine) {
  const ModalTrainModel model(ice3_train(2));
  const double v = 1.0;  // speed parameter v / (2 f₁ L) = 0.0035: quasi-static
  const ModalTrainResult r = model.run(v);
  ASSERT_EQ(r.status, ModalTrainStatus::Ok);
  std::vector<MovingForce> forces;
  for (const TrainAxle& a : model.static_axle_loads()) forces.push_back({-a.behind_first_m, a.force_N});
  const double w_static = std::abs(static_extreme_deflection(*model.spec().beam, forces, 10.0));
  // The dynamic part at crawl is a fraction of the speed parameter (0.35 %), and the cars'
  // inertia on the slowly deflecting deck less still: 1e-3 (measured 6.4e-6).
  EXPECT_NEAR(r.deflection_m[0], w_static, 1e-3 * w_static);
  ::testing::Test::RecordProperty("relative_difference", fmt::format("{:.2e}", r.deflection_m[0] / w_static - 1));
  // The car bodies ride the slowly deflecting deck: their acceleration is that of a 1.6 mm dip
  // crossed in 20 s, far below the 1 m/s² of "very good" comfort.
  for (double a : r.body_acceleration_m_per_s2) EXPECT_LT(a, 1e-3);
  EXPECT_GT(r.min_contact_force_N, 0.9 * model.static_axle_loads().front().force_N);
}

TEST(ModalTrain, TheStepAndTheModesKeptAreConverged) {
  // At the second resonance (87.6 m/s), where the deck and the interaction are strongest: the
  // rule's step (40 a period of the wheel hop at 157 Hz) and modes (up to 1.5 × the hop) against
  // a quarter of the step and every vertical mode of the FE deck (20, up to 3.6 kHz).
  const double v = f1_Hz * car_D / 2;
  ModalTrainSpec s = ice3_train(2);
  const ModalTrainModel rule(s);
  s.time_step_s = rule.time_step_s() / 4;
  s.mode_cutoff_Hz = 1e6;
  const ModalTrainModel fine(s);
  EXPECT_EQ(rule.modes_kept(), 5);
  EXPECT_EQ(fine.modes_kept(), 20);
  const ModalTrainResult a = rule.run(v), b = fine.run(v);
  ASSERT_EQ(a.status, ModalTrainStatus::Ok);
  ASSERT_EQ(b.status, ModalTrainStatus::Ok);
  // Second order in the step: a quarter of it leaves 1/16 of the error; 0.5 % bounds the rule's
  // (measured: deflection 1.2e-5, deck acceleration 6.9e-4, car bodies 2.2e-4).
  EXPECT_NEAR(a.deflection_m[0], b.deflection_m[0], 5e-3 * b.deflection_m[0]);
  EXPECT_NEAR(a.acceleration_m_per_s2[0], b.acceleration_m_per_s2[0], 5e-3 * b.acceleration_m_per_s2[0]);
  for (std::size_t c = 0; c < 2; ++c) {
    EXPECT_NEAR(a.body_acceleration_m_per_s2[c], b.body_acceleration_m_per_s2[c], 5e-3 * b.body_acceleration_m_per_s2[c]);
  }
  ::testing::Test::RecordProperty("deflection_difference", fmt::format("{:.2e}", a.deflection_m[0] / b.deflection_m[0] - 1));
  ::testing::Test::RecordProperty("acceleration_difference",
                                  fmt::format("{:.2e}", a.acceleration_m_per_s2[0] / b.acceleration_m_per_s2[0] - 1));
  ::testing::Test::RecordProperty("body_difference", fmt::format("{:.2e}", a.body_acceleration_m_per_s2[0] /
                                                                               b.body_acceleration_m_per_s2[0] - 1));
}

TEST(ModalTrain, CarBodiesShakeMoreAsTheTrainNearsTheDecksFirstResonance) {
  // The deck under a train of cars D apart vibrates at resonance when v = f₁ D: towards it the
  // deck's dynamic deflection under the cars grows, and with it what the bodies ride. Eight cars
  // (the ICE 3's count) at 0.5, 0.6 and 0.7 of v₁ = 175 m/s.
  const ModalTrainModel model(ice3_train(8));
  double previous = 0.0;
  for (const double ratio : {0.5, 0.6, 0.7}) {
    const ModalTrainResult r = model.run(ratio * f1_Hz * car_D);
    ASSERT_EQ(r.status, ModalTrainStatus::Ok);
    const double body = *std::max_element(r.body_acceleration_m_per_s2.begin(), r.body_acceleration_m_per_s2.end());
    EXPECT_TRUE(std::isfinite(body));
    EXPECT_GT(body, 1.1 * previous) << ratio;  // 10 % more at least (measured 0.028, 0.035, 0.049 m/s²)
    ::testing::Test::RecordProperty(fmt::format("body_acc_at_{}_v1", ratio), fmt::format("{:.4f}", body));
    previous = body;
  }
}

TEST(ModalTrain, BadSpecificationsAreRefused) {
  ModalTrainSpec s = ice3_train(1);
  s.contact = RigidContact{};
  EXPECT_THROW(ModalTrainModel{s}, std::invalid_argument);
  s = ice3_train(1);
  s.deck_x_m = {21.0};
  EXPECT_THROW(ModalTrainModel{s}, std::invalid_argument);
  s = ice3_train(1);
  s.cars.clear();
  EXPECT_THROW(ModalTrainModel{s}, std::invalid_argument);
  const ModalTrainModel model(ice3_train(1));
  EXPECT_THROW((void)model.run(0.0), std::invalid_argument);
}

}  // namespace
}  // namespace vbi
