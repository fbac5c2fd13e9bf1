// The only translation unit that includes SUNDIALS. RAII owners free everything in the
// order SUNDIALS requires (integrator, solvers, matrix, vectors, context last).

#include "vbi/integrate/integrator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#include <sunnonlinsol/sunnonlinsol_newton.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

#include <fmt/format.h>

#include "sundials_handles.hpp"
#include "vbi/integrate/generalized_alpha.hpp"

namespace vbi {

IntegratorStats& IntegratorStats::operator+=(const IntegratorStats& other) {
  steps += other.steps;
  rhs_evaluations += other.rhs_evaluations;
  nonlinear_iterations += other.nonlinear_iterations;
  nonlinear_failures += other.nonlinear_failures;
  error_test_failures += other.error_test_failures;
  linear_setups += other.linear_setups;
  restarts += other.restarts;
  last_order = other.last_order;
  max_order_used = std::max(max_order_used, other.max_order_used);
  last_step = other.last_step;
  return *this;
}

IntegrationError::IntegrationError(std::string call, int flag, double t, double h,
                                   const std::string& detail)
    : std::runtime_error(fmt::format("{} failed with flag {} at t = {:.9g} s (step h = {:.3g} s){}{}",
                                     call, flag, t, h, detail.empty() ? "" : ": ", detail)),
      call_(std::move(call)),
      flag_(flag),
      t_(t),
      h_(h) {}

const char* to_string(IntegrationMethod method) { return name_of(integration_method_names, method).data(); }

namespace {

struct NonlinearSolverDeleter {
  void operator()(SUNNonlinearSolver s) const { SUNNonlinSolFree(s); }
};
struct CvodeDeleter {
  void operator()(void* mem) const { CVodeFree(&mem); }
};

using detail::ContextPtr;
using detail::LinearSolverPtr;
using detail::MatrixPtr;
using detail::VectorPtr;
using detail::view;
using detail::view_mut;
using NonlinearSolverPtr =
    std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, NonlinearSolverDeleter>;
using CvodePtr = std::unique_ptr<void, CvodeDeleter>;


}  // namespace

struct Integrator::Impl {
  OdeSystem& system;
  IntegratorOptions options;
  Vector y;  // aliased by ny: never resized after construction
  Vector atol;
  ContextPtr ctx;
  VectorPtr ny;
  VectorPtr atol_vector;
  Vector dky_buffer;  // aliased by dky (dense output), allocated on first use
  VectorPtr dky;
  Vector local_error_buffer, error_weight_buffer;  // aliased by the two below, allocated on first use
  VectorPtr local_error, error_weight;
  MatrixPtr matrix;
  LinearSolverPtr linear_solver;
  NonlinearSolverPtr nonlinear_solver;
  CvodePtr mem;
  double t = 0.0;
  IntegratorStats previous;  // accumulated over reinit() calls (CVodeReInit zeroes counters)
  int max_order_seen = 0;
  std::exception_ptr callback_error;
  std::string last_message;
  Eigen::SparseMatrix<double> jacobian;
  // method = GeneralizedAlpha: the one-step method of vbi's own, in place of CVODE.
  std::unique_ptr<GeneralizedAlphaStepper> alpha;

  Impl(OdeSystem& sys, const IntegratorOptions& opts) : system(sys), options(opts) {}

  [[nodiscard]] double current_step() const {
    double h = 0.0;
    if (mem) CVodeGetLastStep(mem.get(), &h);
    return h;
  }

  void check(int flag, const char* call) {
    if (callback_error) {
      auto error = callback_error;
      callback_error = nullptr;
      std::rethrow_exception(error);
    }
    if (flag < 0) {
      std::string detail = last_message;
      last_message.clear();
      throw IntegrationError(call, flag, t, current_step(), detail);
    }
  }

  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* data) {
    auto* self = static_cast<Impl*>(data);
    if (self->callback_error) return -1;  // a fatal error is pending: stop evaluating
    try {
      auto out = view_mut(ydot);
      self->system.rhs(t, view(y), out);
      return 0;
    } catch (...) {
      self->callback_error = std::current_exception();
      return -1;
    }
  }

