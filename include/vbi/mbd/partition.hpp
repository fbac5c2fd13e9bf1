#pragma once
// Generalized coordinate partitioning (paper step 2, Wehage & Haug 1982): LU with full
// pivoting of the m x n Jacobian Phi_q; the m pivot columns become the dependent coordinates
// q_d (their block Phi_qd is then as well conditioned as full pivoting can make it), the
// n - m others the independent coordinates q_i that are integrated.
//
// Health of a partition: rho(B) = min_k |u_kk| / max_k |u_kk| over the pivots of a full-pivot
// LU of a square block B. The measure used to decide a re-partition is
//     relative_pivot_ratio = rho(Phi_qd of the current partition) / rho(Phi_qd of the partition
//                            full pivoting would choose now),
// which is 1 for a fresh partition and tends to 0 as the current Phi_qd becomes singular.
// Being relative, it does not depend on the units mixing metres and radians in Phi_q.

#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/LU>

#include "vbi/mbd/kinematics.hpp"

namespace vbi::mbd {

struct Partition {
  std::vector<Eigen::Index> independent;  ///< ascending coordinate indices, n - m of them
  std::vector<Eigen::Index> dependent;    ///< ascending coordinate indices, m of them
  friend bool operator==(const Partition&, const Partition&) = default;
};

/// Thrown when Phi_q has rank < m: some constraints repeat others (or the configuration is
/// singular). The message names the redundant constraint rows.
class RedundantConstraintError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Pivots whose magnitude is below rank_threshold times the largest count as zero.
inline constexpr double default_rank_threshold = 1e-10;

/// Chooses the partition at this Jacobian (m x n, m < n). Throws RedundantConstraintError.
[[nodiscard]] Partition choose_partition(const Model& model, const Eigen::Ref<const Eigen::MatrixXd>& phi_q,
                                         double rank_threshold = default_rank_threshold);

/// rho of the square block of phi_q formed by the given columns (0 when singular).
[[nodiscard]] double pivot_ratio(const Eigen::Ref<const Eigen::MatrixXd>& phi_q,
                                 const std::vector<Eigen::Index>& columns);
/// rho of a block already factored by full pivoting (its pivots' smallest over largest).
[[nodiscard]] double pivot_ratio(const Eigen::FullPivLU<Eigen::MatrixXd>& block);

/// Throws ModelError unless the lists are disjoint, cover 0..n-1 and dependent has m entries.
void validate(const Model& model, const Partition& partition);

/// "independent: pendulum.x | dependent: pendulum.y, pendulum.phi" for logs.
[[nodiscard]] std::string describe(const Model& model, const Partition& partition);

/// Entries of v at the given indices, and the inverse (scatter into v).
[[nodiscard]] Eigen::VectorXd gather(const ConstVecRef& v, const std::vector<Eigen::Index>& indices);
/// The same into `out` (indices.size() entries), without allocating.
void gather(const ConstVecRef& v, const std::vector<Eigen::Index>& indices, VecRef out);
void scatter(const ConstVecRef& values, const std::vector<Eigen::Index>& indices, VecRef v);

}  // namespace vbi::mbd
