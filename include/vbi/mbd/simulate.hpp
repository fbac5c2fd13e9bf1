#pragma once
// The paper's algorithm (steps 1-6) for a multibody model on its own:
//   1. project the initial state onto the constraints (assembly.hpp);
//   2. partition by full-pivot LU of Phi_q (partition.hpp), or use a partition given;
//   3-5. integrate y = [q_i, q'_i] with vbi::Integrator (CVODE, Adams-Moulton by default)
//        through IndependentCoordinateOde, one internal step at a time;
//   6. after every step check the partition and re-partition + Integrator::reinit when
//        - relative_pivot_ratio < RepartitionPolicy::min_relative_pivot_ratio (the dependent
//          block is becoming singular, see partition.hpp), or
//        - a Newton solve in the step needed more than max_newton_iterations (slow
//          convergence), or
//        - a Newton solve failed inside the step (the step is retried from the last accepted
//          state with the new partition; a second failure there is rethrown).
//      The Newton-failure rule is a last resort only: by the time Newton fails, q'_d solved
//      through the nearly singular block is already wrong. The pivot-ratio rule is what keeps
//      the motion right: with it disabled (min_relative_pivot_ratio = 0) a pendulum with x
//      independent is reflected at the horizontal instead of swinging through it.
// Outputs are interpolated (CVODE dense output of q_i, q'_i) and completed by steps 3 and 5,
// so every sample satisfies Phi = 0 to the Newton tolerance.

#include <optional>
#include <vector>

#include "vbi/integrate/integrator.hpp"
#include "vbi/mbd/assembly.hpp"

namespace vbi::mbd {

struct RepartitionPolicy {
  double min_relative_pivot_ratio = 0.1;
  int max_newton_iterations = 5;
  friend bool operator==(const RepartitionPolicy&, const RepartitionPolicy&) = default;
};

/// The paper's Adams–Moulton with a fixed-point corrector; the mechanism's states carry no
/// tolerance scales, so atol is in m, rad, m/s and rad/s.
[[nodiscard]] inline vbi::IntegratorOptions default_mechanism_integrator() {
  vbi::IntegratorOptions o;
  o.atol = 1e-10;
  return o;
}

/// The defaults of a mechanism case's [solver] table: the case reader takes them from here.
struct SimulationOptions {
  vbi::IntegratorOptions integrator = default_mechanism_integrator();
  NewtonOptions newton;
  RepartitionPolicy repartition;
  double rank_threshold = default_rank_threshold;
  /// Use this partition at t0 instead of choosing one (validated, must be nonsingular).
  std::optional<Partition> initial_partition;
};

struct Sample {
  double t = 0.0;
  Eigen::VectorXd q, qd, qdd, lambda;
  double position_residual = 0.0;  ///< max |Phi| (m or rad)
  double velocity_residual = 0.0;  ///< max |Phi_q q' + Phi_t|
};

enum class RepartitionReason { IllConditioned, SlowNewton, NewtonFailed };
[[nodiscard]] const char* to_string(RepartitionReason reason);

struct RepartitionEvent {
  double t = 0.0;
  RepartitionReason reason = RepartitionReason::IllConditioned;
  double relative_pivot_ratio = 1.0;  ///< of the old partition at t
  int newton_iterations = 0;          ///< largest count in the step before
  Partition from;
  Partition to;
};

/// The re-partition rule of step 6 at an accepted state (q at t, after the dependent
/// coordinates were solved): the partition full pivoting would choose now, the health of the
/// current one and whether to switch (ill-conditioned, slow Newton, or a Newton failure, and
/// only when the best partition differs). Shared by simulate() and the vehicle–bridge system.
struct PartitionCheck {
  bool change = false;
  RepartitionReason reason = RepartitionReason::IllConditioned;
  double relative_pivot_ratio = 1.0;
  Partition best;
};
/// True when check_partition(...) with newton_failed = false cannot switch, decided from the
/// current dependent block's pivot ratio alone (pivot_ratio of the current partition at the
/// configuration; NaN when unknown): the best partition's ratio is at most 1, so the relative
/// ratio is at least the current one, and a Newton solve that was not slow leaves the
/// ill-conditioning rule as the only reason to switch.
[[nodiscard]] inline bool partition_healthy(double current_pivot_ratio, int newton_iterations,
                                            const RepartitionPolicy& policy) {
  return newton_iterations <= policy.max_newton_iterations && current_pivot_ratio >= policy.min_relative_pivot_ratio;
}
[[nodiscard]] PartitionCheck check_partition(const Model& model, const ConstVecRef& q, double t,
                                             const Partition& current, int newton_iterations, bool newton_failed,
                                             const RepartitionPolicy& policy, double rank_threshold);

struct SimulationResult {
  ProjectionReport initial_projection;
  Partition initial_partition;
  std::vector<Sample> samples;  ///< one per output time
  std::vector<RepartitionEvent> repartitions;
  vbi::IntegratorStats integrator_stats;
  double max_position_residual = 0.0;  ///< over all samples
  double max_velocity_residual = 0.0;
};

/// Simulates from `initial` at t0 and samples at `output_times` (non-decreasing, >= t0).
/// Throws ModelError for bad arguments, ConstraintSolveError, RedundantConstraintError or
/// vbi::IntegrationError when the solution cannot proceed.
[[nodiscard]] SimulationResult simulate(const Model& model, const State& initial, double t0,
                                        const std::vector<double>& output_times,
                                        const SimulationOptions& options);

}  // namespace vbi::mbd
