#pragma once
// Solves with a FullPivLU of an invertible square matrix in place, through work arrays the
// caller keeps: Eigen's FullPivLU::solve allocates its permuted right-hand side on every call,
// and the configuration, velocity and acceleration solves of a vehicle run once per evaluation.
// The same steps as Eigen's solve (P A Q = L U), so the same numbers.

#include <Eigen/LU>

namespace vbi::mbd::detail {

/// x ← A⁻¹ x (x a vector or a matrix of right-hand sides; `work` of x's type).
template <typename Rhs, typename Work>
void lu_solve_in_place(const Eigen::FullPivLU<Eigen::MatrixXd>& lu, Rhs& x, Work& work) {
  work = lu.permutationP() * x;
  lu.matrixLU().template triangularView<Eigen::UnitLower>().solveInPlace(work);
  lu.matrixLU().template triangularView<Eigen::Upper>().solveInPlace(work);
  x = lu.permutationQ() * work;
}

/// x ← A⁻ᵀ x: Aᵀ = Q Uᵀ Lᵀ P.
template <typename Rhs, typename Work>
void lu_transpose_solve_in_place(const Eigen::FullPivLU<Eigen::MatrixXd>& lu, Rhs& x, Work& work) {
  work = lu.permutationQ().transpose() * x;
  lu.matrixLU().template triangularView<Eigen::Upper>().transpose().solveInPlace(work);
  lu.matrixLU().template triangularView<Eigen::UnitLower>().transpose().solveInPlace(work);
  x = lu.permutationP().transpose() * work;
}

}  // namespace vbi::mbd::detail