  static int roots(sunrealtype t, N_Vector y, sunrealtype* gout, void* data) {
    auto* self = static_cast<Impl*>(data);
    try {
      Eigen::Map<Eigen::VectorXd> g(gout, self->system.event_count());
      self->system.events(t, view(y), g);
      return 0;
    } catch (...) {
      self->callback_error = std::current_exception();
      return -1;
    }
  }

  static int sparse_jac(sunrealtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix jac, void* data,
                        N_Vector, N_Vector, N_Vector) {
    auto* self = static_cast<Impl*>(data);
    try {
      self->system.sparse_jacobian(t, view(y), self->jacobian);
      self->jacobian.makeCompressed();
      const auto nnz = static_cast<sunindextype>(self->jacobian.nonZeros());
      if (SUNSparseMatrix_NNZ(jac) < nnz) {
        if (SUNSparseMatrix_Reallocate(jac, nnz) != 0) return -1;
      }
      SUNMatZero(jac);
      const Eigen::Index n = self->jacobian.cols();
      sunindextype* colptr = SUNSparseMatrix_IndexPointers(jac);
      sunindextype* rowind = SUNSparseMatrix_IndexValues(jac);
      sunrealtype* values = SUNSparseMatrix_Data(jac);
      for (Eigen::Index c = 0; c <= n; ++c) colptr[c] = self->jacobian.outerIndexPtr()[c];
      for (sunindextype k = 0; k < nnz; ++k) {
        rowind[k] = self->jacobian.innerIndexPtr()[k];
        values[k] = self->jacobian.valuePtr()[k];
      }
      return 0;
    } catch (...) {
      self->callback_error = std::current_exception();
      return -1;
    }
  }

  static void error_handler(int /*code*/, const char* module, const char* function, char* msg,
                            void* data) {
    auto* self = static_cast<Impl*>(data);
    self->last_message = fmt::format("{}::{}: {}", module, function, msg);
  }

  double prepared_gamma = 0.0;
  long prepared_step = 0;      // CVODE's step count at the last prepare_newton (since reinit)
  long prepared_failures = 0;  // and its Newton convergence failures

  int refresh_newton(bool force) {
    try {
      sunrealtype gamma = 0.0;
      CVodeGetCurrentGamma(mem.get(), &gamma);
      long steps = 0, failures = 0;
      if (system.newton_matrix_varies()) {
        CVodeGetNumSteps(mem.get(), &steps);
        CVodeGetNumNonlinSolvConvFails(mem.get(), &failures);
      }
      const bool stale = system.newton_matrix_varies() && (steps >= prepared_step + 20 || failures > prepared_failures);
      if (!force && !stale && prepared_gamma != 0.0 &&
          std::abs(gamma - prepared_gamma) <= 0.3 * std::abs(prepared_gamma)) {
        return 0;
      }
      prepared_step = steps;
      prepared_failures = failures;
      sunrealtype tcur = 0.0;
      N_Vector ycur = nullptr;
      CVodeGetCurrentTime(mem.get(), &tcur);
      CVodeGetCurrentState(mem.get(), &ycur);
      system.prepare_newton(tcur, view(ycur), gamma, NewtonSetup::Rebuild);  // CVODE: every setup anew
      prepared_gamma = gamma;
      return 0;
    } catch (...) {
      callback_error = std::current_exception();
      return -1;
    }
  }

