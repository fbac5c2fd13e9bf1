#pragma once
// Force elements entering the generalized force g(q, q', t) of paper Eq. 2. Points follow the
// convention of constraints.hpp (body frame, or global on the ground).

#include <functional>
#include <string>
#include <vector>

#include "vbi/mbd/geometry.hpp"

namespace vbi::mbd {

/// Translational spring-damper-actuator between point i and point j, along the line joining
/// them (length l = |r_Pi - r_Pj| > 0 required). Tension is positive:
///     f = k (l - l0) + c dl/dt + f_a,   force on i = -f e, on j = +f e,  e = (r_Pi - r_Pj)/l,
/// so a positive actuator force pulls the points together.
struct SpringDamperActuator {
  std::string name;
  BodyIndex body_i = ground;
  Vec2 point_i_m = Vec2::Zero();
  BodyIndex body_j = ground;
  Vec2 point_j_m = Vec2::Zero();
  double free_length_m = 0.0;
  double stiffness_N_per_m = 0.0;
  double damping_N_s_per_m = 0.0;
  double actuator_force_N = 0.0;
  friend bool operator==(const SpringDamperActuator&, const SpringDamperActuator&) = default;
};

/// Rotational spring-damper between body i and body j (or ground), theta = phi_i - phi_j:
///     torque on i = -(k (theta - theta0) + c dtheta/dt),  on j the opposite.
struct RotationalSpringDamper {
  std::string name;
  BodyIndex body_i = ground;
  BodyIndex body_j = ground;
  double free_angle_rad = 0.0;
  double stiffness_N_m_per_rad = 0.0;
  double damping_N_m_s_per_rad = 0.0;
  friend bool operator==(const RotationalSpringDamper&, const RotationalSpringDamper&) = default;
};

/// A constant force with fixed global direction at a body point.
struct AppliedForce {
  std::string name;
  BodyIndex body = ground;
  Vec2 point_m = Vec2::Zero();
  Vec2 force_N = Vec2::Zero();
  friend bool operator==(const AppliedForce&, const AppliedForce&) = default;
};

/// A constant torque on a body.
struct AppliedTorque {
  std::string name;
  BodyIndex body = ground;
  double torque_N_m = 0.0;
  friend bool operator==(const AppliedTorque&, const AppliedTorque&) = default;
};

/// Arguments of a user force: time, q and q' (3 nb each).
struct UserForceArgs {
  double t;
  const Eigen::Ref<const Eigen::VectorXd>& q;
  const Eigen::Ref<const Eigen::VectorXd>& qd;
};
/// Adds its generalized force (F_x, F_y, torque about the centre of mass, per body) into `g`.
using UserForceFunction = std::function<void(const UserForceArgs& args, Eigen::Ref<Eigen::VectorXd> g)>;

struct UserForce {
  std::string name;
  UserForceFunction add;
};

struct ForceElements {
  std::vector<SpringDamperActuator> springs;
  std::vector<RotationalSpringDamper> rotational_springs;
  std::vector<AppliedForce> applied_forces;
  std::vector<AppliedTorque> applied_torques;
  std::vector<UserForce> user_forces;
};

}  // namespace vbi::mbd
