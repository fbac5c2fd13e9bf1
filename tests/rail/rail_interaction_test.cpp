// The interaction model of vbi rail (rail.interaction_trains, docs/rail.md): real trains crossing
// the check's deck as their cars (the modal model by default, the multibody vehicles with
// interaction_model = "multibody") beside the same train's static axle loads as moving forces.
// Short trains (one and two ICE 3 cars, written here) on the 20 m deck of cases/rail_ss_20m.toml,
// a few speeds, so that the whole file runs in a few seconds.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "vbi/case/case_error.hpp"
#include "vbi/case/load_case.hpp"
#include "vbi/case/rail_check.hpp"
#include "vbi/simulate/exact_moving_load.hpp"
#include "vbi/simulate/run.hpp"

namespace vbi {
namespace {

namespace fs = std::filesystem;

// One ICE 3 intermediate car (cases/trains/ice3.toml, C2): 47.8 t body, two 3.5 t bogies, four
// 1.8 t wheelsets; 10 + 20 m of deck ahead at the start.
const char* const ice3_car = R"(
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
constexpr double car_mass_kg = 47800 + 2 * 3500 + 4 * 1800;

std::string one_car_file() {
  return std::string("[[vehicles]]\nname = \"icecar\"\ntype = \"railcar\"\nspeed = \"300 km/h\"\nradius = \"0.46 m\"\n") +
         ice3_car + "\n[beam]\nelements_per_span = 2\n# the file's own beam: not the check's\n";
}

std::string two_car_file() {
  return std::string("[[vehicles]]\nname = \"ice2\"\ntype = \"train\"\nspeed = \"300 km/h\"\nradius = \"0.46 m\"\n") +
         "[[vehicles.cars]]\ncount = 2\n" + ice3_car;
}

/// The 20 m deck of cases/rail_ss_20m.toml with HSLM-A1 and the given real trains.
std::string rail_case(const std::string& speeds, const std::string& trains, const std::string& extra = "") {
  return R"([beam]
elements_per_span = 10
supports = ["pinned", "roller"]
[beam.section]
EI = "8.0e10 N m^2"
E = "35 GPa"
A = "8 m^2"
mass_per_length = "25000 kg/m"
[[beam.spans]]
length = "20 m"
[rail]
trains = ["HSLM-A1"]
max_line_speed = "350 km/h"
bridge_type = "prestressed"
deck = ["10 m"]
speeds = ")" + speeds + "\"\ninteraction_trains = " + trains + "\n" + extra;
}

class RailInteraction : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("vbi_rail_interaction_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "trains");
    write("trains/icecar.toml", one_car_file());
    write("trains/ice2.toml", two_car_file());
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(dir_ / name) << text; }
  /// Loads `text` as the case file dir/rail.toml (the train paths are relative to it).
  [[nodiscard]] CaseSpec load(const std::string& text) const {
    write("rail.toml", text);
    return load_case((dir_ / "rail.toml").string());
  }
  fs::path dir_;
};

TEST_F(RailInteraction, RealTrainAtCrawlingSpeedDeflectsTheDeckLikeItsStaticAxleLoads) {
  const RailSetup s = setup_rail(load(rail_case("5 m/s:5 m/s:1", "[\"trains/icecar.toml\"]")));
  ASSERT_EQ(s.interaction.size(), 1u);
  const RailInteractionSetup& car = s.interaction.front();
  // The static axle loads are the car's weight: equilibrium of the built car at rest (its
  // statics are solved to Newton's 1e-12; 1e-9 of the weight allows for the sum's rounding).
  ASSERT_EQ(car.axle_loads.axles.size(), 4u);
  EXPECT_NEAR(car.axle_loads.total_force_N(), car_mass_kg * 9.80665, 1e-9 * car_mass_kg * 9.80665);
  // Symmetric car (centre of mass midway): four equal axle loads, a quarter of the weight each.
  for (const TrainAxle& a : car.axle_loads.axles) EXPECT_NEAR(a.force_N, car_mass_kg * 9.80665 / 4, 1e-6 * a.force_N);
  EXPECT_NEAR(car.axle_loads.axles.back().behind_first_m, 17.375 + 2.5, 1e-9);  // the wheelbase

  const RailCheckRuns runs = run_rail_check(s, 1);
  ASSERT_EQ(runs.interaction_points.size(), 1u);
  const RailInteractionPoint& p = runs.interaction_points[0][0];
  ASSERT_EQ(p.status, "ok") << p.message;
  // At 5 m/s the speed parameter v / (2 f1 L) is 0.018: the deck responds quasi-statically, so the
  // car (its masses lag the deck by less than that) and the moving forces of its static loads
  // deflect it alike. 1 % covers the suspension's small dynamic load (the car bounces at ~1 Hz as
  // it rolls onto the deflecting deck) and the modal model's step (measured 2.4e-4).
  EXPECT_NEAR(p.defl, p.forces_defl, 0.01 * p.forces_defl);
  // Below the cut-off the deck's acceleration at crawl is that of the loads' passage and the small
  // vibration their arrival starts; the car's masses riding the deck change it by about their
  // share of the moving mass, here a few per mille: 2 % (measured 2.7e-3).
  EXPECT_NEAR(p.acc, p.forces_acc, 0.02 * p.forces_acc);
  RecordProperty("acceleration_ratio", fmt::format("{:.4f}", p.acc / p.forces_acc));
  RecordProperty("deflection_ratio", fmt::format("{:.6f}", p.defl / p.forces_defl));
  // And the moving forces' peak is the static extreme of the same loads (influence line), within
  // the quasi-static amplification of ~2 v / (2 f1 L) = 4 %.
  // (static_extreme_deflection is signed, down −; the peaks are magnitudes.)
  const double static_w = std::abs(static_extreme_deflection(*s.beam, car.axle_loads.moving_forces(), 10.0));
  EXPECT_NEAR(p.forces_defl, static_w, 0.04 * static_w);
  // Δζ changes only the small dynamic part of a quasi-static response: 1e-3 of it.
  EXPECT_NEAR(p.dzeta_defl, p.forces_defl, 1e-3 * p.forces_defl);
  // The car body barely moves at crawl: 1e-2 m/s² is far below the comfort levels (1 m/s²).
  EXPECT_LT(p.body_acc, 1e-2);
  EXPECT_EQ(p.body_car, 1);
}

TEST_F(RailInteraction, TheModalModelAgreesWithTheMultibodyVehicleRuns) {
  // The same two cars at the deck's third and second resonances v = f₁ D / i (f₁ = 7.07 Hz, D =
  // 24.775 m: 58.4 and 87.6 m/s), where the interaction is strongest, and at 110 m/s: once as
  // the modal model (the cars' 10-DOF linear model, linearised Hertz contact, the deck's lowest 5
  // modes, Newmark) and once as the multibody vehicles on the FE deck (nonlinear Hertz wheels,
  // generalised-α at the check's rtol = atol = 1e-5, whose deck acceleration for these two cars
  // is within 0.5 % of its own at 1e-6), both with the EN cut-off on the deck acceleration.
  const std::string speeds = "58.4 m/s:110 m/s:3";  // 58.4, 84.2, 110
  const RailSetup modal = setup_rail(load(rail_case(speeds, "[\"trains/ice2.toml\"]")));
  const RailSetup multibody =
      setup_rail(load(rail_case(speeds, "[\"trains/ice2.toml\"]", "interaction_model = \"multibody\"\n")));
  ASSERT_EQ(multibody.vehicle_integrator.rtol, 1e-5);
  ASSERT_TRUE(modal.interaction[0].modal);
  ASSERT_FALSE(multibody.interaction[0].modal);
  // The static axle loads: the lever rule of the linear cars and the multibody start's Newton
  // solve (to 1e-12) are the same statics: 1e-9 of a wheel load.
  const auto& a = modal.interaction[0].axle_loads.axles;
  const auto& b = multibody.interaction[0].axle_loads.axles;
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t j = 0; j < a.size(); ++j) {
    EXPECT_NEAR(a[j].force_N, b[j].force_N, 1e-9 * b[j].force_N) << j;
    EXPECT_NEAR(a[j].behind_first_m, b[j].behind_first_m, 1e-9) << j;
  }
  const RailCheckRuns x = run_rail_check(modal, 1), y = run_rail_check(multibody, 2);
  double worst_defl = 0.0, worst_acc = 0.0, worst_body = 0.0;
  for (std::size_t j = 0; j < modal.speeds_m_per_s.size(); ++j) {
    const RailInteractionPoint& p = x.interaction_points[0][j];
    const RailInteractionPoint& q = y.interaction_points[0][j];
    ASSERT_EQ(p.status, "ok") << p.message;
    ASSERT_EQ(q.status, "ok") << q.message;
    // What separates them: the linearised contact (the wheel forces vary by ±10 %, where the
    // Hertz law's curvature is 4e-3 of the variation), the deck's modes above 176 Hz, and the
    // two integrators' errors (the modal step's 0.25 % on the acceleration, the multibody's
    // 0.5 %). Deflection 2e-4 and car bodies 1e-3 (measured 3.3e-5 and 1.8e-4: both models
    // integrate those smooth, slow responses far more closely), the deck acceleration below the
    // cut-off 1.5 % (measured 0.7 %; 0.4 % against the multibody at 1e-6).
    EXPECT_NEAR(p.defl, q.defl, 2e-4 * q.defl) << modal.speeds_m_per_s[j];
    EXPECT_NEAR(p.body_acc, q.body_acc, 1e-3 * q.body_acc) << modal.speeds_m_per_s[j];
    EXPECT_NEAR(p.acc, q.acc, 0.015 * q.acc) << modal.speeds_m_per_s[j];
    // The same exact runs of axle loads equal to 1e-12 (the lever rule against Newton's statics).
    EXPECT_NEAR(p.forces_acc, q.forces_acc, 1e-9 * q.forces_acc);
    worst_defl = std::max(worst_defl, std::abs(p.defl / q.defl - 1));
    worst_acc = std::max(worst_acc, std::abs(p.acc / q.acc - 1));
    worst_body = std::max(worst_body, std::abs(p.body_acc / q.body_acc - 1));
  }
  RecordProperty("deflection_difference", fmt::format("{:.2e}", worst_defl));
  RecordProperty("acceleration_difference", fmt::format("{:.2e}", worst_acc));
  RecordProperty("body_acceleration_difference", fmt::format("{:.2e}", worst_body));
}