  // A matrix-embedded SUNLinearSolver that hands (I - gamma J) x = b to the system.
  SUNLinearSolver make_system_solver() {
    SUNLinearSolver s = SUNLinSolNewEmpty(ctx.get());
    if (s == nullptr) throw IntegrationError("SUNLinSolNewEmpty", -1, t, 0.0, "out of memory");
    s->content = this;
    s->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_MATRIX_EMBEDDED; };
    s->ops->setup = [](SUNLinearSolver solver, SUNMatrix) -> int {
      auto* self = static_cast<Impl*>(solver->content);
      return self->refresh_newton(true);
    };
    s->ops->solve = [](SUNLinearSolver solver, SUNMatrix, N_Vector x, N_Vector b,
                       sunrealtype) -> int {
      auto* self = static_cast<Impl*>(solver->content);
      try {
        // CVODE does not always call setup for a matrix-embedded solver: refactor here
        // when γ has drifted (the same 30% rule CVODE uses for its own Jacobians).
        if (const int rc = self->refresh_newton(false); rc != 0) return rc;
        N_VScale(1.0, b, x);
        auto xv = view_mut(x);
        self->system.solve_newton(xv);
        return 0;
      } catch (...) {
        self->callback_error = std::current_exception();
        return -1;
      }
    };
    s->ops->free = [](SUNLinearSolver solver) -> int {
      solver->content = nullptr;
      SUNLinSolFreeEmpty(solver);
      return 0;
    };
    return s;
  }

  void create(double t0, const Vector& y0) {
    const Eigen::Index n = system.size();
    if (y0.size() != n) {
      throw IntegrationError("Integrator", -22, t0, 0.0,
                             fmt::format("initial state has {} entries, system has {}", y0.size(), n));
    }
    t = t0;
    y = y0;
    SUNContext raw_ctx = nullptr;
    if (SUNContext_Create(nullptr, &raw_ctx) != 0) throw IntegrationError("SUNContext_Create", -1, t0, 0.0, "");
    ctx.reset(raw_ctx);
    ny.reset(N_VMake_Serial(n, y.data(), ctx.get()));
    const bool adams = options.method == IntegrationMethod::Adams;
    mem.reset(CVodeCreate(adams ? CV_ADAMS : CV_BDF, ctx.get()));
    if (!mem) throw IntegrationError("CVodeCreate", -1, t0, 0.0, "out of memory");
    check(CVodeSetErrHandlerFn(mem.get(), &Impl::error_handler, this), "CVodeSetErrHandlerFn");
    check(CVodeInit(mem.get(), &Impl::rhs, t0, ny.get()), "CVodeInit");
    check(CVodeSetUserData(mem.get(), this), "CVodeSetUserData");
    atol = system.tolerance_scales() * options.atol;
    if (atol.size() != n || !(atol.array() > 0.0).all()) {
      throw IntegrationError("CVodeSVtolerances", -22, t0, 0.0, "absolute tolerances must be > 0");
    }
    atol_vector.reset(N_VMake_Serial(n, atol.data(), ctx.get()));
    check(CVodeSVtolerances(mem.get(), options.rtol, atol_vector.get()), "CVodeSVtolerances");
    check(CVodeSetMaxNumSteps(mem.get(), options.max_steps), "CVodeSetMaxNumSteps");
    check(CVodeSetMaxHnilWarns(mem.get(), -1), "CVodeSetMaxHnilWarns");
    if (options.max_order > 0) check(CVodeSetMaxOrd(mem.get(), options.max_order), "CVodeSetMaxOrd");
    if (options.max_step > 0) check(CVodeSetMaxStep(mem.get(), options.max_step), "CVodeSetMaxStep");
    if (options.initial_step > 0) check(CVodeSetInitStep(mem.get(), options.initial_step), "CVodeSetInitStep");

    if (options.nonlinear == NonlinearSolverKind::FixedPoint) {
      nonlinear_solver.reset(SUNNonlinSol_FixedPoint(ny.get(), options.anderson_depth, ctx.get()));
      check(CVodeSetNonlinearSolver(mem.get(), nonlinear_solver.get()), "CVodeSetNonlinearSolver");
    } else {
      nonlinear_solver.reset(SUNNonlinSol_Newton(ny.get(), ctx.get()));
      check(CVodeSetNonlinearSolver(mem.get(), nonlinear_solver.get()), "CVodeSetNonlinearSolver");
      switch (options.linear) {
        case LinearSolverKind::DenseDifferenceQuotient:
          matrix.reset(SUNDenseMatrix(n, n, ctx.get()));
          linear_solver.reset(SUNLinSol_Dense(ny.get(), matrix.get(), ctx.get()));
          check(CVodeSetLinearSolver(mem.get(), linear_solver.get(), matrix.get()), "CVodeSetLinearSolver");
          break;
        case LinearSolverKind::SparseKlu: {
          if (!system.has_sparse_jacobian()) {
            throw IntegrationError("CVodeSetLinearSolver", -22, t0, 0.0,
                                   "KLU needs a sparse Jacobian, which this system does not provide");
          }
          system.sparse_jacobian(t0, y, jacobian);
          const auto nnz = std::max<sunindextype>(1, static_cast<sunindextype>(jacobian.nonZeros()));
          matrix.reset(SUNSparseMatrix(n, n, nnz, CSC_MAT, ctx.get()));
          linear_solver.reset(SUNLinSol_KLU(ny.get(), matrix.get(), ctx.get()));
          check(CVodeSetLinearSolver(mem.get(), linear_solver.get(), matrix.get()), "CVodeSetLinearSolver");
          check(CVodeSetJacFn(mem.get(), &Impl::sparse_jac), "CVodeSetJacFn");
          break;
        }
        case LinearSolverKind::SystemProvided:
          if (!system.has_newton_solver()) {
            throw IntegrationError("CVodeSetLinearSolver", -22, t0, 0.0,
                                   "this system provides no structured Newton solver");
          }
          linear_solver.reset(make_system_solver());
          check(CVodeSetLinearSolver(mem.get(), linear_solver.get(), nullptr), "CVodeSetLinearSolver");
          break;
      }
    }
    if (system.event_count() > 0) {
      check(CVodeRootInit(mem.get(), system.event_count(), &Impl::roots), "CVodeRootInit");
      CVodeSetNoInactiveRootWarn(mem.get());
    }
  }

  [[nodiscard]] IntegratorStats current_stats() const {
    IntegratorStats s;
    long nsteps = 0, nfevals = 0, nlinsetups = 0, netfails = 0;
    int qlast = 0, qcur = 0;
    sunrealtype hinused = 0, hlast = 0, hcur = 0, tcur = 0;
    CVodeGetIntegratorStats(mem.get(), &nsteps, &nfevals, &nlinsetups, &netfails, &qlast, &qcur,
                            &hinused, &hlast, &hcur, &tcur);
    long nniters = 0, nncfails = 0;
    CVodeGetNumNonlinSolvIters(mem.get(), &nniters);
    CVodeGetNumNonlinSolvConvFails(mem.get(), &nncfails);
    s.steps = nsteps;
    s.rhs_evaluations = nfevals;
    s.linear_setups = nlinsetups;
    s.error_test_failures = netfails;
    s.nonlinear_iterations = nniters;
    s.nonlinear_failures = nncfails;
    s.last_order = qlast;
    s.last_step = hlast;
    return s;
  }
};

