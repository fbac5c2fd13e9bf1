// Influence lines: the static extreme of a moving group of forces at a deflection probe, the
// reference of impact factors and DAF columns (run.hpp).

#include <algorithm>
#include <cmath>
#include <limits>

#include "vbi/beam/spd_solver.hpp"
#include "vbi/simulate/run.hpp"
#include "vbi/loads/force_window.hpp"

namespace vbi {
namespace {

double shape_w(const BeamModel& beam, double x, const Eigen::VectorXd& active) {
  return beam.interpolate(x, active)(1);
}

// Golden-section search for the maximum of f on [a, b].
template <class F>
double golden_max(F f, double a, double b, int iterations = 80) {
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - r * (b - a), d = a + r * (b - a);
  double fc = f(c), fd = f(d);
  for (int i = 0; i < iterations && b - a > 1e-15 * std::max(1.0, std::abs(b)); ++i) {
    if (fc > fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - r * (b - a);
      fc = f(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + r * (b - a);
      fd = f(d);
    }
  }
  return 0.5 * (a + b);
}

}  // namespace

double static_extreme_deflection(const BeamModel& beam, const MovingLoadSpec& load, double x_probe) {
  if (load.kind != MovingSystemKind::Forces) {
    return static_extreme_deflection(beam, std::vector<MovingForce>{{0.0, load.mass_kg * load.gravity_m_per_s2}},
                                     x_probe);
  }
  return static_extreme_deflection(beam, load.forces, x_probe);
}

double static_extreme_deflection(const BeamModel& beam, const std::vector<MovingForce>& forces, double x_probe) {
  // Influence line of w(x_p): g = K⁻¹ N_w(x_p); w_static(s) = Σ_j (−F_j) N_w(s + o_j)ᵀ g.
  const SpdSolver k(beam.stiffness());
  Eigen::VectorXd unit = Eigen::VectorXd::Zero(beam.active_dof_count());
  beam.add_point_load(x_probe, 0.0, 1.0, 0.0, unit);
  const Eigen::VectorXd g = k.solve(unit);
  const double L = beam.length_m();
  const ForceWindow window(forces);
  auto w_static = [&](double s) {
    double w = 0.0;
    const auto [first, last] = window.between(-s, L - s);
    for (std::size_t fi = first; fi < last; ++fi) {
      const MovingForce& f = forces[fi];
      const double x = s + f.offset_m;
      if (x >= 0.0 && x <= L) w -= f.downward_N * shape_w(beam, x, g);
    }
    return w;
  };
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& f : forces) {
    lo = std::min(lo, -f.offset_m);
    hi = std::max(hi, L - f.offset_m);
  }
  double h = L;
  for (const auto& e : beam.elements()) h = std::min(h, e.length_m);
  const int samples = static_cast<int>(std::ceil((hi - lo) / (h / 16.0)));
  double best_s = lo, best = 0.0;
  for (int i = 0; i <= samples; ++i) {
    const double s = lo + (hi - lo) * i / samples;
    const double w = w_static(s);
    if (std::abs(w) > std::abs(best)) {
      best = w;
      best_s = s;
    }
  }
  const double step = (hi - lo) / samples;
  const double sign = best < 0.0 ? -1.0 : 1.0;
  const double s_star = golden_max([&](double s) { return sign * w_static(s); }, std::max(lo, best_s - step),
                                   std::min(hi, best_s + step));
  const double refined = w_static(s_star);
  return std::abs(refined) > std::abs(best) ? refined : best;
}

}  // namespace vbi
