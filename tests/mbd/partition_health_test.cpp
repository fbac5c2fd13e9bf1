// The cheap partition check of a vehicle run's steps (mbd::partition_healthy, from the velocity
// solve's factor) against the full check (mbd::check_partition: three rank-revealing
// factorisations), on a pendulum whose horizontal coordinate stops being a good independent
// coordinate as it swings up to the horizontal (the dependent block's pivot ratio is cos θ there).

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "vbi/mbd/kinematics.hpp"
#include "vbi/mbd/partition.hpp"
#include "vbi/mbd/partitioned_dynamics.hpp"
#include "vbi/mbd/simulate.hpp"

#include "mechanisms.hpp"

namespace vbi::mbd {
namespace {

TEST(PartitionHealth, CheapCheckNeverKeepsAPartitionTheFullCheckWouldSwitch) {
  const fixtures::Pendulum pendulum;
  const Model model = pendulum.model();
  // x independent; y and φ dependent: the pivot of y vanishes as the pendulum reaches the horizontal.
  const Partition x_independent{{0}, {1, 2}};
  const RepartitionPolicy policy;
  int healthy = 0, switched = 0;
  for (double theta = 0.0; theta < 0.5 * std::numbers::pi - 1e-3; theta += 0.01) {
    const State s = pendulum.state(theta, 0.3);
    PartitionedDynamics dynamics(model, x_independent, s, NewtonOptions{});
    const Eigen::VectorXd qi = gather(s.q, x_independent.independent);
    const Eigen::VectorXd qdi = gather(s.qd, x_independent.independent);
    dynamics.solve_configuration(0.0, qi, qdi);
    const double ratio = dynamics.dependent_pivot_ratio(0.0);
    // The velocity solve factors the same block with the same algorithm: the same ratio, exactly.
    EXPECT_EQ(ratio, pivot_ratio(constraint_jacobian(model, dynamics.q(), 0.0), x_independent.dependent)) << theta;
    const PartitionCheck full =
        check_partition(model, dynamics.q(), 0.0, x_independent, 0, false, policy, default_rank_threshold);
    if (partition_healthy(ratio, 0, policy)) {
      ++healthy;
      EXPECT_FALSE(full.change) << "theta = " << theta << ": the cheap check kept a partition the full one switches";
    } else {
      switched += full.change ? 1 : 0;
    }
    // A slow Newton solve always goes to the full check.
    EXPECT_FALSE(partition_healthy(ratio, policy.max_newton_iterations + 1, policy));
  }
  // Both sides of the rule are exercised: healthy swings, and near the horizontal a switch.
  EXPECT_GT(healthy, 100);
  EXPECT_GT(switched, 0);
  // Another time than the last configuration's: unknown, never healthy.
  const State s = pendulum.state(0.2, 0.0);
  PartitionedDynamics dynamics(model, x_independent, s, NewtonOptions{});
  dynamics.solve_configuration(0.0, gather(s.q, x_independent.independent), gather(s.qd, x_independent.independent));
  EXPECT_TRUE(std::isnan(dynamics.dependent_pivot_ratio(1.0)));
  EXPECT_FALSE(partition_healthy(dynamics.dependent_pivot_ratio(1.0), 0, policy));
}

}  // namespace
}  // namespace vbi::mbd
