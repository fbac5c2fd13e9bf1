// Road profiles through the CLI ([profile], vbi profile, vbi sweep --stats) on the Yang & Yau
// sprung mass (cases/yang_yau_1997.toml: a rigid wheel, so it follows r(x) exactly), on an
// ISO 8608 class A road with waves from 1 m to 50 m (cheap: the step limit is 1 m / v / 8).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cli_fixtures.hpp"

namespace vbi::testing::cli {
namespace {

const std::string kRough = case_path("yang_yau_1997.toml") +
                           " --set 'profile.kind=\"iso8608\"' --set 'profile.class=\"A\"'"
                           " --set 'profile.min_wavelength=\"1 m\"' --set 'profile.max_wavelength=\"50 m\"'";
// The paper's Adams method at the case's former tolerance, for bounds derived from it.
const std::string kAdams = " --set integrator.method=adams --set integrator.rtol=1e-7 --set integrator.atol=1e-7";

std::vector<std::vector<std::string>> csv_rows(const fs::path& file) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream l(line);
    for (std::string c; std::getline(l, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

TEST(ProfileCli, TheSameSeedGivesTheSameRunBitForBitAndAnotherSeedAnother) {
  const fs::path a = fresh("vbi_profile_", "seed_a"), b = fresh("vbi_profile_", "seed_b"),
                 c = fresh("vbi_profile_", "seed_c");
  ASSERT_EQ(run_vbi("run " + kRough + " --set profile.seed=3 -q -o " + a.string()).exit_code, 0);
  ASSERT_EQ(run_vbi("run " + kRough + " --set profile.seed=3 -q -o " + b.string()).exit_code, 0);
  ASSERT_EQ(run_vbi("run " + kRough + " --set profile.seed=4 -q -o " + c.string()).exit_code, 0);
  EXPECT_EQ(read(a / "history.csv"), read(b / "history.csv"));
  EXPECT_NE(read(a / "history.csv"), read(c / "history.csv"));
  // The rough road moves the sprung mass: its acceleration peak is not the smooth road's.
  const fs::path smooth = fresh("vbi_profile_", "smooth");
  ASSERT_EQ(run_vbi("run " + case_path("yang_yau_1997.toml") + " -q -o " + smooth.string()).exit_code, 0);
  EXPECT_GT(number_at(read_json(a / "summary.json"), "/probes/acc/abs_max"),
            1.5 * number_at(read_json(smooth / "summary.json"), "/probes/acc/abs_max"));
}

// vbi profile's profile.csv, read back as a kind = "file" profile, is the same profile: on the
// same grid its natural spline passes through the same points (to the CSV's 12 digits), and
// the run over it gives the same mid-span peak. The profile starts 2 m behind the wheel (which
// then starts on it, on a slope), so that the two splines' different end conditions (natural
// for a file, zero slope for a random profile) lie where no wheel runs; what is left is the
// integrator's error (Adams at rtol 1e-7) on two runs over the same surface (measured 5e-9 relative).
TEST(ProfileCli, AWrittenProfileReadBackAsAFileIsTheSameProfileAndTheSameRun) {
  const fs::path gen = fresh("vbi_profile_", "generated"), back = fresh("vbi_profile_", "read_back");
  const std::string rough = kRough + " --set 'profile.from=\"-2 m\"'";
  const auto made = run_vbi("profile " + rough + " -o " + gen.string());
  ASSERT_EQ(made.exit_code, 0) << made.output;
  EXPECT_NE(made.output.find("rms"), std::string::npos) << made.output;
  const std::string file_case = case_path("yang_yau_1997.toml") + " --set 'profile.kind=\"file\"' --set 'profile.file=\"" +
                                (gen / "profile.csv").string() + "\"'" + kAdams;
  ASSERT_EQ(run_vbi("profile " + file_case + " -q -o " + back.string()).exit_code, 0);
  const auto p = csv_rows(gen / "profile.csv"), q = csv_rows(back / "profile.csv");
  ASSERT_EQ(p.size(), q.size());
  ASSERT_GT(p.size(), 100u);
  double peak = 0.0, worst = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) {
    EXPECT_NEAR(std::stod(p[i][0]), std::stod(q[i][0]), 1e-9);  // the same grid, to the CSV's 12 digits (x ≤ 39 m)
    peak = std::max(peak, std::abs(std::stod(p[i][1])));
    worst = std::max(worst, std::abs(std::stod(p[i][1]) - std::stod(q[i][1])));
  }
  // The grid's x printed to 12 digits (≤ 1e-10 m) times the slope (≤ 2π peak / λ_min, 6.3 peak
  // per m), and the two splines' end conditions inside the tapers: 1e-8 peak is ample.
  EXPECT_LT(worst, 1e-8 * peak);
  // psd.csv: a spectrum with the target inside the band.
  const auto psd = csv_rows(gen / "psd.csv");
  ASSERT_EQ(psd[0], (std::vector<std::string>{"n_cycles_per_m", "wavelength_m", "psd_m3", "target_psd_m3"}));

  const fs::path run_gen = fresh("vbi_profile_", "run_generated"), run_back = fresh("vbi_profile_", "run_read_back");
  ASSERT_EQ(run_vbi("run " + rough + kAdams + " -q -o " + run_gen.string()).exit_code, 0);
  ASSERT_EQ(run_vbi("run " + file_case + " -q -o " + run_back.string()).exit_code, 0);
  const double a = number_at(read_json(run_gen / "summary.json"), "/probes/midspan/abs_max");
  const double b = number_at(read_json(run_back / "summary.json"), "/probes/midspan/abs_max");
  EXPECT_NEAR(b / a, 1.0, 1e-6);
}

TEST(ProfileCli, BadProfileKeysNameTheKeyAndWhatIsExpected) {
  const std::string base = case_path("yang_yau_1997.toml") + " --set 'profile.kind=\"iso8608\"'";
  auto r = run_vbi("check " + base + " --set 'profile.class=\"Z\"'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("profile.class"), std::string::npos) << r.output;
  r = run_vbi("check " + case_path("yang_yau_1997.toml") + " --set 'profile.kind=\"fra7\"'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("fra6"), std::string::npos) << r.output;  // the list of kinds
  r = run_vbi("check " + case_path("yang_yau_1997.toml") + " --set 'profile.kind=\"file\"'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("profile.file"), std::string::npos) << r.output;
  r = run_vbi("check " + base + " --set 'profile.min_wavelength=\"2 m\"' --set 'profile.max_wavelength=\"1 m\"'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("profile.max_wavelength"), std::string::npos) << r.output;
  // A moving force feels no profile.
  r = run_vbi("run " + case_path("moving_load_ss.toml") + " --set 'profile.kind=\"iso8608\"' -o " +
              fresh("vbi_profile_", "force").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("moving forces ride over no profile"), std::string::npos) << r.output;
}

// A Monte Carlo over the seed: stats.csv's numbers are the sweep.csv column's, recomputed here.
TEST(ProfileCli, SweepStatsOverTheSeedAreTheStatisticsOfTheSweepColumn) {
  const fs::path dir = fresh("vbi_profile_", "monte_carlo");
  const auto r = run_vbi("sweep " + kRough + " --vary profile.seed=1:4:4 --stats -j 2 -q -o " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto sweep = csv_rows(dir / "sweep.csv"), stats = csv_rows(dir / "stats.csv");
  const auto column = [&](const std::vector<std::string>& header, const std::string& name) {
    for (std::size_t j = 0; j < header.size(); ++j) {
      if (header[j] == name) return j;
    }
    ADD_FAILURE() << "no column " << name;
    return std::size_t{0};
  };
  const std::size_t j = column(sweep[0], "midspan_impact_factor");
  std::vector<double> v;
  for (std::size_t i = 1; i < sweep.size(); ++i) v.push_back(std::stod(sweep[i][j]));
  ASSERT_EQ(v.size(), 4u);
  double mean = 0.0;
  for (const double x : v) mean += x / 4.0;
  const auto row = std::find_if(stats.begin(), stats.end(),
                                [](const auto& s) { return !s.empty() && s[0] == "midspan_impact_factor"; });
  ASSERT_NE(row, stats.end());
  EXPECT_EQ((*row)[column(stats[0], "n")], "4");
  // Both files print 12 significant digits.
  EXPECT_NEAR(std::stod((*row)[column(stats[0], "mean")]), mean, 1e-11 * mean);
  EXPECT_NEAR(std::stod((*row)[column(stats[0], "max")]), *std::max_element(v.begin(), v.end()), 1e-11 * mean);
  EXPECT_NEAR(std::stod((*row)[column(stats[0], "min")]), *std::min_element(v.begin(), v.end()), 1e-11 * mean);
  EXPECT_GT(*std::max_element(v.begin(), v.end()) - *std::min_element(v.begin(), v.end()), 1e-4);  // seeds differ
}

}  // namespace
}  // namespace vbi::testing::cli

namespace vbi::testing::cli {
namespace {

// cases/bridge_3span_rough.toml on ISO classes A, C and E, two profiles each, on the modal beam
// cut at the wheel hop (docs/case-format.md, beam.reduction) and with a short free vibration,
// to keep it cheap. Each class doubles the profile's amplitude, and the Table 3 vehicle's steel
// wheels then land on the deck harder: the mean impact factor grows with the class (10 seeds
// each, docs/validation.md: 1.35, 2.32, 5.86 at mid2; with two, 1.54, 2.39, 3.97, so the
// ordering has a wide margin), and the wheels leave the road on every class (each separation
// is reported as an event).
TEST(ProfileCli, OnTheThreeSpanBridgeTheMeanImpactFactorGrowsWithTheRoadClassAndContactIsLost) {
  std::vector<double> mean_if;
  for (const char* c : {"A", "C", "E"}) {
    const fs::path dir = fresh("vbi_profile_class_", c);
    const auto r = run_vbi("sweep " + case_path("bridge_3span_rough.toml") + " --set 'profile.class=\"" + c +
                           "\"' --set 'beam.reduction.cutoff=\"166 Hz\"' --set 'output.after_exit=\"0.05 s\"'"
                           " --vary profile.seed=1:2:2 --stats -j 2 -q -o " + dir.string());
    ASSERT_EQ(r.exit_code, 0) << c << ": " << r.output;
    double events = 0.0, mean = 0.0;
    std::ifstream in(dir / "stats.csv");
    for (std::string line; std::getline(in, line);) {
      std::stringstream l(line);
      std::vector<std::string> cells;
      for (std::string cell; std::getline(l, cell, ',');) cells.push_back(cell);
      if (cells.size() < 5) continue;
      if (cells[0] == "mid2_impact_factor") mean = std::stod(cells[3]);
      if (cells[0] == "contact_events") events = std::stod(cells[5]);  // the minimum over the seeds
    }
    EXPECT_GT(events, 0.0) << "class " << c << ": every profile should lift a wheel";
    mean_if.push_back(mean);
  }
  EXPECT_GT(mean_if[0], 1.0);
  EXPECT_LT(mean_if[0], mean_if[1]);
  EXPECT_LT(mean_if[1], mean_if[2]);
}

}  // namespace
}  // namespace vbi::testing::cli
