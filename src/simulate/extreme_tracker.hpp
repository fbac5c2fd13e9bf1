#pragma once
// Extremes of one probe over a run, over the whole run and over the window while something is
// on the beam, and the impact factors they give against a static reference. Shared by the
// time-stepping run loop (run.cpp) and the exact moving-load method (exact_moving_load.cpp),
// with the root finder both use to locate an extreme at a sign change of the probe's rate.

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "vbi/simulate/run.hpp"

namespace vbi::detail {

struct ExtremeTracker {
  Extreme max{-std::numeric_limits<double>::infinity(), 0.0};
  Extreme min{std::numeric_limits<double>::infinity(), 0.0};
  Extreme window_max{-std::numeric_limits<double>::infinity(), 0.0};
  Extreme window_min{std::numeric_limits<double>::infinity(), 0.0};

  void offer(double t, double v, bool in_window) {
    if (v > max.value) max = {v, t};
    if (v < min.value) min = {v, t};
    if (in_window) {
      if (v > window_max.value) window_max = {v, t};
      if (v < window_min.value) window_min = {v, t};
    }
  }
  /// Would v, offered in the window, change a window extreme? When not, whether it lies in the
  /// window changes nothing, and the caller need not find out (a vehicle run configures every
  /// vehicle to know whether a wheel is on the deck).
  [[nodiscard]] bool beats_window(double v) const { return v > window_max.value || v < window_min.value; }
  /// Could a value in [v − spread, v + spread] change an extreme?
  [[nodiscard]] bool could_change(double v, double spread, bool in_window) const {
    if (v + spread > max.value || v - spread < min.value) return true;
    return in_window && (v + spread > window_max.value || v - spread < window_min.value);
  }
  /// max, min and, with a static reference s, the impact factors: the extreme of the sign of s
  /// divided by s, over the window (impact_factor) and the whole run (impact_factor_total).
  void summarize(ProbeSummary& p, const std::optional<double>& static_reference) const {
    p.max = max;
    p.min = min;
    if (!static_reference) return;
    const double s = *static_reference;
    p.static_extreme = s;
    const Extreme total = s < 0.0 ? min : max;
    const Extreme window = s < 0.0 ? window_min : window_max;
    p.impact_factor_total = Extreme{total.value / s, total.t_s};
    if (std::isfinite(window.value)) p.impact_factor = Extreme{window.value / s, window.t_s};
  }
};

/// The root of f in [a, b] (f(a), f(b) of opposite signs) by the Illinois variant of regula falsi:
/// superlinear on smooth functions, to 1e-15 relative in t (absolute below t = 1).
template <class F>
double illinois_root(F f, double a, double b, double fa, double fb) {
  double ts = 0.5 * (a + b);
  int side = 0;
  for (int it = 0; it < 60 && b - a > 1e-15 * std::max(1.0, std::abs(b)); ++it) {
    double m = (a * fb - b * fa) / (fb - fa);
    if (!(m > a && m < b)) m = 0.5 * (a + b);
    const double moved = std::abs(m - ts);
    ts = m;
    const double fm = f(m);
    if (fm == 0.0 || (it > 0 && moved <= 1e-15 * std::max(1.0, std::abs(m)))) break;
    if ((fm > 0.0) == (fb > 0.0)) {
      b = m;
      fb = fm;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = m;
      fa = fm;
      if (side == +1) fb *= 0.5;
      side = +1;
    }
  }
  return ts;
}

}  // namespace vbi::detail
