#include "vbi/mbd/assembly.hpp"

#include <Eigen/LU>
#include <Eigen/QR>

#include <cmath>

#include <fmt/format.h>

#include "lu_solve.hpp"

namespace vbi::mbd {
namespace {

double inf_norm(const Eigen::VectorXd& v) { return v.size() == 0 ? 0.0 : v.lpNorm<Eigen::Infinity>(); }

[[noreturn]] void fail_to_converge(const Model& model, const char* call, double t, const Eigen::VectorXd& phi,
                                   int iterations, const NewtonOptions& options) {
  Eigen::Index worst = 0;
  const double residual = phi.cwiseAbs().maxCoeff(&worst);
  throw ConstraintSolveError(
      fmt::format("{}: Newton on Phi = 0 did not converge in {} iterations at t = {:.9g} s: ||Phi||_inf = {:.3e} "
                  "(tolerance {:.1e}), largest in {} = {:.3e}",
                  call, iterations, t, residual, options.tolerance, constraint_row_name(model, worst), phi[worst]),
      t, residual);
}

void columns(const Eigen::MatrixXd& a, const std::vector<Eigen::Index>& cols, Eigen::MatrixXd& out) {
  out.resize(a.rows(), static_cast<Eigen::Index>(cols.size()));
  for (std::size_t k = 0; k < cols.size(); ++k) out.col(static_cast<Eigen::Index>(k)) = a.col(cols[k]);
}

void check_options(const NewtonOptions& options, const char* where) {
  if (!(options.tolerance > 0.0) || options.max_iterations < 1) {
    throw ModelError(fmt::format("{}: Newton tolerance = {} must be > 0 and max_iterations = {} >= 1", where,
                                 options.tolerance, options.max_iterations));
  }
}

}  // namespace

ProjectionReport project_initial_conditions(const Model& model, double t, State& state,
                                            const NewtonOptions& options) {
  check_coordinate_size(model, state.q, "state.q", "project_initial_conditions");
  check_coordinate_size(model, state.qd, "state.qd", "project_initial_conditions");
  check_options(options, "project_initial_conditions");
  ProjectionReport report;
  const Eigen::Index m = constraint_count(model);
  if (m == 0) return report;
  Eigen::VectorXd q = state.q;
  Eigen::VectorXd phi = constraint_residual(model, q, t);
  int iterations = 0;
  while (!(inf_norm(phi) <= options.tolerance)) {
    if (iterations == options.max_iterations || !phi.allFinite()) {
      fail_to_converge(model, "project_initial_conditions", t, phi, iterations, options);
    }
    // Minimum-norm solution of Phi_q dq = -Phi (also for rank-deficient Phi_q).
    const Eigen::MatrixXd jac = constraint_jacobian(model, q, t);
    q += jac.completeOrthogonalDecomposition().solve(-phi);
    constraint_residual(model, q, t, phi);
    ++iterations;
  }
  const Eigen::MatrixXd jac = constraint_jacobian(model, q, t);
  const Eigen::VectorXd violation = jac * state.qd + constraint_time_derivative(model, q, t);
  const Eigen::VectorXd dqd = jac.completeOrthogonalDecomposition().solve(-violation);
  report.position_correction_norm = (q - state.q).norm();
  report.velocity_correction_norm = dqd.norm();
  report.newton = NewtonReport{iterations, inf_norm(phi)};
  state.q = q;
  state.qd += dqd;
  return report;
}

NewtonReport solve_dependent_positions(const Model& model, const Partition& partition, double t, VecRef q,
                                       const NewtonOptions& options) {
  ConstraintWorkspace work;
  Eigen::VectorXd iterate = q;
  const NewtonReport report = solve_dependent_positions(model, partition, t, iterate, options, work);
  q = iterate;
  return report;
}

NewtonReport solve_dependent_positions(const Model& model, const Partition& partition, double t, VecRef q,
                                       const NewtonOptions& options, ConstraintWorkspace& work) {
  check_coordinate_size(model, q, "q", "solve_dependent_positions");
  const Eigen::Index m = constraint_count(model);
  if (m == 0) return {};
  work.residual.resize(m);
  work.jacobian.resize(m, coordinate_count(model));
  work.time_derivative.resize(m);
  // Φ, Φ_q (this iterate's step) and Φ_t in one pass: at the solution the last two are the
  // velocity equation's.
  constraint_terms(model, q, t, work.residual, work.jacobian, work.time_derivative);
  int iterations = 0;
  while (!(inf_norm(work.residual) <= options.tolerance)) {
    if (iterations == options.max_iterations || !work.residual.allFinite()) {
      fail_to_converge(model, "solve_dependent_positions", t, work.residual, iterations, options);
    }
    columns(work.jacobian, partition.dependent, work.dependent_block);
    work.lu.compute(work.dependent_block);
    if (!work.lu.isInvertible()) {
      throw ConstraintSolveError(
          fmt::format("solve_dependent_positions: dependent block Phi_qd is singular at t = {:.9g} s "
                      "(rank {} < {}) for partition {}",
                      t, work.lu.rank(), m, describe(model, partition)),
          t, inf_norm(work.residual));
    }
    work.step = -work.residual;
    detail::lu_solve_in_place(work.lu, work.step, work.product);
    for (std::size_t k = 0; k < partition.dependent.size(); ++k) {
      q[partition.dependent[k]] += work.step[static_cast<Eigen::Index>(k)];
    }
    constraint_terms(model, q, t, work.residual, work.jacobian, work.time_derivative);
    ++iterations;
  }
  return {iterations, inf_norm(work.residual)};
}

void solve_dependent_velocities(const Model& model, const Partition& partition, double t, const ConstVecRef& q,
                                VecRef qd) {
  ConstraintWorkspace work;
  solve_dependent_velocities(model, partition, t, q, qd, work);
}

void solve_dependent_velocities(const Model& model, const Partition& partition, double t, const ConstVecRef& q,
                                VecRef qd, ConstraintWorkspace& work, bool terms_current) {
  check_coordinate_size(model, qd, "qd", "solve_dependent_velocities");
  const Eigen::Index m = constraint_count(model);
  if (m == 0) return;
  if (!terms_current) {
    work.jacobian.resize(m, coordinate_count(model));
    constraint_jacobian(model, q, t, work.jacobian);
    work.time_derivative.resize(m);
    constraint_time_derivative(model, q, t, work.time_derivative);
  }
  work.rates = qd;  // the independent rates only
  for (Eigen::Index k : partition.dependent) work.rates[k] = 0.0;
  work.product.noalias() = work.jacobian * work.rates;
  work.rhs = -(work.time_derivative + work.product);
  columns(work.jacobian, partition.dependent, work.dependent_block);
  work.lu.compute(work.dependent_block);
  if (!work.lu.isInvertible()) {
    throw ConstraintSolveError(fmt::format("solve_dependent_velocities: dependent block Phi_qd is singular at "
                                           "t = {:.9g} s for partition {}",
                                           t, describe(model, partition)),
                               t, 0.0);
  }
  work.step = work.rhs;
  detail::lu_solve_in_place(work.lu, work.step, work.product);
  scatter(work.step, partition.dependent, qd);
}

}  // namespace vbi::mbd
