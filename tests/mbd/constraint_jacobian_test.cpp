// Every constraint type's analytic Phi_q, Phi_t and gamma against finite differences at
// seeded random configurations.
#include <gtest/gtest.h>

#include <functional>
#include <numbers>
#include <random>

#include "vbi/mbd/kinematics.hpp"

namespace vbi::mbd {
namespace {

// A braking profile with its breakpoints at 0.3 s and 2.3 s, outside the sampled t in [0.4, 2.2].
DrivingProfile smooth_braking() { return DrivingProfile::braking(0.2, 2.0, 0.3, 1.0); }

Model two_bodies(Constraint c) {
  Model m;
  m.bodies.push_back(Body{"a", 2.0, 0.3});
  m.bodies.push_back(Body{"b", 1.5, 0.2});
  m.constraints.push_back(std::move(c));
  return m;
}

struct Case {
  const char* name;
  std::function<Constraint()> make;
};

const Vec2 pa(0.3, -0.2);
const Vec2 pb(-0.4, 0.5);

std::vector<Case> cases() {
  return {
      {"RevoluteBetweenBodies", [] { return RevoluteJoint{"r", 0, pa, 1, pb}; }},
      {"RevoluteToGround", [] { return RevoluteJoint{"r", 1, pb, ground, Vec2(0.7, 0.1)}; }},
      {"RevoluteGroundFirst", [] { return RevoluteJoint{"r", ground, Vec2(0.7, 0.1), 0, pa}; }},
      {"TranslationalBetweenBodies", [] { return TranslationalJoint{"t", 0, pa, 1, pb, Vec2(0.6, 0.8), 0.25}; }},
      {"TranslationalOnGround", [] { return TranslationalJoint{"t", 1, pb, ground, Vec2(0.1, 0.2), Vec2(0.8, -0.6), 0.0}; }},
      {"TranslationalGroundSlidesOnBody", [] { return TranslationalJoint{"t", ground, Vec2(0.5, 0.5), 0, pa, Vec2(0.0, 1.0), 0.0}; }},
      {"DistanceBetweenBodies", [] { return DistanceConstraint{"d", 0, pa, 1, pb, 1.3}; }},
      {"DistanceToGround", [] { return DistanceConstraint{"d", 1, pb, ground, Vec2(-1.0, 2.0), 0.9}; }},
      {"AbsoluteFixedX", [] { return AbsoluteConstraint{"x", 0, Coordinate::X, DrivingProfile::constant(0.4)}; }},
      {"AbsoluteBrakingPhi", [] { return AbsoluteConstraint{"phi", 1, Coordinate::Phi, smooth_braking()}; }},
      {"DrivingConstantSpeed", [] { return DrivingConstraint{"drive", 0, pa, Vec2(1.0, 0.0), DrivingProfile::constant_rate(0.0, 13.9)}; }},
      {"RelativeAngleBetweenBodies", [] { return RelativeAngleConstraint{"lock", 0, pa, 1, pb, 0.3}; }},
      {"RelativeAngleToGround", [] { return RelativeAngleConstraint{"lock", 1, pb, ground, Vec2::Zero(), -0.2}; }},
      {"DrivingBrakingOblique", [] { return DrivingConstraint{"drive", 1, pb, Vec2(0.6, 0.8), smooth_braking()}; }},
  };
}

class ConstraintDerivatives : public ::testing::TestWithParam<Case> {};

// Central differences: error <= h^2/6 |Phi'''| + eps |Phi| / h. With h = 1e-6 and O(1)
// geometry this is ~1e-10, so 1e-8 leaves a factor of 100 and still catches any wrong term.
constexpr double h = 1e-6;
constexpr double tolerance = 1e-8;

TEST_P(ConstraintDerivatives, AnalyticJacobianTimeDerivativeAndGammaMatchFiniteDifferences) {
  const Model model = two_bodies(GetParam().make());
  const Eigen::Index n = coordinate_count(model);
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> coord(-1.5, 1.5);
  std::uniform_real_distribution<double> time(0.4, 2.2);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd q(n), qd(n);
    for (Eigen::Index k = 0; k < n; ++k) {
      q[k] = coord(rng);
      qd[k] = coord(rng);
    }
    const double t = time(rng);
    const Eigen::MatrixXd jac = constraint_jacobian(model, q, t);
    for (Eigen::Index k = 0; k < n; ++k) {
      Eigen::VectorXd qp = q, qm = q;
      qp[k] += h;
      qm[k] -= h;
      const Eigen::VectorXd fd = (constraint_residual(model, qp, t) - constraint_residual(model, qm, t)) / (2 * h);
      EXPECT_LT((jac.col(k) - fd).lpNorm<Eigen::Infinity>(), tolerance) << "column " << k << " trial " << trial;
    }
    const Eigen::VectorXd phi_t_fd =
        (constraint_residual(model, q, t + h) - constraint_residual(model, q, t - h)) / (2 * h);
    EXPECT_LT((constraint_time_derivative(model, q, t) - phi_t_fd).lpNorm<Eigen::Infinity>(), tolerance);

    // Along q(s) = q + s q', t(s) = t + s (so q'' = 0): d/ds (Phi_q q' + Phi_t) = -gamma.
    auto velocity_term = [&](double s) {
      const Eigen::VectorXd qs = q + s * qd;
      return Eigen::VectorXd(constraint_jacobian(model, qs, t + s) * qd + constraint_time_derivative(model, qs, t + s));
    };
    const Eigen::VectorXd gamma_fd = -(velocity_term(h) - velocity_term(-h)) / (2 * h);
    // gamma is quadratic in q' (|q'| <= 1.5): the same bound times ~|q'|^2 -> 1e-7.
    EXPECT_LT((acceleration_rhs(model, q, qd, t) - gamma_fd).lpNorm<Eigen::Infinity>(), 10 * tolerance);

    // The configuration solve's one pass (constraint_terms, each body rotated once) gives the
    // three separate calls' numbers exactly: the same operations on the same values.
    const Eigen::Index m = constraint_count(model);
    Eigen::VectorXd phi(m), phi_t(m);
    Eigen::MatrixXd phi_q = Eigen::MatrixXd::Constant(m, n, 7.0);  // overwritten in full
    constraint_terms(model, q, t, phi, phi_q, phi_t);
    EXPECT_EQ(phi, constraint_residual(model, q, t));
    EXPECT_EQ(phi_q, jac);
    EXPECT_EQ(phi_t, constraint_time_derivative(model, q, t));
  }
}

std::string case_name(const ::testing::TestParamInfo<Case>& param_info) { return param_info.param.name; }

INSTANTIATE_TEST_SUITE_P(EveryConstraintType, ConstraintDerivatives, ::testing::ValuesIn(cases()), case_name);

TEST(ConstraintKinematics, RevoluteResidualIsTheSeparationOfItsTwoPoints) {
  const Model model = two_bodies(RevoluteJoint{"pin", 0, Vec2(1.0, 0.0), 1, Vec2::Zero()});
  Eigen::VectorXd q(6);
  q << 0.0, 0.0, std::numbers::pi / 2, 0.0, 1.0, 0.0;  // body a's point (1, 0) rotated to (0, 1)
  EXPECT_LT(constraint_residual(model, q, 0.0).norm(), 1e-15);
}

TEST(ConstraintKinematics, RowNamesIdentifyTheConstraintAndEquation) {
  Model model = two_bodies(RevoluteJoint{"pin", 0, pa, 1, pb});
  model.constraints.push_back(DistanceConstraint{"link", 0, pa, ground, Vec2::Zero(), 1.0});
  EXPECT_EQ(constraint_row_name(model, 1), "revolute 'pin' equation 2 of 2");
  EXPECT_EQ(constraint_row_name(model, 2), "distance 'link' equation 1 of 1");
  EXPECT_EQ(coordinate_name(model, 5), "b.phi");
}

}  // namespace
}  // namespace vbi::mbd
