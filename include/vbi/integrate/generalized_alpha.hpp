#pragma once
// A one-step implicit integrator for y' = f(t, y): the first-order generalised-α method of
// Jansen, Whiting & Hulbert (2000, Comput. Methods Appl. Mech. Engrg. 190, 305-319), as used
// for structural dynamics written in first-order form by Kadapa, Dettmer & Perić (2017,
// Computers & Structures 193, 226-238). Second order, A-stable, with the spectral radius at
// infinity ρ∞ chosen by the user: ρ∞ = 1 is the trapezoidal rule (no numerical damping),
// ρ∞ = 0 annihilates unresolved modes within a few steps.
//
// The step size comes from a local error estimate (CVODE's weighted RMS norm), never from the
// stability of stiff modes. Its public methods mirror vbi::Integrator so the run loop can use
// either one. No SUNDIALS here: the Newton matrix is the system's own solver
// (OdeSystem::solve_newton) when it has one, else a dense difference-quotient Jacobian with
// Eigen's LU.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>

#include "vbi/integrate/integrator.hpp"
#include "vbi/integrate/ode_system.hpp"

namespace vbi {

/// The method's parameters for a given ρ∞ and the local error constants derived for it
/// (derivation in generalized_alpha.cpp).
struct GeneralizedAlphaCoefficients {
  double rho_infinity = 0.0;
  double alpha_m = 0.0;
  double alpha_f = 0.0;
  double gamma = 0.0;
  /// c = α_f − α_m ∈ [−1/2, 0]: in steady stepping the method's derivative variable ẏ_n
  /// approximates y'(t_n + c h), not y'(t_n).
  double derivative_lag = 0.0;
  /// E: the local error of a step, y_{n+1} − y(t_{n+1}) ≈ E h³ y''' (steady stepping).
  double error_constant = 0.0;
  /// The same for the first step after a (re)start, from y_0 and ẏ_0 = f_0 + c h y''_0.
  double first_step_error_constant = 0.0;
  /// On the first step the y''' estimate is this multiple of the true y''' (to leading order).
  double first_step_estimate_ratio = 0.0;
};

/// Throws std::invalid_argument unless 0 <= rho_infinity <= 1.
[[nodiscard]] GeneralizedAlphaCoefficients generalized_alpha_coefficients(double rho_infinity);

struct GeneralizedAlphaOptions {
  /// 0.5: unresolved modes lose half their amplitude per step, the method's parasitic root
  /// at h → 0 is −0.2 (quickly forgotten start-up transients), and forcing-driven error
  /// (y' = g(t)) has a zero h³ term.
  double rho_infinity = 0.5;
  double rtol = 1e-8;
  /// One absolute tolerance per state component, already multiplied by the system's
  /// tolerance_scales(); all > 0.
  Vector atol;
  double max_step = 0.0;       ///< 0: no limit
  double initial_step = 0.0;   ///< 0: estimated after every (re)start
  long max_steps = 100000000;  ///< per advance() call
  /// Use the system's own Newton solver when it has one (OdeSystem::has_newton_solver); false:
  /// always the dense difference-quotient Jacobian (rigid contact, which the structured solve
  /// does not model).
  bool system_solver = true;
};

class GeneralizedAlphaStepper {
 public:
  /// The system must outlive the stepper. Evaluates f(t0, y0) and the event functions once.
  GeneralizedAlphaStepper(OdeSystem& system, double t0, const Vector& y0, const GeneralizedAlphaOptions& options);
  GeneralizedAlphaStepper(const GeneralizedAlphaStepper&) = delete;
  GeneralizedAlphaStepper& operator=(const GeneralizedAlphaStepper&) = delete;

  /// Integrate towards t_out, never past t_stop (a known discontinuity of the forcing; steps
  /// land on it exactly). One step only if `single_step`; otherwise the last step is shortened
  /// to land on t_out (no interpolated output beyond the state). ReachedStop when t == t_stop;
  /// Event when an event function changed sign in the step: time and state are then at the
  /// located root (on the interpolant, to ~1e-12 of the step), and the next advance() restarts
  /// there unless reinit() is called first.
  AdvanceResult advance(double t_out, double t_stop, bool single_step = false);

