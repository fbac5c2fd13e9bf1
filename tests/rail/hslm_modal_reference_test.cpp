// HSLM-A1 over a simply supported 20 m bridge, by vbi's exact modal method on the FE beam,
// against an independent solution written here: the continuous beam's own sine modes
// (ω_n = (nπ/L)² √(EI/m), φ_n = √(2/(mL)) sin(nπx/L)), each modal equation integrated by
// classical Runge–Kutta with a fixed small step, the axle forces evaluated at every stage.
// Nothing is shared with vbi but the train's axle list.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "vbi/case/load_case.hpp"
#include "vbi/rail/hslm.hpp"
#include "vbi/simulate/run.hpp"

namespace vbi {
namespace {

constexpr double L = 20.0, EI = 8.0e10, mass = 25000.0, zeta = 0.01;

// The reference: modes 1 and 3 (mode 2 has a node at mid-span; the EN 1990 cut-off,
// f₃ = 9 f₁, counts modes 1 to 3). Peak |ẅ(L/2)| and |w(L/2)| over the run.
struct Peaks {
  double acc = 0.0, defl = 0.0;
};

Peaks sine_mode_reference(const Train& train, double v, double t_end, double dt) {
  const double pi = std::numbers::pi;
  const int modes[] = {1, 3};
  Peaks peaks;
  const double norm = std::sqrt(2.0 / (mass * L));
  struct Mode {
    double omega, q = 0.0, dq = 0.0, at_mid;
    int n;
  };
  std::vector<Mode> m;
  for (int n : modes) m.push_back({std::pow(n * pi / L, 2) * std::sqrt(EI / mass), 0.0, 0.0, norm * std::sin(n * pi / 2), n});
  auto force = [&](int n, double t) {  // generalized force of mode n: Σ −P φ_n(x_k(t)) (down −)
    double f = 0.0;
    for (const auto& a : train.axles) {
      const double x = v * t - a.behind_first_m;
      if (x > 0.0 && x < L) f -= a.force_N * norm * std::sin(n * pi * x / L);
    }
    return f;
  };
  const auto steps = static_cast<long>(std::ceil(t_end / dt));
  for (long s = 0; s < steps; ++s) {
    const double t = static_cast<double>(s) * dt;
    double acc = 0.0, defl = 0.0;
    for (Mode& md : m) {
      const double w2 = md.omega * md.omega, c = 2 * zeta * md.omega;
      auto rhs = [&](double tt, double q, double dq) { return force(md.n, tt) - c * dq - w2 * q; };
      const double k1q = md.dq, k1v = rhs(t, md.q, md.dq);
      const double k2q = md.dq + 0.5 * dt * k1v, k2v = rhs(t + 0.5 * dt, md.q + 0.5 * dt * k1q, md.dq + 0.5 * dt * k1v);
      const double k3q = md.dq + 0.5 * dt * k2v, k3v = rhs(t + 0.5 * dt, md.q + 0.5 * dt * k2q, md.dq + 0.5 * dt * k2v);
      const double k4q = md.dq + dt * k3v, k4v = rhs(t + dt, md.q + dt * k3q, md.dq + dt * k3v);
      md.q += dt / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
      md.dq += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
      acc += md.at_mid * rhs(t + dt, md.q, md.dq);
      defl += md.at_mid * md.q;
    }
    peaks.acc = std::max(peaks.acc, std::abs(acc));
    peaks.defl = std::max(peaks.defl, std::abs(defl));
  }
  return peaks;
}

// vbi: the same bridge from a case text, 20 elements, ζ = 1 % at modes 1 and 3, the mid-span
// acceleration counting the modes up to f₃ (1.01 f₃ keeps mode 3 and drops mode 4 at 16 f₁).
RunSummary vbi_run(double v, double after_exit) {
  const std::string text = R"(
[beam]
elements_per_span = 20
supports = ["pinned", "roller"]
[beam.section]
EI = 8.0e10
E = 35e9
A = 8.0
mass_per_length = 25000
[beam.damping]
ratios = [0.01, 0.01]
modes = [1, 3]
[[beam.spans]]
length = 20
[load]
kind = "train"
train = "HSLM-A1"
speed = )" + std::to_string(v) + R"(
[integrator]
method = "exact"
[output]
after_exit = )" + std::to_string(after_exit) + R"(
[[probes]]
name = "acc"
quantity = "acceleration"
x = 10
cutoff = 64.3
[[probes]]
name = "defl"
x = 10
)";
  const CaseSpec spec = load_case_from_string(text, "hslm_reference.toml");
  return run_simulation(make_simulation(spec, std::make_shared<const BeamModel>(BeamModel::build(spec.beam))), nullptr);
}

double peak(const ProbeSummary& p) { return std::max(std::abs(p.max.value), std::abs(p.min.value)); }

// f₁ = (π/2L²) √(EI/m) = 7.0686 Hz; HSLM-A1's second resonance f₁ D / 2 = 63.62 m/s (D = 18 m)
// and a speed between resonances, 75 m/s. The tolerance, 0.5 %, is the issue's; the two models
// differ by the FE discretisation of modes 1 and 3 (20 elements: frequencies within 1e-6) and
// the reference's step (dt = 5e-5 s: 285 steps per period of mode 3, a peak sampled within
// 6e-5 and RK4's phase error below 1e-6 per period).
TEST(HslmModalReference, ResonantAndNonResonantSpeedsMatchAnIndependentSineModeSolution) {
  const Train a1 = hslm_a_train(1);
  const double f1 = std::numbers::pi / (2 * L * L) * std::sqrt(EI / mass);
  for (const double v : {f1 * 18.0 / 2, 75.0}) {
    const double after = 1.0;
    const RunSummary r = vbi_run(v, after);
    ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
    ASSERT_EQ(r.probes[0].modes_counted, 3);
    const double t_end = (a1.length_m() + L) / v + after;
    const Peaks ref = sine_mode_reference(a1, v, t_end, 5e-5);
    std::printf("v = %.3f m/s: acceleration vbi / reference - 1 = %.2e, deflection %.2e\n", v, peak(r.probes[0]) / ref.acc - 1, peak(r.probes[1]) / ref.defl - 1);
    EXPECT_NEAR(peak(r.probes[0]) / ref.acc, 1.0, 5e-3) << "v = " << v << ": vbi " << peak(r.probes[0]) << ", reference " << ref.acc;
    // Deflection: vbi counts every FE mode (the higher ones add a quasi-static 1/n⁴ share, under
    // 0.3 % at mid-span: 1/5⁴ + 1/7⁴ + ... relative to mode 1), so the same 0.5 %.
    EXPECT_NEAR(peak(r.probes[1]) / ref.defl, 1.0, 5e-3) << "v = " << v << ": vbi " << peak(r.probes[1]) << ", reference " << ref.defl;
  }
}

}  // namespace
}  // namespace vbi
