#pragma once
// Assembled constraint quantities over the whole model, all analytic (no finite differences):
//
//     Phi(q, t)        m-vector, constraint equations stacked in model order
//     Phi_q(q, t)      m x n Jacobian dPhi/dq
//     Phi_t(q, t)      m-vector dPhi/dt (nonzero only for prescribed motions)
//     gamma(q, q', t)  m-vector with Phi_q q'' = gamma, i.e.
//                      gamma = -(Phi_q q')_q q' - 2 Phi_qt q' - Phi_tt
//
// The velocity equation is Phi_q q' = -Phi_t.
// n = 3 nb coordinates, m = constraint_count(model).

#include <Eigen/Core>

#include "vbi/mbd/model.hpp"

namespace vbi::mbd {

using ConstVecRef = Eigen::Ref<const Eigen::VectorXd>;
using VecRef = Eigen::Ref<Eigen::VectorXd>;
using MatRef = Eigen::Ref<Eigen::MatrixXd>;

void constraint_residual(const Model& model, const ConstVecRef& q, double t, VecRef phi);
/// Overwrites all of phi_q (m x n).
void constraint_jacobian(const Model& model, const ConstVecRef& q, double t, MatRef phi_q);
void constraint_time_derivative(const Model& model, const ConstVecRef& q, double t, VecRef phi_t);
/// Φ, all of Φ_q and Φ_t at (q, t) in one pass over the constraints: the configuration solve
/// needs the three at every Newton iterate (the last one's Φ_q and Φ_t are the velocity
/// equation's). The same numbers as the three calls above.
void constraint_terms(const Model& model, const ConstVecRef& q, double t, VecRef phi, MatRef phi_q, VecRef phi_t);
void acceleration_rhs(const Model& model, const ConstVecRef& q, const ConstVecRef& qd, double t,
                      VecRef gamma);

[[nodiscard]] Eigen::VectorXd constraint_residual(const Model& model, const ConstVecRef& q, double t);
[[nodiscard]] Eigen::MatrixXd constraint_jacobian(const Model& model, const ConstVecRef& q, double t);
[[nodiscard]] Eigen::VectorXd constraint_time_derivative(const Model& model, const ConstVecRef& q,
                                                         double t);
[[nodiscard]] Eigen::VectorXd acceleration_rhs(const Model& model, const ConstVecRef& q,
                                               const ConstVecRef& qd, double t);

/// max_k |Phi_k(q, t)| (m or rad), and the velocity-equation residual max_k |Phi_q q' + Phi_t|.
[[nodiscard]] double position_residual(const Model& model, const ConstVecRef& q, double t);
[[nodiscard]] double velocity_residual(const Model& model, const ConstVecRef& q, const ConstVecRef& qd,
                                       double t);

/// Throws ModelError when v does not have the model's coordinate count; `what` names it.
void check_coordinate_size(const Model& model, const ConstVecRef& v, const char* what, const char* where);

}  // namespace vbi::mbd
