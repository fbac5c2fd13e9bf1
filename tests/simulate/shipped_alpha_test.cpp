// The shipped 3-span vehicle cases run the generalised-α method (issue 24: defaults that are
// fast and converged). Each shipped file, as vbi run reads it, against the same file at BDF
// rtol = atol = 1e-8 (the full FE model, the tight reference): the bounds are 0.5 % on
// every impact factor and 1 ms on the braking stop.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "vbi/case/case_spec.hpp"
#include "vbi/case/load_case.hpp"
#include "vbi/simulate/run.hpp"
#include "vbi/simulate/vehicle_bridge_system.hpp"

namespace vbi {
namespace {

RunSummary run_case(const std::string& file, const std::vector<std::string>& overrides) {
  const CaseSpec spec = load_case(std::string(VBI_SOURCE_DIR) + "/cases/" + file, overrides);
  const BeamModel beam = BeamModel::build(spec.beam);
  return run_vehicle_simulation(make_vehicle_simulation(spec, beam), nullptr);
}

const std::vector<std::string> tight_bdf{"integrator.method=\"bdf\"", "integrator.rtol=1e-8", "integrator.atol=1e-8"};

// Measured: the three mid-span impact factors 3.0e-5, 9.6e-5 and 7.4e-4 relative from the
// reference (alpha, rtol 1e-3: 1,984 steps; BDF 1e-8: 50,755).
TEST(ShippedAlpha, ThreeSpanVehicleImpactFactorsMatchTightBdf) {
  const RunSummary shipped = run_case("bridge_3span_vehicle.toml", {});
  const RunSummary ref = run_case("bridge_3span_vehicle.toml", tight_bdf);
  ASSERT_EQ(shipped.status, RunStatus::Ok) << shipped.message;
  ASSERT_EQ(ref.status, RunStatus::Ok) << ref.message;
  EXPECT_EQ(load_case(std::string(VBI_SOURCE_DIR) + "/cases/bridge_3span_vehicle.toml", {}).integrator.method,
            IntegrationMethod::GeneralizedAlpha);
  int compared = 0;
  for (std::size_t p = 0; p < ref.probes.size(); ++p) {
    if (!ref.probes[p].impact_factor) continue;
    ASSERT_TRUE(shipped.probes[p].impact_factor.has_value());
    const double a = shipped.probes[p].impact_factor->value, r = ref.probes[p].impact_factor->value;
    std::printf("[ measured ] %s: IF %.6f (BDF 1e-8: %.6f, %.1e); %ld steps against %ld\n",
                ref.probes[p].probe.name.c_str(), a, r, a / r - 1.0, shipped.stats.steps, ref.stats.steps);
    EXPECT_NEAR(a / r, 1.0, 5e-3) << ref.probes[p].probe.name;
    ++compared;
  }
  EXPECT_EQ(compared, 3);
}

// Measured: the stop 0.38 ms after the reference's (alpha, rtol 1e-4: 8,710 steps; BDF 1e-8:
// 87,932).
TEST(ShippedAlpha, ThreeSpanBrakingStopsAtTheTimeOfTightBdf) {
  const RunSummary shipped = run_case("bridge_3span_braking.toml", {});
  const RunSummary ref = run_case("bridge_3span_braking.toml", tight_bdf);
  ASSERT_EQ(shipped.status, RunStatus::Ok) << shipped.message;
  ASSERT_EQ(ref.status, RunStatus::Ok) << ref.message;
  ASSERT_TRUE(shipped.stop_time_s.has_value() && ref.stop_time_s.has_value());
  std::printf("[ measured ] stop at %.6f s (BDF 1e-8: %.6f s); %ld steps against %ld\n", *shipped.stop_time_s,
              *ref.stop_time_s, shipped.stats.steps, ref.stats.steps);
  EXPECT_NEAR(*shipped.stop_time_s, *ref.stop_time_s, 1e-3);
  for (std::size_t p = 0; p < ref.probes.size(); ++p) {
    if (!ref.probes[p].impact_factor) continue;
    EXPECT_NEAR(shipped.probes[p].impact_factor->value / ref.probes[p].impact_factor->value, 1.0, 5e-3)
        << ref.probes[p].probe.name;
  }
}

// cases/moving_mass_ss.toml (Hertz contact) and the same with continuous contact (a rigid
// contact: the dense Jacobian, chosen because the case does not name `linear`), each against
// BDF at 1e-8 on the same model (Adams at 1e-8 agrees with it to 1e-7). Measured: the impact
// factor 7.9e-5 and 1.1e-4 relative, the contact force's extremes within 3.2e-5 and 1.6e-3 (the
// contact force is an acceleration-level quantity). Bounds: 0.5 % on both.
TEST(ShippedAlpha, MovingMassMatchesTightBdfWithHertzAndContinuousContact) {
  for (const char* contact : {"hertz", "continuous"}) {
    const std::vector<std::string> with{std::string("load.contact=\"") + contact + "\""};
    std::vector<std::string> tight = tight_bdf;
    tight.push_back(with.front());
    const CaseSpec shipped_case = load_case(std::string(VBI_SOURCE_DIR) + "/cases/moving_mass_ss.toml", with);
    EXPECT_EQ(shipped_case.integrator.method, IntegrationMethod::GeneralizedAlpha);
    const BeamModel beam = BeamModel::build(shipped_case.beam);
    const RunSummary shipped = run_simulation(make_simulation(shipped_case, beam), nullptr);
    const CaseSpec ref_case = load_case(std::string(VBI_SOURCE_DIR) + "/cases/moving_mass_ss.toml", tight);
    const RunSummary ref = run_simulation(make_simulation(ref_case, beam), nullptr);
    ASSERT_EQ(shipped.status, RunStatus::Ok) << shipped.message;
    ASSERT_EQ(ref.status, RunStatus::Ok) << ref.message;
    for (std::size_t p = 0; p < ref.probes.size(); ++p) {
      const auto& a = shipped.probes[p];
      const auto& r = ref.probes[p];
      if (r.impact_factor) {
        std::printf("[ measured ] %s, %s: IF %.7f (BDF 1e-8: %.7f, %.1e); %ld steps against %ld\n", contact,
                    r.probe.name.c_str(), a.impact_factor->value, r.impact_factor->value,
                    a.impact_factor->value / r.impact_factor->value - 1.0, shipped.stats.steps, ref.stats.steps);
        EXPECT_NEAR(a.impact_factor->value / r.impact_factor->value, 1.0, 5e-3) << contact;
      }
      if (r.probe.quantity == ProbeQuantity::ContactForce) {
        std::printf("[ measured ] %s: contact force %.6g..%.6g N (BDF 1e-8: %.6g..%.6g N)\n", contact, a.min.value,
                    a.max.value, r.min.value, r.max.value);
        EXPECT_NEAR(a.max.value / r.max.value, 1.0, 5e-3) << contact;
        EXPECT_NEAR(a.min.value / r.min.value, 1.0, 5e-3) << contact;
      }
    }
  }
}

}  // namespace
}  // namespace vbi
