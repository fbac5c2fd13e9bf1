// vbi run / vbi sweep --error-estimate: the error bars in summary.json, on the printed line and in
// sweep.csv; output.error_tolerance with --strict; what is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cli_fixtures.hpp"

namespace vbi::testing::cli {
namespace {

// The Table 1 case (exact method: three meshes, observed order). The key and the flag are the
// same run: their summaries agree to the last digit.
TEST(ErrorEstimateCli, RunWritesEachProbesErrorBarAndPrintsIt) {
  const fs::path dir = fresh("vbi_error_", "flag"), keyed = fresh("vbi_error_", "key");
  const auto r = run_vbi("run " + case_path("moving_load_ss.toml") + " --error-estimate -o " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("IF 1.0071"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" ± "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("error estimate: 4, 8, 16 elements a span"), std::string::npos) << r.output;
  const Json s = read_json(dir / "summary.json");
  EXPECT_EQ(s["error_estimate"]["elements_per_span"], Json::array({4, 8, 16}));
  EXPECT_EQ(s["error_estimate"]["refined_runs"], 2);
  const double e = number_at(s, "/probes/midspan/error_estimate/impact_factor");
  EXPECT_GT(e, 0.0);
  // The run's own value and its extrapolation differ by the estimate (no tolerance part: exact).
  EXPECT_NEAR(std::abs(number_at(s, "/probes/midspan/impact_factor") -
                       number_at(s, "/probes/midspan/extrapolated/impact_factor")),
              e, 1e-15);
  EXPECT_EQ(number_at(s, "/probes/midspan/error_parts/tolerance/impact_factor"), 0.0);
  const auto k = run_vbi("run " + case_path("moving_load_ss.toml") + " --set output.error_estimate=true -q -o " +
                         keyed.string());
  ASSERT_EQ(k.exit_code, 0) << k.output;
  EXPECT_EQ(read_json(keyed / "summary.json")["probes"], s["probes"]);
}

// The estimate against a tolerance it exceeds: a warning that names the key (exit 0), an error
// with --strict (exit 1); summary.json is written either way.
TEST(ErrorEstimateCli, ErrorToleranceExceededWarnsAndIsAnErrorWhenStrict) {
  const fs::path dir = fresh("vbi_error_", "tolerance");
  const std::string args = "run " + case_path("moving_load_ss.toml") +
                           " --error-estimate --set output.error_tolerance=1e-9 --force -q -o " + dir.string();
  const auto warned = run_vbi(args);
  EXPECT_EQ(warned.exit_code, 0) << warned.output;
  EXPECT_NE(warned.output.find("warning:"), std::string::npos) << warned.output;
  EXPECT_NE(warned.output.find("output.error_tolerance: probe midspan: impact factor"), std::string::npos)
      << warned.output;
  const auto strict = run_vbi(args + " --strict");
  EXPECT_EQ(strict.exit_code, 1) << strict.output;
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  // A loose tolerance says nothing.
  const auto quiet = run_vbi("run " + case_path("moving_load_ss.toml") +
                             " --error-estimate --set output.error_tolerance=0.01 --force -q --strict -o " + dir.string());
  EXPECT_EQ(quiet.exit_code, 0) << quiet.output;
  EXPECT_EQ(quiet.output.find("error_tolerance"), std::string::npos) << quiet.output;
}

TEST(ErrorEstimateCli, RigidBridgeIsRefusedBeforeAnyWork) {
  const fs::path dir = fresh("vbi_error_", "rigid");
  const auto r = run_vbi("run " + case_path("bridge_3span_braking.toml") +
                         " --set bridge.rigid=true --error-estimate -q -o " + dir.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("output.error_estimate"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("rigid bridge has no mesh to refine"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
}

// vbi sweep --error-estimate: sweep.csv's error columns equal vbi run's estimate at that point.
TEST(ErrorEstimateCli, SweepColumnsCarryTheSameEstimateAsARunOfThatPoint) {
  const fs::path dir = fresh("vbi_error_", "sweep"), one = fresh("vbi_error_", "point");
  const std::string c = case_path("moving_load_ss.toml");
  const auto r = run_vbi("sweep " + c + " --vary 'load.speed=200,400' --error-estimate -q -o " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto columns = read_history(dir / "sweep.csv");  // the numeric columns by name
  ASSERT_EQ(columns.at("midspan_impact_factor_error").size(), 2u);
  const auto p = run_vbi("run " + c + " --set load.speed=400 --error-estimate -q -o " + one.string());
  ASSERT_EQ(p.exit_code, 0) << p.output;
  const double e = number_at(read_json(one / "summary.json"), "/probes/midspan/error_estimate/impact_factor");
  EXPECT_GT(e, 0.0);
  EXPECT_NEAR(columns.at("midspan_impact_factor_error")[1], e, 1e-11 * e);  // sweep.csv prints 12 digits
  const double extrapolated = number_at(read_json(one / "summary.json"), "/probes/midspan/extrapolated/impact_factor");
  EXPECT_NEAR(columns.at("midspan_impact_factor_extrapolated")[1], extrapolated, 1e-11 * extrapolated);
}

// vbi rail --error-estimate: each train's peaks with their bars, the governing peak's on the
// printed line and in report.md; without the flag none of it.
TEST(ErrorEstimateCli, RailCheckCarriesEachTrainsErrorBarAndTheVerdictsRobustness) {
  const fs::path dir = fresh("vbi_error_", "rail"), plain = fresh("vbi_error_", "rail_plain");
  const std::string c = case_path("rail_ss_20m.toml") + " --set 'rail.trains=[\"HSLM-A1\", \"HSLM-A3\"]' --no-plot";
  const auto r = run_vbi("rail " + c + " --error-estimate -o " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("m/s^2 (HSLM-A3)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" ± "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("error estimate: 10, 20, 40 elements a span"), std::string::npos) << r.output;
  const Json s = read_json(dir / "summary.json");
  EXPECT_EQ(s["error_estimate"]["elements_per_span"], Json::array({10, 20, 40}));
  EXPECT_GT(number_at(s, "/error_estimate/max_acc_m_per_s2"), 0.0);
  EXPECT_GT(number_at(s, "/trains/HSLM-A1/error_estimate/phi_dyn"), 0.0);
  // The verdict's robustness is the margin against the error, both from the summary.
  EXPECT_EQ(s["error_estimate"]["verdict_holds_within_error"].get<bool>(),
            std::abs(number_at(s, "/margin_m_per_s2")) > number_at(s, "/error_estimate/max_acc_m_per_s2"));
  EXPECT_NE(read(dir / "report.md").find("estimated discretisation error"), std::string::npos);
  const auto p = run_vbi("rail " + c + " -q -o " + plain.string());
  ASSERT_EQ(p.exit_code, 0) << p.output;
  const Json q = read_json(plain / "summary.json");
  EXPECT_FALSE(q.contains("error_estimate"));
  EXPECT_EQ(q["max_acc_m_per_s2"], s["max_acc_m_per_s2"]);  // the check itself is the same
}

}  // namespace
}  // namespace vbi::testing::cli
