#pragma once
// A train as its axles: each a distance behind the first axle and a vertical force. The
// moving-load model of a train (the axles' forces at constant spacing, no vehicle dynamics).

#include <optional>
#include <string>
#include <vector>

#include "vbi/loads/moving_load.hpp"

namespace vbi {

struct TrainAxle {
  double behind_first_m = 0.0;  ///< distance behind the first axle (>= 0, non-decreasing)
  double force_N = 0.0;         ///< vertical force pressing on the track (gravity direction +)
};

struct Train {
  std::string name;
  std::vector<TrainAxle> axles;
  /// The regular spacing of its axle groups, which sets the resonance speeds v = f₁ D / i:
  /// the coach length D of HSLM-A, the spacing d of HSLM-B; unknown for a file's train.
  std::optional<double> regular_spacing_m;
  /// The axle file it was read from (resolved path), empty for a built-in train.
  std::string source_file;

  /// From the first axle to the last.
  [[nodiscard]] double length_m() const;
  [[nodiscard]] double total_force_N() const;
  /// The mass each axle carries, force / g, for interaction models.
  [[nodiscard]] std::vector<double> axle_masses_kg(double gravity_m_per_s2 = 9.80665) const;
  /// The axles as moving forces: the first axle at the path's reference point, the others
  /// behind it (offset = −distance).
  [[nodiscard]] std::vector<MovingForce> moving_forces() const;
};

}  // namespace vbi