TEST_F(RailInteraction, MovingForceColumnsAreTheHslmRunsOfTheSameAxleLoads) {
  // The moving-force side is the check's own machinery: the real train's static axle loads run as
  // an HSLM train does (run_rail_point on the check's beam and basis) give the same numbers, on
  // the beam without Δζ and, from a check with interaction_damping = true, on the one with it.
  const std::string speeds = "58.4 m/s:87.6 m/s:2";
  const RailSetup s = setup_rail(load(rail_case(speeds, "[\"trains/ice2.toml\"]")));
  const RailSetup with = setup_rail(load(rail_case(speeds, "[\"trains/ice2.toml\"]", "interaction_damping = true\n")));
  const RailCheckRuns runs = run_rail_check(s, 1);
  const Train& loads = s.interaction[0].axle_loads;
  const ExactModalBasis basis(rail_point_simulation(s, loads, s.speeds_m_per_s[0]));
  const ExactModalBasis basis_with(rail_point_simulation(with, loads, s.speeds_m_per_s[0]));
  for (std::size_t j = 0; j < s.speeds_m_per_s.size(); ++j) {
    const double v = s.speeds_m_per_s[j];
    const RailInteractionPoint& p = runs.interaction_points[0][j];
    const RailPoint hslm = run_rail_point(s, basis, loads, v), hslm_with = run_rail_point(with, basis_with, loads, v);
    ASSERT_EQ(hslm.status, "ok");
    // The same exact method on the same beam, loads and window: equal to rounding (1e-12).
    EXPECT_NEAR(p.forces_acc, hslm.acc, 1e-12 * hslm.acc) << v;
    EXPECT_NEAR(p.forces_defl, hslm.defl, 1e-12 * hslm.defl) << v;
    EXPECT_NEAR(p.dzeta_acc, hslm_with.acc, 1e-12 * hslm_with.acc) << v;
    EXPECT_NEAR(p.dzeta_defl, hslm_with.defl, 1e-12 * hslm_with.defl) << v;
    // Δζ (0.30 % on 1 % for L = 20 m) damps the resonant response: less acceleration.
    EXPECT_LT(p.dzeta_acc, p.forces_acc) << v;
  }
}

