// First-order generalised-α (Jansen, Whiting & Hulbert 2000, CMAME 190; Kadapa, Dettmer &
// Perić 2017, Computers & Structures 193) with a local-error step-size control.
//
// The step (t_n, y_n, ẏ_n) → (t_{n+1}, y_{n+1}, ẏ_{n+1}), h = t_{n+1} − t_n:
//   y_{n+1} = y_n + h [(1 − γ) ẏ_n + γ ẏ_{n+1}]
//   (1 − α_m) ẏ_n + α_m ẏ_{n+1} = f(t_n + α_f h, (1 − α_f) y_n + α_f y_{n+1})
// with α_m = (3 − ρ∞) / (2 (1 + ρ∞)), α_f = 1 / (1 + ρ∞), γ = 1/2 + α_m − α_f (= α_f).
// Newton unknown: w = ẏ_{n+1}; the residual's Jacobian is α_m I − α_f γ h J
// = α_m (I − g J) with g = α_f γ h / α_m, the matrix OdeSystem::solve_newton inverts.
//
// Local error constant (derived with sympy). Eliminating ẏ gives, for linear f, the two-step
// scheme ρ(E) y_n = h σ(E) f_n with ρ(ζ) = (α_m ζ + 1 − α_m)(ζ − 1) and
// σ(ζ) = (γ ζ + 1 − γ)(α_f ζ + 1 − α_f), ρ'(1) = σ(1) = 1. Expanding ρ(e^h) − h σ(e^h), the h⁰..h²
// terms vanish and the h³ term is C3 = −(1 − ρ∞ + ρ∞²) / (3 (1 + ρ∞)²). Equivalently the
// principal root of the amplification matrix for y' = λy is e^z + E z³ + O(z⁴), z = hλ, with
//   E = (1 − ρ∞ + ρ∞²) / (3 (1 + ρ∞)²)      (1/3 at ρ∞ = 0, 1/9 at 1/2, 1/12 at 1: trapezoidal),
// so a step's local error is E h³ y'''. The two roots at z → ∞ are both −ρ∞. For y' = g(t)
// alone the constant is (2 − ρ∞)(1 − 2ρ∞) / (6 (1 + ρ∞)²), smaller than E in magnitude: the
// estimate below is then conservative.
//
// The derivative variable lags: on the principal eigenvector ẏ_n = y'(t_n + c h)(1 + O(h²)),
// c = α_f − α_m ∈ [−1/2, 0]. A step of size h therefore needs ẏ_n at the node t_n + c h. We keep
// the quadratic q(τ) through the last three (node, ẏ) pairs and take ẏ_n = q(t_n + c h), which is
// the stored ẏ_n when h is unchanged and otherwise moves it to the node of the new h (without
// this, every change of h costs an O(h²) local error). This variable-step device is ours, not the
// papers'.
//
// Restart. q is the Taylor line f0 + y''_0 (τ − t0), y''_0 by one difference quotient of f along
// f0. The first step takes ẏ_0 = f0 + c h (I − gJ)⁻¹ y''_0: the filter (I − gJ)⁻¹ changes resolved
// modes only at O(h²) (the step stays second order: first-step local error E1 h³ y''' with
//   E1 = (3 + 12ρ∞ − 10ρ∞² + 4ρ∞³ − ρ∞⁴) / (6 (3 − ρ∞)² (1 + ρ∞)²)   (1/18 at 0, 1/12 at 1))
// while a mode with c h |λ| ≫ 1 is not extrapolated (without it, ρ∞ = 0 at hω = 100 grows an
// excited mode 25-fold in the first step instead of damping it).
//
// Error estimate. y''' ≈ q''_{n+1}, q_{n+1} being the quadratic through ẏ_{n−1}, ẏ_n at their
// nodes and ẏ_{n+1} at t_{n+1} + c h; the estimate is E h³ q''_{n+1}. It uses only the method's
// own (damped) derivative values, never f at a step end, so a stiff mode at rest (ẏ ≈ 0) adds
// nothing however large its |λ|. On the first step after a restart, q'' = K y''' to leading order
// (sympy), K = 4 (2 + 9ρ∞ − 2ρ∞² − ρ∞³) / ((3 − ρ∞)² (1 + ρ∞)(1 + 3ρ∞)) (8/9 at 0, 1 at 1), and the
// estimate uses E1 / K.
//
// Solver logic after CVODE (Hindmarsh et al. 2005, ACM TOMS 31; Serban & Hindmarsh's CVODE
// guide): error weights w_i = 1 / (rtol |y_i| + atol_i), the Newton convergence test on the
// weighted correction with a rate estimate, the 30 % rule and the 2 / (1 + γ-ratio) correction
// for a stale Newton matrix, and the event root search by regula falsi with the Illinois
// modification (Dowell & Jarratt 1971, BIT 11).

