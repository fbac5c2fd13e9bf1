// PartitionedDynamics keeps D = Φ_d⁻¹ Φ_i and the Cholesky factor of the reduced mass matrix
// while the configuration (q, t) stays, and recomputes only what depends on the velocities (a
// difference quotient in a rate solves the same configuration again). The kept path against a
// fresh PartitionedDynamics at the same configuration and velocities, on a double pendulum whose
// constraints are nonlinear in q and whose accelerations depend on the velocities (centripetal
// terms in γ). And the unit-force responses taken from those factors (force_response).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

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

// Both links at an angle: upper at 30° below the horizontal, lower at 60°.
State bent(const Model& model) {
  State s = zero_state(model);
  const double a0 = -0.5236, a1 = -1.0472;
  const Vec2 c0(0.5 * std::cos(a0), 0.5 * std::sin(a0));
  set_body(s, 0, c0, a0);
  set_body(s, 1, 2.0 * c0 + Vec2(0.5 * std::cos(a1), 0.5 * std::sin(a1)), a1);
  return s;
}

TEST(KeptReducedFactor, SameConfigurationOtherVelocitiesGivesTheFreshSolveExactly) {
  const Model model = double_pendulum();
  const State s = bent(model);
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

// The accelerations are affine in the external forces: force_response(F) from the factors of
// one solve, added to it, is what a solve with F added gives (the rigid wheels' coupled solve
// takes its unit-force responses this way, vehicle_rigid_contact.cpp). The reference is the
// second solve; the two differ by rounding (the same factors, another order of operations).
TEST(KeptReducedFactor, ForceResponseAddedToASolveIsTheSolveWithThatForce) {
  const Model model = double_pendulum();
  const State s = bent(model);
  const Partition p = choose_partition(model, constraint_jacobian(model, s.q, 0.0));
  const NewtonOptions newton{1e-13, 25};
  PartitionedDynamics dynamics(model, p, s, newton), reference(model, p, s, newton);
  const Eigen::Index ni = dynamics.independent_count();
  const Eigen::VectorXd qi = gather(s.q, p.independent), qdi = Eigen::VectorXd::Constant(ni, 2.0);
  Eigen::VectorXd external = Eigen::VectorXd::Zero(6), acc(ni), acc_ref(ni);
  external << 3.0, -20.0, 0.5, -1.0, -10.0, 0.0;
  const double t = 0.2;
  dynamics.evaluate(t, qi, qdi, external, acc);
  const Eigen::VectorXd base_qdd = dynamics.qdd(), base_lambda = dynamics.lambda();
  for (int c = 0; c < 6; ++c) {
    Eigen::VectorXd force = Eigen::VectorXd::Zero(6), dqdd, dlambda;
    force[c] = 7.0;
    dynamics.force_response(force, dqdd, dlambda);
    reference.evaluate(t, qi, qdi, external + force, acc_ref);
    const Eigen::VectorXd qdd = base_qdd + dqdd, lambda = base_lambda + dlambda;
    const double e_qdd = (qdd - reference.qdd()).norm() / reference.qdd().norm();
    const double e_lambda = (lambda - reference.lambda()).norm() / reference.lambda().norm();
    std::printf("force on coordinate %d: q'' %.1e, lambda %.1e\n", c, e_qdd, e_lambda);
    // Rounding: a few ε of the conditioning of these 6 × 6 and 4 × 4 systems (measured 2e-17 to
    // 3.4e-16).
    EXPECT_LT(e_qdd, 1e-13) << c;
    EXPECT_LT(e_lambda, 1e-13) << c;
    // And the combination set as the solve's result reads back as its q''_i.
    dynamics.set_accelerations(qdd, lambda, acc);
    EXPECT_LT((acc - acc_ref).norm(), 1e-13 * acc_ref.norm()) << c;
    dynamics.evaluate(t, qi, qdi, external, acc);  // (back to the base solve for the next column)
  }
  // Without a solve at this configuration there is nothing to respond from.
  PartitionedDynamics unsolved(model, p, s, newton);
  Eigen::VectorXd dqdd, dlambda;
  EXPECT_THROW(unsolved.force_response(Eigen::VectorXd::Zero(6), dqdd, dlambda), ModelError);
}

}  // namespace
}  // namespace vbi::mbd
