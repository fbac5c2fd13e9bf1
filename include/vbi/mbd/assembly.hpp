#pragma once
// Positions and velocities on the constraint manifold (paper steps 1 and 5).
//
// Step 1, consistent initial conditions: user positions are projected onto Phi = 0 by Newton
// with the minimum-norm correction dq = -Phi_q^T (Phi_q Phi_q^T)^-1 Phi (Euclidean norm over
// metres and radians alike), velocities onto Phi_q q' = -Phi_t the same way.
// Step 5, dependent coordinates: Newton-Raphson on Phi(q_i, q_d, t) = 0 in q_d with q_i fixed,
//     Phi_qd dq_d = -Phi,   warm-started from the q_d passed in;
// dependent velocities from Phi_qd q'_d = -Phi_t - Phi_qi q'_i.

#include <stdexcept>

#include <Eigen/LU>

#include "vbi/mbd/partition.hpp"

namespace vbi::mbd {

struct NewtonOptions {
  double tolerance = 1e-10;  ///< converged when max_k |Phi_k| <= tolerance (m or rad)
  int max_iterations = 25;
  friend bool operator==(const NewtonOptions&, const NewtonOptions&) = default;
};

struct NewtonReport {
  int iterations = 0;     ///< Newton corrections applied
  double residual = 0.0;  ///< max_k |Phi_k| on exit
};

/// Newton failed or met a singular block. The message names the call, t, ||Phi||_inf, the
/// tolerance and the constraint equation with the largest residual.
class ConstraintSolveError : public std::runtime_error {
 public:
  ConstraintSolveError(const std::string& message, double t, double residual)
      : std::runtime_error(message), t_(t), residual_(residual) {}
  [[nodiscard]] double time() const { return t_; }
  [[nodiscard]] double residual() const { return residual_; }

 private:
  double t_;
  double residual_;
};

struct ProjectionReport {
  double position_correction_norm = 0.0;  ///< ||q_projected - q_given||_2
  double velocity_correction_norm = 0.0;  ///< ||q'_projected - q'_given||_2
  NewtonReport newton;
};

/// Projects state onto Phi = 0 and Phi_q q' = -Phi_t in place (step 1).
ProjectionReport project_initial_conditions(const Model& model, double t, State& state,
                                            const NewtonOptions& options);

/// The work arrays of the two solves below, kept between calls so that a run's right-hand
/// side does not allocate (sized on first use). After solve_dependent_velocities, `jacobian`
/// holds Phi_q at the q and t it was given.
struct ConstraintWorkspace {
  Eigen::MatrixXd jacobian, dependent_block;
  Eigen::VectorXd residual, rates, product, rhs, step, time_derivative;
  Eigen::FullPivLU<Eigen::MatrixXd> lu;
};

/// Solves Phi = 0 for the dependent entries of q in place (step 5). Commits q only on success.
NewtonReport solve_dependent_positions(const Model& model, const Partition& partition, double t, VecRef q,
                                       const NewtonOptions& options);
/// The same, with the caller's work arrays; q holds the last iterate when it throws. On return
/// work.jacobian and work.time_derivative hold Φ_q and Φ_t at the solution (q, t).
NewtonReport solve_dependent_positions(const Model& model, const Partition& partition, double t, VecRef q,
                                       const NewtonOptions& options, ConstraintWorkspace& work);

/// Overwrites the dependent entries of qd from the velocity equation, at a q with Phi(q) = 0.
void solve_dependent_velocities(const Model& model, const Partition& partition, double t,
                                const ConstVecRef& q, VecRef qd);
/// `terms_current`: work.jacobian and work.time_derivative already hold Φ_q and Φ_t at (q, t)
/// (solve_dependent_positions just left them there).
void solve_dependent_velocities(const Model& model, const Partition& partition, double t,
                                const ConstVecRef& q, VecRef qd, ConstraintWorkspace& work,
                                bool terms_current = false);

}  // namespace vbi::mbd
