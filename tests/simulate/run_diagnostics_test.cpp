// The run summary names the states whose local error set the step size (RunSummary::
// error_drivers), so a user can see what makes a run slow.
#include <gtest/gtest.h>

#include "simulate_fixtures.hpp"

namespace vbi {
namespace {

// Adams–Moulton's stability region is bounded on the imaginary axis: with an undamped beam the
// step is limited by the highest retained frequency (ω_max h inside the region), and at that
// limit the error estimate of the fastest mode's rate dominates. Table 1 beam, 8 elements, the
// lowest 6 vertical modes, α = 0.5.
TEST(RunDiagnostics, HighestRetainedModeSetsTheAdamsStepOfAModalMovingLoad) {
  SimulationSpec spec = testing::moving_force(8, 0.5);
  spec.reduction.enabled = true;
  spec.reduction.mode_count = 6;
  const RunSummary r = run_simulation(spec, nullptr);
  ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
  ASSERT_FALSE(r.error_drivers.empty());
  EXPECT_EQ(r.error_drivers.front().state.rfind("beam mode 6", 0), 0U) << r.error_drivers.front().state;
  EXPECT_GT(r.error_drivers.front().share, 0.5);
  double total = 0.0;
  for (const auto& d : r.error_drivers) total += d.share;
  EXPECT_LE(total, 1.0 + 1e-12);
}

// The same run on the full FE beam names nodal DOFs by what and where they are.
TEST(RunDiagnostics, NodalStatesAreNamedByDofAndPosition) {
  const RunSummary r = run_simulation(testing::moving_force(4, 0.5), nullptr);
  ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
  ASSERT_FALSE(r.error_drivers.empty());
  const std::string& name = r.error_drivers.front().state;
  EXPECT_EQ(name.rfind("beam ", 0), 0U) << name;
  EXPECT_NE(name.find(" at x = "), std::string::npos) << name;
}

}  // namespace
}  // namespace vbi