#include "vbi/integrate/generalized_alpha.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace vbi {
namespace {

constexpr double kRoundoff = std::numeric_limits<double>::epsilon();
constexpr int kMaxNewtonIterations = 4;
constexpr double kNewtonTolerance = 0.1;  // Newton error allowed, in units of the error test's 1
constexpr double kDivergence = 2.0;       // CVODE's RDIV
constexpr double kRateDecay = 0.3;        // CVODE's CRDOWN
constexpr double kGammaDrift = 0.3;       // refactor when g moved by more than this (CVODE's DGMAX)
constexpr long kVaryingRefresh = 20;      // steps between prepare_newton calls for a varying matrix
constexpr long kJacobianRefresh = 50;     // steps between difference-quotient Jacobians (CVODE's MSBJ)
constexpr double kSafety = 0.9;
constexpr double kMaxGrowth = 10.0;
constexpr double kMaxGrowthFirst = 1e4;  // after a restart's deliberately small first step
constexpr double kHold = 1.5;            // keep h (and the Newton matrix) unless it can grow this much
constexpr double kMinShrink = 0.1;
constexpr double kNewtonShrink = 0.25;
constexpr int kMaxErrorFailures = 10;
constexpr int kMaxNewtonFailures = 10;
constexpr double kRootTolerance = 1e-12;  // of the step
constexpr double kLookAhead = 0.1;        // of the first step, for event functions zero at a restart

// CVODE-compatible flags for IntegrationError.
constexpr int kTooMuchWork = -1;
constexpr int kErrorFailure = -3;
constexpr int kConvergenceFailure = -4;
constexpr int kIllegalInput = -22;
constexpr int kBadK = -24;
constexpr int kBadT = -25;

double weighted_rms(const Vector& v, const Vector& w) { return std::sqrt((v.array() * w.array()).square().mean()); }

bool crosses(double lo, double hi) { return (lo < 0.0 && hi >= 0.0) || (lo > 0.0 && hi <= 0.0); }

}  // namespace

GeneralizedAlphaCoefficients generalized_alpha_coefficients(double rho) {
  if (!(rho >= 0.0 && rho <= 1.0)) {
    throw std::invalid_argument("generalised-alpha: rho_infinity must lie in [0, 1]");
  }
  GeneralizedAlphaCoefficients c;
  c.rho_infinity = rho;
  c.alpha_m = (3.0 - rho) / (2.0 * (1.0 + rho));
  c.alpha_f = 1.0 / (1.0 + rho);
  c.gamma = 0.5 + c.alpha_m - c.alpha_f;
  c.derivative_lag = c.alpha_f - c.alpha_m;
  const double r2 = rho * rho;
  c.error_constant = (1.0 - rho + r2) / (3.0 * (1.0 + rho) * (1.0 + rho));
  c.first_step_error_constant = (3.0 + 12.0 * rho - 10.0 * r2 + 4.0 * r2 * rho - r2 * r2) /
                                (6.0 * (3.0 - rho) * (3.0 - rho) * (1.0 + rho) * (1.0 + rho));
  c.first_step_estimate_ratio = 4.0 * (2.0 + 9.0 * rho - 2.0 * r2 - r2 * rho) /
                                ((3.0 - rho) * (3.0 - rho) * (1.0 + rho) * (1.0 + 3.0 * rho));
  return c;
}

