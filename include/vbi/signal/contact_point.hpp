#pragma once
// The contact-point response of a vehicle's wheel back-calculated from the vehicle's own motion
// (vehicle scanning: Yang et al. 2018, the response at the wheel's contact point, free of the
// vehicle's own frequency). The element between the body that touches the road and the contact
// point, a spring k with a damper c, carries the force the body's own equation gives:
//   c u̇_c + k u_c = g(t),   g = m ü + c u̇ + k u         (a sprung mass m on k, c)
//   g = m_u ü_u + c_s (u̇_u − u̇_s) + k_s (u_u − u_s) + c_t u̇_u + k_t u_u
//                                                       (a quarter car's tyre k_t, c_t)
// with u the body's vertical displacement from its static position. This header solves the
// first line's left-hand side for u_c given g at uniform samples: u_c = g / k without damping;
// with it, exactly for g linear between samples,
//   u_c(t + Δt) = e^{−Δt/τ} u_c(t) + (1 − e^{−Δt/τ}) (g₀ − τ g') / k + Δt g' / k
// (τ = c / k, g₀ = g(t), g' = (g(t + Δt) − g(t)) / Δt), from u_c(0) given.

#include <vector>

namespace vbi::signal {

/// u_c at the samples of g (spacing dt_s > 0, ≥ 1 sample); k > 0, c ≥ 0; u_c(0) = initial_m
/// when c > 0 (g(0) / k when c = 0). Throws std::invalid_argument naming the argument.
[[nodiscard]] std::vector<double> contact_point_response(const std::vector<double>& g_N, double dt_s, double k_N_per_m,
                                                         double c_N_s_per_m, double initial_m = 0.0);

}  // namespace vbi::signal
