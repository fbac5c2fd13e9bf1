#pragma once
// A(phi) of each body, computed on first use within one pass over a model's constraints or force
// elements (a body's points are met several times; sin and cos were a tenth of a vehicle run).
// Bodies beyond the fixed capacity are rotated point by point. Private to src/mbd.

#include <array>
#include <cstddef>

#include <Eigen/Core>

#include "vbi/mbd/geometry.hpp"

namespace vbi::mbd::detail {

class Rotations {
 public:
  [[nodiscard]] const Eigen::Matrix2d& of(BodyIndex body, double phi) {
    if (body >= kCapacity) {
      spare_ = rotation(phi);
      return spare_;
    }
    const auto b = static_cast<std::size_t>(body);
    if (!known_[b]) {
      matrices_[b] = rotation(phi);
      known_[b] = true;
    }
    return matrices_[b];
  }

 private:
  static constexpr BodyIndex kCapacity = 32;
  std::array<Eigen::Matrix2d, kCapacity> matrices_;
  std::array<bool, kCapacity> known_{};
  Eigen::Matrix2d spare_;
};

}  // namespace vbi::mbd::detail
