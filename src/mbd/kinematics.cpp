// Phi, Phi_q, Phi_t and gamma of every constraint type, derived in constraints.hpp's notation.
// For a body point P: r_P = r + u, u = A(phi) s', r_P' = r' + phi' perp(u),
// r_P'' = r'' + phi'' perp(u) - phi'^2 u, so the velocity-independent part of r_P'' gives the
// Jacobian and the rest goes to gamma with the opposite sign.

#include "vbi/mbd/kinematics.hpp"

#include <array>
#include <cmath>

#include <fmt/format.h>

#include "rotations.hpp"

namespace vbi::mbd {
namespace {

struct PointKin {
  BodyIndex body = ground;
  Vec2 pos = Vec2::Zero();
  Vec2 u = Vec2::Zero();  // A s' (zero on the ground)
  Vec2 vel = Vec2::Zero();
  double phi = 0.0;
  double phid = 0.0;
  Eigen::Matrix2d rotation = Eigen::Matrix2d::Identity();  // A(phi)
};

using detail::Rotations;

// What to evaluate; null pointers are skipped. qd is needed only for gamma.
struct Sink {
  const ConstVecRef& q;
  const ConstVecRef* qd;
  double t;
  VecRef* phi;
  MatRef* jac;
  VecRef* phi_t;
  VecRef* gamma;
  Rotations* rotations = nullptr;  // set by evaluate_all
};

PointKin point_kin(const Sink& s, BodyIndex body, const Vec2& point) {
  PointKin p;
  p.body = body;
  if (body == ground) {
    p.pos = point;
    return p;
  }
  const Eigen::Index k = coordinate_index(body, Coordinate::X);
  p.phi = s.q[k + 2];
  p.rotation = s.rotations != nullptr ? s.rotations->of(body, p.phi) : rotation(p.phi);
  p.u = p.rotation * point;
  p.pos = Vec2(s.q[k], s.q[k + 1]) + p.u;
  if (s.qd != nullptr) {
    const ConstVecRef& qd = *s.qd;
    p.phid = qd[k + 2];
    p.vel = Vec2(qd[k], qd[k + 1]) + p.phid * perp(p.u);
  }
  return p;
}

// jac(row, :) += sign * a^T dr_P/dq.
void add_point_row(MatRef& jac, Eigen::Index row, const PointKin& p, const Vec2& a, double sign) {
  if (p.body == ground) return;
  const Eigen::Index k = coordinate_index(p.body, Coordinate::X);
  jac(row, k) += sign * a.x();
  jac(row, k + 1) += sign * a.y();
  jac(row, k + 2) += sign * a.dot(perp(p.u));
}

void add_angle(MatRef& jac, Eigen::Index row, BodyIndex body, double sign) {
  if (body != ground) jac(row, coordinate_index(body, Coordinate::Phi)) += sign;
}

void evaluate(const RevoluteJoint& c, const Sink& s, Eigen::Index row) {
  const PointKin pi = point_kin(s, c.body_i, c.point_i_m);
  const PointKin pj = point_kin(s, c.body_j, c.point_j_m);
  if (s.phi) s.phi->segment<2>(row) = pi.pos - pj.pos;
  if (s.jac) {
    for (Eigen::Index k = 0; k < 2; ++k) {
      const Vec2 a = Vec2::Unit(k);
      add_point_row(*s.jac, row + k, pi, a, 1.0);
      add_point_row(*s.jac, row + k, pj, a, -1.0);
    }
  }
  if (s.phi_t) s.phi_t->segment<2>(row).setZero();
  if (s.gamma) s.gamma->segment<2>(row) = pi.phid * pi.phid * pi.u - pj.phid * pj.phid * pj.u;
}

void evaluate(const TranslationalJoint& c, const Sink& s, Eigen::Index row) {
  const PointKin pi = point_kin(s, c.body_i, c.point_i_m);
  const PointKin pj = point_kin(s, c.body_j, c.point_j_m);
  const Vec2 e = pj.rotation * c.axis_j;  // line direction (global)
  const Vec2 n = perp(e);                      // line normal
  const Vec2 d = pi.pos - pj.pos;
  if (s.phi) {
    (*s.phi)[row] = pi.phi - pj.phi - c.relative_angle_rad;
    (*s.phi)[row + 1] = n.dot(d);
  }
  if (s.jac) {
    add_angle(*s.jac, row, c.body_i, 1.0);
    add_angle(*s.jac, row, c.body_j, -1.0);
    add_point_row(*s.jac, row + 1, pi, n, 1.0);
    add_point_row(*s.jac, row + 1, pj, n, -1.0);
    if (c.body_j != ground) (*s.jac)(row + 1, coordinate_index(c.body_j, Coordinate::Phi)) -= e.dot(d);
  }
  if (s.phi_t) s.phi_t->segment<2>(row).setZero();
  if (s.gamma) {
    const Vec2 dd = pi.vel - pj.vel;
    const double wj = pj.phid;
    (*s.gamma)[row] = 0.0;
    (*s.gamma)[row + 1] =
        wj * wj * n.dot(d) + 2.0 * wj * e.dot(dd) + n.dot(pi.phid * pi.phid * pi.u - wj * wj * pj.u);
  }
}

void evaluate(const DistanceConstraint& c, const Sink& s, Eigen::Index row) {
  const PointKin pi = point_kin(s, c.body_i, c.point_i_m);
  const PointKin pj = point_kin(s, c.body_j, c.point_j_m);
  const double len = c.distance_m;
  const Vec2 d = pi.pos - pj.pos;
  if (s.phi) (*s.phi)[row] = (d.dot(d) - len * len) / (2.0 * len);
  if (s.jac) {
    add_point_row(*s.jac, row, pi, d / len, 1.0);
    add_point_row(*s.jac, row, pj, d / len, -1.0);
  }
  if (s.phi_t) (*s.phi_t)[row] = 0.0;
  if (s.gamma) {
    const Vec2 dd = pi.vel - pj.vel;
    (*s.gamma)[row] = (-dd.dot(dd) + d.dot(pi.phid * pi.phid * pi.u - pj.phid * pj.phid * pj.u)) / len;
  }
}

void evaluate(const AbsoluteConstraint& c, const Sink& s, Eigen::Index row) {
  const Eigen::Index k = coordinate_index(c.body, c.coordinate);
  if (s.phi) (*s.phi)[row] = s.q[k] - c.profile.value(s.t);
  if (s.jac) (*s.jac)(row, k) += 1.0;
  if (s.phi_t) (*s.phi_t)[row] = -c.profile.rate(s.t);
  if (s.gamma) (*s.gamma)[row] = c.profile.acceleration(s.t);
}

void evaluate(const DrivingConstraint& c, const Sink& s, Eigen::Index row) {
  const PointKin p = point_kin(s, c.body, c.point_m);
  if (s.phi) (*s.phi)[row] = c.direction.dot(p.pos) - c.profile.value(s.t);
  if (s.jac) add_point_row(*s.jac, row, p, c.direction, 1.0);
  if (s.phi_t) (*s.phi_t)[row] = -c.profile.rate(s.t);
  if (s.gamma) (*s.gamma)[row] = c.profile.acceleration(s.t) + p.phid * p.phid * c.direction.dot(p.u);
}

void evaluate(const RelativeAngleConstraint& c, const Sink& s, Eigen::Index row) {
  const auto angle = [&](BodyIndex b) { return b == ground ? 0.0 : s.q[coordinate_index(b, Coordinate::Phi)]; };
  if (s.phi) (*s.phi)[row] = angle(c.body_i) - angle(c.body_j) - c.angle_rad;
  if (s.jac) {
    add_angle(*s.jac, row, c.body_i, 1.0);
    add_angle(*s.jac, row, c.body_j, -1.0);
  }
  if (s.phi_t) (*s.phi_t)[row] = 0.0;
  if (s.gamma) (*s.gamma)[row] = 0.0;  // linear in q: no velocity terms
}

void evaluate_all(const Model& model, Sink s) {
  Rotations rotations;
  s.rotations = &rotations;
  Eigen::Index row = 0;
  for (const auto& c : model.constraints) {
    std::visit([&](const auto& e) { evaluate(e, s, row); }, c);
    row += equation_count(c);
  }
}

// m: the model's constraint_count (counted once by the caller: it visits every constraint).
void check_rows(Eigen::Index m, Eigen::Index rows, const char* what, const char* where) {
  if (rows != m) {
    throw ModelError(fmt::format("{}: {} has {} rows, the model has {} constraint equations", where, what, rows, m));
  }
}

void check_jacobian_shape(const Model& model, Eigen::Index m, const MatRef& phi_q, const char* where) {
  check_rows(m, phi_q.rows(), "phi_q", where);
  if (phi_q.cols() != coordinate_count(model)) {
    throw ModelError(fmt::format("{}: phi_q has {} columns, the model has {} coordinates", where, phi_q.cols(),
                                 coordinate_count(model)));
  }
}

}  // namespace

void check_coordinate_size(const Model& model, const ConstVecRef& v, const char* what, const char* where) {
  if (v.size() != coordinate_count(model)) {
    throw ModelError(fmt::format("{}: {} has {} entries, the model has {} coordinates", where, what, v.size(),
                                 coordinate_count(model)));
  }
}

void constraint_residual(const Model& model, const ConstVecRef& q, double t, VecRef phi) {
  check_coordinate_size(model, q, "q", "constraint_residual");
  check_rows(constraint_count(model), phi.size(), "phi", "constraint_residual");
  evaluate_all(model, Sink{q, nullptr, t, &phi, nullptr, nullptr, nullptr});
}

void constraint_jacobian(const Model& model, const ConstVecRef& q, double t, MatRef phi_q) {
  check_coordinate_size(model, q, "q", "constraint_jacobian");
  check_jacobian_shape(model, constraint_count(model), phi_q, "constraint_jacobian");
  phi_q.setZero();
  evaluate_all(model, Sink{q, nullptr, t, nullptr, &phi_q, nullptr, nullptr});
}

void constraint_time_derivative(const Model& model, const ConstVecRef& q, double t, VecRef phi_t) {
  check_coordinate_size(model, q, "q", "constraint_time_derivative");
  check_rows(constraint_count(model), phi_t.size(), "phi_t", "constraint_time_derivative");
  evaluate_all(model, Sink{q, nullptr, t, nullptr, nullptr, &phi_t, nullptr});
}

void constraint_terms(const Model& model, const ConstVecRef& q, double t, VecRef phi, MatRef phi_q, VecRef phi_t) {
  check_coordinate_size(model, q, "q", "constraint_terms");
  const Eigen::Index m = constraint_count(model);
  check_rows(m, phi.size(), "phi", "constraint_terms");
  check_jacobian_shape(model, m, phi_q, "constraint_terms");
  check_rows(m, phi_t.size(), "phi_t", "constraint_terms");
  phi_q.setZero();
  evaluate_all(model, Sink{q, nullptr, t, &phi, &phi_q, &phi_t, nullptr});
}

void acceleration_rhs(const Model& model, const ConstVecRef& q, const ConstVecRef& qd, double t, VecRef gamma) {
  check_coordinate_size(model, q, "q", "acceleration_rhs");
  check_coordinate_size(model, qd, "qd", "acceleration_rhs");
  check_rows(constraint_count(model), gamma.size(), "gamma", "acceleration_rhs");
  evaluate_all(model, Sink{q, &qd, t, nullptr, nullptr, nullptr, &gamma});
}

Eigen::VectorXd constraint_residual(const Model& model, const ConstVecRef& q, double t) {
  Eigen::VectorXd phi(constraint_count(model));
  constraint_residual(model, q, t, phi);
  return phi;
}

Eigen::MatrixXd constraint_jacobian(const Model& model, const ConstVecRef& q, double t) {
  Eigen::MatrixXd phi_q(constraint_count(model), coordinate_count(model));
  constraint_jacobian(model, q, t, phi_q);
  return phi_q;
}

Eigen::VectorXd constraint_time_derivative(const Model& model, const ConstVecRef& q, double t) {
  Eigen::VectorXd phi_t(constraint_count(model));
  constraint_time_derivative(model, q, t, phi_t);
  return phi_t;
}

Eigen::VectorXd acceleration_rhs(const Model& model, const ConstVecRef& q, const ConstVecRef& qd, double t) {
  Eigen::VectorXd gamma(constraint_count(model));
  acceleration_rhs(model, q, qd, t, gamma);
  return gamma;
}

double position_residual(const Model& model, const ConstVecRef& q, double t) {
  if (constraint_count(model) == 0) return 0.0;
  return constraint_residual(model, q, t).lpNorm<Eigen::Infinity>();
}

double velocity_residual(const Model& model, const ConstVecRef& q, const ConstVecRef& qd, double t) {
  if (constraint_count(model) == 0) return 0.0;
  check_coordinate_size(model, qd, "qd", "velocity_residual");
  return (constraint_jacobian(model, q, t) * qd + constraint_time_derivative(model, q, t))
      .lpNorm<Eigen::Infinity>();
}

}  // namespace vbi::mbd