Integrator::Integrator(OdeSystem& system, double t0, const Vector& y0, const IntegratorOptions& options)
    : impl_(std::make_unique<Impl>(system, options)) {
  if (options.method == IntegrationMethod::Exact) {
    throw IntegrationError("Integrator", -22, t0, 0.0,
                           "method \"exact\" does not step in time: run it through run_simulation (moving forces)");
  }
  if (options.method == IntegrationMethod::GeneralizedAlpha) {
    GeneralizedAlphaOptions a;
    a.rho_infinity = options.rho_infinity;
    a.rtol = options.rtol;
    a.atol = options.atol * system.tolerance_scales();
    a.max_step = options.max_step;
    a.initial_step = options.initial_step;
    a.max_steps = options.max_steps;
    a.system_solver = options.linear == LinearSolverKind::SystemProvided;
    impl_->alpha = std::make_unique<GeneralizedAlphaStepper>(system, t0, y0, a);
    return;
  }
  impl_->create(t0, y0);
}

Integrator::~Integrator() = default;

AdvanceResult Integrator::advance(double t_out, double t_stop, bool single_step) {
  Impl& s = *impl_;
  if (s.alpha) return s.alpha->advance(t_out, t_stop, single_step);
  if (std::isfinite(t_stop)) s.check(CVodeSetStopTime(s.mem.get(), t_stop), "CVodeSetStopTime");
  sunrealtype t_reached = s.t;
  const int flag = CVode(s.mem.get(), t_out, s.ny.get(), &t_reached, single_step ? CV_ONE_STEP : CV_NORMAL);
  s.t = t_reached;
  s.check(flag, "CVode");
  int q = 0;
  CVodeGetLastOrder(s.mem.get(), &q);
  s.max_order_seen = std::max(s.max_order_seen, q);
  if (flag == CV_ROOT_RETURN) return AdvanceResult::Event;
  if (flag == CV_TSTOP_RETURN || t_reached == t_stop) return AdvanceResult::ReachedStop;
  return AdvanceResult::ReachedOutput;
}