TEST_F(RailInteraction, SummaryAndInteractionCsvHoldTheMaximaOverTheSpeeds) {
  const RailSetup s = setup_rail(load(rail_case("60 m/s:80 m/s:2", "[\"trains/ice2.toml\"]")));
  ASSERT_EQ(s.interaction.size(), 1u);
  EXPECT_EQ(s.interaction[0].cars.size(), 2u);
  const RailCheckRuns runs = run_rail_check(s, 2);
  // The HSLM check is what it was: envelope.csv names only its trains.
  const std::string envelope = rail_envelope_csv(s, runs.points);
  EXPECT_EQ(envelope.substr(0, envelope.find('\n')), "speed_m_per_s,HSLM-A1_acc_m_per_s2,HSLM-A1_defl_m");
  const std::string csv = rail_interaction_csv(s, runs.interaction_points);
  std::istringstream lines(csv);
  std::string header;
  std::getline(lines, header);
  EXPECT_EQ(header,
            "speed_m_per_s,ice2_acc_m_per_s2,ice2_defl_m,ice2_body_acc_m_per_s2,ice2_body_acc_car,"
            "ice2_forces_acc_m_per_s2,ice2_forces_defl_m,ice2_forces_dzeta_acc_m_per_s2,ice2_forces_dzeta_defl_m");
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(lines, line);) {
    std::vector<double> row;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::stod(cell));
    ASSERT_EQ(row.size(), 9u) << line;
    rows.push_back(row);
  }
  ASSERT_EQ(rows.size(), 2u);
  const auto summary = nlohmann::json::parse(rail_summary_json(s, runs.trains, runs.wall_s, runs.interrupted, runs.interaction));
  ASSERT_TRUE(summary.contains("interaction"));
  const auto& j = summary["interaction"]["ice2"];
  // The maximum over the speeds and the speed it is at, column by column (the json's numbers are
  // the same doubles; the csv's have 10 significant digits).
  const auto check = [&](std::size_t column, const nlohmann::json& value, const nlohmann::json& speed) {
    const std::size_t best = rows[0][column] >= rows[1][column] ? 0 : 1;
    EXPECT_NEAR(value.get<double>(), rows[best][column], 1e-9 * rows[best][column]) << "column " << column;
    EXPECT_NEAR(speed.get<double>(), rows[best][0], 1e-9 * rows[best][0]) << "column " << column;
  };
  check(1, j["max_acc_m_per_s2"], j["speed_at_max_acc_m_per_s"]);
  check(2, j["max_defl_m"], j["speed_at_max_defl_m_per_s"]);
  check(3, j["max_body_acc_m_per_s2"], j["speed_at_max_body_acc_m_per_s"]);
  check(5, j["moving_forces"]["max_acc_m_per_s2"], j["moving_forces"]["speed_at_max_acc_m_per_s"]);
  check(6, j["moving_forces"]["max_defl_m"], j["moving_forces"]["speed_at_max_defl_m_per_s"]);
  check(7, j["moving_forces_dzeta"]["max_acc_m_per_s2"], j["moving_forces_dzeta"]["speed_at_max_acc_m_per_s"]);
  check(8, j["moving_forces_dzeta"]["max_defl_m"], j["moving_forces_dzeta"]["speed_at_max_defl_m_per_s"]);
  EXPECT_EQ(j["cars"], 2);
  EXPECT_EQ(j["axles"], 8);
  EXPECT_NEAR(j["weight_N"].get<double>(), 2 * car_mass_kg * 9.80665, 1e-9 * 2 * car_mass_kg * 9.80665);
  const std::size_t best_body = rows[0][3] >= rows[1][3] ? 0 : 1;
  EXPECT_EQ(j["body_acc_car"], "car" + std::to_string(static_cast<int>(rows[best_body][4])));
  EXPECT_EQ(j["runs_not_ok"], 0);
  EXPECT_EQ(j["verdict"], j["max_acc_m_per_s2"].get<double>() <= 3.5 ? "pass" : "fail");
  // Δζ of Fig. 6.15 for L = 20 m (0.30 %) on top of ζ = 1 %: more damping, so a smaller or equal
  // moving-force acceleration at each speed.
  EXPECT_GT(j["moving_forces_dzeta"]["delta_zeta"].get<double>(), 0.0);
  for (const auto& row : rows) EXPECT_LE(row[7], row[5] * (1 + 1e-9));
  // Existing keys keep their meaning: the verdict is the HSLM trains'.
  EXPECT_EQ(summary["governing_train"], "HSLM-A1");
  EXPECT_EQ(summary["runs"], 2);
  EXPECT_EQ(summary["interaction_runs"], 2);
  const std::string report = rail_report_md(s, runs.trains, RailFigures::NoDirectory, runs.interaction);
  EXPECT_NE(report.find("## Real trains: the interaction model"), std::string::npos);
  EXPECT_NE(report.find("Δζ assumed"), std::string::npos);
}

