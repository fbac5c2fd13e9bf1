// PartitionedDynamics keeps D = Φ_d⁻¹ Φ_i and the Cholesky factor of the reduced mass matrix
// while the configuration (q, t) stays, and recomputes only what depends on the velocities (a
// difference quotient in a rate solves the same configuration again). The kept path against a
// fresh PartitionedDynamics at the same configuration and velocities, on a double pendulum whose
// constraints are nonlinear in q and whose accelerations depend on the velocities (centripetal
// terms in γ).

#include <gtest/gtest.h>

#include <cmath>

#include "vbi/mbd/dynamics.hpp"
#include "vbi/mbd/partition.hpp"
#include "vbi/mbd/partitioned_dynamics.hpp"

namespace vbi::mbd {
namespace {

Model double_pendulum() {
  Model m;
  m.bodies = {Body{"upper", 2.0, 0.2}, Body{"lower", 1.0, 0.1}};
  m.constraints.push_back(RevoluteJoint{"pivot", 0, Vec2(-0.5, 0.0), ground, Vec2::Zero()});
  m.constraints.push_back(RevoluteJoint{"elbow", 0, Vec2(0.5, 0.0), 1, Vec2(-0.5, 0.0)});
  return m;
}

TEST(KeptReducedFactor, SameConfigurationOtherVelocitiesGivesTheFreshSolveExactly) {
  const Model model = double_pendulum();
  // Both links at an angle: upper at 30° below the horizontal, lower at 60°.
  State s = zero_state(model);
  const double a0 = -0.5236, a1 = -1.0472;
  const Vec2 c0(0.5 * std::cos(a0), 0.5 * std::sin(a0));
  const Vec2 elbow = 2.0 * c0;
  set_body(s, 0, c0, a0);
  set_body(s, 1, elbow + Vec2(0.5 * std::cos(a1), 0.5 * std::sin(a1)), a1);
  const Partition p = choose_partition(model, constraint_jacobian(model, s.q, 0.0));
  const NewtonOptions newton{1e-13, 25};
  PartitionedDynamics kept(model, p, s, newton), fresh(model, p, s, newton);
  const Eigen::Index ni = kept.independent_count();
  ASSERT_EQ(ni, 2);
  const Eigen::VectorXd qi = gather(s.q, p.independent);
  const Eigen::VectorXd slow = Eigen::VectorXd::Constant(ni, 0.1), fast = Eigen::VectorXd::Constant(ni, 3.0);
  Eigen::VectorXd acc_slow(ni), acc_kept(ni), acc_fresh(ni);
  const double t = 0.2;

  kept.evaluate(t, qi, slow, Eigen::VectorXd(), acc_slow);
  kept.evaluate(t, qi, fast, Eigen::VectorXd(), acc_kept);  // the same configuration: D and the factor kept
  fresh.evaluate(t, qi, fast, Eigen::VectorXd(), acc_fresh);

  // The same configuration (both solved from the same start with the same q_i) ...
  ASSERT_EQ(kept.q(), fresh.q());
  // ... gives the fresh solve's accelerations and multipliers to the last bit: the kept factor is
  // the one the fresh path computes from the same numbers.
  EXPECT_EQ(acc_kept, acc_fresh);
  EXPECT_EQ(kept.qdd(), fresh.qdd());
  EXPECT_EQ(kept.lambda(), fresh.lambda());
  // And the velocities matter (the centripetal terms): keeping the velocity-dependent part too
  // would have returned the slow solve's accelerations.
  EXPECT_GT((acc_slow - acc_fresh).norm(), 1e-3 * acc_fresh.norm());
}

}  // namespace
}  // namespace vbi::mbd
