#pragma once
// Planar kinematics shared by every part of vbi::mbd.
//
// Each body carries three Cartesian generalized coordinates (paper Eq. 2, Nikravesh/Haug
// "absolute coordinates"): the centre of mass r = (x, y) in metres and the rotation phi in
// radians, so q has 3 nb entries ordered body by body:
//
//     q = [ x_0  y_0  phi_0 | x_1  y_1  phi_1 | ... ]
//            body 0            body 1
//
// A point P fixed on a body at s' (body frame, metres, measured from the centre of mass) is at
//     r_P = r + A(phi) s',   A(phi) = [cos -sin; sin cos],
//     dr_P/dt = dr/dt + phi' perp(A s'),   perp(v) = (-v_y, v_x).
// The ground is not a body: BodyIndex `ground` marks it, and its points are global.

#include <Eigen/Core>

#include <cmath>

namespace vbi::mbd {

using Vec2 = Eigen::Vector2d;
using BodyIndex = int;
/// The fixed frame. Points "on the ground" are global coordinates.
inline constexpr BodyIndex ground = -1;

enum class Coordinate { X = 0, Y = 1, Phi = 2 };
inline constexpr Eigen::Index coordinates_per_body = 3;

/// Index of a body's coordinate in q (body must not be ground).
[[nodiscard]] constexpr Eigen::Index coordinate_index(BodyIndex body, Coordinate c) {
  return coordinates_per_body * Eigen::Index{body} + static_cast<Eigen::Index>(c);
}

[[nodiscard]] const char* to_string(Coordinate c);

[[nodiscard]] inline Eigen::Matrix2d rotation(double phi) {
#if defined(__GLIBC__)
  // glibc's sincos: one call for both, the same bits as std::cos and std::sin
  double s = 0.0, c = 0.0;
  ::sincos(phi, &s, &c);
#else
  const double c = std::cos(phi);
  const double s = std::sin(phi);
#endif
  Eigen::Matrix2d a;
  a << c, -s, s, c;
  return a;
}

/// v rotated by +90 degrees: perp(v) = (-v_y, v_x) = dA/dphi A^T v.
[[nodiscard]] inline Vec2 perp(const Vec2& v) { return {-v.y(), v.x()}; }

/// z-component of the planar cross product a x b.
[[nodiscard]] inline double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// Global position of the point s' of `body` (s' itself when body is ground).
[[nodiscard]] Vec2 point_position(const Eigen::Ref<const Eigen::VectorXd>& q, BodyIndex body,
                                  const Vec2& point_body_m);
/// Global velocity of the point s' of `body` (zero when body is ground).
[[nodiscard]] Vec2 point_velocity(const Eigen::Ref<const Eigen::VectorXd>& q,
                                  const Eigen::Ref<const Eigen::VectorXd>& qd, BodyIndex body,
                                  const Vec2& point_body_m);

/// Adds a force F (global, newtons) acting at the body point s' to the generalized force of
/// `body`: (F_x, F_y, (A s') x F). Nothing is added for the ground. This is how a coupling
/// layer turns a wheel contact force into the `external` vector of PartitionedDynamics.
void add_point_force(const Eigen::Ref<const Eigen::VectorXd>& q, BodyIndex body, const Vec2& point_body_m,
                     const Vec2& force_N, Eigen::Ref<Eigen::VectorXd> generalized);

}  // namespace vbi::mbd