TEST(RailInteractionResult, TheResonanceComparisonTakesEachPeakWithinFivePerCentOfTheMovingForcesOne) {
  // Moving forces peak at 100 m/s; the interaction's resonance comes 3 % lower (the cars' mass
  // lowers the deck's frequency) and is compared peak to peak, not speed by speed; the small
  // response at 60 m/s (under half the forces' peak) is no resonance, however much it is lowered.
  RailSetup s;
  s.speeds_m_per_s = {60, 94, 97, 100, 103, 110};
  const double forces[] = {0.3, 0.5, 0.9, 1.0, 0.8, 0.4}, interaction[] = {0.1, 0.6, 0.85, 0.7, 0.5, 0.35},
               dzeta[] = {0.29, 0.48, 0.85, 0.9, 0.75, 0.38};
  std::vector<RailInteractionPoint> runs(6);
  for (std::size_t j = 0; j < 6; ++j) {
    runs[j].status = "ok";
    runs[j].acc = interaction[j], runs[j].forces_acc = forces[j], runs[j].dzeta_acc = dzeta[j];
    runs[j].defl = runs[j].forces_defl = runs[j].dzeta_defl = runs[j].body_acc = 1e-3;
  }
  const RailInteractionResult r = rail_interaction_result(s, runs);
  EXPECT_EQ(r.largest_reduction.speed, 100.0);
  EXPECT_EQ(r.largest_reduction.forces_acc, 1.0);
  EXPECT_EQ(r.largest_reduction.acc, 0.85);        // at 97 m/s, within 5 % of 100
  EXPECT_EQ(r.largest_reduction.dzeta_acc, 0.9);   // Δζ's own peak in the window
  EXPECT_EQ(r.forces_acc.value, 1.0);
  EXPECT_EQ(r.acc.value, 0.85);
}

