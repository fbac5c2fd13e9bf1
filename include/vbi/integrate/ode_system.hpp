#pragma once
// The interface every time integrator in vbi sees: y' = f(t, y), with optional event
// functions g(t, y) (roots) and an optional way to solve the Newton system of an
// implicit method. The integrator never knows what y holds (beam DOFs, modal amplitudes,
// vehicle coordinates); the system never knows which integrator drives it.

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace vbi {

/// Why the integrator asks for a Newton matrix (OdeSystem::prepare_newton). Rebuild: at a start
/// or restart, after a Newton convergence failure, and periodically: the system's Jacobian is
/// re-evaluated at (t, y). Refactor: γ has drifted, or the periodic refresh of a varying matrix
/// within the Jacobian's life: a system may keep its Jacobian blocks and redo only what depends
/// on γ and on where its loads act.
enum class NewtonSetup { Refactor, Rebuild };

using Vector = Eigen::VectorXd;
using VectorRef = Eigen::Ref<Eigen::VectorXd>;
using ConstVectorRef = Eigen::Ref<const Eigen::VectorXd>;

class OdeSystem {
 public:
  OdeSystem() = default;
  OdeSystem(const OdeSystem&) = delete;
  OdeSystem& operator=(const OdeSystem&) = delete;
  virtual ~OdeSystem() = default;

  [[nodiscard]] virtual Eigen::Index size() const = 0;

  /// ydot = f(t, y). May throw; the integrator stops and rethrows after cleaning up.
  virtual void rhs(double t, const ConstVectorRef& y, VectorRef ydot) = 0;

  /// Typical magnitude of each state component: the absolute tolerance of component i is
  /// atol · scale_i, so that displacements, rotations and velocities are judged alike.
  [[nodiscard]] virtual Vector tolerance_scales() const { return Vector::Ones(size()); }

  /// Number of event functions g_i(t, y) whose sign changes the integrator must locate.
  [[nodiscard]] virtual int event_count() const { return 0; }
  virtual void events(double /*t*/, const ConstVectorRef& /*y*/, VectorRef /*g*/) {}

  /// Sparse Jacobian df/dy for Newton with KLU (LinearSolverKind::SparseKlu).
  [[nodiscard]] virtual bool has_sparse_jacobian() const { return false; }
  virtual void sparse_jacobian(double /*t*/, const ConstVectorRef& /*y*/,
                               Eigen::SparseMatrix<double>& /*jac*/) {}

  /// The system's own solver for the Newton matrix (I - gamma J) x = b of an implicit
  /// step (LinearSolverKind::SystemProvided). `prepare_newton` is called when gamma has
  /// moved enough for a new factorisation; `solve_newton` overwrites b with x.
  [[nodiscard]] virtual bool has_newton_solver() const { return false; }
  /// True when the system's Newton matrix changes with y and t (a nonlinear system), not only
  /// with gamma: the integrator then also calls prepare_newton every 20 steps and after a
  /// Newton convergence failure, the refresh rule CVODE applies to its own matrices (it never
  /// calls the setup of a matrix-embedded solver itself).
  [[nodiscard]] virtual bool newton_matrix_varies() const { return false; }
  virtual void prepare_newton(double /*t*/, const ConstVectorRef& /*y*/, double /*gamma*/, NewtonSetup /*setup*/) {}
  virtual void solve_newton(VectorRef /*b*/) {}
};

}  // namespace vbi
