#include "vbi/mbd/generalized_force.hpp"

#include "rotations.hpp"

#include <fmt/format.h>

namespace vbi::mbd {
namespace {

double angle_of(const ConstVecRef& q, BodyIndex body) {
  return body == ground ? 0.0 : q[coordinate_index(body, Coordinate::Phi)];
}

struct SpringState {
  Vec2 e;            // unit vector from point j to point i
  double length;     // l
  double rate;       // dl/dt
};

// A spring's attachment point on its body: u = A(φ) s' (one rotation, shared by the position,
// the velocity and the force's moment), zero on the ground.
struct Attachment {
  Vec2 u = Vec2::Zero();
  Vec2 pos = Vec2::Zero();
  Vec2 vel = Vec2::Zero();
};

Attachment attachment(const ConstVecRef& q, const ConstVecRef* qd, BodyIndex body, const Vec2& point,
                      detail::Rotations& rotations) {
  Attachment a;
  if (body == ground) {
    a.pos = point;
    return a;
  }
  const Eigen::Index k = coordinate_index(body, Coordinate::X);
  a.u = rotations.of(body, q[k + 2]) * point;
  a.pos = Vec2(q[k], q[k + 1]) + a.u;
  if (qd != nullptr) a.vel = Vec2((*qd)[k], (*qd)[k + 1]) + (*qd)[k + 2] * perp(a.u);
  return a;
}

void add_force(BodyIndex body, const Attachment& a, const Vec2& force_N, VecRef g) {
  if (body == ground) return;
  const Eigen::Index k = coordinate_index(body, Coordinate::X);
  g[k] += force_N.x();
  g[k + 1] += force_N.y();
  g[k + 2] += cross(a.u, force_N);
}

SpringState spring_state(const SpringDamperActuator& s, const Attachment& i, const Attachment& j, bool with_rate,
                         double t) {
  const Vec2 d = i.pos - j.pos;
  const double len = d.norm();
  if (!(len > 1e-12 * (1.0 + s.free_length_m))) {
    throw ModelError(fmt::format("spring-damper '{}': length {} m at t = {} s is zero, its direction is undefined",
                                 s.name, len, t));
  }
  SpringState out{d / len, len, 0.0};
  if (with_rate) out.rate = out.e.dot(i.vel - j.vel);
  return out;
}

}  // namespace

void generalized_force(const Model& model, const ConstVecRef& q, const ConstVecRef& qd, double t,
                       const ConstVecRef& external, VecRef g) {
  check_coordinate_size(model, q, "q", "generalized_force");
  check_coordinate_size(model, qd, "qd", "generalized_force");
  check_coordinate_size(model, g, "g", "generalized_force");
  if (external.size() != 0) check_coordinate_size(model, external, "external", "generalized_force");
  g.setZero();
  for (std::size_t k = 0; k < model.bodies.size(); ++k) {
    const Eigen::Index x = coordinate_index(static_cast<BodyIndex>(k), Coordinate::X);
    g.segment<2>(x) += model.bodies[k].mass_kg * model.gravity_m_per_s2;
  }
  const auto& f = model.forces;
  detail::Rotations rotations;  // each body's A(φ) once, however many springs it carries
  for (const auto& s : f.springs) {
    const Attachment i = attachment(q, &qd, s.body_i, s.point_i_m, rotations);
    const Attachment j = attachment(q, &qd, s.body_j, s.point_j_m, rotations);
    const SpringState st = spring_state(s, i, j, true, t);
    const double tension = s.stiffness_N_per_m * (st.length - s.free_length_m) + s.damping_N_s_per_m * st.rate +
                           s.actuator_force_N;
    add_force(s.body_i, i, -tension * st.e, g);
    add_force(s.body_j, j, tension * st.e, g);
  }
  for (const auto& s : f.rotational_springs) {
    const double theta = angle_of(q, s.body_i) - angle_of(q, s.body_j);
    const double rate = angle_of(qd, s.body_i) - angle_of(qd, s.body_j);
    const double torque = -(s.stiffness_N_m_per_rad * (theta - s.free_angle_rad) + s.damping_N_m_s_per_rad * rate);
    if (s.body_i != ground) g[coordinate_index(s.body_i, Coordinate::Phi)] += torque;
    if (s.body_j != ground) g[coordinate_index(s.body_j, Coordinate::Phi)] -= torque;
  }
  for (const auto& a : f.applied_forces) add_point_force(q, a.body, a.point_m, a.force_N, g);
  for (const auto& a : f.applied_torques) g[coordinate_index(a.body, Coordinate::Phi)] += a.torque_N_m;
  for (const auto& u : f.user_forces) u.add(UserForceArgs{t, q, qd}, g);
  if (external.size() != 0) g += external;
}

Eigen::VectorXd generalized_force(const Model& model, const ConstVecRef& q, const ConstVecRef& qd, double t,
                                  const ConstVecRef& external) {
  Eigen::VectorXd g(coordinate_count(model));
  generalized_force(model, q, qd, t, external, g);
  return g;
}

double kinetic_energy(const Model& model, const ConstVecRef& qd) {
  check_coordinate_size(model, qd, "qd", "kinetic_energy");
  return 0.5 * qd.dot(mass_diagonal(model).cwiseProduct(qd));
}

double potential_energy(const Model& model, const ConstVecRef& q) {
  check_coordinate_size(model, q, "q", "potential_energy");
  double v = 0.0;
  for (std::size_t k = 0; k < model.bodies.size(); ++k) {
    const Eigen::Index x = coordinate_index(static_cast<BodyIndex>(k), Coordinate::X);
    v -= model.bodies[k].mass_kg * model.gravity_m_per_s2.dot(q.segment<2>(x));
  }
  const auto& f = model.forces;
  detail::Rotations rotations;
  for (const auto& s : f.springs) {
    const SpringState st = spring_state(s, attachment(q, nullptr, s.body_i, s.point_i_m, rotations),
                                        attachment(q, nullptr, s.body_j, s.point_j_m, rotations), false, 0.0);
    const double stretch = st.length - s.free_length_m;
    v += 0.5 * s.stiffness_N_per_m * stretch * stretch + s.actuator_force_N * st.length;
  }
  for (const auto& s : f.rotational_springs) {
    const double dtheta = angle_of(q, s.body_i) - angle_of(q, s.body_j) - s.free_angle_rad;
    v += 0.5 * s.stiffness_N_m_per_rad * dtheta * dtheta;
  }
  for (const auto& a : f.applied_forces) v -= a.force_N.dot(point_position(q, a.body, a.point_m));
  for (const auto& a : f.applied_torques) v -= a.torque_N_m * q[coordinate_index(a.body, Coordinate::Phi)];
  return v;
}

}  // namespace vbi::mbd
