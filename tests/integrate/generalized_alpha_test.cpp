// The first-order generalised-α stepper on problems with closed-form solutions. Every bound is
// derived next to its assertion; measured step counts and costs go to the test output
// (RecordProperty and one printed line per test).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/LU>

#include "vbi/integrate/generalized_alpha.hpp"

namespace vbi {
namespace {

constexpr double kPi = std::numbers::pi;

void record(const std::string& name, double value) {
  ::testing::Test::RecordProperty(name, std::to_string(value));
  std::printf("    %s = %.6g\n", name.c_str(), value);
}

// Undamped oscillator x'' = −ω² x as y = (x, v): x = cos(ωt) from (1, 0).
class Oscillator final : public OdeSystem {
 public:
  explicit Oscillator(double omega) : omega_(omega) {}
  [[nodiscard]] Eigen::Index size() const override { return 2; }
  void rhs(double, const ConstVectorRef& y, VectorRef ydot) override {
    ydot[0] = y[1];
    ydot[1] = -omega_ * omega_ * y[0];
  }

 private:
  double omega_;
};

// The exact flow of the oscillator over h.
Vector rotate(const Vector& y, double omega, double h) {
  Vector out(2);
  const double c = std::cos(omega * h), s = std::sin(omega * h);
  out[0] = c * y[0] + s * y[1] / omega;
  out[1] = -omega * s * y[0] + c * y[1];
  return out;
}

GeneralizedAlphaOptions options_for(double rho, double rtol, const Vector& scales) {
  GeneralizedAlphaOptions o;
  o.rho_infinity = rho;
  o.rtol = rtol;
  o.atol = rtol * scales;
  return o;
}

Vector oscillator_scales(double omega) {
  Vector s(2);
  s << 1.0, omega;  // displacement 1, velocity ω: the natural scales of x = cos(ωt)
  return s;
}

// Fixed steps: the error test is made irrelevant (rtol = atol = 1) and max_step pins h.
GeneralizedAlphaOptions fixed_step(double rho, double h) {
  GeneralizedAlphaOptions o;
  o.rho_infinity = rho;
  o.rtol = 1.0;
  o.atol = Vector::Ones(2);
  o.initial_step = h;
  o.max_step = h;
  return o;
}

Vector start() {
  Vector y(2);
  y << 1.0, 0.0;
  return y;
}

TEST(GeneralizedAlphaCoefficients, MatchTheParametrisationAndTheDerivedConstants) {
  const auto c0 = generalized_alpha_coefficients(0.0);
  EXPECT_DOUBLE_EQ(c0.alpha_m, 1.5);
  EXPECT_DOUBLE_EQ(c0.alpha_f, 1.0);
  EXPECT_DOUBLE_EQ(c0.gamma, 1.0);
  EXPECT_DOUBLE_EQ(c0.error_constant, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(c0.first_step_error_constant, 1.0 / 18.0);
  EXPECT_DOUBLE_EQ(c0.first_step_estimate_ratio, 8.0 / 9.0);
  const auto c1 = generalized_alpha_coefficients(1.0);  // the trapezoidal rule
  EXPECT_DOUBLE_EQ(c1.alpha_m, 0.5);
  EXPECT_DOUBLE_EQ(c1.alpha_f, 0.5);
  EXPECT_DOUBLE_EQ(c1.error_constant, 1.0 / 12.0);
  EXPECT_DOUBLE_EQ(c1.first_step_error_constant, 1.0 / 12.0);
  EXPECT_DOUBLE_EQ(c1.derivative_lag, 0.0);
  EXPECT_DOUBLE_EQ(generalized_alpha_coefficients(0.5).error_constant, 1.0 / 9.0);
  EXPECT_THROW((void)generalized_alpha_coefficients(1.5), std::invalid_argument);
}

// With fixed h the principal root is e^{iθ} + E (iθ)³, θ = ωh: a phase lag of E θ³ per step, so
// after N steps the phase error is N E θ³ = E ω³ h² T. Measured against that prediction this
// checks E and second order at once.
TEST(GeneralizedAlphaOscillator, FixedStepPhaseErrorIsTheDerivedConstantTimesHSquared) {
  const double omega = 2.0 * kPi, T = 10.0;
  for (double rho : {0.0, 0.5, 1.0}) {
    double previous = 0.0;
    for (double h : {0.01, 0.005}) {
      Oscillator system(omega);
      GeneralizedAlphaStepper stepper(system, 0.0, start(), fixed_step(rho, h));
      ASSERT_EQ(stepper.advance(T, T), AdvanceResult::ReachedStop);
      const Vector& y = stepper.state();
      const double phase = std::atan2(-y[1] / omega, y[0]);  // exact: ωT = 20π ≡ 0
      const double lag = -phase;
      const double predicted = stepper.coefficients().error_constant * std::pow(omega, 3) * h * h * T;
      std::printf("    rho %.1f h %.4f: phase lag %.6e predicted %.6e\n", rho, h, lag, predicted);
      // The next terms are O(θ²) relative (θ ≤ 0.063: measured ≤ 0.7 %) plus the start-up step
      // (one step's O(θ³), 1/1000 of the total): 2 % holds them with margin.
      EXPECT_NEAR(lag / predicted, 1.0, 0.02) << "rho " << rho << " h " << h;
      if (previous != 0.0) {
        EXPECT_NEAR(previous / lag, 4.0, 0.08) << "second order: halving h quarters the error";
      }
      previous = lag;
    }
  }
}


// The true local error of a step is y_{n+1} − Φ(h) y_n (Φ: the exact flow from the computed
// y_n); the estimate is E h³ q''. Both in the error test's weighted RMS norm, step by step. The
// first step uses the first-step constants (E1 / K): exact to leading order. The second and
// third carry the start-up transient of ẏ (decaying with the parasitic root: 1/3 at ρ∞ = 0,
// −0.2 at 0.5); from then on the quadratic through three derivative values is an O(h)-accurate
// y''', and step-size changes add O(Δh/h): measured 0.91-1.10, asserted within ±15 %.
TEST(GeneralizedAlphaOscillator, ErrorEstimateTracksTheTrueLocalError) {
  const double omega = 2.0 * kPi;
  for (double rho : {0.0, 0.5, 1.0}) {
    Oscillator system(omega);
    const GeneralizedAlphaOptions o = options_for(rho, 1e-6, oscillator_scales(omega));
    GeneralizedAlphaStepper stepper(system, 0.0, start(), o);
    Vector before = stepper.state(), weighted(2);
    std::vector<double> ratios;
    while (stepper.time() < 5.0) {
      const double t0 = stepper.time();
      stepper.advance(5.0, 5.0, true);
      const double h = stepper.time() - t0;
      const Vector truth = stepper.state() - rotate(before, omega, h);
      const Vector w = (o.rtol * before.array().abs() + o.atol.array()).inverse();
      const double true_norm = std::sqrt((truth.array() * w.array()).square().mean());
      stepper.weighted_local_errors(weighted);
      ratios.push_back(std::sqrt(weighted.array().square().mean()) / true_norm);
      before = stepper.state();
    }
    const auto [lo, hi] = std::minmax_element(ratios.begin() + 3, ratios.end());
    std::printf("    rho %.1f: %zu steps; estimate / true: first %.3f, second %.3f, then %.3f..%.3f\n", rho,
                ratios.size(), ratios[0], ratios[1], *lo, *hi);
    EXPECT_NEAR(ratios[0], 1.0, 0.02) << "rho " << rho;
    EXPECT_GT(ratios[1], 0.85) << "start-up transient: may overestimate (2.7 at rho 0), never underestimate much";
    EXPECT_LT(ratios[1], 3.0);
    EXPECT_GT(*lo, 0.85) << "rho " << rho;
    EXPECT_LT(*hi, 1.15) << "rho " << rho;
  }
}

// Linear y' = J y + F(t) with a known J: two unit masses with stiffness K = Q diag(ω1², ω2²) Qᵀ
// mixed by a rotation Q and damping c, y = (x1, x2, v1, v2), force F sin(3t) on the first mass.
// With `own_solver` it solves (I − γJ) x = b itself (Eigen LU), as a structured system would.
class TwoMassSystem final : public OdeSystem {
 public:
  TwoMassSystem(double omega1, double omega2, double damping, double force, bool own_solver)
      : force_(force), own_solver_(own_solver), jac_(Eigen::MatrixXd::Zero(4, 4)) {
    const double a = 0.6;
    q_ << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
    const Eigen::Matrix2d k = q_ * Eigen::Vector2d(omega1 * omega1, omega2 * omega2).asDiagonal() * q_.transpose();
    jac_.topRightCorner(2, 2).setIdentity();
    jac_.bottomLeftCorner(2, 2) = -k;
    jac_.bottomRightCorner(2, 2) = -damping * Eigen::Matrix2d::Identity();
  }
  [[nodiscard]] Eigen::Index size() const override { return 4; }
  void rhs(double t, const ConstVectorRef& y, VectorRef ydot) override {
    ydot = jac_ * y;
    ydot[2] += force_ * std::sin(3.0 * t);
  }
  [[nodiscard]] bool has_newton_solver() const override { return own_solver_; }
  void prepare_newton(double, const ConstVectorRef&, double gamma, NewtonSetup) override {
    ++prepares;
    lu_.compute(Eigen::MatrixXd::Identity(4, 4) - gamma * jac_);
  }
  void solve_newton(VectorRef b) override { b = lu_.solve(Vector(b)); }
  [[nodiscard]] const Eigen::Matrix2d& modes() const { return q_; }
  long prepares = 0;

 private:
  double force_;
  bool own_solver_;
  Eigen::Matrix2d q_;
  Eigen::MatrixXd jac_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
};

// Global error at fixed T under local error control: the local error per step is ~rtol, so
// h ∝ rtol^(1/3) and the global error ~ (T/h) rtol ∝ rtol^(2/3): a decade of rtol divides the
// error by 10^(2/3) = 4.64 and multiplies the steps by 10^(1/3) = 2.15 for a second-order
// method (first order: 10^(1/2) = 3.16 for both).
TEST(GeneralizedAlphaOscillator, ConvergesAtSecondOrderAsRtolFalls) {
  const double omega = 2.0 * kPi, T = 5.0;
  for (double rho : {0.0, 0.5, 1.0}) {
    std::vector<double> errors, steps;
    for (double rtol : {1e-5, 1e-6, 1e-7, 1e-8}) {
      Oscillator system(omega);
      GeneralizedAlphaStepper stepper(system, 0.0, start(), options_for(rho, rtol, oscillator_scales(omega)));
      ASSERT_EQ(stepper.advance(T, T), AdvanceResult::ReachedStop);
      errors.push_back(std::hypot(stepper.state()[0] - 1.0, stepper.state()[1] / omega));
      const IntegratorStats st = stepper.stats();
      steps.push_back(static_cast<double>(st.steps));
      std::printf("    rho %.1f rtol %.0e: error %.3e, %ld steps, %.3f rhs/step, %.3f Newton iterations/step, "
                  "%ld setups, %ld error-test failures\n",
                  rho, rtol, errors.back(), st.steps, double(st.rhs_evaluations) / double(st.steps),
                  double(st.nonlinear_iterations) / double(st.steps), st.linear_setups, st.error_test_failures);
    }
    for (std::size_t i = 1; i < errors.size(); ++i) {
      // ±15 % around 4.64 and ±10 % around 2.15 exclude first order (3.16) by a wide margin.
      EXPECT_NEAR(errors[i - 1] / errors[i], 4.64, 0.7) << "rho " << rho;
      EXPECT_NEAR(steps[i] / steps[i - 1], 2.15, 0.2) << "rho " << rho;
    }
    record("steps_at_rtol_1e-8_rho_" + std::to_string(rho), steps.back());
  }
}

// ρ∞ = 1 is the trapezoidal rule: |R(iθ)| = 1 for every θ, so the oscillator's energy is kept
// to round-off over 50 periods, whatever the step sequence. ρ∞ < 1 dissipates at a high order
// in θ per step: ρ∞ = 0.5 loses ~5e-5 of the energy in the same run (control).
// y' = −(y − φ) + φ' with φ = sin(t²): the solution φ oscillates ever faster, so the step
// shrinks ~12-fold over [0, 6] and changes at almost every step. Each change moves ẏ_n to the
// node t_n + c h of the new h (c = −1/2 at ρ∞ = 0); were that skipped, every change would add an
// O(h²) local error (and the error test, seeing inconsistent ẏ, would reject every other step).
class Chirp final : public OdeSystem {
 public:
  [[nodiscard]] Eigen::Index size() const override { return 1; }
  void rhs(double t, const ConstVectorRef& y, VectorRef ydot) override {
    ydot[0] = -(y[0] - std::sin(t * t)) + 2.0 * t * std::cos(t * t);
  }
};

TEST(GeneralizedAlphaVariableStep, KeepsSecondOrderWhileTheStepKeepsChanging) {
  const double T = 6.0;
  for (double rho : {0.0, 0.5}) {
    std::vector<double> errors;
    for (double rtol : {1e-5, 1e-6, 1e-7, 1e-8}) {
      Chirp system;
      GeneralizedAlphaStepper stepper(system, 0.0, Vector::Zero(1), options_for(rho, rtol, Vector::Ones(1)));
      double h_min = 1e300, h_max = 0.0;
      long changes = 0;
      double h_prev = 0.0, worst = 0.0;
      while (stepper.time() < T) {
        const double t0 = stepper.time();
        stepper.advance(T, T, true);
        const double h = stepper.time() - t0;
        worst = std::max(worst, std::abs(stepper.state()[0] - std::sin(stepper.time() * stepper.time())));
        if (stepper.stats().steps > 3 && stepper.time() < T) {
          h_min = std::min(h_min, h);
          h_max = std::max(h_max, h);
          if (h != h_prev) ++changes;
        }
        h_prev = h;
      }
      errors.push_back(worst);  // the largest error at any step end: less prone to cancellation than one time
      std::printf("    rho %.1f rtol %.0e: error %.3e, %ld steps (%ld changes of h), h from %.2e to %.2e\n", rho, rtol,
                  errors.back(), stepper.stats().steps, changes, h_min, h_max);
    }
    // Over three decades (single decades scatter, 3.8-5.2 measured at ρ∞ = 0.5, where the
    // forcing part of the error constant vanishes): 4.64 ± 10 %; without the re-noding the
    // step count triples and the rate falls below 3.2.
    const double rate = std::cbrt(errors.front() / errors.back());
    std::printf("    rho %.1f: error falls %.2f-fold per decade of rtol\n", rho, rate);
    EXPECT_NEAR(rate, 4.64, 0.46) << "rho " << rho;
  }
}

TEST(GeneralizedAlphaOscillator, RhoOneKeepsTheEnergyOfAnUndampedOscillator) {
  const double omega = 2.0 * kPi, T = 50.0;
  double drift[2] = {0.0, 0.0};
  long steps = 0;
  const double rhos[2] = {1.0, 0.5};
  for (int r = 0; r < 2; ++r) {
    Oscillator system(omega);
    GeneralizedAlphaStepper stepper(system, 0.0, start(), options_for(rhos[r], 1e-6, oscillator_scales(omega)));
    while (stepper.time() < T) {
      stepper.advance(T, T, true);
      const Vector& y = stepper.state();
      const double energy = y[0] * y[0] + y[1] * y[1] / (omega * omega);  // exactly 1
      drift[r] = std::max(drift[r], std::abs(energy - 1.0));
    }
    if (r == 0) steps = stepper.stats().steps;
    std::printf("    rho %.1f: largest energy error %.3e in %ld steps\n", rhos[r], drift[r], stepper.stats().steps);
  }
  // Round-off: ~1e-16 per step over ~13 600 steps; 1e-12 bounds a random walk and a bias alike.
  EXPECT_GT(steps, 10000);
  EXPECT_LT(drift[0], 1e-12);
  EXPECT_GT(drift[1], 1e-6) << "the damped variant must visibly dissipate";
}

// ρ∞ = 0 at h ω = 1e4: both roots of the amplification matrix are O(1/(hω)), so an unresolved
// mode is gone within a couple of steps; ρ∞ = 1 keeps it at full amplitude. The error test is
// switched off (rtol = atol = 1e30) to pin h.
TEST(GeneralizedAlphaOscillator, RhoZeroAnnihilatesAnUnresolvedModeWithinTwoSteps) {
  const double omega = 1e6, h = 1e-2;
  double amplitude[2][4];
  const double rhos[2] = {0.0, 1.0};
  for (int r = 0; r < 2; ++r) {
    Oscillator system(omega);
    GeneralizedAlphaOptions o = fixed_step(rhos[r], h);
    o.rtol = 1e30;
    o.atol *= 1e30;
    GeneralizedAlphaStepper stepper(system, 0.0, start(), o);
    for (int k = 0; k < 4; ++k) {
      stepper.advance(1.0, 1.0, true);
      ASSERT_NEAR(stepper.time(), (k + 1) * h, 1e-15);
      amplitude[r][k] = std::hypot(stepper.state()[0], stepper.state()[1] / omega);
    }
    std::printf("    rho %.0f: amplitude after 1..4 steps %.3e %.3e %.3e %.3e\n", rhos[r], amplitude[r][0],
                amplitude[r][1], amplitude[r][2], amplitude[r][3]);
  }
  EXPECT_LT(amplitude[0][1], 1e-3);  // two steps (the first one from the start-up state): measured 2.3e-4
  EXPECT_LT(amplitude[0][3], 1e-6);  // four: measured 2e-8, i.e. ~1/(hω) per step
  // ρ∞ = 1 loses nothing but Newton error: with the tolerances off, one iteration is accepted,
  // and a difference-quotient J is good to ~sqrt(eps) = 1.5e-8 relative (measured loss 1.6e-8).
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(amplitude[1][k], 1.0, 1e-7);
}

// The step must follow the accuracy of the slow mode (ω1 = 2π), not the stiffness of a mode at
// rest: ω2 = 1e3 and ω2 = 1e6 (h ω2 ≈ 2e3 at the typical step) take the same steps within 2 %
// and give the slow mode's solution to the same accuracy.
TEST(GeneralizedAlphaStiff, AStiffModeAtRestDoesNotShrinkTheStep) {
  const double omega1 = 2.0 * kPi, T = 5.0;
  Vector scales(4);
  scales << 1.0, 1.0, omega1, omega1;
  long steps[2] = {0, 0};
  double error[2] = {0.0, 0.0};
  const double omega2s[2] = {1e3, 1e6};
  for (int r = 0; r < 2; ++r) {
    TwoMassSystem system(omega1, omega2s[r], 0.0, 0.0, false);
    Vector y0 = Vector::Zero(4);
    y0.head(2) = system.modes().col(0);  // mode 1 at unit amplitude, mode 2 at rest
    GeneralizedAlphaStepper stepper(system, 0.0, y0, options_for(0.5, 1e-6, scales));
    ASSERT_EQ(stepper.advance(T, T), AdvanceResult::ReachedStop);
    const IntegratorStats st = stepper.stats();
    steps[r] = st.steps;
    Vector exact(4);
    exact << system.modes().col(0) * std::cos(omega1 * T), -omega1 * system.modes().col(0) * std::sin(omega1 * T);
    error[r] = ((stepper.state() - exact).array() / scales.array()).matrix().norm();
    std::printf("    omega2 %.0e: %ld steps, error %.3e, %.3f rhs/step, %ld error-test failures, last step %.3e\n",
                omega2s[r], st.steps, error[r], double(st.rhs_evaluations) / double(st.steps), st.error_test_failures,
                st.last_step);
    record("steps_omega2_" + std::to_string(omega2s[r]), static_cast<double>(st.steps));
  }
  EXPECT_NEAR(static_cast<double>(steps[1]) / static_cast<double>(steps[0]), 1.0, 0.02);
  // ~1.5e-3 as for the single oscillator at rtol 1e-6 (1400 steps of ~rtol local error each).
  EXPECT_LT(error[1], 3e-3);
  EXPECT_NEAR(error[1] / error[0], 1.0, 0.05);
}

// A mass dropped from H: height and velocity are polynomials of degree ≤ 2, which the
// second-order step and the cubic interpolant reproduce exactly. What remains is the Newton
// iteration's error, up to 0.1 of the local tolerance per step (~1e-11 m here at rtol = atol =
// 1e-11, ~10 steps per flight), i.e. ~1e-11 s at impact speeds of 11-14 m/s, plus the root
// tolerance (1e-12 of a step): 1e-10 s holds with margin.
class FallingMass final : public OdeSystem {
 public:
  static constexpr double g = 9.81;
  [[nodiscard]] Eigen::Index size() const override { return 2; }
  void rhs(double, const ConstVectorRef& y, VectorRef ydot) override {
    ydot[0] = y[1];
    ydot[1] = -g;
  }
  [[nodiscard]] int event_count() const override { return 2; }
  void events(double, const ConstVectorRef& y, VectorRef out) override {
    out[0] = y[0];  // height: impact
    out[1] = y[1];  // velocity: apex
  }
};

TEST(GeneralizedAlphaEvents, FallingMassFindsImpactApexAndSecondImpact) {
  const double H = 10.0, e = 0.8, g = FallingMass::g;
  const double t1 = std::sqrt(2.0 * H / g);
  const double apex = t1 + e * t1;      // rebound speed e g t1, lost at rate g
  const double t2 = t1 + 2.0 * e * t1;  // back at height 0
  FallingMass system;
  Vector y0(2);
  y0 << H, 0.0;
  GeneralizedAlphaOptions o;
  o.rtol = 1e-11;
  o.atol = Vector::Constant(2, 1e-11);
  GeneralizedAlphaStepper stepper(system, 0.0, y0, o);
  std::vector<double> times;
  std::vector<std::vector<int>> found;
  while (stepper.time() < 10.0 && times.size() < 3) {
    if (stepper.advance(10.0, 10.0, true) != AdvanceResult::Event) continue;
    times.push_back(stepper.time());
    found.push_back(stepper.events_found());
    Vector y = stepper.state();
    if (found.back()[0] != 0) y[1] = -e * y[1];  // bounce; height stays at its ~0 root value
    stepper.reinit(stepper.time(), y);
  }
  ASSERT_EQ(times.size(), 3u) << "impact, apex, impact: no root may be reported twice";
  EXPECT_NEAR(times[0], t1, 1e-10);
  EXPECT_EQ(found[0], (std::vector<int>{-1, 0}));
  EXPECT_NEAR(times[1], apex, 1e-10);
  EXPECT_EQ(found[1], (std::vector<int>{0, -1}));
  EXPECT_NEAR(times[2], t2, 1e-10);
  EXPECT_EQ(found[2], (std::vector<int>{-1, 0}));
  std::printf("    impact at %.15f s (exact %.15f s); %ld steps, %ld rhs evaluations, %ld restarts\n", times[0], t1,
              stepper.stats().steps, stepper.stats().rhs_evaluations, stepper.stats().restarts);
}

// Without reinit() after an Event the next advance() restarts at the root by itself and does
// not report it again: the mass falls on through height 0 to t_stop (H − g t²/2, exact up to
// the Newton error ≤ 0.1 (rtol |y| + atol) per step).
TEST(GeneralizedAlphaEvents, ContinuesPastARootWithoutReinit) {
  const double H = 10.0, g = FallingMass::g;
  FallingMass system;
  Vector y0(2);
  y0 << H, 0.0;
  GeneralizedAlphaOptions o;
  o.rtol = 1e-10;
  o.atol = Vector::Constant(2, 1e-10);
  GeneralizedAlphaStepper stepper(system, 0.0, y0, o);
  ASSERT_EQ(stepper.advance(2.0, 2.0), AdvanceResult::Event);
  EXPECT_NEAR(stepper.time(), std::sqrt(2.0 * H / g), 1e-10);
  EXPECT_EQ(stepper.advance(2.0, 2.0), AdvanceResult::ReachedStop);
  EXPECT_EQ(stepper.time(), 2.0);
  const double bound = 0.1 * static_cast<double>(stepper.stats().steps) * (o.rtol * 2.0 * g + o.atol[0]);
  EXPECT_NEAR(stepper.state()[0], H - 0.5 * g * 4.0, bound);
  EXPECT_EQ(stepper.stats().restarts, 1);
}

// x'' = F(t), F = 1 before t_s = 0.3 and −2 after; the rhs records the latest time it was asked
// about. No step and no evaluation may pass t_stop, and the step lands on it exactly.
class SwitchedForce final : public OdeSystem {
 public:
  [[nodiscard]] Eigen::Index size() const override { return 2; }
  void rhs(double t, const ConstVectorRef& y, VectorRef ydot) override {
    latest = std::max(latest, t);
    ydot[0] = y[1];
    ydot[1] = t < 0.3 ? 1.0 : -2.0;
  }
  double latest = -1.0;
};

TEST(GeneralizedAlphaStop, NeverStepsOrEvaluatesPastTStop) {
  const double ts = 0.3;
  SwitchedForce system;
  GeneralizedAlphaOptions o;
  o.rtol = 1e-6;
  o.atol = Vector::Constant(2, 1e-6);
  GeneralizedAlphaStepper stepper(system, 0.0, Vector::Zero(2), o);
  AdvanceResult result = AdvanceResult::ReachedOutput;
  while (result != AdvanceResult::ReachedStop) {
    result = stepper.advance(1.0, ts, true);
    ASSERT_LE(stepper.time(), ts);
    ASSERT_LE(system.latest, ts);
  }
  EXPECT_EQ(stepper.time(), ts);  // exactly
  // Piecewise quadratic, reproduced exactly by the step: what remains is the Newton error,
  // ≤ 0.1 (rtol |y| + atol) ≤ 1e-7 per step here. A step across the switch would instead err
  // by ~h |ΔF| ≫ 1e-3.
  const auto newton_bound = [&] { return 1e-7 * static_cast<double>(stepper.stats().steps); };
  EXPECT_NEAR(stepper.state()[0], 0.5 * ts * ts, newton_bound());
  EXPECT_NEAR(stepper.state()[1], ts, newton_bound());
  stepper.reinit(ts, stepper.state());
  EXPECT_EQ(stepper.advance(1.0, 1.0), AdvanceResult::ReachedStop);
  EXPECT_EQ(stepper.time(), 1.0);
  EXPECT_LE(system.latest, 1.0);
  const double dt = 1.0 - ts;
  EXPECT_NEAR(stepper.state()[1], ts - 2.0 * dt, newton_bound());
  EXPECT_NEAR(stepper.state()[0], 0.5 * ts * ts + ts * dt - dt * dt, newton_bound());
  std::printf("    %ld steps, %ld rhs evaluations\n", stepper.stats().steps, stepper.stats().rhs_evaluations);
}

// Inside each step the interpolant is compared with the exact flow from the step's start
// state y_n, i.e. with the step's own error, not the global error accumulated before. Cubic
// Hermite on y_n, y_{n+1} and the end slopes of the derivative curve: its values carry the
// step's local error (≤ 1 in the weighted norm) plus an O(h⁴) interpolation term, within 1.5
// weighted units (linear interpolation would be off by θ²/8 ≈ 2e-6, ~200 units). Its
// derivatives lose an order each: at mid-step the slope of a cubic through second-order data
// errs by (3/(2h)) × the local error, exactly θ²/8 for the trapezoidal rule (ρ∞ = 1); asserted
// below 0.5 θ² for dx/dt and 0.5 θ for d²x/dt² (per unit amplitude, θ = ω h of the step).
// Against the exact solution the interior error stays within the global error at the step's
// ends (the oscillator rotates the error vector (e_x, e_v/ω) without changing its length).
TEST(GeneralizedAlphaDenseOutput, MatchesTheExactSolutionInsideSteps) {
  const double omega = 2.0 * kPi, T = 2.0, rtol = 1e-8;
  for (double rho : {0.0, 0.5, 1.0}) {
    Oscillator system(omega);
    const GeneralizedAlphaOptions o = options_for(rho, rtol, oscillator_scales(omega));
    GeneralizedAlphaStepper stepper(system, 0.0, start(), o);
    Vector out(2), y_start = stepper.state();
    double worst_y = 0.0, worst_rate = 0.0, worst_second = 0.0, worst_global = 0.0;
    auto global_error = [&](double t, const Vector& y) {
      return std::hypot(y[0] - std::cos(omega * t), (y[1] + omega * std::sin(omega * t)) / omega);
    };
    while (stepper.time() < T) {
      const double t0 = stepper.time();
      const double e0 = global_error(t0, y_start);
      stepper.advance(T, T, true);
      const double h = stepper.time() - t0, theta = omega * h;
      const double e1 = global_error(stepper.time(), stepper.state());
      const Vector w = (o.rtol * y_start.array().abs() + o.atol.array()).inverse();
      for (double s : {0.2, 0.4, 0.5, 0.6, 0.8}) {
        const double t = t0 + s * h;
        const Vector exact = rotate(y_start, omega, s * h);
        stepper.dense_output(t, 0, out);
        worst_y = std::max(worst_y, ((out - exact).array() * w.array()).abs().maxCoeff());
        const double local = 1.5 / w[0];  // the interior bound just asserted, in x
        worst_global = std::max(worst_global, std::abs(out[0] - std::cos(omega * t)) / (std::max(e0, e1) + local));
        stepper.dense_output(t, 1, out);
        worst_rate = std::max(worst_rate, std::abs(out[0] - exact[1]) / (omega * theta * theta));
        stepper.dense_output(t, 2, out);
        worst_second = std::max(worst_second, std::abs(out[0] + omega * omega * exact[0]) / (omega * omega * theta));
      }
      y_start = stepper.state();
    }
    std::printf("    rho %.1f: interior error %.3f tolerance units; dx/dt %.3f theta^2, d2x/dt2 %.3f theta; "
                "vs exact %.3f of the bound\n",
                rho, worst_y, worst_rate, worst_second, worst_global);
    EXPECT_LT(worst_y, 1.5) << "rho " << rho;
    EXPECT_LT(worst_rate, 0.5) << "rho " << rho;
    EXPECT_LT(worst_second, 0.5) << "rho " << rho;
    EXPECT_LT(worst_global, 1.0) << "rho " << rho;
  }
}

// The system's own Newton solver and the dense difference-quotient Jacobian solve the same step
// equations. On a fixed step sequence (h = 1e-3: E θ³ ≈ 3e-8 keeps every error test far below
// its limit at rtol 1e-6) both converge step by step to the same discrete solution; for this
// linear system each path's first Newton iterate is exact up to its matrix (sqrt(eps) relative
// for the difference quotients), so the answers agree to ~1e-9, far inside the Newton tolerance
// (0.1 rtol, asserted). Under error control both reach the exact solution equally well.
TEST(GeneralizedAlphaNewton, SystemSolverGivesTheDenseJacobianAnswer) {
  const double omega1 = 2.0 * kPi, T = 3.0, rtol = 1e-6;
  Vector scales(4);
  scales << 1.0, 1.0, omega1, omega1;
  Vector y0(4);
  y0 << 1.0, 0.0, 0.0, 0.0;
  const auto scaled_difference = [&](const Vector& a, const Vector& b) {
    return ((a - b).array() / scales.array()).abs().maxCoeff();
  };
  {
    TwoMassSystem dense(omega1, 3.0 * omega1, 0.5, 10.0, false);
    TwoMassSystem own(omega1, 3.0 * omega1, 0.5, 10.0, true);
    GeneralizedAlphaOptions o = options_for(0.5, rtol, scales);
    o.initial_step = o.max_step = 1e-3;
    GeneralizedAlphaStepper a(dense, 0.0, y0, o);
    GeneralizedAlphaStepper b(own, 0.0, y0, o);
    ASSERT_EQ(a.advance(T, T), AdvanceResult::ReachedStop);
    ASSERT_EQ(b.advance(T, T), AdvanceResult::ReachedStop);
    const double difference = scaled_difference(a.state(), b.state());
    std::printf("    fixed h: dense Jacobian %ld steps, %ld rhs, %ld setups; own solver %ld steps, %ld rhs, "
                "%ld prepare_newton; difference %.2e\n",
                a.stats().steps, a.stats().rhs_evaluations, a.stats().linear_setups, b.stats().steps,
                b.stats().rhs_evaluations, own.prepares, difference);
    EXPECT_EQ(a.stats().steps, b.stats().steps);
    EXPECT_EQ(a.stats().error_test_failures + b.stats().error_test_failures, 0);
    EXPECT_LT(difference, 0.1 * rtol);
    EXPECT_EQ(own.prepares, b.stats().linear_setups);
    EXPECT_LT(b.stats().rhs_evaluations, a.stats().rhs_evaluations) << "no difference-quotient columns";
  }
  {
    TwoMassSystem reference_system(omega1, 3.0 * omega1, 0.5, 10.0, true);
    TwoMassSystem dense(omega1, 3.0 * omega1, 0.5, 10.0, false);
    TwoMassSystem own(omega1, 3.0 * omega1, 0.5, 10.0, true);
    GeneralizedAlphaStepper reference(reference_system, 0.0, y0, options_for(0.5, 1e-11, scales));
    GeneralizedAlphaStepper a(dense, 0.0, y0, options_for(0.5, rtol, scales));
    GeneralizedAlphaStepper b(own, 0.0, y0, options_for(0.5, rtol, scales));
    reference.advance(T, T);
    a.advance(T, T);
    b.advance(T, T);
    const double error_a = scaled_difference(a.state(), reference.state());
    const double error_b = scaled_difference(b.state(), reference.state());
    std::printf("    adaptive: dense %ld steps error %.3e; own solver %ld steps error %.3e; difference %.2e\n",
                a.stats().steps, error_a, b.stats().steps, error_b, scaled_difference(a.state(), b.state()));
    // The reference's own error is ~(1e-11/1e-6)^(2/3) ≈ 5e-4 of theirs; step sequences differ
    // only where an error test sits near 1: accuracy and cost equal within 20 % and 5 %.
    EXPECT_NEAR(error_a / error_b, 1.0, 0.2);
    EXPECT_NEAR(static_cast<double>(a.stats().steps) / static_cast<double>(b.stats().steps), 1.0, 0.05);
  }
}

class Throwing final : public OdeSystem {
 public:
  [[nodiscard]] Eigen::Index size() const override { return 1; }
  void rhs(double t, const ConstVectorRef& y, VectorRef ydot) override {
    if (t > 0.5) throw std::runtime_error("rhs failed");
    ydot[0] = -y[0];
  }
};

TEST(GeneralizedAlphaErrors, RhsExceptionsPropagateAndTheLastAcceptedStateIsKept) {
  Throwing system;
  GeneralizedAlphaOptions o;
  o.rtol = 1e-6;
  o.atol = Vector::Constant(1, 1e-6);
  GeneralizedAlphaStepper stepper(system, 0.0, Vector::Ones(1), o);
  try {
    stepper.advance(1.0, 1.0);
    FAIL() << "expected the rhs exception";
  } catch (const IntegrationError&) {
    FAIL() << "the system's exception must not be replaced";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "rhs failed");
  }
  // f is evaluated at t_n + α_f h only, so the last accepted step may end a little past 0.5.
  EXPECT_LE(stepper.time() - stepper.stats().last_step, 0.5);
  EXPECT_GT(stepper.time(), 0.4);
  EXPECT_NEAR(stepper.state()[0], std::exp(-stepper.time()), 1e-4);  // global error ≲ 100 rtol
}

TEST(GeneralizedAlphaErrors, TooManyStepsThrowsIntegrationError) {
  Oscillator system(2.0 * kPi);
  GeneralizedAlphaOptions o = options_for(0.5, 1e-6, oscillator_scales(2.0 * kPi));
  o.max_steps = 5;
  GeneralizedAlphaStepper stepper(system, 0.0, start(), o);
  try {
    stepper.advance(1.0, 1.0);
    FAIL() << "expected IntegrationError";
  } catch (const IntegrationError& e) {
    EXPECT_EQ(e.flag(), -1);
    EXPECT_GT(e.step(), 0.0);
    EXPECT_NE(std::string(e.what()).find("max_steps"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vbi
