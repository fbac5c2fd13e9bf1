// Richardson extrapolation (vbi/simulate/error_estimate.hpp) on values that follow
// v(h) = v∞ + C hᵖ exactly: the observed order and the limit come back to rounding.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "vbi/simulate/error_estimate.hpp"

namespace vbi {
namespace {

double power_law(double limit, double c, double p, int elements) { return limit + c * std::pow(1.0 / elements, p); }

TEST(RichardsonExtrapolation, ThreeMeshesOfAPowerLawGiveItsOrderAndLimit) {
  for (const double p : {1.5, 2.0, 3.0, 4.0}) {
    const std::array<double, 3> v{power_law(1.2, 0.3, p, 4), power_law(1.2, 0.3, p, 8), power_law(1.2, 0.3, p, 16)};
    const std::array<MeshTriple, 1> t{MeshTriple{v[0], v[1], v[2], 1.2}};
    const auto observed = pooled_observed_order(t);
    ASSERT_TRUE(observed);
    EXPECT_NEAR(*observed, p, 1e-12) << "p = " << p;
    // v∞ from the two finer values at the observed order: exact for a pure power law.
    EXPECT_NEAR(richardson_extrapolate(v, *observed), 1.2, 1e-14) << "p = " << p;
  }
}

TEST(RichardsonExtrapolation, TwoMeshesAtTheRightOrderGiveTheLimit) {
  const std::array<double, 2> v{power_law(-0.02, 1e-3, 2.0, 4), power_law(-0.02, 1e-3, 2.0, 8)};
  EXPECT_NEAR(richardson_extrapolate(v, 2.0), -0.02, 1e-17);
  // At the cautious order 2 a faster (h⁴) convergence is over-corrected: the error of the
  // coarse value comes out 4/3 |v₂ − v₁| instead of 16/15 |v₂ − v₁|.
  const std::array<double, 2> w{power_law(1.0, 1.0, 4.0, 4), power_law(1.0, 1.0, 4.0, 8)};
  EXPECT_NEAR(std::abs(w[0] - richardson_extrapolate(w, known_mesh_order)), 4.0 / 3.0 * std::abs(w[1] - w[0]), 1e-15);
}

// The three parts of a quantity's error add: the mesh part from Richardson, the tolerance part
// from the tight run, the modes part from the full FE model (each 0 when its run is the base).
TEST(QuantityErrorParts, MeshToleranceAndModalTruncationAddAndEachVanishesWithoutItsRun) {
  const std::array<double, 2> v{power_law(1.2, 1e-2, 2.0, 4), power_law(1.2, 1e-2, 2.0, 8)};
  const QuantityError q = quantity_error(v, 2.0, v[0] + 3e-5, v[0] - 7e-4);
  EXPECT_NEAR(q.mesh_error, std::abs(v[0] - 1.2), 1e-15);
  EXPECT_NEAR(q.tolerance_error, 3e-5, 1e-15);
  EXPECT_NEAR(q.modes_error, 7e-4, 1e-15);
  EXPECT_DOUBLE_EQ(q.error, q.mesh_error + q.tolerance_error + q.modes_error);
  const QuantityError none = quantity_error(v, 2.0, v[0], v[0]);
  EXPECT_EQ(none.tolerance_error, 0.0);
  EXPECT_EQ(none.modes_error, 0.0);
  EXPECT_DOUBLE_EQ(none.error, none.mesh_error);
}

TEST(RichardsonExtrapolation, PooledOrderWeighsEachQuantityByItsScale) {
  // Two quantities of order 3 at different magnitudes: their pooled order is 3.
  std::vector<MeshTriple> t;
  for (const double scale : {1e-3, 10.0}) {
    t.push_back({power_law(scale, 0.1 * scale, 3.0, 4), power_law(scale, 0.1 * scale, 3.0, 8),
                 power_law(scale, 0.1 * scale, 3.0, 16), scale});
  }
  const auto observed = pooled_observed_order(t);
  ASSERT_TRUE(observed);
  EXPECT_NEAR(*observed, 3.0, 1e-12);
}

TEST(RichardsonExtrapolation, NoOrderWhenTheFinerMeshesAgreeOrNothingMoved) {
  const std::array<MeshTriple, 1> converged{MeshTriple{1.01, 1.0, 1.0, 1.0}};
  EXPECT_FALSE(pooled_observed_order(converged));
  const std::array<MeshTriple, 1> still{MeshTriple{1.0, 1.0, 1.0, 1.0}};
  EXPECT_FALSE(pooled_observed_order(still));
  // Diverging meshes give an order below 0 (clamped by the caller to min_observed_order).
  const std::array<MeshTriple, 1> diverging{MeshTriple{1.0, 1.01, 1.03, 1.0}};
  ASSERT_TRUE(pooled_observed_order(diverging));
  EXPECT_LT(*pooled_observed_order(diverging), 0.0);
}

// The order rule at its edges: an observed order inside [1, 8] is used as it is (1 and 8
// included), outside it is clamped; none (the finer meshes agree) takes 8 and says so; two
// meshes take the element's known order.
TEST(RichardsonExtrapolation, MeshOrderClampsTheObservedOrderToOneAndEightAndFallsBackToTheKnownOne) {
  auto triple_of_order = [](double p) {  // |v₂ − v₁| / |v₃ − v₂| = 2ᵖ exactly (powers of two)
    return std::array<MeshTriple, 1>{MeshTriple{0.0, 1.0, 1.0 + std::exp2(-p), 1.0}};
  };
  for (const double p : {1.0, 3.0, 8.0}) {
    const MeshOrder m = mesh_order(triple_of_order(p), 3);
    EXPECT_DOUBLE_EQ(m.order, p);
    EXPECT_TRUE(m.order_observed);
  }
  EXPECT_DOUBLE_EQ(mesh_order(triple_of_order(0.5), 3).order, min_observed_order);
  EXPECT_DOUBLE_EQ(mesh_order(triple_of_order(9.0), 3).order, max_observed_order);
  EXPECT_TRUE(mesh_order(triple_of_order(9.0), 3).order_observed);  // observed, then clamped
  const std::array<MeshTriple, 1> agree{MeshTriple{1.01, 1.0, 1.0, 1.0}};
  const MeshOrder none = mesh_order(agree, 3);
  EXPECT_FALSE(none.observed);
  EXPECT_FALSE(none.order_observed);
  EXPECT_DOUBLE_EQ(none.order, max_observed_order);
  const MeshOrder two = mesh_order({}, 2);
  EXPECT_DOUBLE_EQ(two.order, known_mesh_order);
  EXPECT_FALSE(two.order_observed);
}

TEST(RichardsonExtrapolation, RefusesTooFewValuesAndANonPositiveOrder) {
  const std::array<double, 1> one{1.0};
  EXPECT_THROW((void)richardson_extrapolate(one, 2.0), std::invalid_argument);
  const std::array<double, 2> two{1.0, 1.1};
  EXPECT_THROW((void)richardson_extrapolate(two, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace vbi
