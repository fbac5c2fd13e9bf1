#include "vbi/loads/force_window.hpp"

#include <algorithm>
#include <cmath>

namespace vbi {

ForceWindow::ForceWindow(const std::vector<MovingForce>& forces) : forces_(&forces) {
  bool up = true, down = true;
  for (std::size_t i = 1; i < forces.size(); ++i) {
    up = up && forces[i].offset_m >= forces[i - 1].offset_m;
    down = down && forces[i].offset_m <= forces[i - 1].offset_m;
  }
  order_ = up ? 1 : (down ? -1 : 0);
}

std::pair<std::size_t, std::size_t> ForceWindow::between(double lo, double hi) const {
  const auto& f = *forces_;
  if (order_ == 0 || !(lo <= hi)) return {0, f.size()};
  // Widened past rounding: a caller's x_ref + offset test may round the other way at an end.
  const double margin = 1e-9 * (1.0 + std::abs(lo) + std::abs(hi));
  lo -= margin;
  hi += margin;
  const auto offset_less = [](const MovingForce& a, double v) { return a.offset_m < v; };
  const auto less_offset = [](double v, const MovingForce& a) { return v < a.offset_m; };
  if (order_ > 0) {
    const auto first = std::lower_bound(f.begin(), f.end(), lo, offset_less);
    const auto last = std::upper_bound(first, f.end(), hi, less_offset);
    return {static_cast<std::size_t>(first - f.begin()), static_cast<std::size_t>(last - f.begin())};
  }
  // Non-increasing: the first with offset ≤ hi, then the first with offset < lo.
  const auto first = std::partition_point(f.begin(), f.end(), [&](const MovingForce& a) { return a.offset_m > hi; });
  const auto last = std::partition_point(first, f.end(), [&](const MovingForce& a) { return a.offset_m >= lo; });
  return {static_cast<std::size_t>(first - f.begin()), static_cast<std::size_t>(last - f.begin())};
}

}  // namespace vbi
