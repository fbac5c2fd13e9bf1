// The modal beam's block of the coupled Newton matrix (BeamDynamics::NewtonBlock), 1 + γ Φᵀ C Φ
// + γ² Ω², on the paper's 3-span bridge (4 elements a span, the modes up to 250 Hz as the shipped
// vehicle cases cut it). Undamped, Φᵀ C Φ is zero and the block is solved by division (the fast
// path); with Rayleigh damping it is full to rounding and takes the LU. Both are checked against
// the block written out densely and solved by Eigen's LU: the reference.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Dense>

#include "vbi/beam/beam_model.hpp"
#include "vbi/simulate/beam_dynamics.hpp"
#include "vehicle_fixtures.hpp"

namespace vbi {
namespace {

TEST(ModalNewtonBlock, SolvesTheBlockWrittenOutDenselyWithAndWithoutDamping) {
  for (const bool damped : {false, true}) {
    const BeamModel model =
        testing::three_span_bridge(4, damped ? std::optional<RayleighDamping>(RayleighDamping{0.8, 2e-5}) : std::nullopt);
    BeamReduction reduction;
    reduction.enabled = true;
    reduction.cutoff_Hz = 250.0;
    const BeamDynamics beam(model, reduction, {}, 1e5);
    const int n = beam.n();
    ASSERT_GT(n, 5);
    // The modal block from what the beam reports: f(d, v) = −Ω² d − Φᵀ C Φ v.
    Eigen::MatrixXd omega2(n, n), damping(n, n);
    Eigen::VectorXd f(n);
    for (int j = 0; j < n; ++j) {
      const Eigen::VectorXd e = Eigen::VectorXd::Unit(n, j), zero = Eigen::VectorXd::Zero(n);
      beam.internal_force(e, zero, f);
      omega2.col(j) = -f;
      beam.internal_force(zero, e, f);
      damping.col(j) = -f;
    }
    for (const double gamma : {1e-5, 1e-3, 1e-1}) {
      BeamDynamics::NewtonBlock block(beam);
      block.prepare(gamma);
      // (I − γJ) [x_d; x_v] = [b_d; b_v] with J = [0 I; −Ω² −C]: x_v from (1 + γC + γ²Ω²) x_v = b_v − γ Ω² b_d.
      const Eigen::MatrixXd a = Eigen::MatrixXd::Identity(n, n) + gamma * damping + (gamma * gamma) * omega2;
      Eigen::VectorXd bd = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0).array().sin();
      Eigen::VectorXd bv = Eigen::VectorXd::LinSpaced(n, 0.5, -3.0).array().cos();
      const Eigen::VectorXd xv = a.partialPivLu().solve(bv - gamma * (omega2 * bd));
      const Eigen::VectorXd xd = bd + gamma * xv;
      block.solve(bd, bv);
      const double cond = a.norm() * a.inverse().norm();
      const double ev = (bv - xv).norm() / xv.norm(), ed = (bd - xd).norm() / xd.norm();
      std::printf("%s gamma %.0e: cond %.2e, x_v %.2e, x_d %.2e\n", damped ? "damped" : "undamped", gamma, cond, ev, ed);
      // Both backward stable: within ~cond · ε of each other (cond in the Frobenius norm, an upper
      // bound; n ≤ 20). Measured: 0 undamped (division), ≤ 1e-16 damped (the LU).
      EXPECT_LT(ev, 50.0 * cond * 2.2e-16);
      EXPECT_LT(ed, 50.0 * cond * 2.2e-16);
      // A unit load's response, γ (1 + γC + γ²Ω²)⁻¹ L.
      const Eigen::VectorXd load = Eigen::VectorXd::LinSpaced(n, 1.0, -1.0);
      const Eigen::VectorXd response = block.load_response(load), expected = gamma * a.partialPivLu().solve(load);
      EXPECT_LT((response - expected).norm() / expected.norm(), 50.0 * cond * 2.2e-16);
    }
  }
}

}  // namespace
}  // namespace vbi
