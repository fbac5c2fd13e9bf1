// The shipped 3-span vehicle cases run the generalised-α method on a modal beam (issue 24:
// defaults that are fast and converged). Each shipped file, as vbi run reads it, against the
// same file on the full FE model at BDF rtol = atol = 1e-8 (the tight reference): the issue's
// bounds are 0.5 % on every impact factor and 1 ms on the braking stop.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "vbi/case/case_spec.hpp"
#include "vbi/case/load_case.hpp"
#include "vbi/simulate/run.hpp"
#include "vbi/simulate/vehicle_bridge_system.hpp"

namespace vbi {
namespace {

RunSummary run_case(const std::string& file, const std::vector<std::string>& overrides) {
  const CaseSpec spec = load_case(std::string(VBI_SOURCE_DIR) + "/cases/" + file, overrides);
  const auto beam = std::make_shared<const BeamModel>(BeamModel::build(spec.beam));
  return run_vehicle_simulation(make_vehicle_simulation(spec, beam), nullptr);
}

const std::vector<std::string> tight_bdf{"integrator.method=\"bdf\"", "integrator.rtol=1e-8", "integrator.atol=1e-8"};
// The same on the full FE model, for the files that ship a modal beam.
const std::vector<std::string> tight_full_fe_bdf{"beam.reduction.enabled=false", "integrator.method=\"bdf\"",
                                                 "integrator.rtol=1e-8", "integrator.atol=1e-8"};

// A shipped file's beam is the modal beam cut at 1.5 times the wheel hop (250 Hz).
void expect_modal_beam_cut_at_250_Hz(const std::string& file) {
  const CaseSpec spec = load_case(std::string(VBI_SOURCE_DIR) + "/cases/" + file, {});
  EXPECT_EQ(spec.integrator.method, IntegrationMethod::GeneralizedAlpha) << file;
  EXPECT_TRUE(spec.reduction.enabled) << file;
  EXPECT_DOUBLE_EQ(spec.reduction.cutoff_Hz, 250.0) << file;
}

// Measured: the three mid-span impact factors -5.6e-4, -6.8e-4 and +1.1e-3 relative from the
// reference (alpha, rtol 3e-4, on the 15 modes up to 250 Hz: 1,560 steps; BDF 1e-8 on full FE:
// 50,750). Of that, the modal truncation (the same modal beam at BDF 1e-8): -5.7e-4, -5.6e-4,
// -1.8e-4. (Full FE at alpha rtol 1e-3, shipped before: 4e-7, 1.3e-5, 6.0e-4 in 2,030 steps.)
TEST(ShippedAlpha, ThreeSpanVehicleImpactFactorsMatchTightBdf) {
  const RunSummary shipped = run_case("bridge_3span_vehicle.toml", {});
  const RunSummary ref = run_case("bridge_3span_vehicle.toml", tight_full_fe_bdf);
  ASSERT_EQ(shipped.status, RunStatus::Ok) << shipped.message;
  ASSERT_EQ(ref.status, RunStatus::Ok) << ref.message;
  expect_modal_beam_cut_at_250_Hz("bridge_3span_vehicle.toml");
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

// Measured: the stop 0.12 ms after the reference's (alpha, rtol 1e-4, rho_infinity 0.3, on the
// 17 modes up to 250 Hz with the longitudinal ones: 2,451 steps; at the default 0.5: 0.34 ms,
// 5,130 steps; BDF 1e-8 on full FE: 85,505), the impact factors within 5.8e-4 (the modal beam at
// BDF 1e-8: the stop 0.45 ms later, 1.0e-3). (Full FE at alpha, shipped before: 0.21 ms, 3.5e-4
// in 5,391 steps.) It moves by a few tenths of a millisecond with the Newton matrix's history: the locked
// wheel's stop is a root of the rolling speed, whose slope at the stop is small.
TEST(ShippedAlpha, ThreeSpanBrakingStopsAtTheTimeOfTightBdf) {
  const RunSummary shipped = run_case("bridge_3span_braking.toml", {});
  const RunSummary ref = run_case("bridge_3span_braking.toml", tight_full_fe_bdf);
  expect_modal_beam_cut_at_250_Hz("bridge_3span_braking.toml");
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

// cases/bridge_3span_rough.toml (ISO class C; α at rtol = atol = 1e-3 on the modal beam of the
// 3-span vehicle case, 15 modes up to 250 Hz and the static correction) against the full FE
// model at BDF rtol = atol = 1e-6 (its model and method until now), seeds 1-10, the free
// vibration after the exit cut to 0.05 s to keep it cheap (both runs alike). One crossing is a
// chaotic sample, not a converged number (the bouncing steel wheels; docs/validation.md: seed 7
// at rtol 1e-6, 1e-7, 1e-8 gives mid2 2.62, 2.33, 1.83; any change of the step sequence draws
// new samples), so statistics are compared: each mid-span impact factor's mean within three
// standard errors of a difference of 10-sample means, 3 sqrt((s_a² + s_b²) / 10) (99.7 % for
// independent samples: a bias above ~25 % of the mean fails), and the standard deviations
// within a factor 2.5 (the F test's 99 % point on the variances for 9 and 9 degrees of freedom
// is 6.54). Measured (this file's runs): means 1.92, 2.25, 2.13 against 2.09, 2.26, 2.27
// (differences -1.21, -0.03, -0.89 standard errors), standard deviations 0.32, 0.48, 0.39
// against 0.31, 0.57, 0.31; about 12,000 steps against 73,000 a seed. (Cut at the hop itself,
// 166 Hz: -0.63, +0.54, -0.40 in 7,600 steps; α on the full FE model, shipped before: 41,000
// steps, means 2.08, 2.51, 2.09.)
TEST(ShippedAlpha, RoughRoadImpactFactorStatisticsOverTenSeedsMatchBdf) {
  expect_modal_beam_cut_at_250_Hz("bridge_3span_rough.toml");
  constexpr int seeds = 10;
  std::vector<std::vector<double>> alpha, bdf;  // [probe][seed]
  auto collect = [&](const std::vector<std::string>& extra, std::vector<std::vector<double>>& into) {
    for (int seed = 1; seed <= seeds; ++seed) {
      std::vector<std::string> overrides{"profile.seed=" + std::to_string(seed), "output.after_exit=\"0.05 s\""};
      overrides.insert(overrides.end(), extra.begin(), extra.end());
      const RunSummary r = run_case("bridge_3span_rough.toml", overrides);
      ASSERT_EQ(r.status, RunStatus::Ok) << "seed " << seed << ": " << r.message;
      std::size_t k = 0;
      for (const ProbeSummary& p : r.probes) {
        if (!p.impact_factor || p.probe.name.rfind("mid", 0) != 0) continue;
        if (into.size() <= k) into.emplace_back();
        into[k++].push_back(p.impact_factor->value);
      }
    }
  };
  collect({}, alpha);
  collect({"beam.reduction.enabled=false", "integrator.method=\"bdf\"", "integrator.rtol=1e-6",
           "integrator.atol=1e-6"},
          bdf);
  ASSERT_EQ(alpha.size(), 3u);
  ASSERT_EQ(bdf.size(), 3u);
  auto mean = [](const std::vector<double>& v) {
    double s = 0.0;
    for (double x : v) s += x;
    return s / static_cast<double>(v.size());
  };
  auto stddev = [&](const std::vector<double>& v) {
    const double m = mean(v);
    double s = 0.0;
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / static_cast<double>(v.size() - 1));
  };
  for (std::size_t k = 0; k < 3; ++k) {
    const double ma = mean(alpha[k]), mb = mean(bdf[k]), sa = stddev(alpha[k]), sb = stddev(bdf[k]);
    const double standard_error = std::sqrt((sa * sa + sb * sb) / seeds);
    std::printf("[ measured ] mid%zu: IF %.4f +- %.4f (BDF 1e-6: %.4f +- %.4f), difference %.2f standard errors\n",
                k + 1, ma, sa, mb, sb, (ma - mb) / standard_error);
    EXPECT_LE(std::abs(ma - mb), 3.0 * standard_error) << "mid" << k + 1;
    EXPECT_LE(sa / sb, 2.5) << "mid" << k + 1;
    EXPECT_GE(sa / sb, 0.4) << "mid" << k + 1;
  }
}

// cases/moving_mass_ss.toml (Hertz contact) and the same with continuous contact (a rigid
// contact: the dense Jacobian, chosen because the case does not name `linear`), each against
// BDF at 1e-8 on the same model (Adams at 1e-8 agrees with it to 1e-7). Measured (rho_infinity
// 0.3, 5,145 and 5,520 steps): the impact factor 2.2e-4 and 8.3e-4 relative, the contact force's
// extremes within 1.7e-4 and 2.4e-3 (the contact force is an acceleration-level quantity; at the
// default 0.5, 9,236 steps: 5.9e-5 and 1.1e-4, 3.2e-5 and 1.6e-3). Bounds: 0.5 % on both.
TEST(ShippedAlpha, MovingMassMatchesTightBdfWithHertzAndContinuousContact) {
  for (const char* contact : {"hertz", "continuous"}) {
    const std::vector<std::string> with{std::string("load.contact=\"") + contact + "\""};
    std::vector<std::string> tight = tight_bdf;
    tight.push_back(with.front());
    const CaseSpec shipped_case = load_case(std::string(VBI_SOURCE_DIR) + "/cases/moving_mass_ss.toml", with);
    EXPECT_EQ(shipped_case.integrator.method, IntegrationMethod::GeneralizedAlpha);
    const auto beam = std::make_shared<const BeamModel>(BeamModel::build(shipped_case.beam));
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
