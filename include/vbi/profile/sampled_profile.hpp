#pragma once
// A profile stored as heights on a uniform grid x_i = x0 + i dx (i = 0..N−1) and read through a
// cubic spline: r, r' and r'' continuous, r'' piecewise linear, r''' piecewise constant. The
// lookup is O(1) (i = floor((x − x0)/dx)), so it is cheap enough for every right-hand side; a
// random profile (random_profile.hpp) is summed once onto such a grid, never in a right-hand side.
// Outside [x0, x0 + (N−1) dx] the profile is 0.
//
// Interpolation error for a wave of wavelength λ at h = dx (kh = 2π h/λ), relative to its
// amplitude times k⁰, k¹, k², away from the ends: r ≤ (5/384)(kh)⁴ (measured (kh)⁴/384),
// r' ≤ (kh)³/24, r'' ≈ (kh)²/12 (the nodal r'' is f''(1 + (kh)²/12 + …)). At h = λ/16 measured:
// 6.3e-5, 4.9e-4, 1.29e-2 (tests/profile/sampled_profile_test.cpp).
#include <string>
#include <vector>

#include "vbi/loads/road_profile.hpp"

namespace vbi::profile {

/// The spline's end conditions: natural (r'' = 0 at both ends) or zero slope (r' = 0 at both
/// ends: a tapered random profile, whose exact r' is 0 there, so r and r' stay continuous with
/// the 0 outside).
enum class SplineEnds { natural, zero_slope };

class SampledProfile final : public RoadProfile {
 public:
  /// heights_m[i] at x0_m + i dx_m; at least 4 values, dx_m > 0, shortest_wavelength_m > 0 (the
  /// shortest wave the samples are meant to carry; road.hpp holds the step below it).
  SampledProfile(double x0_m, double dx_m, std::vector<double> heights_m, double shortest_wavelength_m,
                 SplineEnds ends = SplineEnds::natural);

  /// Non-uniform points (x strictly increasing, ≥ 4 points) resampled onto a uniform grid from
  /// x_m.front() to x_m.back(): the points' natural cubic spline evaluated at spacing ≤ dx_m
  /// (dx_m = 0: the smallest spacing between points). Shortest wavelength: twice the smallest
  /// spacing between points (the Nyquist wavelength where the data are densest).
  /// The most grid intervals from_points lays out (a grid of 400 MB).
  static constexpr double max_intervals = 5e7;
  [[nodiscard]] static SampledProfile from_points(const std::vector<double>& x_m, const std::vector<double>& z_m,
                                                  double dx_m = 0.0);

  [[nodiscard]] ProfilePoint at(double x_m) const override;
  [[nodiscard]] double shortest_wavelength_m() const override { return shortest_wavelength_m_; }

  [[nodiscard]] double x0_m() const { return x0_m_; }
  [[nodiscard]] double dx_m() const { return dx_m_; }
  [[nodiscard]] double x_end_m() const { return x0_m_ + dx_m_ * static_cast<double>(heights_m_.size() - 1); }
  [[nodiscard]] const std::vector<double>& heights_m() const { return heights_m_; }

 private:
  double x0_m_, dx_m_, shortest_wavelength_m_;
  std::vector<double> heights_m_;
  std::vector<double> curvatures_per_m_;  // the spline's r'' at the nodes
};

/// The columns of a profile CSV file.
struct ProfilePoints {
  std::vector<double> x_m;
  std::vector<double> z_m;
};

/// Reads a CSV whose first line is exactly `x_m,z_m` and whose other lines are `x,z` (numbers,
/// x strictly increasing, at least 4 rows; blank lines are skipped). Throws std::runtime_error
/// "PATH:LINE: problem" naming the file, the line and the bad value.
[[nodiscard]] ProfilePoints read_profile_csv(const std::string& path);

}  // namespace vbi::profile
