// vbi run and vbi sweep on the shipped vehicle cases (the paper's section 3): each case is a
// regression test of its physical outputs, and the command contract of vehicle runs
// (summary.json fields, history columns, events) is checked here; plus what bad vehicle input
// says. The reference values were recorded from the cases at their shipped tolerances
// (rtol = atol = 1e-6, where these outputs are converged to ~1e-5); the tolerance 2e-3 of each
// value leaves room for other platforms' rounding, not for changed physics.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "cli_fixtures.hpp"

namespace {

using namespace vbi::testing::cli;
namespace cli = vbi::testing::cli;

fs::path fresh(const std::string& name) { return cli::fresh("vbi_vehicle_test_", name); }

// The probe's "min" in summary.json.
double probe_min(const Json& summary, const std::string& probe) { return number_at(summary, "/probes/" + probe + "/min"); }

// Whether summary.json's contact events hold one of this kind (and, if given, this wheel) with a time.
bool has_event(const Json& summary, const std::string& kind, const std::string& wheel = "") {
  for (const Json& e : summary.at("contact").at("events")) {
    if (e.at("kind") == kind && e.at("t_s").is_number() && (wheel.empty() || e.value("wheel", "") == wheel)) return true;
  }
  return false;
}

TEST(VehicleCases, ThreeSpanVehicleDeflectsTheSecondSpanMoreThanItsMovingLoad) {
  const fs::path vehicle = fresh("fig9"), load = fresh("fig9_load");
  const Result r = run_vbi("run " + case_path("bridge_3span_vehicle.toml") + " -q -o " + vehicle.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Result l = run_vbi("run " + case_path("bridge_3span_moving_load.toml") + " -q -o " + load.string());
  ASSERT_EQ(l.exit_code, 0) << l.output;
  const Json summary = read_json(vehicle / "summary.json");
  EXPECT_EQ(summary.at("status"), "ok");
  EXPECT_NEAR(probe_min(summary, "mid2") / -2.040444e-02, 1.0, 2e-3);
  EXPECT_NEAR(probe_min(summary, "bounce") / 0.1942236, 1.0, 2e-3);
  EXPECT_NEAR(probe_min(read_json(load / "summary.json"), "mid2") / -1.749887e-02, 1.0, 2e-3);
  // Free rolling: no u, to the rounding of the modal beam's static correction (exactly zero on
  // full FE; here 1e-17 m against the 2e-2 m deflection).
  EXPECT_LE(std::abs(number_at(summary, "/probes/mid2_u/max")), 1e-12 * std::abs(probe_min(summary, "mid2")));
  // The front wheel rolls off the bridge end onto the exit road and bounces (separation events).
  EXPECT_TRUE(has_event(summary, "separation")) << summary.at("contact");
  EXPECT_TRUE(has_event(summary, "separation", "car.front")) << summary.at("contact");
  EXPECT_EQ(number_at(summary, "/integrator/repartitions"), 0.0);
  EXPECT_FALSE(summary.at("contact").contains("stop_time_s"));  // nothing brakes
  std::ifstream history(vehicle / "history.csv");
  std::string header;
  std::getline(history, header);
  EXPECT_EQ(header,
            "t_s,position_m,mid1_m,mid1_daf,mid2_m,mid2_daf,mid3_m,mid3_daf,mid2_u_m,bounce_m,pitch_rad,"
            "front_force_N,rear_force_N");
}

struct Study {
  const char* file;
  const char* probe;
  double min;
};

// Figs. 10-12: the wheelbase and foundation studies, each against its recorded values.
TEST(VehicleCases, WheelbaseAndFoundationStudiesReproduceTheirRecordedResponses) {
  const std::vector<Study> studies{{"bridge_3span_wheelbase.toml", "mid2", -2.015742e-02},
                                   {"bridge_3span_wheelbase.toml", "bounce", 0.1945108},
                                   {"bridge_3span_continuous_foundation.toml", "mid2", -1.688952e-02},
                                   {"bridge_3span_continuous_foundation.toml", "bounce", 0.1980844},
                                   {"bridge_3span_discrete_foundation.toml", "mid2", -1.445677e-02},
                                   {"bridge_3span_discrete_foundation.toml", "bounce", 0.2012418}};
  std::string last;
  Json summary;
  for (const Study& s : studies) {
    if (last != s.file) {
      const fs::path dir = fresh(s.file);
      const Result r = run_vbi("run " + case_path(s.file) + " -q -o " + dir.string());
      ASSERT_EQ(r.exit_code, 0) << s.file << ": " << r.output;
      summary = read_json(dir / "summary.json");
      last = s.file;
    }
    EXPECT_NEAR(probe_min(summary, s.probe) / s.min, 1.0, 2e-3) << s.file << " " << s.probe;
  }
}

// Fig. 13: full-lock braking of the front wheel stops the vehicle at 3.316 s (the paper: 3.4 s;
// the hand calculation of tests/simulate/vehicle_braking_test.cpp: 3.315 s), on the rigid bridge
// at 3.313 s; the friction loads the bridge's longitudinal DOFs only when it is elastic.
TEST(VehicleCases, BrakingCaseStopsNearThePapersTimeOnTheElasticAndTheRigidBridge) {
  const fs::path elastic = fresh("fig13"), rigid = fresh("fig13_rigid");
  const Result r = run_vbi("run " + case_path("bridge_3span_braking.toml") + " -q -o " + elastic.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Result q = run_vbi("run " + case_path("bridge_3span_braking.toml") + " -q --set bridge.rigid=true -o " +
                       rigid.string());
  ASSERT_EQ(q.exit_code, 0) << q.output;
  const Json a = read_json(elastic / "summary.json"), b = read_json(rigid / "summary.json");
  EXPECT_NEAR(number_at(a, "/contact/stop_time_s"), 3.31609, 2e-3 * 3.316);
  EXPECT_NEAR(number_at(b, "/contact/stop_time_s"), 3.31303, 2e-3 * 3.313);
  EXPECT_NEAR(number_at(a, "/contact/stop_time_s") / 3.4, 1.0, 0.05);
  EXPECT_TRUE(has_event(a, "stop")) << a.at("contact");
  EXPECT_EQ(b.at("beam").at("representation"), "rigid");
  EXPECT_GT(number_at(a, "/probes/mid2_u/max"), 1e-5);
  EXPECT_EQ(number_at(b, "/probes/mid2_u/max"), 0.0);
}

// The Table 3 vehicle on rigid (continuous) wheels: the rear wheel rolls from the approach onto
// the bridge end A, which the front wheel (0.6 m ahead) has already tilted down. Following that
// kink takes a tensile impulse, so a rigid wheel would leave the road there: vbi reports the
// lift-off where the rear wheel reaches x = 0, at t = (1.55 + 0.6) m / (50 km/h) = 0.15480 s,
// and only that one: as the file runs (the 250 Hz modal beam, rtol 3e-4) and on the full FE model
// at 1e-3 and 1e-4. The front wheel's entry onto the unloaded deck is no lift-off: its kink
// impulse (the interpolated beam state at the located crossing, P = -0.016 N s) lifts it by 8e-11 m,
// below what the run resolves. Until 2026-12-25 it was reported at some tolerances and
// invalidated the run from t = 0.1116 s on.
TEST(VehicleCases, RigidWheelsLiftOffWhereTheRearWheelEntersTheTiltedBridgeEnd) {
  const fs::path dir = fresh("rigid");
  fs::create_directories(dir);
  std::string text = read(case_path("bridge_3span_vehicle.toml"));
  for (const std::string key : {"E_wheel = \"206 GPa\"\n", "poisson_wheel = 0.29\n", "E_beam = \"205.6 GPa\"\n",
                                "poisson_beam = 0.30\n"}) {
    for (auto at = text.find(key); at != std::string::npos; at = text.find(key)) text.erase(at, key.size());
  }
  for (auto at = text.find("contact = \"hertz\""); at != std::string::npos; at = text.find("contact = \"hertz\"")) {
    text.replace(at, 17, "contact = \"rigid\"");
  }
  std::ofstream(dir / "rigid.toml") << text;
  for (const std::string& sets : {std::string(""),
                                 std::string(" --set beam.reduction.enabled=false --set integrator.rtol=1e-3 --set integrator.atol=1e-3"),
                                 std::string(" --set beam.reduction.enabled=false --set integrator.rtol=1e-4 --set integrator.atol=1e-4")}) {
    SCOPED_TRACE(sets);
    const Result r = run_vbi("run " + (dir / "rigid.toml").string() + " --set integrator.linear=dense" + sets + " --force -o " +
                             (dir / "out").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("contact: car.rear lift_off at t = 0.1548"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("car.front lift_off"), std::string::npos) << r.output;
    const Json summary = read_json(dir / "out" / "summary.json");
    EXPECT_NEAR(number_at(summary, "/contact/valid_until_s"), 2.15 / (50 / 3.6), 1e-5);
  }
}

TEST(VehicleCases, SpeedSweepWritesOneRowPerSpeed) {
  const fs::path dir = fresh("sweep");
  const Result r = run_vbi("sweep " + case_path("bridge_3span_vehicle.toml") +
                       " -q --vary 'vehicles[0].speed=40 km/h:60 km/h:3' -j 2 -o " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream csv(dir / "sweep.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("vehicles[0].speed,status,mid1_max,", 0), 0U) << line;
  int rows = 0;
  while (std::getline(csv, line)) {
    EXPECT_NE(line.find(",ok,"), std::string::npos) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 3);
}

struct BadInput {
  const char* name;
  std::string set;       ///< --set overrides applied to bridge_3span_vehicle.toml
  std::string expected;  ///< a piece of the error message
};

class VehicleBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(VehicleBadInput, IsRejectedWithAMessageNamingTheKey) {
  const BadInput& c = GetParam();
  const Result r = run_vbi("check " + case_path("bridge_3span_vehicle.toml") + " " + c.set);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(c.expected), std::string::npos) << r.output;
}

INSTANTIATE_TEST_SUITE_P(
    Keys, VehicleBadInput,
    ::testing::Values(
        BadInput{"UnknownWheelBody", "--set 'vehicles[0].wheels[0].body=frnt'",
                 "vehicles[0].wheels[0].body = \"frnt\": unknown body 'frnt'; did you mean 'front'?"},
        BadInput{"LockedWheelWithoutFriction", "--set 'vehicles[0].wheels[0].braking=locked'",
                 "missing required key 'friction'"},
        BadInput{"FrictionOnAFreeWheel", "--set 'vehicles[0].wheels[0].friction=0.5'",
                 "only for braking = \"locked\" or \"torque\""},
        BadInput{"RigidContactWithHertzMaterials", "--set 'vehicles[0].wheels[1].contact=rigid'",
                 "vehicles[0].wheels[1].E_wheel = \"206 GPa\": not for contact = \"rigid\""},
        BadInput{"NegativeRadius", "--set 'vehicles[0].wheels[0].radius=-0.1'", "vehicles[0].wheels[0].radius"},
        BadInput{"MaterialsWithLinearContact", "--set 'vehicles[0].wheels[0].contact=linear'",
                 "missing required key 'stiffness'"},
        BadInput{"NegativeSpeed", "--set 'vehicles[0].speed=-1'", "vehicles[0].speed = -1"},
        BadInput{"UnknownProbeWheel", "--set 'probes[6].wheel=middle'", "unknown wheel 'middle'"}),
    [](const ::testing::TestParamInfo<BadInput>& p) { return std::string(p.param.name); });

TEST(VehicleBadInput, ErrorsPointAtTheLineOfTheCaseFile) {
  const Result r = run_vbi("check " + case_path("bridge_3span_vehicle.toml") + " --set 'vehicles[0].wheels[0].body=frnt'");
  EXPECT_NE(r.output.find("--set vehicles[0].wheels[0].body=frnt"), std::string::npos) << r.output;
  const fs::path dir = fresh("bad_file");
  fs::create_directories(dir);
  std::string text = read(case_path("bridge_3span_vehicle.toml"));
  text.replace(text.find("body = \"front\"\nradius"), 14, "body = \"frnt\"");
  std::ofstream(dir / "bad.toml") << text;
  const Result f = run_vbi("check " + (dir / "bad.toml").string());
  EXPECT_EQ(f.exit_code, 1);
  EXPECT_NE(f.output.find("bad.toml:"), std::string::npos) << f.output;
  EXPECT_NE(f.output.find(": vehicles[0].wheels[0].body = \"frnt\": unknown body"), std::string::npos) << f.output;
}

TEST(VehicleBadInput, BrakingWithoutAnEndTimeAsksForOne) {
  const fs::path dir = fresh("no_t_end");
  fs::create_directories(dir);
  std::string text = read(case_path("bridge_3span_braking.toml"));
  text.replace(text.find("t_end = \"4.5 s\"\n"), 16, "");
  std::ofstream(dir / "braking.toml") << text;
  const Result r = run_vbi("run " + (dir / "braking.toml").string() + " -q -o " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("output.t_end"), std::string::npos) << r.output;
}

// A rigid wheel couples its force algebraically, which the structured Newton solve does not
// model: BDF and alpha take the dense Jacobian when the case names no `linear` (they were
// refused), and a case that asks for "structured" by name is still refused (bad_input_test).
TEST(VehicleCli, ImplicitMethodsOnARigidWheelTakeTheDenseJacobianByDefault) {
  for (const char* method : {"alpha", "bdf"}) {
    const fs::path dir = fresh(std::string("rigid_") + method);
    const Result r = run_vbi("run " + case_path("yang_yau_1997.toml") + " -q --set integrator.method=" + method +
                             " --set integrator.rtol=1e-5 --set integrator.atol=1e-5 -o " + dir.string());
    EXPECT_EQ(r.exit_code, 0) << method << "\n" << r.output;
    EXPECT_EQ(read_json(dir / "summary.json").at("status"), "ok");
  }
}

}  // namespace
