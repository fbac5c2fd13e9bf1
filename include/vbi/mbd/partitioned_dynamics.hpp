#pragma once
// The equations of motion reduced to the independent coordinates (paper steps 3-5): given
// q_i, q'_i and t, solve the dependent positions (Newton) and velocities, then the augmented
// system for q'' and lambda, and return q''_i. This is the vehicle half of the combined
// system (paper Eq. 4) as a function, so that another OdeSystem can embed it:
//
//     coupled state  y = [ v_a, v_a' | q_i, q_i' ]
//     coupled rhs:   dynamics.solve_configuration(t, q_i, q_i')     -> full q, q'
//                    contact forces from dynamics.q(), dynamics.qd() -> external (add_point_force)
//                    dynamics.solve_accelerations(t, external, q_i'') -> q'', lambda
//
// IndependentCoordinateOde is that embedding for a vehicle alone (no external forces), with
// state y = [q_i, q'_i] and y' = [q'_i, q''_i].
//
// A PartitionedDynamics is the mutable workspace of one simulation: it owns q, q', q'',
// lambda (the warm start of the next Newton solve) and the current partition. The Model must
// outlive it.

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "vbi/integrate/ode_system.hpp"
#include "vbi/mbd/assembly.hpp"

namespace vbi::mbd {

class PartitionedDynamics {
 public:
  /// `reference` is a consistent state (Phi = 0) whose dependent entries warm-start Newton.
  PartitionedDynamics(const Model& model, Partition partition, const State& reference,
                      const NewtonOptions& newton);

  [[nodiscard]] const Model& model() const { return model_; }
  [[nodiscard]] const Partition& partition() const { return partition_; }
  [[nodiscard]] Eigen::Index independent_count() const {
    return static_cast<Eigen::Index>(partition_.independent.size());
  }
  /// Switches to another partition of the same model; q, q' stay as they are.
  void set_partition(Partition partition);
  /// Start Newton from the last solution extrapolated to the new t along its velocity,
  /// q_d + q'_d (t - t_last), instead of the last solution itself: a vehicle driving at speed
  /// moves ~v h in one step, far from where the dependent coordinates last were. Off by default.
  void extrapolate_warm_start(bool on) { extrapolate_ = on; }
  /// From now on Newton starts from the configuration of the last solve (extrapolated as above),
  /// not from whatever was solved after it, until the next call. The configuration solved for
  /// (t, q_i) is then a function of (t, q_i) and this anchor only: evaluations in between (a
  /// probe, an output sample, a Jacobian column) change no later result, not even by rounding.
  /// A coupled run anchors at each accepted step.
  void anchor_warm_start();

  /// Step 5: q_i, q'_i (independent_count() each) -> full q and q'. Throws ConstraintSolveError.
  /// Newton starts from the last solution (extrapolated, see extrapolate_warm_start).
  NewtonReport solve_configuration(double t, const ConstVecRef& qi, const ConstVecRef& qdi);
  /// Step 3 at the configuration of the last solve_configuration: fills q'' and lambda and
  /// writes q''_i. `external`: extra generalized forces (3 nb entries, or size 0 for none).
  /// The equations are those of the augmented matrix [N Φ_qᵀ; Φ_q 0] (mbd::solve_accelerations,
  /// the reference), solved in the independent coordinates: with q'' = B q''_i + c,
  /// B = [I; −Φ_d⁻¹ Φ_i], c = [0; Φ_d⁻¹ γ], the reduced mass matrix Bᵀ N B (n_i × n_i, symmetric
  /// positive definite) gives q''_i from Bᵀ (Q − N c), and Φ_dᵀ λ = (Q − N q'')_d gives λ. Φ_d is
  /// the velocity solve's factor; B, c and the Cholesky factor depend on (q, q', t) only: they
  /// are made once per configuration, and further calls with other external forces (a coupled
  /// system's unit-load responses) only solve again. The augmented LU is the fallback when the
  /// reduced matrix is not positive definite (a massless independent coordinate).
  void solve_accelerations(double t, const ConstVecRef& external, VecRef qddi);
  /// What `force` (generalized, 3 nb entries) added to the external forces of the last
  /// solve_accelerations would add to q'' and λ, from that solve's factors: the accelerations are
  /// affine in the loads, so a coupled system's unit-load responses need no force evaluation.
  /// Call it only after solve_accelerations at the current configuration (throws otherwise).
  void force_response(const ConstVecRef& force, Eigen::VectorXd& qdd_change, Eigen::VectorXd& lambda_change);
  /// Sets q'' and λ to a combination of the last solve and its force_response()s (what
  /// solve_accelerations with those forces would give, to rounding) and writes q''_i.
  void set_accelerations(const ConstVecRef& qdd, const ConstVecRef& lambda, VecRef qddi);
  /// Both steps.
  void evaluate(double t, const ConstVecRef& qi, const ConstVecRef& qdi, const ConstVecRef& external,
                VecRef qddi);