GeneralizedAlphaStepper::GeneralizedAlphaStepper(OdeSystem& system, double t0, const Vector& y0,
                                                 const GeneralizedAlphaOptions& options)
    : system_(system),
      options_(options),
      coef_(generalized_alpha_coefficients(options.rho_infinity)),
      n_(system.size()),
      event_count_(system.event_count()),
      use_system_solver_(options.system_solver && system.has_newton_solver()),
      event_time_(std::numeric_limits<double>::quiet_NaN()) {
  t_ = t0;
  if (n_ <= 0) fail("GeneralizedAlphaStepper", kIllegalInput, 0.0, "the system has no state");
  if (y0.size() != n_) {
    fail("GeneralizedAlphaStepper", kIllegalInput, 0.0,
         "initial state has " + std::to_string(y0.size()) + " entries, system has " + std::to_string(n_));
  }
  if (options_.atol.size() != n_ || !(options_.atol.array() > 0.0).all() || !(options_.rtol >= 0.0)) {
    fail("GeneralizedAlphaStepper", kIllegalInput, 0.0,
         "atol needs one entry > 0 per state component and rtol must be >= 0");
  }
  if (options_.max_step < 0.0 || options_.initial_step < 0.0 || options_.max_steps <= 0) {
    fail("GeneralizedAlphaStepper", kIllegalInput, 0.0, "max_step, initial_step must be >= 0, max_steps > 0");
  }
  for (Vector* v : {&y_, &q0_, &q1_, &q2_, &f0_, &ydd0_, &ewt_, &ydot_n_, &w_, &y_new_, &y_alpha_, &f_alpha_,
                    &residual_, &delta_, &work_, &solve_buffer_, &kappa_, &err_, &jac_point_, &jac_column_,
                    &dense_y0_, &dense_y1_, &dense_d0_, &dense_d1_, &y_probe_}) {
    v->setZero(n_);
  }
  if (!use_system_solver_) {
    jacobian_.setZero(n_, n_);
    newton_matrix_.setZero(n_, n_);
    lu_ = Eigen::PartialPivLU<Eigen::MatrixXd>(n_);
  }
  const auto ne = static_cast<Eigen::Index>(event_count_);
  for (Vector* v : {&g_lo_, &g_hi_, &g_a_, &g_b_, &g_m_, &event_uncertainty_}) v->setZero(ne);
  active_.assign(static_cast<std::size_t>(event_count_), 1);
  events_found_.assign(static_cast<std::size_t>(event_count_), 0);
  restart(t0, y0);
}

void GeneralizedAlphaStepper::fail(const char* call, int flag, double h, const std::string& detail) const {
  throw IntegrationError(call, flag, t_, h, detail);
}

void GeneralizedAlphaStepper::call_rhs(double t, const Vector& y, Vector& ydot) {
  ++stats_.rhs_evaluations;
  system_.rhs(t, y, ydot);
}

void GeneralizedAlphaStepper::restart(double t, const Vector& y, Discontinuity kind) {
  t_ = t;
  y_ = y;
  call_rhs(t_, y_, f0_);
  fresh_ = true;
  history_ready_ = false;  // y''_0 needs t_stop (the difference quotient must not pass it)
  pending_restart_ = false;
  small_first_step_ = kind == Discontinuity::Jump || h_ <= 0.0;
  if (kind == Discontinuity::Jump) {
    h_ = 0.0;
    matrix_ready_ = false;  // f may have changed at the discontinuity
    rate_ = 1.0;
  }
  dense_t0_ = dense_t1_ = t_;
  dense_y0_ = y_;
  dense_y1_ = y_;
  dense_d0_ = f0_;
  dense_d1_ = f0_;
  err_.setZero();
  std::fill(events_found_.begin(), events_found_.end(), 0);
  zero_events_pending_ = false;
  if (event_count_ > 0) {
    system_.events(t_, y_, g_lo_);
    const bool at_last_event = (t_ == event_time_);
    for (int i = 0; i < event_count_; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const bool zero = g_lo_[i] == 0.0 || (at_last_event && std::abs(g_lo_[i]) <= 10.0 * event_uncertainty_[i]);
      active_[k] = zero ? 0 : 1;
      zero_events_pending_ = zero_events_pending_ || zero;
    }
  }
  event_time_ = std::numeric_limits<double>::quiet_NaN();
}

void GeneralizedAlphaStepper::reinit(double t, const Vector& y, Discontinuity kind) {
  if (y.size() != n_) {
    fail("GeneralizedAlphaStepper::reinit", kIllegalInput, 0.0,
         "state has " + std::to_string(y.size()) + " entries, system has " + std::to_string(n_));
  }
  ++stats_.restarts;
  restart(t, y, kind);
}

