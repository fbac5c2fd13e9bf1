#include "vbi/vehicle/wheel_contact.hpp"

#include <algorithm>

#include "vbi/mbd/geometry.hpp"

namespace vbi {

double wheel_normal_force_N(const WheelSpec& w, double overlap_m, double overlap_rate, double rigid_static_N_per_m) {
  if (!(overlap_m > 0.0)) return 0.0;
  const double f = is_rigid(w.law) ? rigid_static_N_per_m * overlap_m : elastic_force_N(w.law, overlap_m);
  return std::max(0.0, f + w.damping_N_s_per_m * overlap_rate);
}

double static_overlap_m(const WheelSpec& w, double load_N) {
  return is_rigid(w.law) ? rigid_static_overlap_m : overlap_under_m(w.law, load_N);
}

void update_contact_forces(const WheelSpec& w, double rigid_static_N_per_m, WheelContact& c) {
  c.overlap_m = w.radius_m - (c.y_m - c.w);
  c.overlap_rate = -c.vy + c.w_rate + c.vx * c.slope;
  c.normal_N = wheel_normal_force_N(w, c.overlap_m, c.overlap_rate, rigid_static_N_per_m);
  c.slip_m_per_s = c.vx + c.omega * w.radius_m - c.u_rate;
  c.tangential_N = w.traction == WheelTraction::FreeRolling
                       ? 0.0
                       : -w.friction_coefficient * c.normal_N *
                             std::clamp(c.slip_m_per_s / w.slip_velocity_m_per_s, -1.0, 1.0);
}

void add_wheel_loads(const WheelSpec& w, const WheelContact& c, bool drive, Eigen::VectorXd& external) {
  const Eigen::Index k = mbd::coordinate_index(w.body, mbd::Coordinate::X);
  // At the contact point (0, −R) from the centre: (T, N) and the moment (−R ŷ) × (T x̂) = R T.
  external[k] += c.tangential_N;
  external[k + 1] += c.normal_N;
  external[k + 2] += w.radius_m * c.tangential_N;
  if (w.traction == WheelTraction::Torque && drive) {
    // A forward drive turns the wheel clockwise (−), the mount the other way.
    external[k + 2] -= w.drive_torque_N_m;
    external[mbd::coordinate_index(w.mount, mbd::Coordinate::Phi)] += w.drive_torque_N_m;
  }
}

}  // namespace vbi
