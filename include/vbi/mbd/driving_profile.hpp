#pragma once
// A prescribed motion f(t) with its first and second derivatives, for driving and absolute
// constraints: a constant, a constant rate (vehicle at constant speed, crank at constant
// angular speed), or a speed profile with piecewise-constant acceleration (accelerating,
// braking to rest). Units are those of the driven coordinate (m or rad) per s^k.
//
//     f''(t) = a_k                     for s_k <= t < s_{k+1},   0 before s_0
//     f(t)   = f0 + v0 t + sum_k (a_k - a_{k-1}) (t - s_k)_+^2 / 2,   a_{-1} = 0
//
// so f(0) = f0 and f'(0) = v0 whenever s_0 >= 0. f is C^1; f'' jumps at each s_k, which is a
// discontinuity the integrator should be told about (stop and restart at s_k).

#include <string_view>
#include <vector>

namespace vbi::mbd {

struct AccelerationSegment {
  double start_time_s = 0.0;
  double acceleration = 0.0;  ///< f'' from start_time_s on (m/s^2 or rad/s^2)
  friend bool operator==(const AccelerationSegment&, const AccelerationSegment&) = default;
};

struct DrivingProfile {
  double initial_value = 0.0;  ///< f(0)
  double initial_rate = 0.0;   ///< f'(0)
  std::vector<AccelerationSegment> segments;  ///< strictly increasing start times >= 0

  [[nodiscard]] static DrivingProfile constant(double value);
  [[nodiscard]] static DrivingProfile constant_rate(double value_at_zero, double rate);
  /// Constant rate until `brake_start_s`, then `deceleration` (> 0) until the rate is zero,
  /// then at rest: a full-lock braking profile for the vehicle's longitudinal position.
  [[nodiscard]] static DrivingProfile braking(double value_at_zero, double rate, double brake_start_s,
                                              double deceleration);

  [[nodiscard]] double value(double t) const;
  [[nodiscard]] double rate(double t) const;
  [[nodiscard]] double acceleration(double t) const;
  /// Times where f'' jumps (segment starts).
  [[nodiscard]] std::vector<double> breakpoints() const;
  friend bool operator==(const DrivingProfile&, const DrivingProfile&) = default;
};

/// Throws std::invalid_argument naming `where` when values are not finite or start times are
/// negative or not strictly increasing.
void validate(const DrivingProfile& profile, std::string_view where);

}  // namespace vbi::mbd