// y''_0 ≈ (f(t + δ, y + δ f0) − f0) / δ, exact for linear f; δ moves y by about one tolerance unit
// (weighted norm 1), capped at 1e-6 of the time span ahead so it never reaches t_stop.
void GeneralizedAlphaStepper::start_history(double t_out, double t_stop) {
  ewt_ = (options_.rtol * y_.array().abs() + options_.atol.array()).inverse();
  double span = t_stop - t_;
  if (t_out > t_ && t_out - t_ < span) span = t_out - t_;
  if (!std::isfinite(span) || !(span > 0.0)) span = std::max(1.0, std::abs(t_));
  const double cap = 1e-6 * span;
  const double fnorm = weighted_rms(f0_, ewt_);
  double delta = fnorm > 0.0 ? 1.0 / fnorm : cap;
  delta = std::min(delta, cap);
  work_ = y_ + delta * f0_;
  call_rhs(t_ + delta, work_, ydd0_);
  ydd0_ = (ydd0_ - f0_) / delta;
  q0_ = f0_;
  q1_ = ydd0_;
  q2_.setZero();
  anchor_ = t_;
  node_prev_ = t_;
  history_ready_ = true;
}

// CVODE's idea (cvHin): the step whose Euler error h² |y''| / 2 is one tolerance unit, halved;
// conservative for this second-order method, and the first step may then grow 10⁴-fold.
double GeneralizedAlphaStepper::initial_step(double t_out, double t_stop) const {
  double span = t_stop - t_;
  if (t_out > t_ && t_out - t_ < span) span = t_out - t_;
  if (!std::isfinite(span)) span = std::max(1.0, std::abs(t_));
  double h = 0.1 * span;
  const double ydd = weighted_rms(ydd0_, ewt_);
  const double fnorm = weighted_rms(f0_, ewt_);
  if (ydd > 0.0) {
    h = std::min(h, 0.5 * std::sqrt(2.0 / ydd));
  } else if (fnorm > 0.0) {
    h = std::min(h, 1.0 / fnorm);
  }
  if (options_.max_step > 0.0) h = std::min(h, options_.max_step);
  return std::max(h, 100.0 * kRoundoff * std::max(std::abs(t_), span));
}

// Event functions that were zero at the restart: take their sign a tenth of the first step
// ahead on the Taylor line y + s f0 (CVODE's cvRcheck1); still zero there: inactive until nonzero.
void GeneralizedAlphaStepper::resolve_zero_events(double h, double t_stop) {
  zero_events_pending_ = false;
  const double s = std::min(kLookAhead * h, t_stop - t_);
  y_probe_ = y_ + s * f0_;
  system_.events(t_ + s, y_probe_, g_m_);
  for (int i = 0; i < event_count_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (active_[k] == 0 && g_m_[i] != 0.0) {
      active_[k] = 1;
      g_lo_[i] = g_m_[i];
    }
  }
}

// q(τ) of the derivative curve.
void GeneralizedAlphaStepper::derivative_curve(double tau, Vector& out) const {
  const double x = tau - anchor_;
  out = q0_ + x * (q1_ + x * q2_);
}

void GeneralizedAlphaStepper::setup_newton(double t, const Vector& y_lin, const Vector& f_lin, double gamma,
                                           bool new_jacobian) {
  ++stats_.linear_setups;
  matrix_ready_ = false;  // until done: an exception from f or the system leaves no half-built matrix
  if (use_system_solver_) {
    system_.prepare_newton(t, y_lin, gamma, new_jacobian ? NewtonSetup::Rebuild : NewtonSetup::Refactor);
    if (new_jacobian) steps_since_jacobian_ = 0;
  } else {
    if (new_jacobian) {
      // Forward differences, increment as CVODE's dense DQ Jacobian: sqrt(eps) of |y_j| or of 1/w_j.
      const double root_eps = std::sqrt(kRoundoff);
      jac_point_ = y_lin;
      for (Eigen::Index j = 0; j < n_; ++j) {
        const double inc = root_eps * std::max(std::abs(y_lin[j]), 1.0 / ewt_[j]);
        jac_point_[j] = y_lin[j] + inc;
        call_rhs(t, jac_point_, jac_column_);
        jacobian_.col(j) = (jac_column_ - f_lin) / (jac_point_[j] - y_lin[j]);
        jac_point_[j] = y_lin[j];
      }
      steps_since_jacobian_ = 0;
    }
    newton_matrix_ = -gamma * jacobian_;
    newton_matrix_.diagonal().array() += 1.0;
    lu_.compute(newton_matrix_);
  }
  prepared_gamma_ = gamma;
  matrix_ready_ = true;
  // A system's refactored matrix keeps its old Jacobian when that varies with y.
  matrix_current_ = new_jacobian || (use_system_solver_ && !system_.newton_matrix_varies());
  steps_since_setup_ = 0;
  rate_ = 1.0;
}