  /// Restart at (t, y) after a discontinuity: the derivative history is dropped and y'
  /// re-evaluated from f; the Newton matrix is rebuilt. Event functions that are zero at t
  /// (or, at the time of the last event, within that root's uncertainty) are judged by
  /// looking a tenth of the first step ahead, as CVODE does for exact zeros. At a kink (f
  /// continuous, its derivative not) the step size and the Newton matrix are kept: the matrix
  /// approximates the Jacobian on both sides, and the next step starts where the last one would
  /// have gone.
  void reinit(double t, const Vector& y, Discontinuity kind = Discontinuity::Jump);

  [[nodiscard]] double time() const { return t_; }
  [[nodiscard]] const Vector& state() const { return y_; }
  /// k-th derivative (k = 0, 1, 2) at t inside the last step: the cubic Hermite interpolant of
  /// y and of the step's derivative estimate at both ends. `out` is resized if needed.
  void dense_output(double t, int k, Vector& out) const;
  [[nodiscard]] int last_order() const { return 2; }
  /// |e_i| w_i of the last step: estimated local error over tolerance, w_i = 1 / (rtol |y_i| + atol_i).
  void weighted_local_errors(Vector& out) const;
  /// After AdvanceResult::Event: +1 / −1 (g increasing / decreasing) for each event function
  /// that crossed zero at the returned time, else 0.
  [[nodiscard]] std::vector<int> events_found() const { return events_found_; }
  [[nodiscard]] IntegratorStats stats() const { return stats_; }
  [[nodiscard]] const GeneralizedAlphaCoefficients& coefficients() const { return coef_; }

 private:
  enum class Outcome { Accepted, NewtonFailed, ErrorFailed };

  void restart(double t, const Vector& y, Discontinuity kind = Discontinuity::Jump);
  void start_history(double t_out, double t_stop);
  [[nodiscard]] double initial_step(double t_out, double t_stop) const;
  void resolve_zero_events(double h, double t_stop);
  Outcome attempt(double h, double t_new, bool force_setup);
  void setup_newton(double t, const Vector& y_lin, const Vector& f_lin, double gamma, bool new_jacobian);
  void newton_solve(Vector& b);
  void commit(double h, double t_new);
  bool locate_event();
  void derivative_curve(double tau, Vector& out) const;
  void call_rhs(double t, const Vector& y, Vector& ydot);
  [[noreturn]] void fail(const char* call, int flag, double h, const std::string& detail) const;

  OdeSystem& system_;
  GeneralizedAlphaOptions options_;
  GeneralizedAlphaCoefficients coef_;
  Eigen::Index n_;
  int event_count_;
  bool use_system_solver_;

  double t_ = 0.0;
  Vector y_;
  double h_ = 0.0;          // step to try next (0: estimate)
  bool fresh_ = true;       // no derivative history since the last (re)start
  bool small_first_step_ = true;  // the first step after the restart is initial_step()'s, not the last h
  bool history_ready_ = false;
  bool pending_restart_ = false;

  // The derivative curve q(τ) = Q0 + Q1 (τ − anchor) + Q2 (τ − anchor)²: the quadratic through
  // the method's last three derivative values ẏ at their nodes (after a restart: the Taylor line
  // f0 + y''_0 (τ − t0)).
  Vector q0_, q1_, q2_;
  double anchor_ = 0.0;
  double node_prev_ = 0.0;  // node of the derivative value used by the previous step
  Vector f0_, ydd0_;        // f and y'' (difference quotient) at the last (re)start

  // Step work space (no allocation per step).
  Vector ewt_, ydot_n_, w_, y_new_, y_alpha_, f_alpha_, residual_, delta_, work_, solve_buffer_, kappa_, err_;

  // Newton matrix I − gamma J.
  Eigen::MatrixXd jacobian_, newton_matrix_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
  Vector jac_point_, jac_column_;
  bool matrix_ready_ = false;
  bool matrix_current_ = false;  // prepared in this attempt from a new Jacobian (or by the system)
  double prepared_gamma_ = 0.0;
  long steps_since_setup_ = 0;
  long steps_since_jacobian_ = 0;
  double rate_ = 1.0;

  // Dense output over the last step [dense_t0_, dense_t1_].
  double dense_t0_ = 0.0, dense_t1_ = 0.0;
  Vector dense_y0_, dense_y1_, dense_d0_, dense_d1_;

  // Events.
  Vector g_lo_, g_hi_, g_a_, g_b_, g_m_, y_probe_, event_uncertainty_;
  std::vector<char> active_;
  std::vector<int> events_found_;
  bool zero_events_pending_ = false;
  double event_time_;

  IntegratorStats stats_;
  double last_error_norm_ = 0.0;
};

}  // namespace vbi
