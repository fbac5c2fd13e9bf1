// The contact point's motion from the force its spring and damper carry (vbi/signal/contact_point.hpp).
#include "vbi/signal/contact_point.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace vbi::signal {

std::vector<double> contact_point_response(const std::vector<double>& g, double dt, double k, double c,
                                           double initial) {
  if (g.empty()) throw std::invalid_argument("contact_point_response: no samples of g");
  if (!(dt > 0.0)) throw std::invalid_argument("contact_point_response: dt = " + std::to_string(dt) + " s: expected > 0");
  if (!(k > 0.0)) throw std::invalid_argument("contact_point_response: k = " + std::to_string(k) + " N/m: expected > 0");
  if (!(c >= 0.0)) throw std::invalid_argument("contact_point_response: c = " + std::to_string(c) + " N s/m: expected >= 0");
  std::vector<double> u(g.size());
  if (c == 0.0) {
    for (std::size_t j = 0; j < g.size(); ++j) u[j] = g[j] / k;
    return u;
  }
  const double tau = c / k;
  const double decay = std::exp(-dt / tau);
  const double rise = -std::expm1(-dt / tau);  // 1 − e^{−Δt/τ}, accurate when Δt ≪ τ
  u[0] = initial;
  for (std::size_t j = 0; j + 1 < g.size(); ++j) {
    const double slope = (g[j + 1] - g[j]) / dt;
    u[j + 1] = decay * u[j] + (rise * (g[j] - tau * slope) + dt * slope) / k;
  }
  return u;
}

}  // namespace vbi::signal
