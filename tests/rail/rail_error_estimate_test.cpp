// The rail check's error bar (vbi/case/rail_error_estimate.hpp): each train's peaks on the
// case's mesh against the same check on a mesh 8 times finer, whose own error is ~ 8^-p of
// the coarse one's (p the observed order, ~3: below 1 % of it).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "vbi/case/load_case.hpp"
#include "vbi/case/rail_check.hpp"
#include "vbi/case/rail_error_estimate.hpp"

namespace vbi {
namespace {

const std::string rail_case = std::string(VBI_SOURCE_DIR) + "/cases/rail_ss_20m.toml";

std::vector<RailTrainResult> check(const CaseSpec& spec) {
  const RailSetup s = setup_rail(spec);
  const RailCheckRuns runs = run_rail_check(s, 1);
  for (const auto& t : runs.trains) EXPECT_EQ(t.failed, 0);
  return runs.trains;
}

// 20 m simply supported bridge, HSLM-A1 and A5, on 4 elements (the case ships 10): the peak
// acceleration, deflection and φ'dyn of each train, and the governing peak, differ from the
// 32-element check's by their estimate to within a factor 3 (the bound for the moving
// load), and the governing peak's estimate is not zero.
TEST(RailErrorEstimate, CoarseMeshPeaksDifferFromAFineMeshCheckByTheirEstimate) {
  const std::vector<std::string> trains{"rail.trains=[\"HSLM-A1\", \"HSLM-A5\"]"};
  auto with = [&](int elements) {
    std::vector<std::string> sets = trains;
    sets.push_back("beam.elements_per_span=" + std::to_string(elements));
    return load_case(rail_case, sets);
  };
  const CaseSpec coarse = with(4);
  const std::vector<RailTrainResult> base = check(coarse);
  const RailErrorEstimateOutcome out = estimate_rail_errors(coarse, base, 1);
  ASSERT_TRUE(out.estimate) << out.message;
  const RailErrorEstimate& e = *out.estimate;
  EXPECT_EQ(e.elements_per_span, (std::vector<int>{4, 8, 16}));
  const std::vector<RailTrainResult> fine = check(with(32));
  double worst_coarse = 0.0, worst_fine = 0.0;
  for (std::size_t t = 0; t < base.size(); ++t) {
    worst_coarse = std::max(worst_coarse, base[t].max_acc);
    worst_fine = std::max(worst_fine, fine[t].max_acc);
    const double values[3][2] = {{base[t].max_acc, fine[t].max_acc},
                                 {base[t].max_defl, fine[t].max_defl},
                                 {base[t].phi_dyn, fine[t].phi_dyn}};
    const QuantityError* bars[3] = {&e.trains[t].max_acc, &e.trains[t].max_defl, &e.trains[t].phi_dyn};
    const char* names[3] = {"max_acc", "max_defl", "phi_dyn"};
    for (int q = 0; q < 3; ++q) {
      const double truth = std::abs(values[q][0] - values[q][1]), bar = bars[q]->error;
      std::printf("[ measured ] train %zu %s: 4 el. %.6g, 32 el. %.6g: difference %.3e, estimate %.3e (ratio %.2f), order %.2f\n",
                  t, names[q], values[q][0], values[q][1], truth, bar, truth / bar, e.order.order);
      EXPECT_LE(truth, 3.0 * bar) << names[q] << " of train " << t;
      EXPECT_GE(truth, bar / 3.0) << names[q] << " of train " << t;
    }
  }
  const double truth = std::abs(worst_coarse - worst_fine);
  std::printf("[ measured ] governing peak: %.6g against %.6g: difference %.3e, estimate %.3e\n", worst_coarse, worst_fine,
              truth, e.max_acc.error);
  EXPECT_GT(e.max_acc.error, 0.0);
  EXPECT_LE(truth, 3.0 * e.max_acc.error);
  EXPECT_GE(truth, e.max_acc.error / 3.0);
}

// summary.json and report.md carry the bars; without an estimate they are as before.
TEST(RailErrorEstimate, SummaryAndReportCarryTheBarsOnlyWhenEstimated) {
  const CaseSpec spec = load_case(rail_case, {"rail.trains=[\"HSLM-A1\"]", "beam.elements_per_span=4"});
  const RailSetup s = setup_rail(spec);
  const RailCheckRuns runs = run_rail_check(s, 1);
  const RailErrorEstimateOutcome out = estimate_rail_errors(spec, runs.trains, 1);
  ASSERT_TRUE(out.estimate) << out.message;
  const std::string with = rail_summary_json(s, runs.trains, 0.0, false, {}, &*out.estimate);
  const std::string without = rail_summary_json(s, runs.trains, 0.0, false, {});
  EXPECT_NE(with.find("\"verdict_holds_within_error\""), std::string::npos);
  EXPECT_NE(with.find("\"extrapolated\""), std::string::npos);
  EXPECT_EQ(without.find("error_estimate"), std::string::npos);
  EXPECT_NE(rail_report_md(s, runs.trains, RailFigures::NoDirectory, {}, &*out.estimate).find("estimated discretisation error"),
            std::string::npos);
}

}  // namespace
}  // namespace vbi
