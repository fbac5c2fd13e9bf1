#pragma once
// The forces of a moving load that can be on a stretch of the beam, found without visiting the
// others: a train of 10^5 axles has ten on a 20 m span, and every segment, sample and static
// position looked at all 10^5 (92 s before a run's first step).

#include <cstddef>
#include <utility>
#include <vector>

#include "vbi/loads/moving_load.hpp"

namespace vbi {

class ForceWindow {
 public:
  /// Remembers whether the offsets are monotone in the forces' order (a train's axles are,
  /// either way); the forces must outlive the window.
  explicit ForceWindow(const std::vector<MovingForce>& forces);

  /// [first, last): an index range of the forces, in their own order, that holds every force
  /// with lo ≤ offset ≤ hi (the ends widened by 1e-9 of their size, past rounding); all of them
  /// when the offsets are not monotone. Callers keep their own on-beam test, so a loop over the
  /// range sums what the loop over all forces summed, in the same order.
  [[nodiscard]] std::pair<std::size_t, std::size_t> between(double lo, double hi) const;

 private:
  const std::vector<MovingForce>* forces_;
  int order_ = 0;  ///< +1 offsets non-decreasing, −1 non-increasing, 0 neither
};

}  // namespace vbi
