// Cubic splines for vbi/profile/sampled_profile.hpp: the uniform one every wheel reads, and the
// natural spline through non-uniform points that resamples a CSV profile onto a uniform grid.
#include "vbi/profile/sampled_profile.hpp"
#include "profile_format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

namespace vbi::profile {
namespace {

using detail::number;

// Solves the tridiagonal system sub[i] m[i−1] + diag[i] m[i] + sup[i] m[i+1] = rhs[i] (Thomas;
// the spline systems are diagonally dominant, so no pivoting). Overwrites diag and rhs.
std::vector<double> solve_tridiagonal(const std::vector<double>& sub, std::vector<double>& diag,
                                      const std::vector<double>& sup, std::vector<double>& rhs) {
  const std::size_t n = diag.size();
  for (std::size_t i = 1; i < n; ++i) {
    const double f = sub[i] / diag[i - 1];
    diag[i] -= f * sup[i - 1];
    rhs[i] -= f * rhs[i - 1];
  }
  std::vector<double> m(n);
  m[n - 1] = rhs[n - 1] / diag[n - 1];
  for (std::size_t i = n - 1; i-- > 0;) m[i] = (rhs[i] - sup[i] * m[i + 1]) / diag[i];
  return m;
}

// The second derivatives M_i at the nodes of the cubic spline through (x_i, y_i):
//   h_{i−1} M_{i−1} + 2 (h_{i−1} + h_i) M_i + h_i M_{i+1} = 6 (Δy_i/h_i − Δy_{i−1}/h_{i−1}),
// closed by M = 0 (natural) or by r' = 0 at the ends (2 h M_0 + h M_1 = 6 Δy_0/h_0, and its mirror).
std::vector<double> spline_moments(const std::vector<double>& x, const std::vector<double>& y, SplineEnds ends) {
  const std::size_t n = y.size();
  std::vector<double> sub(n, 0.0), diag(n, 1.0), sup(n, 0.0), rhs(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double h0 = x[i] - x[i - 1], h1 = x[i + 1] - x[i];
    sub[i] = h0;
    diag[i] = 2.0 * (h0 + h1);
    sup[i] = h1;
    rhs[i] = 6.0 * ((y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0);
  }
  if (ends == SplineEnds::zero_slope) {
    const double h0 = x[1] - x[0], hn = x[n - 1] - x[n - 2];
    diag[0] = 2.0 * h0;
    sup[0] = h0;
    rhs[0] = 6.0 * (y[1] - y[0]) / h0;
    sub[n - 1] = hn;
    diag[n - 1] = 2.0 * hn;
    rhs[n - 1] = -6.0 * (y[n - 1] - y[n - 2]) / hn;
  }
  return solve_tridiagonal(sub, diag, sup, rhs);
}

// The spline on [x_i, x_i + h] at a = (x_{i+1} − x)/h, b = 1 − a.
ProfilePoint spline_piece(double h, double a, double y0, double y1, double m0, double m1) {
  const double b = 1.0 - a;
  return {a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0,
          (y1 - y0) / h - (3.0 * a * a - 1.0) / 6.0 * h * m0 + (3.0 * b * b - 1.0) / 6.0 * h * m1, a * m0 + b * m1};
}

}  // namespace

SampledProfile::SampledProfile(double x0_m, double dx_m, std::vector<double> heights_m, double shortest_wavelength_m,
                               SplineEnds ends)
    : x0_m_(x0_m), dx_m_(dx_m), shortest_wavelength_m_(shortest_wavelength_m), heights_m_(std::move(heights_m)) {
  if (!std::isfinite(x0_m)) throw std::invalid_argument("SampledProfile: x0_m = " + number(x0_m) + " is not finite");
  if (!(dx_m > 0.0) || !std::isfinite(dx_m))
    throw std::invalid_argument("SampledProfile: dx_m = " + number(dx_m) + ": expected > 0");
  if (heights_m_.size() < 4)
    throw std::invalid_argument("SampledProfile: " + std::to_string(heights_m_.size()) +
                                " heights: a cubic spline needs at least 4");
  if (!(shortest_wavelength_m > 0.0))
    throw std::invalid_argument("SampledProfile: shortest_wavelength_m = " + number(shortest_wavelength_m) +
                                ": expected > 0");
  for (std::size_t i = 0; i < heights_m_.size(); ++i)
    if (!std::isfinite(heights_m_[i]))
      throw std::invalid_argument("SampledProfile: height " + std::to_string(i) + " = " + number(heights_m_[i]) +
                                  " is not finite");
  std::vector<double> x(heights_m_.size());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = static_cast<double>(i) * dx_m;  // uniform: h = dx
  curvatures_per_m_ = spline_moments(x, heights_m_, ends);
}

ProfilePoint SampledProfile::at(double x_m) const {
  const double s = (x_m - x0_m_) / dx_m_;
  const auto last = static_cast<double>(heights_m_.size() - 1);
  if (!(s >= 0.0 && s <= last)) return {};  // outside (and NaN): flat ground
  const auto i = std::min(static_cast<std::size_t>(s), heights_m_.size() - 2);
  const double a = static_cast<double>(i + 1) - s;
  return spline_piece(dx_m_, a, heights_m_[i], heights_m_[i + 1], curvatures_per_m_[i], curvatures_per_m_[i + 1]);
}

SampledProfile SampledProfile::from_points(const std::vector<double>& x_m, const std::vector<double>& z_m,
                                           double dx_m) {
  if (x_m.size() != z_m.size())
    throw std::invalid_argument("SampledProfile::from_points: " + std::to_string(x_m.size()) + " x values but " +
                                std::to_string(z_m.size()) + " z values");
  if (x_m.size() < 4)
    throw std::invalid_argument("SampledProfile::from_points: " + std::to_string(x_m.size()) +
                                " points: a cubic spline needs at least 4");
  double smallest_spacing_m = INFINITY;
  for (std::size_t i = 1; i < x_m.size(); ++i) {
    const double h = x_m[i] - x_m[i - 1];
    if (!(h > 0.0))
      throw std::invalid_argument("SampledProfile::from_points: x[" + std::to_string(i) + "] = " + number(x_m[i]) +
                                  " does not exceed x[" + std::to_string(i - 1) + "] = " + number(x_m[i - 1]));
    smallest_spacing_m = std::min(smallest_spacing_m, h);
  }
  if (dx_m < 0.0 || !std::isfinite(dx_m))
    throw std::invalid_argument("SampledProfile::from_points: dx_m = " + number(dx_m) + ": expected >= 0");
  const double target_dx_m = dx_m > 0.0 ? dx_m : smallest_spacing_m;
  const double length_m = x_m.back() - x_m.front();
  const double intervals = std::ceil(length_m / target_dx_m * (1.0 - 1e-6));  // x printed to ~12 digits
  if (intervals > max_intervals)
    throw std::invalid_argument("SampledProfile::from_points: " + number(length_m) + " m at dx = " +
                                number(target_dx_m) + " m would need " + number(intervals) + " samples (limit 5e7)");
  const auto n = std::max<std::size_t>(3, static_cast<std::size_t>(intervals));  // ≥ 4 samples
  const double grid_dx_m = length_m / static_cast<double>(n);  // the grid ends on the last point
  const std::vector<double> moments = spline_moments(x_m, z_m, SplineEnds::natural);
  std::vector<double> heights(n + 1);
  std::size_t j = 0;  // the data interval [x_j, x_{j+1}] holding grid point i
  for (std::size_t i = 0; i <= n; ++i) {
    const double x = i == n ? x_m.back() : x_m.front() + static_cast<double>(i) * grid_dx_m;
    while (j + 2 < x_m.size() && x > x_m[j + 1]) ++j;
    const double h = x_m[j + 1] - x_m[j];
    heights[i] = spline_piece(h, (x_m[j + 1] - x) / h, z_m[j], z_m[j + 1], moments[j], moments[j + 1]).height_m;
  }
  return {x_m.front(), grid_dx_m, std::move(heights), 2.0 * smallest_spacing_m, SplineEnds::natural};
}

}  // namespace vbi::profile