void Integrator::reinit(double t, const Vector& y, Discontinuity kind) {
  Impl& s = *impl_;
  if (s.alpha) {
    s.alpha->reinit(t, y, kind);
    return;
  }
  IntegratorStats done = s.current_stats();
  done.restarts = 1;
  s.previous += done;
  s.t = t;
  s.y = y;
  s.prepared_step = 0;  // CVODE's counters restart
  s.prepared_failures = 0;
  s.check(CVodeReInit(s.mem.get(), t, s.ny.get()), "CVodeReInit");
}

double Integrator::time() const { return impl_->alpha ? impl_->alpha->time() : impl_->t; }
const Vector& Integrator::state() const { return impl_->alpha ? impl_->alpha->state() : impl_->y; }

Vector Integrator::dense_output(double t, int k) const {
  Vector out;
  dense_output(t, k, out);
  return out;
}

void Integrator::dense_output(double t, int k, Vector& out) const {
  Impl& s = *impl_;
  if (s.alpha) {
    s.alpha->dense_output(t, k, out);
    return;
  }
  if (!s.dky) {
    s.dky_buffer.resize(s.y.size());
    s.dky.reset(N_VMake_Serial(s.dky_buffer.size(), s.dky_buffer.data(), s.ctx.get()));
  }
  s.check(CVodeGetDky(s.mem.get(), t, k, s.dky.get()), "CVodeGetDky");
  out = s.dky_buffer;
}

void Integrator::weighted_local_errors(Vector& out) const {
  Impl& m = *impl_;
  if (m.alpha) {
    m.alpha->weighted_local_errors(out);
    return;
  }
  if (!m.local_error) {  // called after every step by the run loop: no allocation after the first
    const Eigen::Index n = m.system.size();
    m.local_error_buffer.resize(n);
    m.error_weight_buffer.resize(n);
    m.local_error.reset(N_VMake_Serial(n, m.local_error_buffer.data(), m.ctx.get()));
    m.error_weight.reset(N_VMake_Serial(n, m.error_weight_buffer.data(), m.ctx.get()));
  }
  m.check(CVodeGetEstLocalErrors(m.mem.get(), m.local_error.get()), "CVodeGetEstLocalErrors");
  m.check(CVodeGetErrWeights(m.mem.get(), m.error_weight.get()), "CVodeGetErrWeights");
  out = m.local_error_buffer.cwiseAbs().cwiseProduct(m.error_weight_buffer);
}

int Integrator::last_order() const {
  if (impl_->alpha) return impl_->alpha->last_order();
  int q = 0;
  CVodeGetLastOrder(impl_->mem.get(), &q);
  return q;
}

std::vector<int> Integrator::events_found() const {
  if (impl_->alpha) return impl_->alpha->events_found();
  std::vector<int> found(static_cast<std::size_t>(impl_->system.event_count()), 0);
  if (!found.empty()) impl_->check(CVodeGetRootInfo(impl_->mem.get(), found.data()), "CVodeGetRootInfo");
  return found;
}

IntegratorStats Integrator::stats() const {
  if (impl_->alpha) {
    IntegratorStats s = impl_->alpha->stats();
    s.max_order_used = 2;
    return s;
  }
  IntegratorStats total = impl_->previous;
  total += impl_->current_stats();
  total.max_order_used = std::max(total.max_order_used, impl_->max_order_seen);
  return total;
}

}  // namespace vbi