TEST_F(RailInteraction, WithoutInteractionTrainsTheSummaryHasNoInteractionKeys) {
  std::string text = rail_case("60 m/s:60 m/s:1", "[\"trains/icecar.toml\"]");
  text = text.substr(0, text.find("interaction_trains"));
  const RailSetup s = setup_rail(load(text));
  EXPECT_TRUE(s.interaction.empty());
  const RailCheckRuns runs = run_rail_check(s, 1);
  const auto summary = nlohmann::json::parse(rail_summary_json(s, runs.trains, runs.wall_s, runs.interrupted, runs.interaction));
  EXPECT_FALSE(summary.contains("interaction"));
  EXPECT_FALSE(summary.contains("interaction_runs"));
  EXPECT_EQ(rail_report_md(s, runs.trains, RailFigures::NoDirectory).find("interaction model"), std::string::npos);
}

TEST_F(RailInteraction, BadInteractionTrainsNameTheKeyAndTheFile) {
  // The message of the CaseError that loading the case with these trains throws ("" when it loads).
  const auto error = [&](const std::string& trains) -> std::string {
    try {
      (void)load(rail_case("60 m/s:60 m/s:1", trains));
    } catch (const CaseError& e) {
      return e.what();
    }
    return "";
  };
  // A missing file: the key, the line of the list in rail.toml, and the file it looked for.
  std::string e = error("[\"trains/nosuch.toml\"]");
  EXPECT_NE(e.find("rail.interaction_trains"), std::string::npos) << e;
  EXPECT_NE(e.find("rail.toml:17"), std::string::npos) << e;
  EXPECT_NE(e.find("nosuch.toml"), std::string::npos) << e;
  // A file without a train.
  write("trains/beam_only.toml", "[beam]\nelements_per_span = 4\n");
  e = error("[\"trains/beam_only.toml\"]");
  EXPECT_NE(e.find("rail.interaction_trains"), std::string::npos) << e;
  EXPECT_NE(e.find("has no [[vehicles]]"), std::string::npos) << e;
  // A vehicle that is not a train.
  write("trains/car.toml", "[[vehicles]]\ntype = \"quarter_car\"\nspeed = \"10 m/s\"\nradius = \"0.3 m\"\n");
  e = error("[\"trains/car.toml\"]");
  EXPECT_NE(e.find("rail.interaction_trains"), std::string::npos) << e;
  EXPECT_NE(e.find("not a train"), std::string::npos) << e;
  // Not a list of strings.
  e = error("\"trains/icecar.toml\"");
  EXPECT_NE(e.find("rail.interaction_trains"), std::string::npos) << e;
  e = error("[]");
  EXPECT_NE(e.find("rail.interaction_trains"), std::string::npos) << e;
  // Rigid wheels: not for the modal model (its contact is the law linearised), named with the file.
  write("trains/rigid.toml", std::string("[[vehicles]]\nname = \"rigid\"\ntype = \"railcar\"\nspeed = \"1 m/s\"\n"
                                         "radius = \"0.46 m\"\ncontact = \"rigid\"\n") + ice3_car);
  e = error("[\"trains/rigid.toml\"]");
  EXPECT_NE(e.find("rail.interaction_trains"), std::string::npos) << e;
  EXPECT_NE(e.find("rigid.toml"), std::string::npos) << e;
  EXPECT_NE(e.find("interaction_model = \"multibody\""), std::string::npos) << e;
  // A braked train does not cross at a constant speed.
  write("trains/braked.toml", std::string("[[vehicles]]\nname = \"braked\"\ntype = \"railcar\"\nspeed = \"1 m/s\"\n"
                                          "radius = \"0.46 m\"\nbraking = \"locked\"\nfriction = 0.2\n") + ice3_car);
  e = error("[\"trains/braked.toml\"]");
  EXPECT_NE(e.find("rail.interaction_trains"), std::string::npos) << e;
  EXPECT_NE(e.find("braked.toml"), std::string::npos) << e;
  // The model without trains, and a model that does not exist.
  const auto model_error = [&](const std::string& extra) -> std::string {
    std::string text = rail_case("60 m/s:60 m/s:1", "[\"trains/icecar.toml\"]");
    text = text.substr(0, text.find("interaction_trains")) + extra;
    try {
      (void)load(text);
    } catch (const CaseError& x) {
      return x.what();
    }
    return "";
  };
  e = model_error("interaction_model = \"multibody\"\n");
  EXPECT_NE(e.find("rail.interaction_model"), std::string::npos) << e;
  EXPECT_NE(e.find("give interaction_trains too"), std::string::npos) << e;
  e = model_error("interaction_trains = [\"trains/icecar.toml\"]\ninteraction_model = \"fem\"\n");
  EXPECT_NE(e.find("rail.interaction_model"), std::string::npos) << e;
  EXPECT_NE(e.find("modal"), std::string::npos) << e;
  // Two trains of the same name.
  e = error("[\"trains/icecar.toml\", \"trains/icecar.toml\"]");
  EXPECT_NE(e.find("another interaction train is named \"icecar\""), std::string::npos) << e;
  // A bad key in the train file: the train file's own line and key.
  write("trains/bad.toml", std::string("[[vehicles]]\nname = \"bad\"\ntype = \"railcar\"\nspeed = \"1 m/s\"\nradius = \"0.46 m\"\n") +
                               ice3_car + "body_mas = \"1 kg\"\n");
  e = error("[\"trains/bad.toml\"]");
  EXPECT_NE(e.find("bad.toml:19"), std::string::npos) << e;
  EXPECT_NE(e.find("body_mas"), std::string::npos) << e;
}

TEST_F(RailInteraction, TheTrainFileIsAnInputOfTheCaseHash) {
  const CaseSpec before = load(rail_case("60 m/s:60 m/s:1", "[\"trains/icecar.toml\"]"));
  ASSERT_EQ(before.info.inputs.size(), 1u);
  EXPECT_EQ(before.info.inputs[0].key, "rail.interaction_trains");
  write("trains/icecar.toml", one_car_file() + "# edited\n");
  const CaseSpec after = load(rail_case("60 m/s:60 m/s:1", "[\"trains/icecar.toml\"]"));
  EXPECT_NE(before.info.content_hash, after.info.content_hash);  // --resume redoes the runs
}

}  // namespace
}  // namespace vbi
