// The interaction model of vbi rail (rail.interaction_trains, docs/rail.md): real trains as
// multibody vehicles on the check's deck beside the same train's static axle loads as moving
// forces. Short trains (one and two ICE 3 cars, written here) on the 20 m deck of
// cases/rail_ss_20m.toml, two speeds at most, so that the whole file runs in a few seconds.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vbi/case/case_error.hpp"
#include "vbi/case/load_case.hpp"
#include "vbi/case/rail_check.hpp"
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
  // vehicles (their masses lag the deck by less than that) and the moving forces of their static
  // loads deflect it alike. 1 % covers the vehicle run's rtol = 1e-3 and the suspension's small
  // dynamic load (the car bounces at ~1 Hz as it rolls onto the deflecting deck).
  EXPECT_NEAR(p.defl, p.forces_defl, 0.01 * p.forces_defl);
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

// Holds once vehicle runs honour Probe::cutoff_Hz (BeamDynamics, on main later): at crawl the deck
// acceleration below the EN cut-off is the quasi-static one of the axle loads, as the moving
// forces give it; without the cut-off the Hertz wheels' high modes (hundreds of Hz) dominate.
TEST_F(RailInteraction, DISABLED_RealTrainAtCrawlingSpeedAcceleratesTheDeckBelowTheCutOffLikeItsAxleLoads) {
  const RailSetup s = setup_rail(load(rail_case("5 m/s:5 m/s:1", "[\"trains/icecar.toml\"]")));
  const RailCheckRuns runs = run_rail_check(s, 1);
  const RailInteractionPoint& p = runs.interaction_points[0][0];
  ASSERT_EQ(p.status, "ok") << p.message;
  // The vehicles add what their masses' inertia does to the loads (a few % at 5 m/s) and the
  // wheels rolling onto the deck's end: 25 % bounds that, where the unfiltered value is many times it.
  EXPECT_NEAR(p.acc, p.forces_acc, 0.25 * p.forces_acc);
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
  // Δζ of Fig. 6.15 for L = 20 m (0.16 %) on top of ζ = 1 %: more damping, so a smaller or equal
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