  [[nodiscard]] const Eigen::VectorXd& q() const { return state_.q; }
  [[nodiscard]] const Eigen::VectorXd& qd() const { return state_.qd; }
  [[nodiscard]] const Eigen::VectorXd& qdd() const { return qdd_; }
  [[nodiscard]] const Eigen::VectorXd& lambda() const { return lambda_; }

  /// The dependent block's pivot ratio (partition.hpp's pivot_ratio) at the configuration of the
  /// last solve_configuration, from the velocity solve's factor, when that solve was at time t;
  /// NaN otherwise.
  [[nodiscard]] double dependent_pivot_ratio(double t) const;

  /// Largest Newton iteration count since the last reset (the "slow convergence" signal).
  [[nodiscard]] int max_newton_iterations() const { return max_newton_iterations_; }
  void reset_newton_monitor() { max_newton_iterations_ = 0; }

 private:
  const Model& model_;
  Partition partition_;
  NewtonOptions newton_;
  State state_;
  Eigen::VectorXd qdd_;
  Eigen::VectorXd lambda_;
  int max_newton_iterations_ = 0;
  // The factored equations of motion of the current configuration (invalid after a solve):
  // the reduced form (B, c, Cholesky of Bᵀ N B) or, when that fails, the augmented matrix.
  struct Augmented {
    bool valid = false;
    bool reduced = false;
    double t = 0.0;
    Eigen::VectorXd mass;  // N's diagonal
    Eigen::MatrixXd kkt, phi_q;
    Eigen::PartialPivLU<Eigen::MatrixXd> lu;
    Eigen::VectorXd rhs, x;
    Eigen::MatrixXd phi_i, D, weighted_D, reduced_mass;  // Φ_i, Φ_d⁻¹ Φ_i, N_d D, Bᵀ N B
    Eigen::FullPivLU<Eigen::MatrixXd> phi_d;  // when the velocity solve's factor is stale
    Eigen::LLT<Eigen::MatrixXd> llt;
    Eigen::VectorXd gamma, c_d, force, reduced_rhs, residual_d;
    // The configuration (q, t) that D, N_d D and the Cholesky factor were taken at, which of the
    // two factors of Φ_d gave D, and whether the factorisation succeeded: they depend on q and t
    // only, so a solve at the same configuration with other velocities (a difference quotient in
    // a rate) keeps them.
    bool configuration_kept = false;
    bool kept_from_velocity_factor = false;
    bool kept_reduced = false;
    double kept_t = 0.0;
    Eigen::VectorXd kept_q;
    Eigen::MatrixXd work_matrix;  // the in-place solves' work arrays
    Eigen::VectorXd work_vector;
  };
  bool factor_reduced(double t);
  Augmented augmented_;
  // Work arrays of the configuration solve (its Jacobian is Phi_q at (state_.q, t_last_)).
  ConstraintWorkspace work_;
  Eigen::VectorXd q_work_;
  double t_last_ = 0.0;
  bool has_last_ = false;
  State anchor_;  // the warm start's origin once anchored (anchor_warm_start)
  double anchor_t_ = 0.0;
  bool anchored_ = false;
  bool jacobian_current_ = false;
  bool extrapolate_ = false;
};

/// y = [q_i, q'_i] of the dynamics' partition, y' = [q'_i, q''_i]; no external forces.
class IndependentCoordinateOde final : public vbi::OdeSystem {
 public:
  explicit IndependentCoordinateOde(PartitionedDynamics& dynamics) : dynamics_(dynamics) {}
  [[nodiscard]] Eigen::Index size() const override { return 2 * dynamics_.independent_count(); }
  void rhs(double t, const vbi::ConstVectorRef& y, vbi::VectorRef ydot) override;

  /// y for the current partition from a full state.
  [[nodiscard]] Eigen::VectorXd pack(const State& state) const;

 private:
  PartitionedDynamics& dynamics_;
};

}  // namespace vbi::mbd
