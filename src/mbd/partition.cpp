#include "vbi/mbd/partition.hpp"

#include <Eigen/LU>

#include <algorithm>

#include <fmt/format.h>

namespace vbi::mbd {

Partition choose_partition(const Model& model, const Eigen::Ref<const Eigen::MatrixXd>& phi_q,
                           double rank_threshold) {
  const Eigen::Index m = phi_q.rows();
  const Eigen::Index n = phi_q.cols();
  if (m != constraint_count(model) || n != coordinate_count(model) || m >= n) {
    throw ModelError(fmt::format("choose_partition: Jacobian is {} x {}, the model has {} equations and {} coordinates",
                                 m, n, constraint_count(model), coordinate_count(model)));
  }
  Partition p;
  if (m == 0) {
    for (Eigen::Index k = 0; k < n; ++k) p.independent.push_back(k);
    return p;
  }
  Eigen::FullPivLU<Eigen::MatrixXd> lu(phi_q);
  lu.setThreshold(rank_threshold);
  if (lu.rank() < m) {
    // The rows left without a pivot are the redundant ones: rank-revealing LU of Phi_q^T.
    Eigen::FullPivLU<Eigen::MatrixXd> rows(phi_q.transpose());
    rows.setThreshold(rank_threshold);
    std::string names;
    for (Eigen::Index k = rows.rank(); k < m; ++k) {
      if (!names.empty()) names += "; ";
      names += constraint_row_name(model, rows.permutationQ().indices()[k]);
    }
    throw RedundantConstraintError(fmt::format(
        "choose_partition: Phi_q has rank {} < {} constraint equations (pivot threshold {:.1e} relative to the "
        "largest pivot {:.3g}): redundant or singular at this configuration: {}",
        lu.rank(), m, rank_threshold, lu.maxPivot(), names));
  }
  std::vector<bool> is_dependent(static_cast<std::size_t>(n), false);
  for (Eigen::Index k = 0; k < m; ++k) is_dependent[static_cast<std::size_t>(lu.permutationQ().indices()[k])] = true;
  for (Eigen::Index k = 0; k < n; ++k) {
    (is_dependent[static_cast<std::size_t>(k)] ? p.dependent : p.independent).push_back(k);
  }
  return p;
}

double pivot_ratio(const Eigen::Ref<const Eigen::MatrixXd>& phi_q, const std::vector<Eigen::Index>& columns) {
  const Eigen::Index m = phi_q.rows();
  if (static_cast<Eigen::Index>(columns.size()) != m) {
    throw ModelError(fmt::format("pivot_ratio: {} columns for a Jacobian with {} rows", columns.size(), m));
  }
  if (m == 0) return 1.0;
  Eigen::MatrixXd block(m, m);
  for (Eigen::Index k = 0; k < m; ++k) block.col(k) = phi_q.col(columns[static_cast<std::size_t>(k)]);
  return pivot_ratio(Eigen::FullPivLU<Eigen::MatrixXd>(block));
}

double pivot_ratio(const Eigen::FullPivLU<Eigen::MatrixXd>& block) {
  if (block.rows() == 0) return 1.0;
  const auto pivots = block.matrixLU().diagonal().cwiseAbs();
  const double largest = pivots.maxCoeff();
  return largest > 0.0 ? pivots.minCoeff() / largest : 0.0;
}

void validate(const Model& model, const Partition& partition) {
  const Eigen::Index n = coordinate_count(model);
  const Eigen::Index m = constraint_count(model);
  if (static_cast<Eigen::Index>(partition.dependent.size()) != m ||
      static_cast<Eigen::Index>(partition.independent.size()) != n - m) {
    throw ModelError(fmt::format("partition: {} dependent and {} independent coordinates, the model needs {} and {}",
                                 partition.dependent.size(), partition.independent.size(), m, n - m));
  }
  std::vector<int> seen(static_cast<std::size_t>(n), 0);
  for (const auto* list : {&partition.dependent, &partition.independent}) {
    for (Eigen::Index k : *list) {
      if (k < 0 || k >= n) throw ModelError(fmt::format("partition: coordinate index {} is not in 0..{}", k, n - 1));
      if (++seen[static_cast<std::size_t>(k)] > 1) {
        throw ModelError(fmt::format("partition: coordinate {} ({}) is listed twice", k, coordinate_name(model, k)));
      }
    }
  }
}

std::string describe(const Model& model, const Partition& partition) {
  auto names = [&](const std::vector<Eigen::Index>& list) {
    std::string out;
    for (Eigen::Index k : list) {
      if (!out.empty()) out += ", ";
      out += coordinate_name(model, k);
    }
    return out;
  };
  return fmt::format("independent: {} | dependent: {}", names(partition.independent), names(partition.dependent));
}

Eigen::VectorXd gather(const ConstVecRef& v, const std::vector<Eigen::Index>& indices) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(indices.size()));
  gather(v, indices, out);
  return out;
}

void gather(const ConstVecRef& v, const std::vector<Eigen::Index>& indices, VecRef out) {
  for (std::size_t k = 0; k < indices.size(); ++k) out[static_cast<Eigen::Index>(k)] = v[indices[k]];
}

void scatter(const ConstVecRef& values, const std::vector<Eigen::Index>& indices, VecRef v) {
  for (std::size_t k = 0; k < indices.size(); ++k) v[indices[k]] = values[static_cast<Eigen::Index>(k)];
}

}  // namespace vbi::mbd
