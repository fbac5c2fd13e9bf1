#pragma once
// vbi's single boundary to SUNDIALS CVODE: a variable-step, variable-order linear
// multistep integrator, either Adams–Moulton predictor–corrector (orders 1..12, the
// paper's method, for non-stiff problems) or BDF (orders 1..5, for stiff meshes and
// contact). Every SUNDIALS return code is checked; a failure throws IntegrationError
// naming the call, the flag, t and the step size h.

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "vbi/enum_names.hpp"
#include "vbi/integrate/ode_system.hpp"

namespace vbi {

/// Exact: no time stepping at all, the closed-form modal solution of a linear beam under moving
/// forces (simulate/exact_moving_load.hpp); the Integrator itself refuses it. GeneralizedAlpha:
/// the one-step, second-order, A-stable method of structural dynamics with numerical damping
/// ρ∞ (vbi/integrate/generalized_alpha.hpp); its step is set by accuracy, not by the stability
/// of the stiff modes.
enum class IntegrationMethod { Adams, Bdf, Exact, GeneralizedAlpha };
enum class NonlinearSolverKind { FixedPoint, Newton };
/// Linear solver inside Newton: a dense difference-quotient Jacobian, the system's sparse
/// Jacobian factored by KLU, or the system's own structured solve (OdeSystem::solve_newton).
enum class LinearSolverKind { DenseDifferenceQuotient, SparseKlu, SystemProvided };

/// The case-file names ([integrator] method, nonlinear, linear) and summary.json's.
inline constexpr EnumNames<IntegrationMethod, 4> integration_method_names{{{IntegrationMethod::Adams, "adams"},
                                                                         {IntegrationMethod::Bdf, "bdf"},
                                                                         {IntegrationMethod::Exact, "exact"},
                                                                         {IntegrationMethod::GeneralizedAlpha, "alpha"}}};
inline constexpr EnumNames<NonlinearSolverKind, 2> nonlinear_solver_names{
    {{NonlinearSolverKind::FixedPoint, "fixed_point"}, {NonlinearSolverKind::Newton, "newton"}}};
inline constexpr EnumNames<LinearSolverKind, 3> linear_solver_names{{{LinearSolverKind::SystemProvided, "structured"},
                                                                     {LinearSolverKind::DenseDifferenceQuotient, "dense"},
                                                                     {LinearSolverKind::SparseKlu, "klu"}}};

/// The defaults here are the defaults of every case file's [integrator] table: the case readers
/// take them from a default-constructed IntegratorOptions, nowhere else.
struct IntegratorOptions {
  IntegrationMethod method = IntegrationMethod::Adams;
  NonlinearSolverKind nonlinear = NonlinearSolverKind::FixedPoint;
  LinearSolverKind linear = LinearSolverKind::DenseDifferenceQuotient;
  double rtol = 1e-8;
  /// Multiplied by OdeSystem::tolerance_scales(): a coupled system's natural scales (the static
  /// deflection, and ω₁ times it), so 1e-8 is 1e-8 of those; 1 per state where a system gives none.
  double atol = 1e-8;
  double max_step = 0.0;      ///< 0: no limit
  double initial_step = 0.0;  ///< 0: CVODE's estimate
  int max_order = 0;          ///< 0: method's maximum (12 Adams, 5 BDF)
  long max_steps = 100000000;  ///< per advance() call
  int anderson_depth = 0;     ///< fixed-point acceleration depth
  /// GeneralizedAlpha: the spectral radius at infinite step (1: no numerical damping, 0: the
  /// unresolved modes vanish in a few steps).
  double rho_infinity = 0.5;
};

struct IntegratorStats {
  long steps = 0;
  long rhs_evaluations = 0;
  long nonlinear_iterations = 0;
  long nonlinear_failures = 0;
  long error_test_failures = 0;
  long linear_setups = 0;
  long restarts = 0;  ///< reinit() calls (history discarded at a discontinuity)
  int last_order = 0;
  int max_order_used = 0;
  double last_step = 0.0;
  IntegratorStats& operator+=(const IntegratorStats& other);
};

class IntegrationError : public std::runtime_error {
 public:
  IntegrationError(std::string call, int flag, double t, double h, const std::string& detail);
  [[nodiscard]] const std::string& call() const { return call_; }
  [[nodiscard]] int flag() const { return flag_; }
  [[nodiscard]] double time() const { return t_; }
  [[nodiscard]] double step() const { return h_; }

 private:
  std::string call_;
  int flag_;
  double t_;
  double h_;
};

enum class AdvanceResult { ReachedOutput, Event, ReachedStop };

/// What a restart follows. Jump: f itself jumps (a contact opens, a wheel locks, the state is
/// repacked). Kink: f is continuous there and only its derivative is not (a contact point
/// crossing a beam node: the element's shape functions are C¹ across it, their curvature is
/// not). Every method drops its derivative history at both; a one-step method keeps its step
/// size and Newton matrix at a kink, which the multistep methods cannot (CVODE restarts).
enum class Discontinuity { Jump, Kink };

class Integrator {
 public:
  /// The system must outlive the integrator.
  Integrator(OdeSystem& system, double t0, const Vector& y0, const IntegratorOptions& options);
  ~Integrator();
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  /// Integrate towards t_out, never past t_stop (a known discontinuity of the forcing).
  /// One internal step only if `single_step`. Returns why it stopped.
  AdvanceResult advance(double t_out, double t_stop, bool single_step = false);

  /// Restart the multistep history at (t, y): needed after any discontinuity in f.
  void reinit(double t, const Vector& y, Discontinuity kind = Discontinuity::Jump);

  [[nodiscard]] double time() const;
  [[nodiscard]] const Vector& state() const;
  /// k-th derivative of the interpolating polynomial at t within the last step.
  [[nodiscard]] Vector dense_output(double t, int k) const;
  /// The same into `out` (resized if needed): no allocation in a stepping loop.
  void dense_output(double t, int k, Vector& out) const;
  /// Order of the last step taken (1 after a restart).
  [[nodiscard]] int last_order() const;
  /// |e_i| w_i of the last step: each component's estimated local error over its tolerance
  /// (w_i = 1 / (rtol |y_i| + atol_i)), the terms of the error test's RMS norm. Says which
  /// states limit the step size.
  void weighted_local_errors(Vector& out) const;
  /// After AdvanceResult::Event: +1/-1 for each event function that crossed zero, else 0.
  [[nodiscard]] std::vector<int> events_found() const;
  [[nodiscard]] IntegratorStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

[[nodiscard]] const char* to_string(IntegrationMethod method);

}  // namespace vbi
