#pragma once
// Solves with a FullPivLU of an invertible square matrix in place, through work arrays the
// caller keeps: Eigen's FullPivLU::solve allocates its permuted right-hand side on every call,
// and the configuration, velocity and acceleration solves of a vehicle run once per evaluation.
// lu_solve_in_place takes the same steps as Eigen's solve (P A Q = L U), so the same numbers.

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

/// X ← A⁻¹ X for a matrix of a few right-hand sides, column by column with plain substitution in
/// axpy form (not Eigen's order of operations: the numbers differ by rounding): Eigen's blocked
/// matrix solve packs its operands, which for the 6 × 15 blocks of a railcar costs more than the
/// arithmetic.
inline void lu_solve_columns_in_place(const Eigen::FullPivLU<Eigen::MatrixXd>& lu, Eigen::MatrixXd& x,
                                      Eigen::MatrixXd& work) {
  const Eigen::MatrixXd& f = lu.matrixLU();
  const Eigen::Index n = f.rows();
  work = lu.permutationP() * x;
  for (Eigen::Index j = 0; j < work.cols(); ++j) {
    double* c = work.col(j).data();
    for (Eigen::Index k = 0; k < n; ++k) {  // L (unit lower)
      const double v = c[k];
      if (v == 0.0) continue;
      const double* l = f.col(k).data();
      for (Eigen::Index i = k + 1; i < n; ++i) c[i] -= l[i] * v;
    }
    for (Eigen::Index k = n - 1; k >= 0; --k) {  // U
      c[k] /= f(k, k);
      const double v = c[k];
      if (v == 0.0) continue;
      const double* u = f.col(k).data();
      for (Eigen::Index i = 0; i < k; ++i) c[i] -= u[i] * v;
    }
  }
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