void GeneralizedAlphaStepper::newton_solve(Vector& b) {
  if (use_system_solver_) {
    system_.solve_newton(b);
  } else {
    solve_buffer_ = lu_.solve(b);
    b = solve_buffer_;
  }
}

GeneralizedAlphaStepper::Outcome GeneralizedAlphaStepper::attempt(double h, double t_new, bool force_setup) {
  const double c = coef_.derivative_lag;
  const double am = coef_.alpha_m, af = coef_.alpha_f, gm = coef_.gamma;
  const double t_alpha = t_ + af * h;
  const double g = af * gm * h / am;
  const double node = t_ + c * h;  // where ẏ_n sits for this h
  const double tau_new = node + h;  // where ẏ_{n+1} will sit

  // A new Jacobian at a restart after a jump, on request (retry after a Newton failure) and every
  // 50 steps; a new factorisation also when g drifted by more than 30 % or, for a system whose
  // matrix varies, every 20 steps (NewtonSetup::Refactor: the system may keep its Jacobian).
  const bool varying = use_system_solver_ && system_.newton_matrix_varies();
  const bool new_jacobian = force_setup || !matrix_ready_ ||
                            ((!use_system_solver_ || varying) && steps_since_jacobian_ >= kJacobianRefresh);
  const bool setup_now = new_jacobian || std::abs(g / prepared_gamma_ - 1.0) > kGammaDrift ||
                         (varying && steps_since_setup_ >= kVaryingRefresh);
  matrix_current_ = false;
  bool have_f = false;
  if (fresh_) {
    if (setup_now) setup_newton(t_, y_, f0_, g, new_jacobian);
    work_ = ydd0_;
    newton_solve(work_);  // filtered y''_0
    ydot_n_ = f0_ + (c * h) * work_;
    w_ = f0_ + ((1.0 + c) * h) * work_;
  } else {
    derivative_curve(node, ydot_n_);
    derivative_curve(tau_new, w_);
    if (setup_now) {
      y_new_ = y_ + h * ((1.0 - gm) * ydot_n_ + gm * w_);
      y_alpha_ = y_ + af * (y_new_ - y_);
      call_rhs(t_alpha, y_alpha_, f_alpha_);
      have_f = true;
      setup_newton(t_alpha, y_alpha_, f_alpha_, g, new_jacobian);
    }
  }

  // Modified Newton with CVODE's correction for a matrix prepared at another g: for stiff
  // components the stale matrix overshoots by g/g_p, for others not at all; 2 / (1 + g/g_p) splits it.
  const double ratio = g / prepared_gamma_;
  const double scale = ratio == 1.0 ? 1.0 : 2.0 / (1.0 + ratio);
  double rate = ratio == 1.0 ? rate_ : std::max(rate_, std::abs(ratio - 1.0) / (ratio + 1.0));
  double del_prev = 0.0;
  bool converged = false;
  for (int m = 0; m < kMaxNewtonIterations; ++m) {
    if (!have_f) {
      y_new_ = y_ + h * ((1.0 - gm) * ydot_n_ + gm * w_);
      y_alpha_ = y_ + af * (y_new_ - y_);
      call_rhs(t_alpha, y_alpha_, f_alpha_);
    }
    have_f = false;
    residual_ = (1.0 - am) * ydot_n_ + am * w_ - f_alpha_;
    newton_solve(residual_);
    delta_ = (-scale / am) * residual_;
    w_ += delta_;
    ++stats_.nonlinear_iterations;
    // The correction in y-units: y_{n+1} moves by h γ δw.
    const double del = h * gm * weighted_rms(delta_, ewt_);
    if (!std::isfinite(del)) break;
    if (m > 0) rate = std::max(kRateDecay * rate, del / del_prev);
    if (del * std::min(1.0, rate) <= kNewtonTolerance) {
      converged = true;
      break;
    }
    if (m > 0 && del > kDivergence * del_prev) break;
    del_prev = del;
  }
  if (!converged) {
    ++stats_.nonlinear_failures;
    return Outcome::NewtonFailed;
  }
  rate_ = rate;
  y_new_ = y_ + h * ((1.0 - gm) * ydot_n_ + gm * w_);

  // Local error: E h³ y''' with y''' = q''_{n+1}, q_{n+1} = q_n + κ (τ − node)(τ − node_prev)
  // through ẏ_{n+1} at tau_new (q_n already passes through the two older values).
  derivative_curve(tau_new, work_);
  kappa_ = (w_ - work_) / ((tau_new - node) * (tau_new - node_prev_));
  const double constant =
      fresh_ ? coef_.first_step_error_constant / coef_.first_step_estimate_ratio : coef_.error_constant;
  err_ = (2.0 * constant * h * h * h) * (q2_ + kappa_);
  last_error_norm_ = weighted_rms(err_, ewt_);
  if (!(last_error_norm_ <= 1.0)) return Outcome::ErrorFailed;  // NaN fails too
  commit(h, t_new);
  return Outcome::Accepted;
}

