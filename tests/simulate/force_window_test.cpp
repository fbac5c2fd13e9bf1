// ForceWindow (vbi/loads/force_window.hpp): the forces that can be on a stretch of the beam,
// found by binary search when the offsets are monotone. The exact method sums only those; a
// window that dropped an axle would change the answer by that axle's share, a window that
// keeps them all changes nothing but the order of a sum.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "simulate_fixtures.hpp"
#include "vbi/loads/force_window.hpp"
#include "vbi/simulate/exact_moving_load.hpp"

namespace vbi {
namespace {

std::vector<MovingForce> train(int axles, double spacing_m) {
  std::vector<MovingForce> f;
  for (int i = 0; i < axles; ++i) f.push_back({-spacing_m * i, 1000.0 + 10.0 * i});
  return f;
}

// Every force with lo <= offset <= hi lies in the range, in either monotone order, at the
// ends exactly; a non-monotone list gives all of them.
TEST(ForceWindow, HoldsEveryForceBetweenItsEndsInEitherOrder) {
  const std::vector<MovingForce> down = train(50, 2.0);
  const std::vector<MovingForce> up(down.rbegin(), down.rend());
  for (const std::vector<MovingForce>* forces : {&down, &up}) {
    const ForceWindow w(*forces);
    for (double lo = -101.0; lo <= 1.0; lo += 0.5) {
      for (const double width : {0.0, 0.5, 2.0, 20.0}) {
        const auto [first, last] = w.between(lo, lo + width);
        ASSERT_LE(first, last);
        ASSERT_LE(last, forces->size());
        for (std::size_t i = 0; i < forces->size(); ++i) {
          const double o = (*forces)[i].offset_m;
          if (o >= lo && o <= lo + width) {
            EXPECT_TRUE(i >= first && i < last) << lo << " " << width << " " << o;
          }
        }
        // Not more than the forces within the window widened by its rounding margin.
        EXPECT_LE(last - first, static_cast<std::size_t>(std::floor(width / 2.0)) + 2);
      }
    }
  }
  std::vector<MovingForce> mixed = down;
  std::swap(mixed[3], mixed[4]);
  const auto [first, last] = ForceWindow(mixed).between(-10.0, -5.0);
  EXPECT_EQ(first, 0U);
  EXPECT_EQ(last, mixed.size());
}

// A 20-axle train crossing the Table 1 beam (five axles on it at a time) by the exact method:
// the axles in their order (the window binary-searches them) against the same axles with two
// swapped (no longer monotone: every axle visited). Only the order of two terms of a sum
// differs, so the mid-span history agrees to rounding (1e-12 of the one-axle static
// deflection; an axle dropped would be ~0.05 of it).
TEST(ForceWindow, ExactTrainRunEqualsTheRunOverEveryAxle) {
  SimulationSpec s = testing::moving_force(16, 0.25);
  s.integrator.method = IntegrationMethod::Exact;
  s.load.forces = train(20, 0.15);
  const double v = s.load.path.speed_m_per_s;
  s.t_end_s = (testing::L + 3.0) / v;
  s.output_interval_s = s.t_end_s / 500;
  testing::Collect windowed, every;
  (void)run_simulation(s, &windowed);
  std::swap(s.load.forces[7], s.load.forces[8]);
  (void)run_simulation(s, &every);
  ASSERT_EQ(windowed.rows.size(), every.rows.size());
  const std::size_t c = windowed.column("midspan_m");
  ASSERT_LT(c, windowed.columns.size());
  const double w_static = 1000.0 * testing::L * testing::L * testing::L / (48 * testing::EI);
  double worst = 0.0, largest = 0.0;
  for (std::size_t i = 0; i < windowed.rows.size(); ++i) {
    worst = std::max(worst, std::abs(windowed.rows[i][c] - every.rows[i][c]));
    largest = std::max(largest, std::abs(windowed.rows[i][c]));
  }
  EXPECT_LT(worst, 1e-12 * w_static) << worst / w_static;
  EXPECT_GT(largest, 2.0 * w_static);  // several axles were on the beam at once
}

}  // namespace
}  // namespace vbi
