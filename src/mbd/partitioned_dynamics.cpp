#include "vbi/mbd/partitioned_dynamics.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "vbi/mbd/dynamics.hpp"
#include "vbi/mbd/generalized_force.hpp"
#include "vbi/mbd/kinematics.hpp"

namespace vbi::mbd {


PartitionedDynamics::PartitionedDynamics(const Model& model, Partition partition, const State& reference,
                                         const NewtonOptions& newton)
    : model_(model), partition_(std::move(partition)), newton_(newton), state_(reference) {
  validate(model_, partition_);
  check_coordinate_size(model_, state_.q, "reference.q", "PartitionedDynamics");
  check_coordinate_size(model_, state_.qd, "reference.qd", "PartitionedDynamics");
  qdd_ = Eigen::VectorXd::Zero(coordinate_count(model_));
  lambda_ = Eigen::VectorXd::Zero(constraint_count(model_));
}

void PartitionedDynamics::set_partition(Partition partition) {
  validate(model_, partition);
  partition_ = std::move(partition);
}

NewtonReport PartitionedDynamics::solve_configuration(double t, const ConstVecRef& qi, const ConstVecRef& qdi) {
  const Eigen::Index ni = independent_count();
  if (qi.size() != ni || qdi.size() != ni) {
    throw ModelError(fmt::format("PartitionedDynamics::solve_configuration: q_i has {} and q_i' {} entries, the "
                                 "partition has {} independent coordinates",
                                 qi.size(), qdi.size(), ni));
  }
  Eigen::VectorXd& q = q_work_;
  q = state_.q;  // dependent entries: the warm start
  if (extrapolate_ && has_last_ && t != t_last_) {
    for (const Eigen::Index k : partition_.dependent) q[k] += state_.qd[k] * (t - t_last_);
  }
  scatter(qi, partition_.independent, q);
  augmented_.valid = false;
  jacobian_current_ = false;  // work_.jacobian no longer matches state_.q
  const NewtonReport report = solve_dependent_positions(model_, partition_, t, q, newton_, work_);
  max_newton_iterations_ = std::max(max_newton_iterations_, report.iterations);
  state_.q.swap(q);
  t_last_ = t;
  scatter(qdi, partition_.independent, state_.qd);
  has_last_ = true;
  solve_dependent_velocities(model_, partition_, t, state_.q, state_.qd, work_);
  jacobian_current_ = true;
  return report;
}

void PartitionedDynamics::solve_accelerations(double t, const ConstVecRef& external, VecRef qddi) {
  // The same equations as mbd::solve_accelerations, with the factorization kept.
  const Eigen::Index n = coordinate_count(model_);
  const Eigen::Index m = constraint_count(model_);
  Augmented& a = augmented_;
  if (!a.valid || a.t != t) {
    a.kkt.setZero(n + m, n + m);
    a.rhs.resize(n + m);
    a.kkt.topLeftCorner(n, n).diagonal() = mass_diagonal(model_);
    if (m > 0) {
      // Phi_q of the velocity solve when it was at this configuration and time.
      const bool current = jacobian_current_ && t == t_last_;
      if (!current) {
        a.phi_q.resize(m, n);
        constraint_jacobian(model_, state_.q, t, a.phi_q);
      }
      const Eigen::MatrixXd& phi_q = current ? work_.jacobian : a.phi_q;
      a.kkt.bottomLeftCorner(m, n) = phi_q;
      a.kkt.topRightCorner(n, m) = phi_q.transpose();
      acceleration_rhs(model_, state_.q, state_.qd, t, a.rhs.tail(m));
    }
    a.lu.compute(a.kkt);
    a.valid = true;
    a.t = t;
  }
  generalized_force(model_, state_.q, state_.qd, t, external, a.rhs.head(n));
  a.x = a.lu.solve(a.rhs);
  if (!a.x.allFinite()) {
    throw ModelError(fmt::format("solve_accelerations: augmented matrix [N Phi_q^T; Phi_q 0] is singular at "
                                 "t = {:.9g} s (redundant constraints?)",
                                 t));
  }
  qdd_ = a.x.head(n);
  lambda_ = a.x.tail(m);
  gather(qdd_, partition_.independent, qddi);
}

void PartitionedDynamics::evaluate(double t, const ConstVecRef& qi, const ConstVecRef& qdi,
                                   const ConstVecRef& external, VecRef qddi) {
  solve_configuration(t, qi, qdi);
  solve_accelerations(t, external, qddi);
}

void IndependentCoordinateOde::rhs(double t, const vbi::ConstVectorRef& y, vbi::VectorRef ydot) {
  const Eigen::Index ni = dynamics_.independent_count();
  dynamics_.evaluate(t, y.head(ni), y.tail(ni), Eigen::VectorXd(), ydot.tail(ni));
  ydot.head(ni) = y.tail(ni);
}

Eigen::VectorXd IndependentCoordinateOde::pack(const State& state) const {
  const Eigen::Index ni = dynamics_.independent_count();
  Eigen::VectorXd y(2 * ni);
  y.head(ni) = gather(state.q, dynamics_.partition().independent);
  y.tail(ni) = gather(state.qd, dynamics_.partition().independent);
  return y;
}

}  // namespace vbi::mbd
