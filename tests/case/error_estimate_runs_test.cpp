// The error bar of a run (vbi/case/error_estimate_runs.hpp) against true errors: the Table 1
// moving load against Timoshenko's series, the 3-span vehicle case against a 16-element run,
// and a converged mesh. Plus the plan of refined runs and the error tolerance's warning.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "vbi/analytic/moving_force_series.hpp"
#include "vbi/case/case_error.hpp"
#include "vbi/case/error_estimate_runs.hpp"
#include "vbi/case/load_case.hpp"
#include "vbi/case/physics_check.hpp"

namespace vbi {
namespace {

const std::string cases = std::string(VBI_SOURCE_DIR) + "/cases/";

// cases/moving_load_ss.toml: the Table 1 beam.
const analytic::SimplySupportedBeam table1{0.625, 4.03e6, 50.47};

const ProbeSummary& probe(const RunSummary& r, const std::string& name) {
  for (const auto& p : r.probes) {
    if (p.probe.name == name) return p;
  }
  throw std::runtime_error("no probe " + name);
}

const ProbeErrorEstimate& estimate(const RunSummary& r, const std::string& name) {
  for (const auto& p : r.error_estimate->probes) {
    if (p.probe == name) return p;
  }
  throw std::runtime_error("no estimate for " + name);
}

RunSummary run_with_estimate(const CaseSpec& spec) {
  RunSummary r = run_case(spec);
  EXPECT_EQ(r.status, RunStatus::Ok) << r.message;
  const ErrorEstimateOutcome e = run_error_estimate(spec, r, [](const CaseSpec& c) { return run_case(c); });
  EXPECT_TRUE(e.estimate) << e.message;
  r.error_estimate = e.estimate;
  return r;
}

// The test: Table 1 beam on 4 and 8 elements, exact method (three meshes, observed
// order), 20 speeds α = 0.05 ... 1.0. The true error of the impact factor against the series
// (1487 modes: 1e-10) lies within a factor 3 of the estimate at >= 90 % of the speeds.
TEST(ErrorEstimate, MovingLoadImpactFactorErrorIsWithinAFactorThreeOfTheTrueErrorAtNinetyPercentOfSpeeds) {
  for (const int elements : {4, 8}) {
    int within = 0, total = 0;
    double worst_ratio = 1.0;
    for (int k = 1; k <= 20; ++k) {
      const double alpha = 0.05 * k, v = table1.speed_for_parameter(alpha);
      const CaseSpec spec = load_case(cases + "moving_load_ss.toml",
                                      {fmt::format("beam.elements_per_span={}", elements), fmt::format("load.speed=\"{} m/s\"", v)});
      const RunSummary r = run_with_estimate(spec);
      ASSERT_TRUE(r.error_estimate);
      ASSERT_EQ(r.error_estimate->elements_per_span, (std::vector<int>{elements, 2 * elements, 4 * elements}));
      const analytic::MovingForceSeries exact(table1, 1.0, v, 1487);
      const double truth = std::abs(probe(r, "midspan").impact_factor->value -
                                    exact.impact_factor_during_crossing(table1.length_m / 2).value);
      const double e = estimate(r, "midspan").impact_factor->error;
      const double ratio = truth / e;
      std::printf("[ measured ] %d elements, alpha %.2f: IF error %.3e, estimate %.3e (ratio %.2f), order %.2f\n", elements,
                  alpha, truth, e, ratio, r.error_estimate->order.order);
      ++total;
      if (ratio >= 1.0 / 3.0 && ratio <= 3.0) ++within;
      worst_ratio = std::max({worst_ratio, ratio, 1.0 / ratio});
    }
    std::printf("[ measured ] %d elements: %d of %d speeds within a factor 3 (worst factor %.2f)\n", elements, within,
                total, worst_ratio);
    EXPECT_GE(within, 18) << elements << " elements";
  }
}

// The test: the 3-span vehicle case as shipped (4 elements a span, the modal beam up
// to 250 Hz, α at rtol 3e-4): the impact factors of the full FE model on 16 elements at a tenth
// of that tolerance lie within twice the estimate of the shipped run's (two meshes at the
// element's cautious order, the tolerance part from rtol 3e-5, and the modal beam's truncation
// against full FE on 4 elements). Measured: differences 1.0e-3, 1.15e-2, 1.51e-2 against
// estimates 9.6e-4, 1.46e-2, 2.46e-2 (modes parts 7.0e-4, 8.0e-4, 1.3e-3; without them mid1's
// 2.6e-4 would miss its difference by 3.8 times).
TEST(ErrorEstimate, ThreeSpanVehicleSixteenElementImpactFactorsLieWithinTwiceTheFourElementEstimate) {
  const CaseSpec spec = load_case(cases + "bridge_3span_vehicle.toml", {});
  ASSERT_TRUE(spec.reduction.enabled);
  const RunSummary r = run_with_estimate(spec);
  ASSERT_TRUE(r.error_estimate);
  EXPECT_EQ(r.error_estimate->elements_per_span, (std::vector<int>{4, 8}));
  ASSERT_EQ(r.error_estimate->rtol.size(), 2u);
  EXPECT_DOUBLE_EQ(r.error_estimate->rtol[0], 3e-4);
  EXPECT_DOUBLE_EQ(r.error_estimate->rtol[1], 3e-5);
  EXPECT_TRUE(r.error_estimate->covers_modes);
  EXPECT_EQ(r.error_estimate->refined_runs, 3);
  const RunSummary fine = run_case(load_case(
      cases + "bridge_3span_vehicle.toml",
      {"beam.elements_per_span=16", "beam.reduction.enabled=false", "integrator.rtol=3e-5", "integrator.atol=3e-5"}));
  ASSERT_EQ(fine.status, RunStatus::Ok) << fine.message;
  for (const char* name : {"mid1", "mid2", "mid3"}) {
    const double coarse = probe(r, name).impact_factor->value, reference = probe(fine, name).impact_factor->value;
    const QuantityError& e = *estimate(r, name).impact_factor;
    std::printf("[ measured ] %s: IF %.6f (4 el.) against %.6f (16 el.): difference %.3e, estimate %.3e (mesh %.3e, "
                "tolerance %.3e, modes %.3e)\n",
                name, coarse, reference, std::abs(coarse - reference), e.error, e.mesh_error, e.tolerance_error,
                e.modes_error);
    EXPECT_LE(std::abs(coarse - reference), 2.0 * e.error) << name;
  }
  // mid2 is the paper's 0.9 % case (1.2030 against 1.2136): the estimate must see it.
  EXPECT_GT(estimate(r, "mid2").impact_factor->error, 0.005);
}

// The test: a converged case reports an estimate below 1e-5. The Table 1 beam on 32
// elements at α = 0.5 (its FE error there is ~1e-6: the 16-element floor 5e-5 over 2^2.6).
TEST(ErrorEstimate, ConvergedMeshReportsAnImpactFactorErrorBelowOneInAHundredThousand) {
  const double v = table1.speed_for_parameter(0.5);
  const CaseSpec spec =
      load_case(cases + "moving_load_ss.toml", {"beam.elements_per_span=32", fmt::format("load.speed=\"{} m/s\"", v)});
  const RunSummary r = run_with_estimate(spec);
  ASSERT_TRUE(r.error_estimate);
  const double e = estimate(r, "midspan").impact_factor->error;
  std::printf("[ measured ] 32 elements, alpha 0.5: IF error estimate %.3e\n", e);
  EXPECT_LT(e, 1e-5);
  EXPECT_GT(e, 0.0);  // it is measured, not assumed
}

TEST(ErrorEstimatePlan, ExactMethodTakesThreeMeshesAndNoTightRun) {
  const CaseSpec spec = load_case(cases + "moving_load_ss.toml", {});
  const ErrorEstimatePlan plan = plan_error_estimate(spec);
  EXPECT_EQ(plan.elements_per_span, (std::vector<int>{4, 8, 16}));
  ASSERT_EQ(plan.refined.size(), 2u);
  EXPECT_EQ(plan.refined[1].beam.elements_per_span, 16);
  EXPECT_FALSE(plan.refined[0].output.error_estimate);  // a refined run does not estimate again
  EXPECT_FALSE(plan.tight);
}

TEST(ErrorEstimatePlan, StepIntegratedRunTakesTwoMeshesAndATenthOfItsTolerances) {
  const CaseSpec spec = load_case(cases + "bridge_3span_vehicle.toml", {});
  const ErrorEstimatePlan plan = plan_error_estimate(spec);
  EXPECT_EQ(plan.elements_per_span, (std::vector<int>{4, 8}));
  ASSERT_TRUE(plan.tight);
  EXPECT_EQ(plan.tight->beam.elements_per_span, 4);
  EXPECT_DOUBLE_EQ(plan.tight->integrator.rtol, 0.1 * spec.integrator.rtol);
  EXPECT_DOUBLE_EQ(plan.tight->integrator.atol, 0.1 * spec.integrator.atol);
  // Three meshes when asked.
  const CaseSpec three = load_case(cases + "bridge_3span_vehicle.toml", {"output.error_estimate_meshes=3"});
  EXPECT_EQ(plan_error_estimate(three).elements_per_span, (std::vector<int>{4, 8, 16}));
}

// A modal beam's truncation is measured, not taken for a mesh error: the case's mesh again on
// the full FE model (same method and tolerances); a full FE case has no such run.
TEST(ErrorEstimatePlan, ModalBeamIsRunAgainOnTheFullFeModelAndAFullFeBeamIsNot) {
  const CaseSpec modal = load_case(cases + "bridge_3span_vehicle.toml", {});
  ASSERT_TRUE(modal.reduction.enabled);
  const ErrorEstimatePlan plan = plan_error_estimate(modal);
  ASSERT_TRUE(plan.full_model);
  EXPECT_FALSE(plan.full_model->reduction.enabled);
  EXPECT_EQ(plan.full_model->beam.elements_per_span, modal.beam.elements_per_span);
  EXPECT_DOUBLE_EQ(plan.full_model->integrator.rtol, modal.integrator.rtol);
  EXPECT_FALSE(plan.full_model->output.error_estimate);
  for (const CaseSpec& c : plan.refined) EXPECT_TRUE(c.reduction.enabled);  // the meshes refine the modal beam
  const CaseSpec full = load_case(cases + "bridge_3span_vehicle.toml", {"beam.reduction.enabled=false"});
  EXPECT_FALSE(plan_error_estimate(full).full_model);
}

TEST(ErrorEstimatePlan, MeshCountOutsideTwoOrThreeIsRefusedWithItsKey) {
  for (const char* bad : {"output.error_estimate_meshes=1", "output.error_estimate_meshes=4"}) {
    try {
      (void)load_case(cases + "moving_load_ss.toml", {bad});
      ADD_FAILURE() << bad << " was accepted";
    } catch (const CaseError& e) {
      EXPECT_NE(std::string(e.what()).find("output.error_estimate_meshes"), std::string::npos) << e.what();
    }
  }
}

TEST(ErrorEstimatePlan, RigidBridgeHasNoMeshToRefine) {
  const CaseSpec spec = load_case(cases + "bridge_3span_braking.toml", {"bridge.rigid=true"});
  try {
    (void)plan_error_estimate(spec);
    ADD_FAILURE() << "a rigid bridge was accepted";
  } catch (const CaseError& e) {
    EXPECT_EQ(e.key_path(), "output.error_estimate");
  }
}

// output.error_tolerance at its edge: an estimate equal to the tolerance passes, one just above
// it is warned about, naming the key, the probe and both numbers.
TEST(ErrorEstimateTolerance, EstimateEqualToTheToleranceIsNotWarnedAndOneAboveItIs) {
  CaseSpec spec = load_case(cases + "moving_load_ss.toml", {"output.error_tolerance=0.005"});
  RunSummary r;
  ProbeSummary p;
  p.probe.name = "midspan";
  p.quantity = "deflection";
  p.max = {0.0, 0.0};
  p.min = {-1e-4, 0.0};
  p.impact_factor = Extreme{1.25, 0.0};
  r.probes.push_back(p);
  ErrorEstimate e;
  ProbeErrorEstimate pe;
  pe.probe = "midspan";
  pe.impact_factor = QuantityError{0.005 * 1.25, 0.005 * 1.25, 0.0, 1.25};
  pe.min.error = 0.005 * 1e-4;
  e.probes.push_back(pe);
  r.error_estimate = e;
  auto tolerance_warnings = [&] {
    int n = 0;
    for (const PhysicsWarning& w : physics_warnings_after(spec, r)) n += w.key == "output.error_tolerance" ? 1 : 0;
    return n;
  };
  EXPECT_EQ(tolerance_warnings(), 0) << "an estimate at the tolerance passes";
  r.error_estimate->probes[0].impact_factor->error = std::nextafter(0.005 * 1.25, 1.0) * (1.0 + 1e-12);
  EXPECT_EQ(tolerance_warnings(), 1);
  r.error_estimate->probes[0].min.error = 0.006 * 1e-4;
  EXPECT_EQ(tolerance_warnings(), 2);
  spec.output.error_tolerance.reset();
  EXPECT_EQ(tolerance_warnings(), 0) << "no tolerance, no warning";
}

}  // namespace
}  // namespace vbi
