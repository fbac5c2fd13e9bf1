#pragma once
// One wheel at one evaluation, and the contact law's side of it as pure functions of the wheel,
// its centre's motion and the road under it: the overlap δ = R − (y − z) and its rate
// δ̇ = −ẏ + ż + ẋ z', the normal force (the elastic law plus contact damping, never tensile), the
// slip v = ẋ + ω R − u̇ and the friction force T = −μ₀ N sat(v / v_ε), and the loads these put on
// the wheel's body. The road's values (z, z', ż, u̇, r'') come from whoever knows the road: the
// coupled run reads them from its Road (vbi/simulate/road.hpp).

#include <Eigen/Core>

#include "vbi/vehicle/vehicle_spec.hpp"

namespace vbi {

/// One wheel at one evaluation of the system.
struct WheelContact {
  double x_m = 0.0, y_m = 0.0;          ///< centre
  double vx = 0.0, vy = 0.0, omega = 0.0;
  bool on_beam = false;  ///< on the deck (its force loads the beam)
  /// The road under the centre (simulate/road.hpp): height w + r, slope w' + r', the deck's
  /// ẇ and u̇ at x, and the profile's r''.
  double w = 0.0, slope = 0.0, w_rate = 0.0, u_rate = 0.0, profile_curvature = 0.0;
  double overlap_m = 0.0, overlap_rate = 0.0;
  double normal_N = 0.0;      ///< N, up on the wheel (compression +)
  double tangential_N = 0.0;  ///< T, along +x on the wheel
  double slip_m_per_s = 0.0;  ///< contact point velocity relative to the surface
};

/// Rigid wheels in the static start: a stiff linear spring finds the loads (the overlap it
/// leaves, 1e-8 m under a wheel's share of the load, is what the constraint then closes).
inline constexpr double rigid_static_overlap_m = 1e-8;

/// The normal force of a wheel from its overlap and overlap rate: the elastic law plus contact
/// damping, never tensile. Rigid wheels in motion get theirs from the coupled solve; in the
/// static start they are springs of `rigid_static_N_per_m` (see rigid_static_overlap_m).
[[nodiscard]] double wheel_normal_force_N(const WheelSpec& w, double overlap_m, double overlap_rate,
                                          double rigid_static_N_per_m = 0.0);

/// The overlap under a wheel load N, to start the static solution from a touching wheel.
[[nodiscard]] double static_overlap_m(const WheelSpec& w, double load_N);

/// From the centre's position and rates and the road's values in `c`: the overlap and its rate,
/// the normal force, the slip and the friction force (0 for a free-rolling wheel).
void update_contact_forces(const WheelSpec& w, double rigid_static_N_per_m, WheelContact& c);

/// Adds the contact's generalized forces on the wheel body (T, N and the moment R T at the
/// contact point (0, −R) from the centre) to `external` (3 per body), and with `drive` a torque
/// wheel's drive torque between the wheel and its mount.
void add_wheel_loads(const WheelSpec& w, const WheelContact& c, bool drive, Eigen::VectorXd& external);

}  // namespace vbi