void GeneralizedAlphaStepper::commit(double h, double t_new) {
  const double node = t_ + coef_.derivative_lag * h;
  const double tau_new = node + h;
  // Re-anchor q at tau_new and add κ (τ − node)(τ − node_prev).
  q1_ += (2.0 * (tau_new - anchor_)) * q2_ + (2.0 * tau_new - node - node_prev_) * kappa_;
  q2_ += kappa_;
  q0_ = w_;
  anchor_ = tau_new;
  node_prev_ = node;

  dense_t0_ = t_;
  dense_t1_ = t_new;
  dense_y0_ = y_;
  dense_y1_ = y_new_;
  derivative_curve(t_, dense_d0_);
  derivative_curve(t_new, dense_d1_);
  y_ = y_new_;
  t_ = t_new;
  fresh_ = false;
  ++steps_since_setup_;
  ++steps_since_jacobian_;
  ++stats_.steps;
  stats_.last_step = h;
  stats_.last_order = 2;
  stats_.max_order_used = 2;
}

AdvanceResult GeneralizedAlphaStepper::advance(double t_out, double t_stop, bool single_step) {
  if (std::isnan(t_stop) || std::isnan(t_out)) fail("GeneralizedAlphaStepper::advance", kIllegalInput, 0.0, "NaN time");
  if (t_stop < t_) fail("GeneralizedAlphaStepper::advance", kIllegalInput, 0.0, "t_stop is behind the current time");
  if (pending_restart_) {
    ++stats_.restarts;
    restart(t_, y_);
  }
  std::fill(events_found_.begin(), events_found_.end(), 0);
  if (t_ == t_stop) return AdvanceResult::ReachedStop;
  if (!single_step && t_out <= t_) return AdvanceResult::ReachedOutput;
  const double target = single_step ? t_stop : std::min(t_out, t_stop);

  long steps = 0;
  for (;;) {
    if (++steps > options_.max_steps) {
      fail("GeneralizedAlphaStepper::advance", kTooMuchWork, h_,
           "more than " + std::to_string(options_.max_steps) + " steps (max_steps) in one advance() call");
    }
    if (!history_ready_) start_history(t_out, t_stop);
    ewt_ = (options_.rtol * y_.array().abs() + options_.atol.array()).inverse();
    if (h_ <= 0.0) h_ = options_.initial_step > 0.0 ? options_.initial_step : initial_step(t_out, t_stop);
    if (options_.max_step > 0.0) h_ = std::min(h_, options_.max_step);
    if (zero_events_pending_) resolve_zero_events(h_, t_stop);

    double h = h_;
    bool shortened = false;  // by landing on the target, not by a failure
    int error_failures = 0;
    int newton_failures = 0;
    bool force_setup = false;
    const bool was_fresh = fresh_ && small_first_step_;
    const double h_floor = 100.0 * kRoundoff * std::max({std::abs(t_), std::abs(target), 1e-300});
    for (;;) {
      // Land exactly on the target; split a remainder under two steps in halves (no slivers).
      const double remaining = target - t_;
      bool lands = false;
      if (h >= remaining) {
        shortened = h > remaining;
        h = remaining;
        lands = true;
      } else if (h > 0.5 * remaining) {
        h = 0.5 * remaining;
        shortened = true;
      }
      if (h < h_floor) {
        fail("GeneralizedAlphaStepper::advance", error_failures > 0 ? kErrorFailure : kConvergenceFailure, h,
             error_failures > 0 ? "the local error test failed with the step at its floor"
                                : "the Newton iteration did not converge with the step at its floor");
      }
      const double t_new = lands ? target : t_ + h;
      const Outcome outcome = attempt(h, t_new, force_setup);
      force_setup = false;
      if (outcome == Outcome::Accepted) break;
      shortened = false;
      if (outcome == Outcome::NewtonFailed) {
        if (++newton_failures > kMaxNewtonFailures) {
          fail("GeneralizedAlphaStepper::advance", kConvergenceFailure, h,
               "the Newton iteration failed " + std::to_string(newton_failures) + " times in one step");
        }
        if (!matrix_current_) {
          force_setup = true;  // retry with a fresh matrix first
        } else {
          h *= kNewtonShrink;
        }
        continue;
      }
      ++stats_.error_test_failures;
      if (++error_failures > kMaxErrorFailures) {
        fail("GeneralizedAlphaStepper::advance", kErrorFailure, h,
             "the local error test failed " + std::to_string(error_failures) + " times in one step");
      }
      double eta = kSafety * std::pow(last_error_norm_, -1.0 / 3.0);
      if (!std::isfinite(eta)) eta = kMinShrink;
      eta = std::clamp(eta, kMinShrink, error_failures >= 2 ? 0.2 : 0.9);
      h *= eta;
      if (error_failures == 3 && !fresh_) {
        // Three failures: the derivative history is suspect (a kink in f); restart it from f here.
        call_rhs(t_, y_, f0_);
        fresh_ = true;
        start_history(t_out, t_stop);
        matrix_ready_ = false;
      }
    }

    // Next step size from the accepted error norm, CVODE-style limits and hysteresis.
    const double h_used = stats_.last_step;
    double eta = last_error_norm_ > 0.0 ? kSafety * std::pow(last_error_norm_, -1.0 / 3.0) : kMaxGrowthFirst;
    eta = std::min(eta, was_fresh ? kMaxGrowthFirst : kMaxGrowth);
    if (error_failures > 0) eta = std::min(eta, 1.0);
    if (eta >= 1.0 && eta < kHold) eta = 1.0;
    // A step shortened to land on the target does not shrink the next one.
    if (!(shortened && eta >= 1.0)) h_ = eta * h_used;
    if (options_.max_step > 0.0) h_ = std::min(h_, options_.max_step);

    if (event_count_ > 0) {
      system_.events(t_, y_, g_hi_);
      if (locate_event()) return AdvanceResult::Event;
    }
    if (t_ == t_stop) return AdvanceResult::ReachedStop;
    if (single_step || t_ >= t_out) return AdvanceResult::ReachedOutput;
  }
}

