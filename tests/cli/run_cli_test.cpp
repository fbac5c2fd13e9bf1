// vbi run and vbi sweep on the shipped moving-load cases: the command contract.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "cli_fixtures.hpp"
#include "vbi/analytic/moving_force_series.hpp"

namespace {

using namespace vbi::testing::cli;
namespace cli = vbi::testing::cli;

Result vbi(const std::string& args) { return run_vbi(args); }

fs::path fresh(const char* name) { return cli::fresh("vbi_run_test_", name); }

// The README's example: Table 1 beam, 349 kgf at 37 km/h (α = 0.0072), 4 elements. The
// impact factor must match the exact series to the 4-element FE floor (3e-3).
TEST(RunCommand, TableOneMovingLoadMatchesTheExactSeriesAndWritesTheContractFiles) {
  const fs::path dir = fresh("table1");
  const Result r = vbi("run " + case_path("moving_load_ss.toml") + " -q -o " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Json summary = read_json(dir / "summary.json");
  EXPECT_EQ(summary.at("status"), "ok");
  const double v = 37.0 / 3.6;
  const vbi::analytic::MovingForceSeries exact({0.625, 4.03e6, 50.47}, 349 * 9.80665, v, 1487);
  EXPECT_NEAR(number_at(summary, "/probes/midspan/impact_factor") / exact.impact_factor_during_crossing(0.3125).value,
              1.0, 3e-3);
  EXPECT_NEAR(number_at(summary, "/probes/midspan/static_max") / -exact.static_max_deflection(0.3125), 1.0, 1e-12);
  std::ifstream history(dir / "history.csv");
  std::string header;
  std::getline(history, header);
  EXPECT_EQ(header, "t_s,position_m,midspan_m,midspan_daf");
  EXPECT_FALSE(fs::exists(dir / ".history.csv.partial"));
}

TEST(RunCommand, ExistingResultsAreNotOverwrittenWithoutForce) {
  const fs::path dir = fresh("overwrite");
  const std::string args = "run " + case_path("moving_load_ss.toml") + " -q --set load.speed=\"300 km/h\" -o " + dir.string();
  ASSERT_EQ(vbi(args).exit_code, 0);
  const Result again = vbi(args);
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.output.find("exists; use --force"), std::string::npos) << again.output;
  EXPECT_EQ(vbi(args + " --force").exit_code, 0);
}

TEST(RunCommand, MovingMassCaseReportsContactForce) {
  const fs::path dir = fresh("mass");
  const Result r = vbi("run " + case_path("moving_mass_ss.toml") + " -q --set load.speed=\"300 km/h\" -o " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Json summary = read_json(dir / "summary.json");
  // The contact force oscillates about the weight, 349 kgf = 3422.5 N.
  EXPECT_GT(number_at(summary, "/probes/contact/max"), 0.0);
  EXPECT_EQ(summary.at("probes").at("contact").at("quantity"), "contact_force") << summary;
}

TEST(SweepCommand, WritesOneRowPerValueInOrder) {
  const fs::path dir = fresh("sweep");
  const Result r = vbi("sweep " + case_path("moving_load_ss.toml") +
                       " -q --vary load.speed=100:700:3 -j 2 -o " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream csv(dir / "sweep.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("load.speed,status,midspan_max,", 0), 0U) << line;
  std::vector<std::string> rows;
  while (std::getline(csv, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 3U);
  EXPECT_EQ(rows[0].rfind("100,ok,", 0), 0U) << rows[0];
  EXPECT_EQ(rows[1].rfind("400,ok,", 0), 0U) << rows[1];
  EXPECT_EQ(rows[2].rfind("700,ok,", 0), 0U) << rows[2];
}

TEST(SweepCommand, BadVarySpecificationIsRejectedBeforeAnyRun) {
  const Result r = vbi("sweep " + case_path("moving_load_ss.toml") + " --vary load.speed=1:2 -o /tmp/vbi_never");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_FALSE(fs::exists("/tmp/vbi_never"));
}

}  // namespace
