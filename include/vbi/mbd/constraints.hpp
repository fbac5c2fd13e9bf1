#pragma once
// Kinematic constraints Phi(q, t) = 0 (paper Eq. 3), as plain structs. Each type documents its
// equations; kinematics.hpp evaluates Phi, the Jacobian Phi_q, Phi_t and the acceleration
// right-hand side gamma (Phi_q q'' = gamma) analytically. "Point i" is fixed on body i (body
// frame, metres from the centre of mass); when a body index is `ground` its point is global.
// The Lagrange multiplier of each equation has the units of force per unit of Phi: N for
// equations in metres, N m for equations in radians. The reaction on the bodies is
// -Phi_q^T lambda.

#include <string>
#include <variant>

#include "vbi/mbd/driving_profile.hpp"
#include "vbi/mbd/geometry.hpp"

namespace vbi::mbd {

/// Pin joint, 2 equations: r_Pi - r_Pj = 0.
struct RevoluteJoint {
  std::string name;
  BodyIndex body_i = ground;
  Vec2 point_i_m = Vec2::Zero();
  BodyIndex body_j = ground;
  Vec2 point_j_m = Vec2::Zero();
  friend bool operator==(const RevoluteJoint&, const RevoluteJoint&) = default;
};

/// Prismatic joint, 2 equations: point i slides on the line through point j with direction
/// `axis_j` (unit vector, body-j frame; global when body j is ground), without relative rotation:
///     phi_i - phi_j - relative_angle_rad = 0,     n_j . (r_Pi - r_Pj) = 0,   n_j = perp(A_j axis_j).
struct TranslationalJoint {
  std::string name;
  BodyIndex body_i = ground;
  Vec2 point_i_m = Vec2::Zero();
  BodyIndex body_j = ground;
  Vec2 point_j_m = Vec2::Zero();
  Vec2 axis_j = Vec2::Zero();
  double relative_angle_rad = 0.0;
  friend bool operator==(const TranslationalJoint&, const TranslationalJoint&) = default;
};

/// Rigid massless link, 1 equation: (d.d - L^2) / (2 L) = 0 with d = r_Pi - r_Pj, which equals
/// |d| - L to first order, so lambda is the link's compressive force in N (reaction on body i is
/// -lambda d/L).
struct DistanceConstraint {
  std::string name;
  BodyIndex body_i = ground;
  Vec2 point_i_m = Vec2::Zero();
  BodyIndex body_j = ground;
  Vec2 point_j_m = Vec2::Zero();
  double distance_m = 0.0;
  friend bool operator==(const DistanceConstraint&, const DistanceConstraint&) = default;
};

/// One coordinate of a body held at a prescribed f(t), 1 equation: q_k - f(t) = 0.
/// DrivingProfile::constant(c) fixes it; a rate turns a crank (Phi) or moves a carriage (X).
struct AbsoluteConstraint {
  std::string name;
  BodyIndex body = ground;
  Coordinate coordinate = Coordinate::X;
  DrivingProfile profile;
  friend bool operator==(const AbsoluteConstraint&, const AbsoluteConstraint&) = default;
};

/// A body point moved along a global direction, 1 equation: d . r_P - f(t) = 0 (d unit): the
/// longitudinal position of a vehicle at constant speed or braking.
struct DrivingConstraint {
  std::string name;
  BodyIndex body = ground;
  Vec2 point_m = Vec2::Zero();
  Vec2 direction = Vec2::Zero();
  DrivingProfile profile;
  friend bool operator==(const DrivingConstraint&, const DrivingConstraint&) = default;
};

/// Relative rotation held fixed, 1 equation: phi_i - phi_j - angle_rad = 0 (body j may be the
/// ground, phi_j = 0): a wheel locked to its carrier under full-lock braking. lambda is the
/// locking torque in N m (the reaction on body i is the torque -lambda). The points do not
/// enter Phi; they only say about which point a reaction moment is reported (centres of mass
/// by default).
struct RelativeAngleConstraint {
  std::string name;
  BodyIndex body_i = ground;
  Vec2 point_i_m = Vec2::Zero();
  BodyIndex body_j = ground;
  Vec2 point_j_m = Vec2::Zero();
  double angle_rad = 0.0;
  friend bool operator==(const RelativeAngleConstraint&, const RelativeAngleConstraint&) = default;
};

using Constraint = std::variant<RevoluteJoint, TranslationalJoint, DistanceConstraint, AbsoluteConstraint,
                                DrivingConstraint, RelativeAngleConstraint>;

/// Number of scalar equations of the constraint (2 or 1).
[[nodiscard]] Eigen::Index equation_count(const Constraint& constraint);
/// "revolute", "translational", "distance", "absolute", "driving", "relative_angle".
[[nodiscard]] const char* kind_name(const Constraint& constraint);
[[nodiscard]] const std::string& name_of(const Constraint& constraint);

}  // namespace vbi::mbd
