#include "vbi/mbd/partitioned_dynamics.hpp"

#include <algorithm>
#include <limits>

#include <fmt/format.h>

#include "vbi/mbd/dynamics.hpp"
#include "vbi/mbd/generalized_force.hpp"
#include "vbi/mbd/kinematics.hpp"
#include "lu_solve.hpp"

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
  augmented_.configuration_kept = false;
}

NewtonReport PartitionedDynamics::solve_configuration(double t, const ConstVecRef& qi, const ConstVecRef& qdi) {
  const Eigen::Index ni = independent_count();
  if (qi.size() != ni || qdi.size() != ni) {
    throw ModelError(fmt::format("PartitionedDynamics::solve_configuration: q_i has {} and q_i' {} entries, the "
                                 "partition has {} independent coordinates",
                                 qi.size(), qdi.size(), ni));
  }
  // The same (t, q_i) as the last solve: its dependent coordinates stand (Newton from the warm
  // start would return them; a Jacobian's rate columns ask for them again and again).
  bool same = has_last_ && t == t_last_;
  for (Eigen::Index j = 0; same && j < ni; ++j) same = state_.q[partition_.independent[static_cast<std::size_t>(j)]] == qi[j];
  if (same) {
    scatter(qdi, partition_.independent, state_.qd);
    augmented_.valid = false;
    if (!jacobian_current_) {
      solve_dependent_velocities(model_, partition_, t, state_.q, state_.qd, work_, /*terms_current=*/false);
      jacobian_current_ = true;
    } else {
      solve_dependent_velocities(model_, partition_, t, state_.q, state_.qd, work_, /*terms_current=*/true);
    }
    return {0, 0.0};
  }
  Eigen::VectorXd& q = q_work_;
  const State& start = anchored_ ? anchor_ : state_;
  const double t_start = anchored_ ? anchor_t_ : t_last_;
  q = start.q;  // dependent entries: the warm start
  if (extrapolate_ && (anchored_ || has_last_) && t != t_start) {
    for (const Eigen::Index k : partition_.dependent) q[k] += start.qd[k] * (t - t_start);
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
  solve_dependent_velocities(model_, partition_, t, state_.q, state_.qd, work_, /*terms_current=*/true);
  jacobian_current_ = true;
  return report;
}

void PartitionedDynamics::anchor_warm_start() {
  anchor_ = state_;
  anchor_t_ = t_last_;
  anchored_ = true;
}

double PartitionedDynamics::dependent_pivot_ratio(double t) const {
  if (!jacobian_current_ || t != t_last_) return std::numeric_limits<double>::quiet_NaN();
  if (constraint_count(model_) == 0) return 1.0;
  return pivot_ratio(work_.lu);
}

// B = [I; −D], D = Φ_d⁻¹ Φ_i, c = [0; Φ_d⁻¹ γ]; the reduced mass matrix Bᵀ N B = N_i + Dᵀ N_d D.
// False when it is not positive definite (the augmented LU then takes over).
bool PartitionedDynamics::factor_reduced(double t) {
  Augmented& a = augmented_;
  const auto& ind = partition_.independent;
  const auto& dep = partition_.dependent;
  const auto ni = static_cast<Eigen::Index>(ind.size());
  const auto m = static_cast<Eigen::Index>(dep.size());
  const bool current = jacobian_current_ && t == t_last_;
  if (a.configuration_kept && a.kept_t == t && a.kept_from_velocity_factor == current && a.kept_q == state_.q) {
    if (!a.kept_reduced) return false;
    a.c_d = a.gamma;  // c depends on the velocities: Φ_d⁻¹ γ anew, with the same factor of Φ_d
    if (current) {
      detail::lu_solve_in_place(work_.lu, a.c_d, a.work_vector);
    } else {
      a.c_d = a.phi_d.solve(a.gamma);
    }
    return true;
  }
  a.configuration_kept = false;
  const Eigen::MatrixXd& phi_q = current ? work_.jacobian : a.phi_q;
  a.phi_i.resize(m, ni);
  for (Eigen::Index j = 0; j < ni; ++j) a.phi_i.col(j) = phi_q.col(ind[static_cast<std::size_t>(j)]);
  if (current) {
    // the velocity solve's factor of Φ_d at this (q, t)
    a.D = a.phi_i;
    detail::lu_solve_columns_in_place(work_.lu, a.D, a.work_matrix);
    a.c_d = a.gamma;
    detail::lu_solve_in_place(work_.lu, a.c_d, a.work_vector);
  } else {
    Eigen::MatrixXd phi_d(m, m);
    for (Eigen::Index j = 0; j < m; ++j) phi_d.col(j) = phi_q.col(dep[static_cast<std::size_t>(j)]);
    a.phi_d.compute(phi_d);
    if (!a.phi_d.isInvertible()) return false;
    a.D = a.phi_d.solve(a.phi_i);
    a.c_d = a.phi_d.solve(a.gamma);
  }
  a.weighted_D = a.D;  // N_d D
  for (Eigen::Index k = 0; k < m; ++k) a.weighted_D.row(k) *= a.mass[dep[static_cast<std::size_t>(k)]];
  // (lazyProduct: coefficient by coefficient; the blocked product packs its operands, which for a
  // 15 × 6 by 6 × 15 product costs more than the arithmetic)
  // Only the lower triangle: the Cholesky factorisation reads no other.
  if (a.reduced_mass.rows() != ni) a.reduced_mass.setZero(ni, ni);  // (its upper triangle is never read)
  a.reduced_mass.triangularView<Eigen::Lower>() = a.D.transpose().lazyProduct(a.weighted_D);
  for (Eigen::Index j = 0; j < ni; ++j) a.reduced_mass(j, j) += a.mass[ind[static_cast<std::size_t>(j)]];
  a.llt.compute(a.reduced_mass);
  a.kept_reduced = a.llt.info() == Eigen::Success;
  a.kept_q = state_.q;
  a.kept_t = t;
  a.kept_from_velocity_factor = current;
  a.configuration_kept = true;
  return a.kept_reduced;
}

void PartitionedDynamics::solve_accelerations(double t, const ConstVecRef& external, VecRef qddi) {
  const Eigen::Index n = coordinate_count(model_);
  const Eigen::Index m = constraint_count(model_);
  Augmented& a = augmented_;
  const auto& ind = partition_.independent;
  const auto& dep = partition_.dependent;
  if (a.mass.size() != n) a.mass = mass_diagonal(model_);
  // Phi_q and Phi_d's factor of the velocity solve, when it was at this configuration and time.
  const bool current = jacobian_current_ && t == t_last_;
  if (!a.valid || a.t != t) {
    a.reduced = false;
    if (m > 0) {
      if (!current) {
        a.phi_q.resize(m, n);
        constraint_jacobian(model_, state_.q, t, a.phi_q);
      }
      a.gamma.resize(m);
      acceleration_rhs(model_, state_.q, state_.qd, t, a.gamma);
      a.reduced = factor_reduced(t);  // the partition has m dependent coordinates (validate)
    } else {
      a.reduced = true;  // N q'' = Q
    }
    if (!a.reduced) {
      const Eigen::MatrixXd& phi_q = current ? work_.jacobian : a.phi_q;
      a.kkt.setZero(n + m, n + m);
      a.rhs.resize(n + m);
      a.kkt.topLeftCorner(n, n).diagonal() = a.mass;
      a.kkt.bottomLeftCorner(m, n) = phi_q;
      a.kkt.topRightCorner(n, m) = phi_q.transpose();
      a.rhs.tail(m) = a.gamma;
      a.lu.compute(a.kkt);
    }
    a.valid = true;
    a.t = t;
  }
  if (!a.reduced) {
    generalized_force(model_, state_.q, state_.qd, t, external, a.rhs.head(n));
    a.x = a.lu.solve(a.rhs);
    if (!a.x.allFinite()) {
      throw ModelError(fmt::format("solve_accelerations: augmented matrix [N Phi_q^T; Phi_q 0] is singular at "
                                   "t = {:.9g} s (redundant constraints?)",
                                   t));
    }
    qdd_ = a.x.head(n);
    lambda_ = a.x.tail(m);
    gather(qdd_, ind, qddi);
    return;
  }
  a.force.resize(n);
  generalized_force(model_, state_.q, state_.qd, t, external, a.force);
  if (m == 0) {
    qdd_ = a.force.cwiseQuotient(a.mass);
    gather(qdd_, ind, qddi);
    return;
  }
  // Bᵀ (Q − N c) = Q_i − Dᵀ (Q_d − N_d c_d).
  const auto ni = static_cast<Eigen::Index>(ind.size());
  a.residual_d.resize(m);
  for (Eigen::Index k = 0; k < m; ++k) {
    const Eigen::Index d = dep[static_cast<std::size_t>(k)];
    a.residual_d[k] = a.force[d] - a.mass[d] * a.c_d[k];
  }
  a.reduced_rhs.resize(ni);
  for (Eigen::Index j = 0; j < ni; ++j) a.reduced_rhs[j] = a.force[ind[static_cast<std::size_t>(j)]];
  a.reduced_rhs.noalias() -= a.D.transpose() * a.residual_d;
  a.llt.solveInPlace(a.reduced_rhs);
  if (!a.reduced_rhs.allFinite()) {
    throw ModelError(fmt::format("solve_accelerations: the reduced mass matrix is singular at t = {:.9g} s", t));
  }
  // q''_i, then q''_d = c_d − D q''_i, and Φ_dᵀ λ = (Q − N q'')_d.
  qdd_.resize(n);
  scatter(a.reduced_rhs, ind, qdd_);
  a.x.noalias() = a.c_d - a.D * a.reduced_rhs;
  scatter(a.x, dep, qdd_);
  for (Eigen::Index k = 0; k < m; ++k) {
    const Eigen::Index d = dep[static_cast<std::size_t>(k)];
    a.residual_d[k] = a.force[d] - a.mass[d] * qdd_[d];
  }
  if (current) {
    lambda_ = a.residual_d;
    detail::lu_transpose_solve_in_place(work_.lu, lambda_, a.work_vector);
  } else {
    lambda_ = a.phi_d.transpose().solve(a.residual_d);
  }
  qddi = a.reduced_rhs;
}

void PartitionedDynamics::force_response(const ConstVecRef& force, Eigen::VectorXd& qdd_change,
                                         Eigen::VectorXd& lambda_change) {
  const Eigen::Index n = coordinate_count(model_);
  const Eigen::Index m = constraint_count(model_);
  Augmented& a = augmented_;
  if (!a.valid || force.size() != n) {
    throw ModelError(fmt::format("PartitionedDynamics::force_response: needs solve_accelerations at this "
                                 "configuration and {} generalized forces (got {})",
                                 n, force.size()));
  }
  const auto& ind = partition_.independent;
  const auto& dep = partition_.dependent;
  if (!a.reduced) {
    a.rhs.head(n) = force;
    a.rhs.tail(m).setZero();
    a.x = a.lu.solve(a.rhs);
    qdd_change = a.x.head(n);
    lambda_change = a.x.tail(m);
    a.rhs.tail(m) = a.gamma;  // (the next solve with other forces reads it)
    return;
  }
  if (m == 0) {
    qdd_change = force.cwiseQuotient(a.mass);
    lambda_change.resize(0);
    return;
  }
  // As solve_accelerations without c (it does not depend on the loads): Bᵀ F, then Φ_dᵀ Δλ = (F − N Δq'')_d.
  const auto ni = static_cast<Eigen::Index>(ind.size());
  a.residual_d.resize(m);
  for (Eigen::Index k = 0; k < m; ++k) a.residual_d[k] = force[dep[static_cast<std::size_t>(k)]];
  a.reduced_rhs.resize(ni);
  for (Eigen::Index j = 0; j < ni; ++j) a.reduced_rhs[j] = force[ind[static_cast<std::size_t>(j)]];
  a.reduced_rhs.noalias() -= a.D.transpose() * a.residual_d;
  a.llt.solveInPlace(a.reduced_rhs);
  qdd_change.resize(n);
  scatter(a.reduced_rhs, ind, qdd_change);
  a.x.noalias() = -(a.D * a.reduced_rhs);
  scatter(a.x, dep, qdd_change);
  for (Eigen::Index k = 0; k < m; ++k) {
    const Eigen::Index d = dep[static_cast<std::size_t>(k)];
    a.residual_d[k] = force[d] - a.mass[d] * qdd_change[d];
  }
  if (jacobian_current_ && a.t == t_last_) {
    lambda_change = a.residual_d;
    detail::lu_transpose_solve_in_place(work_.lu, lambda_change, a.work_vector);
  } else {
    lambda_change = a.phi_d.transpose().solve(a.residual_d);
  }
}

void PartitionedDynamics::set_accelerations(const ConstVecRef& qdd, const ConstVecRef& lambda, VecRef qddi) {
  qdd_ = qdd;
  lambda_ = lambda;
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