// A sign change of an active g over the last step: its earliest root on the interpolant by
// regula falsi (Illinois), bracket to 1e-12 of the step. Time and state move to the bracket's
// right end, where g has its new sign (or is 0), so a restart there does not find it again.
bool GeneralizedAlphaStepper::locate_event() {
  bool any = false;
  for (int i = 0; i < event_count_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (active_[k] == 0) {
      if (g_hi_[i] != 0.0) active_[k] = 1;  // becomes active with its value at this step's end
      continue;
    }
    any = any || crosses(g_lo_[i], g_hi_[i]);
  }
  if (!any) {
    g_lo_ = g_hi_;
    return false;
  }
  double ta = dense_t0_;
  double tb = dense_t1_;
  g_a_ = g_lo_;
  g_b_ = g_hi_;
  const double tol = std::max(kRootTolerance * (tb - ta), 4.0 * kRoundoff * std::max(std::abs(ta), std::abs(tb)));
  double weight_a = 1.0, weight_b = 1.0;
  int last_moved = 0;  // -1: right end moved last, +1: left end
  for (int it = 0; it < 200 && tb - ta > tol; ++it) {
    // The function whose linear root lies earliest picks the secant point.
    int pick = -1;
    double best = -1.0;
    for (int i = 0; i < event_count_; ++i) {
      if (active_[static_cast<std::size_t>(i)] == 0 || !crosses(g_a_[i], g_b_[i])) continue;
      const double frac = std::abs(g_b_[i]) / std::abs(g_b_[i] - g_a_[i]);
      if (frac > best) {
        best = frac;
        pick = i;
      }
    }
    if (pick < 0) break;
    const double ga = weight_a * g_a_[pick];
    const double gb = weight_b * g_b_[pick];
    double tm = it < 50 ? tb - gb * (tb - ta) / (gb - ga) : 0.5 * (ta + tb);
    tm = std::clamp(tm, ta + 0.5 * tol, tb - 0.5 * tol);
    dense_output(tm, 0, y_probe_);
    system_.events(tm, y_probe_, g_m_);
    bool left = false;
    for (int i = 0; i < event_count_; ++i) {
      if (active_[static_cast<std::size_t>(i)] != 0 && crosses(g_a_[i], g_m_[i])) left = true;
    }
    if (left) {
      tb = tm;
      g_b_ = g_m_;
      weight_b = 1.0;
      if (last_moved == -1) weight_a *= 0.5;
      last_moved = -1;
    } else {
      ta = tm;
      g_a_ = g_m_;
      weight_a = 1.0;
      if (last_moved == +1) weight_b *= 0.5;
      last_moved = +1;
    }
  }
  for (int i = 0; i < event_count_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const bool hit = active_[k] != 0 && crosses(g_a_[i], g_b_[i]);
    events_found_[k] = hit ? (g_lo_[i] > 0.0 ? -1 : 1) : 0;
    event_uncertainty_[i] = hit ? std::max(std::abs(g_a_[i]), std::abs(g_b_[i])) : 0.0;
  }
  if (tb < dense_t1_) {
    dense_output(tb, 0, y_probe_);
    y_ = y_probe_;
  }
  t_ = tb;
  g_lo_ = g_b_;
  event_time_ = tb;
  pending_restart_ = true;
  return true;
}

void GeneralizedAlphaStepper::dense_output(double t, int k, Vector& out) const {
  if (k < 0 || k > 2) fail("GeneralizedAlphaStepper::dense_output", kBadK, stats_.last_step, "k must be 0, 1 or 2");
  const double fuzz = 100.0 * kRoundoff * (std::abs(dense_t1_) + std::abs(dense_t1_ - dense_t0_));
  if (!(t >= dense_t0_ - fuzz && t <= dense_t1_ + fuzz)) {
    fail("GeneralizedAlphaStepper::dense_output", kBadT, stats_.last_step,
         "t = " + std::to_string(t) + " is outside the last step");
  }
  out.resize(n_);
  const double h = dense_t1_ - dense_t0_;
  if (h == 0.0) {  // at a restart point, before any step
    if (k == 0) out = y_;
    if (k == 1) out = f0_;
    if (k == 2) {
      if (history_ready_) out = ydd0_;
      else out.setZero();
    }
    return;
  }
  const double s = (t - dense_t0_) / h;
  const double s2 = s * s;
  if (k == 0) {
    out = (2.0 * s2 * s - 3.0 * s2 + 1.0) * dense_y0_ + (h * (s2 * s - 2.0 * s2 + s)) * dense_d0_ +
          (-2.0 * s2 * s + 3.0 * s2) * dense_y1_ + (h * (s2 * s - s2)) * dense_d1_;
  } else if (k == 1) {
    out = ((6.0 * s2 - 6.0 * s) / h) * (dense_y0_ - dense_y1_) + (3.0 * s2 - 4.0 * s + 1.0) * dense_d0_ +
          (3.0 * s2 - 2.0 * s) * dense_d1_;
  } else {
    out = ((12.0 * s - 6.0) / (h * h)) * (dense_y0_ - dense_y1_) + ((6.0 * s - 4.0) / h) * dense_d0_ +
          ((6.0 * s - 2.0) / h) * dense_d1_;
  }
}

void GeneralizedAlphaStepper::weighted_local_errors(Vector& out) const {
  out.resize(n_);
  out = err_.cwiseAbs().cwiseProduct(ewt_);
}

}  // namespace vbi
