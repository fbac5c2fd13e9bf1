#include "vbi/simulate/exact_moving_load.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <optional>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "vbi/beam/element.hpp"
#include "vbi/beam/mode_cutoff.hpp"
#include "vbi/beam/modes.hpp"
#include "vbi/beam/moment_influence_line.hpp"
#include "vbi/beam/spd_solver.hpp"
#include "vbi/loads/force_window.hpp"
#include "extreme_tracker.hpp"

namespace vbi {
namespace {

using cplx = std::complex<double>;
constexpr double two_pi = 2.0 * std::numbers::pi;
// Segments with |λh| below a limit use the Taylor series of the mode, above it the polynomial
// particular solution plus the free response, whose rounding grows like (p+1)! / |λh|^(p+1):
// at most ~400 ε for cubic forcing (limit 0.5), ~40 ε for degree 6 (limit 2).
double taylor_limit(int degree) { return degree <= 3 ? 0.5 : 2.0; }
constexpr int max_taylor_terms = 48;
// Extremes are bracketed on a grid that resolves the modes whose sum carries the probe but for
// this fraction of its scale (the largest of |static extreme|, |max|, |min| so far).
constexpr double extreme_tolerance = 1e-10;
// The first bracketing grid resolves the probe to this fraction of its scale; candidates that
// could change an extreme are searched again, 1000x tighter each time, down to extreme_tolerance.
constexpr double first_tolerance = 1e-4;
constexpr int grid_per_period = 8;
constexpr long max_grid_points = 4'000'000;

// e^z as e^{Re z} (cos Im z + i sin Im z): libm's cexp spends most of its time saving and
// restoring the rounding mode, this is twice as fast and as accurate for finite z.
cplx exp_of(cplx z) {
  const double m = std::exp(z.real());
  return {m * std::cos(z.imag()), m * std::sin(z.imag())};
}

// e^{λ τ} for every λ.
Eigen::VectorXcd exp_of(const Eigen::VectorXcd& lambda, double tau) {
  Eigen::VectorXcd out(lambda.size());
  for (Eigen::Index e = 0; e < lambda.size(); ++e) out(e) = exp_of(lambda(e) * tau);
  return out;
}

double horner(const std::vector<double>& c, double t) {
  double s = 0.0;
  for (std::size_t i = c.size(); i-- > 0;) s = s * t + c[i];
  return s;
}

std::vector<double> derivative(const std::vector<double>& c) {
  if (c.size() <= 1) return {0.0};
  std::vector<double> d(c.size() - 1);
  for (std::size_t i = 1; i < c.size(); ++i) d[i - 1] = static_cast<double>(i) * c[i];
  return d;
}

// One first-order complex mode of a real mode k: ż = λ z + β f_k, q_k += gain · Re z.
struct ComplexMode {
  cplx lambda;
  int mode = 0;
  double out_gain = 1.0;
  cplx in_gain;
};

struct ProbePlan {
  int derivative = 0;         // 0: value, 1: rate, 2: second rate of the modal sum
  Eigen::VectorXd on_modes;   // functional on the real modes (0 where cut off)
  Eigen::VectorXcd mu;        // the same on the complex modes, with their gains
  Eigen::VectorXd residual;   // static correction (K⁻¹ − Φ Ω⁻² Φᵀ) n_p on the active DOFs, or empty
  Eigen::VectorXd influence;  // deflection probes: K⁻¹ n_p, the static influence line (Maxwell)
  int modes_counted = 0;
  // Moment probes: the element holding x_p, and the feed-through of a unit downward force on
  // it, (x_p − x_a) N_w1(ξ) − N_w2(ξ) as a cubic in ξ, minus (x_p − s) while s < x_p.
  int moment_element = -1;
  double moment_x = 0.0;
  std::array<double, 4> moment_cubic{};
  // and its parts on the rates: (β c + α c_acc)ᵀ u̇ and c_accᵀ ü on the complex modes.
  Eigen::VectorXcd mu_rate, mu_accel;
};

using Tracker = detail::ExtremeTracker;

std::string damper_list(const BeamDescription& d) {
  std::vector<std::string> items;
  for (std::size_t i = 0; i < d.supports.size(); ++i) {
    const PointSprings& s = d.supports[i].springs;
    if (s.vertical_damping_Ns_per_m > 0.0) items.push_back(fmt::format("beam.supports[{}].cv", i));
    if (s.rotational_damping_Nms_per_rad > 0.0) items.push_back(fmt::format("beam.supports[{}].cr", i));
  }
  for (std::size_t i = 0; i < d.continuous_foundations.size(); ++i) {
    if (d.continuous_foundations[i].vertical_damping_Ns_per_m2 > 0.0) {
      items.push_back(fmt::format("foundation.continuous[{}].cv", i));
    }
  }
  for (std::size_t i = 0; i < d.discrete_foundations.size(); ++i) {
    const PointSprings& s = d.discrete_foundations[i].springs;
    if (s.vertical_damping_Ns_per_m > 0.0) items.push_back(fmt::format("foundation.discrete[{}].cv", i));
    if (s.rotational_damping_Nms_per_rad > 0.0) items.push_back(fmt::format("foundation.discrete[{}].cr", i));
  }
  const bool springs = std::any_of(d.supports.begin(), d.supports.end(),
                                   [](const Support& s) {
                                     return s.springs.vertical_N_per_m > 0.0 || s.springs.rotational_Nm_per_rad > 0.0;
                                   }) ||
                       !d.discrete_foundations.empty() || !d.continuous_foundations.empty();
  if (springs && ((d.rayleigh && d.rayleigh->beta_s > 0.0) || d.modal_damping)) {
    items.emplace_back("beam.damping (its stiffness part acts on the beam alone, not on the foundation springs)");
  }
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + items[i];
  return out;
}

// The spec's beam, once the spec is one the exact method runs (a null beam is refused too).
const std::shared_ptr<const BeamModel>& exact_beam(const SimulationSpec& s) {
  check_exact_applicable(s);
  return s.beam;
}

}  // namespace

// Everything fixed for the runs of one beam: modes, complex modes, probe functionals, shape
// polynomials. Owns copies of the reduction and probes it was built from and shares the spec's
// beam (ExactModalBasis::fits compares them).
class ExactModel {
 public:
  ExactModel(const SimulationSpec& spec, bool every_mode);

  std::shared_ptr<const BeamModel> beam_model;  // the spec's, shared (never null)
  const BeamModel& beam = *beam_model;
  BeamReduction reduction;
  std::vector<Probe> probe_specs;
  bool every_mode = false;
  Eigen::MatrixXd phi;  // active DOFs × kept vertical modes
  Eigen::VectorXd omega;
  std::vector<double> f_Hz;
  std::vector<ComplexMode> cmodes;
  Eigen::VectorXcd lambda;  // of the complex modes
  Eigen::VectorXcd inverse_lambda;
  Eigen::VectorXd speeds;  // |λ|
  [[nodiscard]] double speed(Eigen::Index e) const { return speeds(e); }
  std::vector<int> by_speed;  // complex modes by ascending |λ|
  std::vector<ProbePlan> probes;
  // Per element: N_w of the 6 local DOFs as cubics in ξ (coefficients of ξ^0..ξ^3).
  std::vector<std::array<std::array<double, 4>, 6>> shape_cubic;

 private:
  void build_modes();
  bool vertical_modes_dense();
  void check_restrained() const;
  void build_complex_modes();
  void build_probes();
  void drop_unseen_modes();
};

ExactModel::ExactModel(const SimulationSpec& s, bool keep_every_mode)
    : beam_model(exact_beam(s)), reduction(s.reduction), probe_specs(s.probes), every_mode(keep_every_mode) {
  build_modes();
  build_complex_modes();
  // Cubic coefficients from four samples of the element's own shape functions.
  Eigen::Matrix4d vandermonde;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) vandermonde(i, j) = std::pow(i / 3.0, j);
  }
  const Eigen::Matrix4d inverse = vandermonde.inverse();
  for (const BeamElement& e : beam.elements()) {
    Eigen::Matrix<double, 4, 6> samples;
    for (int i = 0; i < 4; ++i) samples.row(i) = element_shape_functions(i / 3.0, e.length_m).row(1);
    const Eigen::Matrix<double, 4, 6> coef = inverse * samples;
    std::array<std::array<double, 4>, 6> c{};
    for (int l = 0; l < 6; ++l) {
      for (int m = 0; m < 4; ++m) c[static_cast<std::size_t>(l)][static_cast<std::size_t>(m)] = coef(m, l);
    }
    shape_cubic.push_back(c);
  }
  build_probes();
  if (!keep_every_mode) drop_unseen_modes();
}

void ExactModel::build_modes() {
  const int n_active = beam.active_dof_count();
  const BeamReduction& r = reduction;
  if (vertical_modes_dense()) {
    // A reduction keeps the lowest of the same modes.
    Eigen::Index kept = phi.cols();
    if (r.enabled && r.mode_count > 0) kept = std::min<Eigen::Index>(kept, r.mode_count);
    if (r.enabled && r.mode_count == 0) {
      kept = static_cast<Eigen::Index>(std::count_if(f_Hz.begin(), f_Hz.end(), [&](double f) { return mode_within_cutoff(f, r.cutoff_Hz); }));
    }
    if (kept == 0) throw ExactMethodError("the beam has no vertical mode to keep: raise beam.reduction.modes or cutoff");
    phi.conservativeResize(Eigen::NoChange, kept);
    omega.conservativeResize(kept);
    f_Hz.resize(static_cast<std::size_t>(kept));
    return;
  }
  ModeOptions options;
  options.dense_limit = std::max(options.dense_limit, std::min(n_active, 4000));
  options.count = r.enabled && r.mode_count > 0 ? std::min(n_active, 2 * r.mode_count + 8) : n_active;
  if (r.enabled && r.mode_count == 0) options.count = std::min(n_active, 32);
  std::vector<int> keep;
  BeamModes modes;
  for (;;) {
    modes = compute_beam_modes(beam, options);
    keep.clear();
    const auto f = modes.frequencies_Hz();
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (modes.kind[i] != BeamModeKind::Vertical) continue;
      if (r.enabled && r.mode_count == 0 && !mode_within_cutoff(f[i], r.cutoff_Hz)) continue;
      if (r.enabled && r.mode_count > 0 && static_cast<int>(keep.size()) >= r.mode_count) continue;
      keep.push_back(static_cast<int>(i));
    }
    const bool enough = !r.enabled || (r.mode_count > 0 ? static_cast<int>(keep.size()) >= r.mode_count
                                                         : !f.empty() && !mode_within_cutoff(f.back(), r.cutoff_Hz));
    if (enough || options.count >= n_active) break;
    options.count = std::min(n_active, 2 * options.count);
  }
  if (keep.empty()) throw ExactMethodError("the beam has no vertical mode to keep: raise beam.reduction.modes or cutoff");
  const auto n = static_cast<Eigen::Index>(keep.size());
  phi.resize(n_active, n);
  omega.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const auto k = static_cast<std::size_t>(keep[static_cast<std::size_t>(j)]);
    phi.col(j) = modes.basis.shapes.col(static_cast<Eigen::Index>(k));
    omega(j) = modes.basis.omega_rad_per_s[k];
    f_Hz.push_back(omega(j) / two_pi);
  }
  check_restrained();
}

// Every vertical mode at once from the dense w–θ block (axial and bending DOFs are uncoupled in
// K, M: the block is a third smaller than the whole problem). False when the model is too large
// for a dense solve or the blocks are coupled (then build_modes classifies the modes instead).
bool ExactModel::vertical_modes_dense() {
  const int n_active = beam.active_dof_count();
  std::vector<int> vertical, index(static_cast<std::size_t>(n_active), -1);
  for (int a = 0; a < n_active; ++a) {
    if (beam.active_to_full()[static_cast<std::size_t>(a)] % 3 != 0) {
      index[static_cast<std::size_t>(a)] = static_cast<int>(vertical.size());
      vertical.push_back(a);
    }
  }
  const auto nv = static_cast<Eigen::Index>(vertical.size());
  if (nv == 0 || nv > 3000) return false;
  // The w–θ block of a sparse matrix; false if it couples to the axial DOFs.
  auto block = [&](const Eigen::SparseMatrix<double>& sparse, Eigen::MatrixXd& dense) {
    dense = Eigen::MatrixXd::Zero(nv, nv);
    for (int col = 0; col < sparse.outerSize(); ++col) {
      for (Eigen::SparseMatrix<double>::InnerIterator it(sparse, col); it; ++it) {
        const int i = index[static_cast<std::size_t>(it.row())], j = index[static_cast<std::size_t>(it.col())];
        if ((i < 0) != (j < 0) && it.value() != 0.0) return false;
        if (i >= 0 && j >= 0) dense(i, j) = it.value();
      }
    }
    return true;
  };
  Eigen::MatrixXd k, m;
  if (!block(beam.stiffness(), k) || !block(beam.mass(), m)) return false;
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(k, m, Eigen::ComputeEigenvectors | Eigen::Ax_lBx);
  if (solver.info() != Eigen::Success) return false;
  phi = Eigen::MatrixXd::Zero(n_active, nv);
  omega.resize(nv);
  for (Eigen::Index j = 0; j < nv; ++j) {
    for (Eigen::Index i = 0; i < nv; ++i) phi(vertical[static_cast<std::size_t>(i)], j) = solver.eigenvectors()(i, j);
    omega(j) = std::sqrt(std::max(solver.eigenvalues()(j), 0.0));
    f_Hz.push_back(omega(j) / two_pi);
  }
  check_restrained();
  return true;
}

void ExactModel::check_restrained() const {
  if (!(omega(0) > 1e-9)) {
    throw ExactMethodError(fmt::format(
        "the beam's first vertical mode has f = {:.3g} Hz, a rigid-body mode: either the supports leave the beam "
        "free (add supports or springs) or its bending stiffness EI is near zero (check the section's units)",
        f_Hz.front()));
  }
}

void ExactModel::build_complex_modes() {
  const Eigen::Index n = phi.cols();
  const std::string dampers = damper_list(beam.description());
  // Without dampers and foundation springs the damping is α M + β K: the modes diagonalise it
  // by construction, with 2 ζ_k ω_k = α + β ω_k². That is decided from the model, not from the
  // rounding of Φᵀ C Φ, whose cross terms grow like ε ‖K‖ / ω_k² with the mesh (1e-7 of the
  // modal damping at 200 elements a span) and would refuse fine meshes.
  const bool proportional = dampers.empty();
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n, n);
  if (proportional) {
    for (Eigen::Index k = 0; k < n; ++k) d(k, k) = beam.rayleigh().alpha_per_s + beam.rayleigh().beta_s * omega(k) * omega(k);
  } else {
    d = phi.transpose() * (beam.damping() * phi);
  }
  const double dmax = d.diagonal().cwiseAbs().maxCoeff();
  double coupling = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      if (i != j) coupling = std::max(coupling, std::abs(d(i, j)));
    }
  }
  // With dampers or springs under a stiffness-proportional part the coupling is real (of the
  // order of the damping itself); 1e-9 of the largest modal damping lies far above rounding.
  if (coupling > 1e-9 * dmax && coupling > 0.0) {
    throw ExactMethodError(fmt::format(
        "integrator.method = \"exact\" needs damping that the beam's modes diagonalise (Rayleigh damping or modal "
        "ratios of a beam without dampers or foundation springs); here the damping couples the modes (largest "
        "modal cross term {:.3g} of the largest modal damping){}; use integrator.method = \"adams\"",
        coupling / dmax, dampers.empty() ? std::string() : ", from " + dampers));
  }
  for (Eigen::Index k = 0; k < n; ++k) {
    const double w = omega(k);
    const double zeta = d(k, k) / (2.0 * w);
    const int mode = static_cast<int>(k);
    if (zeta < 1.0 - 1e-6) {
      const cplx lam(-zeta * w, w * std::sqrt(1.0 - zeta * zeta));
      cmodes.push_back({lam, mode, 2.0, 1.0 / (lam - std::conj(lam))});
    } else if (zeta > 1.0 + 1e-6) {
      const double root = w * std::sqrt(zeta * zeta - 1.0);
      const cplx l1(-zeta * w + root, 0.0), l2(-zeta * w - root, 0.0);
      cmodes.push_back({l1, mode, 1.0, 1.0 / (l1 - l2)});
      cmodes.push_back({l2, mode, 1.0, 1.0 / (l2 - l1)});
    } else {
      throw ExactMethodError(fmt::format("beam mode {} ({:.6g} Hz) is critically damped (ζ = {:.9g}); the exact "
                                         "method needs ζ ≠ 1: change the damping or use integrator.method = \"adams\"",
                                         k + 1, f_Hz[static_cast<std::size_t>(k)], zeta));
    }
  }
  lambda.resize(static_cast<Eigen::Index>(cmodes.size()));
  for (std::size_t e = 0; e < cmodes.size(); ++e) lambda(static_cast<Eigen::Index>(e)) = cmodes[e].lambda;
  inverse_lambda = lambda.cwiseInverse();
  speeds = lambda.cwiseAbs();
  by_speed.resize(cmodes.size());
  for (std::size_t e = 0; e < cmodes.size(); ++e) by_speed[e] = static_cast<int>(e);
  std::stable_sort(by_speed.begin(), by_speed.end(), [&](int a, int b) {
    return std::abs(cmodes[static_cast<std::size_t>(a)].lambda) < std::abs(cmodes[static_cast<std::size_t>(b)].lambda);
  });
}

// Modes that no probe sees (a mid-span probe of a symmetric beam: the antisymmetric modes) add
// nothing to any result: they are not integrated. "Sees": its weight in some probe exceeds
// 1e-13 of that probe's largest modal weight (the rounding of a zero).
void ExactModel::drop_unseen_modes() {
  std::vector<char> seen(static_cast<std::size_t>(phi.cols()), 0);
  for (const ProbePlan& plan : probes) {
    const double largest = plan.on_modes.cwiseAbs().maxCoeff();
    for (Eigen::Index k = 0; k < plan.on_modes.size(); ++k) {
      if (std::abs(plan.on_modes(k)) > 1e-13 * largest) seen[static_cast<std::size_t>(k)] = 1;
    }
  }
  std::vector<std::size_t> keep;
  for (std::size_t e = 0; e < cmodes.size(); ++e) {
    if (seen[static_cast<std::size_t>(cmodes[e].mode)] != 0) keep.push_back(e);
  }
  // Probes that see no mode at all (a deflection on a rigid support is zero at every instant)
  // still run on the lowest mode, so that every segment has a closed form to evaluate.
  if (keep.empty()) {
    for (std::size_t e = 0; e < cmodes.size(); ++e) {
      if (cmodes[e].mode == cmodes.front().mode) keep.push_back(e);
    }
  }
  if (keep.size() == cmodes.size()) return;
  std::vector<ComplexMode> kept;
  kept.reserve(keep.size());
  for (const std::size_t e : keep) kept.push_back(cmodes[e]);
  cmodes = kept;
  const auto n = static_cast<Eigen::Index>(keep.size());
  Eigen::VectorXcd l(n);
  for (Eigen::Index e = 0; e < n; ++e) l(e) = cmodes[static_cast<std::size_t>(e)].lambda;
  lambda = l;
  inverse_lambda = lambda.cwiseInverse();
  speeds = lambda.cwiseAbs();
  by_speed.resize(cmodes.size());
  for (std::size_t e = 0; e < cmodes.size(); ++e) by_speed[e] = static_cast<int>(e);
  std::stable_sort(by_speed.begin(), by_speed.end(), [&](int a, int b) { return speeds(a) < speeds(b); });
  auto pruned = [&](const Eigen::VectorXcd& all) {
    Eigen::VectorXcd out(n);
    for (Eigen::Index e = 0; e < n; ++e) out(e) = all(static_cast<Eigen::Index>(keep[static_cast<std::size_t>(e)]));
    return out;
  };
  for (ProbePlan& plan : probes) {
    plan.mu = pruned(plan.mu);
    if (plan.mu_rate.size() > 0) plan.mu_rate = pruned(plan.mu_rate);
    if (plan.mu_accel.size() > 0) plan.mu_accel = pruned(plan.mu_accel);
  }
}

void ExactModel::build_probes() {
  // With every mode kept the correction is the rounding of the eigensolver (Φ Ω⁻² Φᵀ differs from
  // K⁻¹ by ~1e-10 at 32 elements): it keeps the quasi-static part of the response exact.
  const bool correct = !reduction.enabled || reduction.static_correction;
  std::optional<SpdSolver> stiffness;
  // A functional on the real modes as weights on the complex modes.
  auto on_complex_modes = [&](const Eigen::VectorXd& on_modes) {
    Eigen::VectorXcd mu(static_cast<Eigen::Index>(cmodes.size()));
    for (std::size_t e = 0; e < cmodes.size(); ++e) mu(static_cast<Eigen::Index>(e)) = cmodes[e].out_gain * on_modes(cmodes[e].mode);
    return mu;
  };
  for (const Probe& p : probe_specs) {
    int row = 1;
    ProbePlan plan;
    switch (p.quantity) {
      case ProbeQuantity::Deflection: break;
      case ProbeQuantity::Velocity: plan.derivative = 1; break;
      case ProbeQuantity::Acceleration: plan.derivative = 2; break;
      case ProbeQuantity::Longitudinal: row = 0; break;
      case ProbeQuantity::Rotation: row = 2; break;
      case ProbeQuantity::Moment: row = -1; break;
      default:
        throw ExactMethodError(fmt::format("probe '{}': {} belongs to a moving mass; integrator.method = \"exact\" "
                                           "is for moving forces",
                                           p.name, to_string(p.quantity)));
    }
    Eigen::VectorXd shape = Eigen::VectorXd::Zero(beam.active_dof_count());
    if (p.quantity == ProbeQuantity::Moment) {
      // M = cᵀ u_e plus the feed-through of the forces on the element (vbi/beam/moment_influence_line.hpp).
      MomentFunctional f;
      try {
        f = bending_moment_functional(beam, p.x_m);
      } catch (const BeamError& e) {
        throw ExactMethodError(fmt::format("probe '{}': {}", p.name, e.what()));
      }
      const auto dofs = beam.element_active_dofs(f.element);
      Eigen::VectorXd rate = Eigen::VectorXd::Zero(beam.active_dof_count()), accel = rate;
      for (int k = 0; k < 6; ++k) {
        const int a = dofs[static_cast<std::size_t>(k)];
        if (a < 0) continue;
        shape(a) += f.c(k);
        rate(a) += f.beta_s * f.c(k) + f.alpha_per_s * f.c_acc(k);
        accel(a) += f.c_acc(k);
      }
      plan.mu_rate = on_complex_modes(phi.transpose() * rate);
      plan.mu_accel = on_complex_modes(phi.transpose() * accel);
      plan.moment_element = f.element;
      plan.moment_x = p.x_m;
      const auto& cubic = shape_cubic[static_cast<std::size_t>(f.element)];
      for (std::size_t m = 0; m < 4; ++m) plan.moment_cubic[m] = (p.x_m - f.x_a_m) * cubic[1][m] - cubic[2][m];
    } else {
      const BeamLocation loc = beam.locate(p.x_m);
      const auto dofs = beam.element_active_dofs(loc.element);
      const auto nf = element_shape_functions(loc.xi, beam.elements()[static_cast<std::size_t>(loc.element)].length_m);
      for (int k = 0; k < 6; ++k) {
        if (dofs[static_cast<std::size_t>(k)] >= 0) shape(dofs[static_cast<std::size_t>(k)]) += nf(row, k);
      }
    }
    plan.on_modes = phi.transpose() * shape;
    plan.modes_counted = static_cast<int>(plan.on_modes.size());
    if (p.cutoff_Hz > 0.0) {
      plan.modes_counted = 0;
      for (Eigen::Index k = 0; k < plan.on_modes.size(); ++k) {
        if (!mode_within_cutoff(f_Hz[static_cast<std::size_t>(k)], p.cutoff_Hz)) {
          plan.on_modes(k) = 0.0;
        } else {
          ++plan.modes_counted;
        }
      }
    }
    plan.mu = on_complex_modes(plan.on_modes);
    if (plan.moment_element >= 0) {
      // ż = λ z + g and z̈ = λ² z + λ g + ġ: the rate parts fold into the weights on z, and
      // the forcing g of each segment adds (μ_rate + μ_accel λ) g + μ_accel ġ (build_segment).
      plan.mu += plan.mu_rate.cwiseProduct(lambda) + plan.mu_accel.cwiseProduct(lambda.cwiseProduct(lambda));
    }
    if ((correct && plan.derivative == 0) || p.quantity == ProbeQuantity::Deflection) {
      if (!stiffness) stiffness.emplace(beam.stiffness());
      const Eigen::VectorXd g = stiffness->solve(shape);
      if (p.quantity == ProbeQuantity::Deflection) plan.influence = g;
      if (correct && plan.derivative == 0) {
        Eigen::VectorXd r = g;
        for (Eigen::Index j = 0; j < phi.cols(); ++j) r -= phi.col(j) * (phi.col(j).dot(shape) / (omega(j) * omega(j)));
        plan.residual = r;
      }
    }
    probes.push_back(std::move(plan));
  }
}

namespace {

// The static extreme of a probe under the group of forces moving along the beam: max |w_static|
// over the reference position s, with w_static(s) = Σ_j (−F_j) N_w(s + o_j)ᵀ g (g = K⁻¹ n_p).
// Between the positions where some force crosses a node it is one cubic in s, so its extremes
// are the ends and the roots of a quadratic: exact, no sampling.
double static_extreme(const ExactModel& m, const Eigen::VectorXd& g, const std::vector<MovingForce>& forces) {
  const double length = m.beam.length_m();
  const auto& nodes = m.beam.node_x();
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  std::vector<double> cuts;
  for (const MovingForce& f : forces) {
    lo = std::min(lo, -f.offset_m);
    hi = std::max(hi, length - f.offset_m);
    for (const double x : nodes) cuts.push_back(x - f.offset_m);
  }
  std::sort(cuts.begin(), cuts.end());
  std::vector<double> points{lo};
  for (const double c : cuts) {
    if (c > points.back() && c < hi) points.push_back(c);
  }
  points.push_back(hi);
  double best = 0.0;
  auto offer = [&](double w) {
    if (std::abs(w) > std::abs(best)) best = w;
  };
  const ForceWindow window(forces);
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const double a = points[i], b = points[i + 1], mid = 0.5 * (a + b);
    if (!(b > a)) continue;
    std::array<double, 4> w{};  // W(σ) = Σ w_m σ^m, σ = s − a
    const auto [first, last] = window.between(-mid, length - mid);
    for (std::size_t fi = first; fi < last; ++fi) {
      const MovingForce& f = forces[fi];
      const double x_mid = mid + f.offset_m;
      if (x_mid < 0.0 || x_mid > length || f.downward_N == 0.0) continue;
      const BeamLocation loc = m.beam.locate(x_mid);
      const BeamElement& el = m.beam.elements()[static_cast<std::size_t>(loc.element)];
      const double xa = nodes[static_cast<std::size_t>(el.node_a)];
      const double alpha = (a + f.offset_m - xa) / el.length_m, beta = 1.0 / el.length_m;  // ξ = α + β σ
      const auto dofs = m.beam.element_active_dofs(loc.element);
      const auto& cubic = m.shape_cubic[static_cast<std::size_t>(loc.element)];
      std::array<double, 4> in_xi{};  // IL(ξ) = Σ c_m ξ^m
      for (int l = 0; l < 6; ++l) {
        const int dof = dofs[static_cast<std::size_t>(l)];
        if (dof < 0) continue;
        for (int k = 0; k < 4; ++k) in_xi[static_cast<std::size_t>(k)] += cubic[static_cast<std::size_t>(l)][static_cast<std::size_t>(k)] * g(dof);
      }
      // Σ_k c_k (α + β σ)^k in powers of σ, times −F (Horner in ξ on polynomials of σ).
      std::array<double, 4> sum{in_xi[3], 0.0, 0.0, 0.0};
      for (int k = 2; k >= 0; --k) {
        for (int j = 3; j >= 1; --j) sum[static_cast<std::size_t>(j)] = sum[static_cast<std::size_t>(j)] * alpha + sum[static_cast<std::size_t>(j - 1)] * beta;
        sum[0] = sum[0] * alpha + in_xi[static_cast<std::size_t>(k)];
      }
      for (int j = 0; j < 4; ++j) w[static_cast<std::size_t>(j)] += -f.downward_N * sum[static_cast<std::size_t>(j)];
    }
    const double span = b - a;
    auto value = [&](double sigma) { return ((w[3] * sigma + w[2]) * sigma + w[1]) * sigma + w[0]; };
    offer(value(0.0));
    offer(value(span));
    // W'(σ) = 3 w3 σ² + 2 w2 σ + w1 = 0
    const double qa = 3 * w[3], qb = 2 * w[2], qc = w[1];
    if (qa == 0.0) {
      if (qb != 0.0 && -qc / qb > 0.0 && -qc / qb < span) offer(value(-qc / qb));
    } else if (const double disc = qb * qb - 4 * qa * qc; disc >= 0.0) {
      const double q = -0.5 * (qb + std::copysign(std::sqrt(disc), qb));
      for (const double r : {q / qa, q != 0.0 ? qc / q : -1.0}) {
        if (r > 0.0 && r < span) offer(value(r));
      }
    }
  }
  return best;
}

// The forcing of one segment: per active DOF touched, the consistent load as a polynomial in τ.
struct SegmentLoad {
  int degree = -1;           // −1: nothing on the beam
  std::vector<int> dofs;     // active DOFs with a load
  Eigen::MatrixXd by_dof;    // dofs × (degree + 1)
  Eigen::MatrixXd by_mode;   // modes × (degree + 1): f_k(τ) = φ_kᵀ P(τ)
};

class ExactRun {
 public:
  ExactRun(const ExactModel& model, const SimulationSpec& spec, HistorySink* history, const std::atomic<bool>* stop,
           const RunProgress& progress);
  RunSummary run();

 private:
  // A segment whose range could change an extreme: its start state and the probes' ranges.
  struct Candidate {
    double t0, h;
    Eigen::VectorXcd z;
    std::vector<std::pair<double, double>> ranges;
  };
  void begin_history();
  // Pass 1: the state segment by segment, the history, and the candidates; returns t reached.
  double propagate(RunSummary& summary, std::vector<Candidate>& candidates);
  // Pass 2: extremes located on the candidates whose range still can change one.
  void locate_extremes(const std::vector<Candidate>& candidates, RunSummary& summary);
  void summarize(RunSummary& summary);
  void build_load(double t0, double h);
  void build_segment(double h);
  void emit(double t, const std::vector<double>& values);
  void snapshot(double t, double tau, const Eigen::VectorXcd& x);
  void outputs(double t0, double t1);
  void extremes(std::size_t probe, double t0, double h);
  // Offers the probe's extremes in [a, b] of the segment to its tracker; returns the number of
  // roots of the rate it bracketed.
  int search(std::size_t probe, double t0, double h, double a, double b, double tol, double floor, int depth);
  // A rigorous range of the probe on the current segment: [min, max] of its polynomial part
  // (samples plus the derivative bound between them) widened by Σ |A_e|.
  [[nodiscard]] std::pair<double, double> range(std::size_t probe, double h) const;
  void advance_state(double h);
  [[nodiscard]] bool loaded(double t) const { return t >= window_.first * (1 - 1e-12) && t <= window_.second * (1 + 1e-12); }
  [[nodiscard]] std::pair<double, double> crossing_window() const;
  [[nodiscard]] std::vector<double> break_times() const;
  // Probe value (s = 0), rate (s = 1) or its rate (s = 2) on the current segment, at τ, from the listed modes
  // (all when `modes` is null).
  [[nodiscard]] double evaluate(std::size_t probe, int s, double tau, const std::vector<int>* modes = nullptr) const;

  const ExactModel& m_;
  const SimulationSpec& spec_;
  ForceWindow force_window_{spec_.load.forces};  // the forces that can be on the beam
  HistorySink* history_;
  const std::atomic<bool>* stop_;
  RunProgress progress_;
  std::pair<double, double> window_;
  std::vector<std::optional<double>> statics_;
  std::vector<Tracker> trackers_;
  SegmentLoad load_;
  // Per-segment scratch, kept between segments so that a segment allocates nothing.
  std::vector<std::pair<int, std::array<double, 7>>> contributions_;
  std::vector<std::array<double, 7>> merged_;
  std::vector<std::array<double, 7>> moment_feed_;  // per probe: a moment probe's feed-through in τ
  // State and the current segment's closed form of each complex mode.
  Eigen::VectorXcd z_;
  Eigen::MatrixXcd coef_;            // complex modes × terms: c (polynomial form) or d (Taylor)
  std::vector<int> terms_;           // used columns of coef_ per mode
  std::vector<char> exponential_;    // polynomial form: z = c(τ) + h0 e^{λτ}
  Eigen::VectorXcd h0_;              // free-response amplitude (0 for the Taylor form)
  Eigen::VectorXcd exp_h_;           // e^{λh} of the segment
  // Per probe on the current segment: real polynomial parts (value, rate) and exponential amplitudes.
  std::vector<std::vector<double>> q_, dq_, ddq_;
  std::vector<Eigen::VectorXcd> amp_, damp_;
  std::vector<double> size_;      // |A_e| of the probe being searched, by ascending |λ|
  Eigen::VectorXcd step_factor_;  // e^{λ Δ} of the output interval
  double interval_ = 0.0;
  long next_output_ = 1;
  long segments_ = 0;
  double last_h_ = 0.0;
};

ExactRun::ExactRun(const ExactModel& model, const SimulationSpec& spec, HistorySink* history,
                   const std::atomic<bool>* stop, const RunProgress& progress)
    : m_(model), spec_(spec), history_(history), stop_(stop), progress_(progress) {
  window_ = crossing_window();
  trackers_.resize(m_.probes.size());
  for (const Probe& p : spec_.probes) {
    std::optional<double> s;
    if (p.quantity == ProbeQuantity::Deflection) {
      s = static_extreme(m_, m_.probes[statics_.size()].influence, spec_.load.forces);
      if (*s == 0.0) s.reset();
    }
    statics_.push_back(s);
  }
  const auto e = m_.lambda.size();
  z_ = Eigen::VectorXcd::Zero(e);
  coef_.resize(e, max_taylor_terms + 8);
  terms_.assign(static_cast<std::size_t>(e), 0);
  exponential_.assign(static_cast<std::size_t>(e), 1);
  h0_ = Eigen::VectorXcd::Zero(e);
  interval_ = spec_.output_interval_s;
  step_factor_ = exp_of(m_.lambda, interval_);
  const std::size_t np = m_.probes.size();
  q_.resize(np);
  moment_feed_.resize(np);
  dq_.resize(np);
  ddq_.resize(np);
  amp_.resize(np);
  damp_.resize(np);
}

std::pair<double, double> ExactRun::crossing_window() const {
  return vbi::crossing_window(spec_.load, spec_.beam->length_m(), spec_.t_end_s);
}

std::vector<double> ExactRun::break_times() const {
  // A force crossing a node, or a moment probe (its feed-through changes form there).
  std::vector<double> at = spec_.beam->node_x();
  for (const ProbePlan& plan : m_.probes) {
    if (plan.moment_element >= 0) at.push_back(plan.moment_x);
  }
  std::vector<double> times = load_event_times(spec_.load, at, spec_.t_end_s);
  times.push_back(spec_.t_end_s);
  return times;
}

void ExactRun::build_load(double t0, double h) {
  const MovingPath& path = spec_.load.path;
  const double length = spec_.beam->length_m();
  const bool stopped = t0 >= path.stop_time_s();
  const double x0 = path.position_m(t0);
  const double v0 = stopped ? 0.0 : path.velocity_m_per_s(t0);
  const double a0 = stopped ? 0.0 : path.acceleration_at(t0);
  const double xm = path.position_m(t0 + 0.5 * h);
  const int xi_degree = a0 != 0.0 ? 2 : (v0 != 0.0 ? 1 : 0);
  load_.degree = -1;
  load_.dofs.clear();
  auto& contributions = contributions_;
  contributions.clear();
  for (auto& feed : moment_feed_) feed.fill(0.0);
  const auto [first, last] = force_window_.between(-xm, length - xm);
  for (std::size_t fi = first; fi < last; ++fi) {
    const MovingForce& f = spec_.load.forces[fi];
    const double mid = xm + f.offset_m;
    if (mid < 0.0 || mid > length || f.downward_N == 0.0) continue;
    const BeamLocation loc = m_.beam.locate(mid);
    const BeamElement& el = m_.beam.elements()[static_cast<std::size_t>(loc.element)];
    const double xa = m_.beam.node_x()[static_cast<std::size_t>(el.node_a)];
    // ξ(τ) = (x(t0 + τ) − x_a) / L_e as coefficients of τ^0..τ^2, and its powers up to 3.
    std::array<std::array<double, 7>, 4> power{};
    power[0][0] = 1.0;
    const std::array<double, 3> xi{(x0 + f.offset_m - xa) / el.length_m, v0 / el.length_m,
                                   0.5 * a0 / el.length_m};
    for (int k = 1; k < 4; ++k) {
      for (int i = 0; i < 7; ++i) {
        for (int j = 0; j < 3 && i + j < 7; ++j) {
          power[static_cast<std::size_t>(k)][static_cast<std::size_t>(i + j)] +=
              power[static_cast<std::size_t>(k - 1)][static_cast<std::size_t>(i)] * xi[static_cast<std::size_t>(j)];
        }
      }
    }
    for (std::size_t k = 0; k < m_.probes.size(); ++k) {
      // A moment probe's element carries this force: its share of M(x_p) that no DOF shows.
      const ProbePlan& plan = m_.probes[k];
      if (plan.moment_element != loc.element) continue;
      auto& feed = moment_feed_[k];
      for (std::size_t n = 0; n < 4; ++n) {
        for (std::size_t i = 0; i < 7; ++i) feed[i] += f.downward_N * plan.moment_cubic[n] * power[n][i];
      }
      if (mid < plan.moment_x) {  // − F (x_p − s(τ)), s(τ) = x0 + o + v0 τ + a0 τ² / 2
        feed[0] += f.downward_N * (x0 + f.offset_m - plan.moment_x);
        feed[1] += f.downward_N * v0;
        feed[2] += f.downward_N * 0.5 * a0;
      }
    }
    const auto dofs = m_.beam.element_active_dofs(loc.element);
    const auto& cubic = m_.shape_cubic[static_cast<std::size_t>(loc.element)];
    for (int l = 0; l < 6; ++l) {
      const int a = dofs[static_cast<std::size_t>(l)];
      if (a < 0 || l == 0 || l == 3) continue;  // u DOFs carry no vertical load
      std::array<double, 7> poly{};
      for (int m = 0; m < 4; ++m) {
        for (int i = 0; i < 7; ++i) {
          poly[static_cast<std::size_t>(i)] += -f.downward_N * cubic[static_cast<std::size_t>(l)][static_cast<std::size_t>(m)] *
                                               power[static_cast<std::size_t>(m)][static_cast<std::size_t>(i)];
        }
      }
      contributions.emplace_back(a, poly);
    }
    load_.degree = std::max(load_.degree, 3 * xi_degree);
  }
  if (load_.degree < 0) return;
  std::sort(contributions.begin(), contributions.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  const int cols = load_.degree + 1;
  auto& merged = merged_;
  merged.clear();
  for (const auto& [dof, poly] : contributions) {
    if (load_.dofs.empty() || load_.dofs.back() != dof) {
      load_.dofs.push_back(dof);
      merged.push_back(poly);
    } else {
      for (int i = 0; i < 7; ++i) merged.back()[static_cast<std::size_t>(i)] += poly[static_cast<std::size_t>(i)];
    }
  }
  const auto nd = static_cast<Eigen::Index>(load_.dofs.size());
  load_.by_dof.resize(nd, cols);
  load_.by_mode.setZero(m_.phi.cols(), cols);
  for (Eigen::Index i = 0; i < nd; ++i) {
    for (int c = 0; c < cols; ++c) load_.by_dof(i, c) = merged[static_cast<std::size_t>(i)][static_cast<std::size_t>(c)];
    // f_k(τ) = Σ_dof φ_k(dof) P_dof(τ), one touched DOF at a time (no temporary matrix).
    load_.by_mode.noalias() += m_.phi.row(load_.dofs[static_cast<std::size_t>(i)]).transpose() * load_.by_dof.row(i);
  }
}

void ExactRun::build_segment(double h) {
  const int p = load_.degree;
  exp_h_ = exp_of(m_.lambda, h);
  const double limit = taylor_limit(p);
  const auto e_count = m_.lambda.size();
  for (Eigen::Index e = 0; e < e_count; ++e) {
    const auto ue = static_cast<std::size_t>(e);
    const ComplexMode& cm = m_.cmodes[ue];
    const cplx lam = cm.lambda;
    const cplx z0 = z_(e);
    std::array<cplx, 7> g{};
    for (int i = 0; i <= p; ++i) g[static_cast<std::size_t>(i)] = cm.in_gain * load_.by_mode(cm.mode, i);
    if (p < 0 || m_.speed(e) * h >= limit) {
      // Polynomial particular solution, from the top degree down, plus the free response.
      exponential_[ue] = 1;
      terms_[ue] = p + 1;
      cplx next = 0.0;
      for (int i = p; i >= 0; --i) {
        const cplx c = (static_cast<double>(i + 1) * next - g[static_cast<std::size_t>(i)]) * m_.inverse_lambda(e);
        coef_(e, i) = c;
        next = c;
      }
      h0_(e) = z0 - (p >= 0 ? coef_(e, 0) : cplx(0.0));
    } else {
      // Taylor series of the exact solution: (m+1) d_{m+1} = λ d_m + g_m.
      exponential_[ue] = 0;
      h0_(e) = 0.0;
      coef_(e, 0) = z0;
      double largest = std::norm(z0);  // squared sizes: no hypot in the inner loop
      double hm = 1.0;
      int m = 0;
      for (; m + 1 < max_taylor_terms; ++m) {
        const cplx gm = m <= p ? g[static_cast<std::size_t>(m)] : cplx(0.0);
        const cplx next = (lam * coef_(e, m) + gm) / static_cast<double>(m + 1);
        coef_(e, m + 1) = next;
        hm *= h;
        const double size = std::norm(next) * hm * hm;
        largest = std::max(largest, size);
        if (m + 1 > p && size <= 1e-36 * largest) break;
      }
      terms_[ue] = m + 2;
    }
  }
  // Per probe: the real polynomial part and the exponential amplitudes.
  const int width = terms_.empty() ? 0 : *std::max_element(terms_.begin(), terms_.end());
  for (std::size_t k = 0; k < m_.probes.size(); ++k) {
    const ProbePlan& plan = m_.probes[k];
    std::vector<double>& q = q_[k];
    q.assign(static_cast<std::size_t>(std::max(width, 1)), 0.0);
    for (Eigen::Index e = 0; e < e_count; ++e) {
      const cplx mu = plan.mu(e);
      if (mu == 0.0) continue;
      for (int i = 0; i < terms_[static_cast<std::size_t>(e)]; ++i) q[static_cast<std::size_t>(i)] += (mu * coef_(e, i)).real();
    }
    for (int d = 0; d < plan.derivative; ++d) q = derivative(q);
    if (plan.residual.size() > 0 && p >= 0) {
      if (q.size() < static_cast<std::size_t>(p + 1)) q.resize(static_cast<std::size_t>(p + 1), 0.0);
      for (std::size_t i = 0; i < load_.dofs.size(); ++i) {
        const double r = plan.residual(load_.dofs[i]);
        for (int c = 0; c <= p; ++c) q[static_cast<std::size_t>(c)] += r * load_.by_dof(static_cast<Eigen::Index>(i), c);
      }
    }
    if (plan.moment_element >= 0 && p >= 0) {
      // A moment probe: the rate parts beyond those folded into μ, (μ_rate + μ_accel λ) g +
      // μ_accel ġ, and the feed-through of the forces on its element.
      if (q.size() < static_cast<std::size_t>(p + 1)) q.resize(static_cast<std::size_t>(p + 1), 0.0);
      for (int c = 0; c <= p; ++c) q[static_cast<std::size_t>(c)] += moment_feed_[k][static_cast<std::size_t>(c)];
      for (Eigen::Index e = 0; e < e_count; ++e) {
        const ComplexMode& cm = m_.cmodes[static_cast<std::size_t>(e)];
        const cplx w1 = plan.mu_rate(e) + plan.mu_accel(e) * m_.lambda(e), w2 = plan.mu_accel(e);
        for (int i = 0; i <= p; ++i) {
          const cplx g = cm.in_gain * load_.by_mode(cm.mode, i);
          q[static_cast<std::size_t>(i)] += (w1 * g).real();
          if (i >= 1) q[static_cast<std::size_t>(i - 1)] += i * (w2 * g).real();
        }
      }
    }
    dq_[k] = derivative(q);
    ddq_[k] = derivative(dq_[k]);
    Eigen::VectorXcd& a = amp_[k];
    a = plan.mu.cwiseProduct(h0_);
    for (int d = 0; d < plan.derivative; ++d) a.array() *= m_.lambda.array();
    damp_[k] = a.cwiseProduct(m_.lambda);
  }
}

double ExactRun::evaluate(std::size_t probe, int s, double tau, const std::vector<int>* modes) const {
  double v = horner(s == 0 ? q_[probe] : s == 1 ? dq_[probe] : ddq_[probe], tau);
  const Eigen::VectorXcd& a = s == 0 ? amp_[probe] : damp_[probe];
  const bool second = s == 2;
  auto term = [&](Eigen::Index e) {
    const cplx c = second ? a(e) * m_.lambda(e) : a(e);
    return (c * exp_of(m_.lambda(e) * tau)).real();
  };
  if (modes != nullptr) {
    for (int e : *modes) v += term(e);
  } else {
    for (Eigen::Index e = 0; e < a.size(); ++e) {
      if (a(e) != 0.0) v += term(e);
    }
  }
  return v;
}

void ExactRun::emit(double t, const std::vector<double>& values) {
  if (history_ == nullptr) return;
  std::vector<double> row{t, spec_.load.path.position_m(t)};
  for (std::size_t i = 0; i < values.size(); ++i) {
    row.push_back(values[i]);
    if (const auto& s = statics_[i]) row.push_back(values[i] / *s);
  }
  history_->row(row);
}

// The deformed beam (modal part) and the forces at t, for animation output.
void ExactRun::snapshot(double t, double tau, const Eigen::VectorXcd& x) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m_.phi.cols());
  for (Eigen::Index e = 0; e < m_.lambda.size(); ++e) {
    const auto ue = static_cast<std::size_t>(e);
    cplx z = 0.0;
    for (int i = terms_[ue] - 1; i >= 0; --i) z = z * tau + coef_(e, i);
    if (exponential_[ue] != 0) z += h0_(e) * x(e);
    q(m_.cmodes[ue].mode) += m_.cmodes[ue].out_gain * z.real();
  }
  const Eigen::VectorXd d = m_.phi * q;
  Snapshot shot;
  shot.t_s = t;
  const double length = spec_.beam->length_m();
  auto w_at = [&](double xp) { return xp < 0.0 || xp > length ? 0.0 : m_.beam.interpolate(xp, d)(1); };
  for (const double xn : m_.beam.node_x()) {
    const Eigen::Vector3d uwt = m_.beam.interpolate(xn, d);
    shot.beam_x_m.push_back(xn);
    shot.beam_u_m.push_back(uwt(0));
    shot.beam_w_m.push_back(uwt(1));
  }
  const double xr = spec_.load.path.position_m(t);
  for (std::size_t i = 0; i < spec_.load.forces.size(); ++i) {
    const double xf = xr + spec_.load.forces[i].offset_m;
    shot.bodies.push_back({fmt::format("force {}", i), xf, w_at(xf), 0.0, 0.0});
  }
  history_->snapshot(shot);
}

void ExactRun::outputs(double t0, double t1) {
  const double t_end = spec_.t_end_s;
  auto output_time = [&](long k) { return std::min(t_end, static_cast<double>(k) * interval_); };
  Eigen::VectorXcd x;
  bool first = true;
  std::vector<double> values(m_.probes.size());
  while (next_output_ >= 0 && output_time(next_output_) <= t1 * (1 + 1e-15) && output_time(next_output_) > t0) {
    const double to = output_time(next_output_);
    const double tau = to - t0;
    if (first || to >= t_end) {
      x = exp_of(m_.lambda, tau);
      first = false;
    } else {
      x = x.cwiseProduct(step_factor_);
    }
    for (std::size_t k = 0; k < m_.probes.size(); ++k) {
      values[k] = horner(q_[k], tau) + amp_[k].cwiseProduct(x).sum().real();
      trackers_[k].offer(to, values[k], loaded(to));
    }
    emit(to, values);
    if (history_ != nullptr && history_->wants_snapshots()) snapshot(to, tau, x);
    if (to >= t_end) {
      next_output_ = -1;
      break;
    }
    ++next_output_;
  }
}

void ExactRun::extremes(std::size_t k, double t0, double h) {
  const Tracker& tr = trackers_[k];
  double scale = std::max(std::abs(tr.max.value), std::abs(tr.min.value));
  if (const auto& s = statics_[k]) scale = std::max(scale, std::abs(*s));
  if (!(scale > 0.0)) scale = std::numeric_limits<double>::min();
  size_.resize(m_.by_speed.size());
  for (std::size_t i = 0; i < m_.by_speed.size(); ++i) size_[i] = std::sqrt(std::norm(amp_[k](m_.by_speed[i])));
  search(k, t0, h, 0.0, h, first_tolerance * scale, extreme_tolerance * scale, 0);
}

int ExactRun::search(std::size_t k, double t0, double h, double a, double b, double tol, double floor, int depth) {
  Tracker& tr = trackers_[k];
  const bool in_window = loaded(t0 + 0.5 * (a + b));
  // The slowest modes, until the rest can move the probe by at most tol.
  double rest = 0.0;
  for (const double v : size_) rest += v;
  std::vector<int> res;
  double speed = 0.0;
  for (std::size_t i = 0; i < m_.by_speed.size() && rest > tol; ++i) {
    if (size_[i] == 0.0) continue;
    res.push_back(m_.by_speed[i]);
    speed = m_.speed(m_.by_speed[i]);
    rest -= size_[i];
  }
  rest = std::max(rest, 0.0);
  const double tighter = std::max(floor, 1e-3 * tol);
  const bool deeper = rest > floor && depth < 6;
  // Around a candidate extreme of the resolved part (value v_R at τ, curvature c), the full
  // probe can exceed its resolved value only by `rest`; the window where p_R ≥ v_R − 2 rest is
  // searched again with more modes when it could change an extreme.
  auto refine = [&](double tau, double curvature_or_slope, bool at_root) {
    const double v_r = evaluate(k, 0, tau, &res);
    if (!deeper || !tr.could_change(v_r, rest, in_window)) {
      tr.offer(t0 + tau, evaluate(k, 0, tau), in_window);
      return;
    }
    const double c = std::max(std::abs(curvature_or_slope), std::numeric_limits<double>::min());
    const double half = at_root ? std::sqrt(4.0 * rest / c) : 2.0 * rest / c;
    // The deeper search offers what it finds; if it brackets no root, the point itself counts.
    if (search(k, t0, h, std::max(a, tau - half), std::min(b, tau + half), tighter, floor, depth + 1) == 0) {
      tr.offer(t0 + tau, evaluate(k, 0, tau), in_window);
    }
  };
  long n = 4;
  if (speed > 0.0) {
    // Clamped as a double first: a long free-vibration segment of a fast mode must not overflow.
    const double wanted = std::ceil((b - a) * speed * grid_per_period / two_pi);
    n = std::max(n, static_cast<long>(std::min(wanted, static_cast<double>(max_grid_points))));
  }
  if (depth == 0) n = std::max(n, 16L);
  n = std::min(n, max_grid_points);
  const double d = (b - a) / static_cast<double>(n);
  const auto nr = static_cast<Eigen::Index>(res.size());
  Eigen::VectorXcd x(nr), step(nr), rate_amp(nr);
  for (Eigen::Index i = 0; i < nr; ++i) {
    const int e = res[static_cast<std::size_t>(i)];
    x(i) = exp_of(m_.lambda(e) * a);
    step(i) = exp_of(m_.lambda(e) * d);
    rate_amp(i) = damp_[k](e);
  }
  auto resolved_rate = [&](double tau) { return evaluate(k, 1, tau, &res); };
  int roots = 0;
  double prev = horner(dq_[k], a) + rate_amp.cwiseProduct(x).sum().real();
  if (depth == 0 && a == 0.0) refine(0.0, prev, false);
  for (long i = 1; i <= n; ++i) {
    const double tau = i == n ? b : a + static_cast<double>(i) * d;
    x = x.cwiseProduct(step);
    const double r = horner(dq_[k], tau) + rate_amp.cwiseProduct(x).sum().real();
    if ((prev > 0.0) != (r > 0.0)) {
      const double root = detail::illinois_root(resolved_rate, tau - d, tau, prev, r);
      refine(root, evaluate(k, 2, root, &res), true);
      ++roots;
    }
    prev = r;
  }
  if (depth == 0 && b == h) refine(h, prev, false);
  return roots;
}

std::pair<double, double> ExactRun::range(std::size_t k, double h) const {
  constexpr int samples = 8;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int i = 0; i <= samples; ++i) {
    const double v = horner(q_[k], h * i / samples);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  double slope = 0.0, hp = 1.0;
  for (const double c : dq_[k]) {
    slope += std::abs(c) * hp;
    hp *= h;
  }
  const double spread = slope * h / (2 * samples) + amp_[k].cwiseAbs2().cwiseSqrt().sum();
  return {lo - spread, hi + spread};
}

void ExactRun::advance_state(double h) {
  for (Eigen::Index e = 0; e < z_.size(); ++e) {
    const auto ue = static_cast<std::size_t>(e);
    cplx v = 0.0;
    for (int i = terms_[ue] - 1; i >= 0; --i) v = v * h + coef_(e, i);
    if (exponential_[ue] != 0) v += h0_(e) * exp_h_(e);
    z_(e) = v;
  }
}

RunSummary ExactRun::run() {
  const auto wall_start = std::chrono::steady_clock::now();
  RunSummary summary;
  summary.beam_coordinates = static_cast<int>(m_.phi.cols());
  summary.modal_frequencies_Hz = m_.f_Hz;
  begin_history();
  // Pass 1 bounds every segment by its range (its samples); pass 2 locates extremes only where
  // a range could still change one.
  std::vector<Candidate> candidates;
  summary.t_reached_s = propagate(summary, candidates);
  if (summary.status == RunStatus::Ok) locate_extremes(candidates, summary);
  summarize(summary);
  summary.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return summary;
}

void ExactRun::begin_history() {
  const std::size_t np = m_.probes.size();
  std::vector<std::string> columns{"t_s", "position_m"};
  for (std::size_t i = 0; i < np; ++i) {
    columns.push_back(fmt::format("{}_{}", spec_.probes[i].name, unit_of(spec_.probes[i].quantity)));
    if (statics_[i]) columns.push_back(spec_.probes[i].name + "_daf");
  }
  if (history_ != nullptr) history_->begin(columns);
  // t = 0: the beam at rest.
  emit(0.0, std::vector<double>(np, 0.0));
  if (history_ != nullptr && history_->wants_snapshots()) {
    build_load(0.0, 0.0);
    build_segment(0.0);
    snapshot(0.0, 0.0, Eigen::VectorXcd::Ones(m_.lambda.size()));
  }
  for (auto& tr : trackers_) tr.offer(0.0, 0.0, loaded(0.0));
}

double ExactRun::propagate(RunSummary& summary, std::vector<Candidate>& candidates) {
  const auto report_after = [this] {
    return std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                  std::chrono::duration<double>(progress_.interval_s));
  };
  auto next_report = report_after();
  const std::size_t np = m_.probes.size();
  std::vector<std::pair<double, double>> ranges(np);
  double t0 = 0.0;
  for (const double t1 : break_times()) {
    if (stop_ != nullptr && stop_->load()) {
      summary.status = RunStatus::Interrupted;
      summary.message = fmt::format("interrupted at t = {:.9g} s", t0);
      break;
    }
    const double h = t1 - t0;
    if (!(h > 0.0)) continue;
    build_load(t0, h);
    build_segment(h);
    outputs(t0, t1);
    bool candidate = false;
    const bool in_window = loaded(t0 + 0.5 * h);
    for (std::size_t k = 0; k < np; ++k) {
      ranges[k] = range(k, h);
      trackers_[k].offer(t1, horner(q_[k], h) + amp_[k].cwiseProduct(exp_h_).sum().real(), loaded(t1));
      const auto [lo, hi] = ranges[k];
      candidate = candidate || trackers_[k].could_change(0.5 * (lo + hi), 0.5 * (hi - lo), in_window);
    }
    if (candidate) candidates.push_back({t0, h, z_, ranges});
    advance_state(h);
    if (!z_.allFinite()) {
      summary.status = RunStatus::Failed;
      summary.message = fmt::format("the modal state became non-finite at t = {:.9g} s", t1);
      break;
    }
    ++segments_;
    last_h_ = h;
    t0 = t1;
    if (progress_.callback && std::chrono::steady_clock::now() >= next_report) {
      progress_.callback(t0, spec_.t_end_s);
      next_report = report_after();
    }
  }
  return t0;
}

void ExactRun::locate_extremes(const std::vector<Candidate>& candidates, RunSummary& summary) {
  for (const Candidate& seg : candidates) {
    if (stop_ != nullptr && stop_->load()) {
      summary.status = RunStatus::Interrupted;
      summary.message = fmt::format("interrupted while locating extremes at t = {:.9g} s", seg.t0);
      return;
    }
    const bool in_window = loaded(seg.t0 + 0.5 * seg.h);
    bool built = false;
    for (std::size_t k = 0; k < m_.probes.size(); ++k) {
      const auto [lo, hi] = seg.ranges[k];
      if (!trackers_[k].could_change(0.5 * (lo + hi), 0.5 * (hi - lo), in_window)) continue;
      if (!built) {
        z_ = seg.z;
        build_load(seg.t0, seg.h);
        build_segment(seg.h);
        built = true;
      }
      extremes(k, seg.t0, seg.h);
    }
  }
}

void ExactRun::summarize(RunSummary& summary) {
  summary.closed_form = true;
  summary.stats.steps = segments_;
  summary.stats.last_step = last_h_;
  summary.crossing_start_s = window_.first;
  summary.crossing_end_s = window_.second;
  for (std::size_t i = 0; i < m_.probes.size(); ++i) {
    ProbeSummary p;
    p.probe = spec_.probes[i];
    p.quantity = to_string(p.probe.quantity);
    p.unit = unit_of(p.probe.quantity);
    trackers_[i].summarize(p, statics_[i]);
    if (p.probe.cutoff_Hz > 0.0) {
      p.cutoff_Hz = p.probe.cutoff_Hz;
      p.modes_counted = m_.probes[i].modes_counted;
    }
    summary.probes.push_back(p);
  }
}

}  // namespace

void check_exact_applicable(const SimulationSpec& spec) {
  if (!spec.beam) throw ExactMethodError("the run has no beam (SimulationSpec::beam is null)");
  if (spec.load.kind != MovingSystemKind::Forces) {
    throw ExactMethodError(
        "integrator.method = \"exact\" is for moving forces ([load] kind = \"force\"): a moving mass couples to the "
        "beam's motion; use integrator.method = \"adams\"");
  }
}

ExactModalBasis::ExactModalBasis(const SimulationSpec& spec, bool every_mode)
    : model_(std::make_unique<const ExactModel>(spec, every_mode)) {}
ExactModalBasis::~ExactModalBasis() = default;

int ExactModalBasis::mode_count() const { return static_cast<int>(model_->phi.cols()); }
const std::vector<double>& ExactModalBasis::frequencies_Hz() const { return model_->f_Hz; }

bool ExactModalBasis::fits(const SimulationSpec& spec) const {
  auto same = [](const Eigen::SparseMatrix<double>& a, const Eigen::SparseMatrix<double>& b) {
    if (a.rows() != b.rows() || a.cols() != b.cols() || a.nonZeros() != b.nonZeros()) return false;
    return Eigen::SparseMatrix<double>(a - b).norm() == 0.0;
  };
  const ExactModel& m = *model_;
  const BeamReduction& r = spec.reduction;
  if (r.enabled != m.reduction.enabled || r.mode_count != m.reduction.mode_count || r.cutoff_Hz != m.reduction.cutoff_Hz ||
      r.static_correction != m.reduction.static_correction) {
    return false;
  }
  if (spec.probes.size() != m.probe_specs.size()) return false;
  for (std::size_t i = 0; i < spec.probes.size(); ++i) {
    const Probe &a = spec.probes[i], &b = m.probe_specs[i];
    if (a.quantity != b.quantity || a.x_m != b.x_m || a.cutoff_Hz != b.cutoff_Hz) return false;
  }
  if (!spec.beam) return false;
  if (spec.beam == m.beam_model) return true;  // the very beam it was built from (a sweep's points share it)
  const BeamModel& beam = *spec.beam;
  return beam.node_x() == m.beam.node_x() && beam.active_to_full() == m.beam.active_to_full() &&
         same(beam.stiffness(), m.beam.stiffness()) && same(beam.mass(), m.beam.mass()) &&
         same(beam.damping(), m.beam.damping());
}

RunSummary run_exact(const SimulationSpec& spec, HistorySink* history, const std::atomic<bool>* stop,
                     const RunProgress& progress) {
  const auto wall_start = std::chrono::steady_clock::now();
  // Animation frames show the whole deformed beam, so they need every mode.
  const ExactModalBasis basis(spec, history != nullptr && history->wants_snapshots());
  RunSummary summary = run_exact(spec, basis, history, stop, progress);
  summary.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return summary;
}

RunSummary run_exact(const SimulationSpec& spec, const ExactModalBasis& basis, HistorySink* history,
                     const std::atomic<bool>* stop, const RunProgress& progress) {
  if (!(spec.t_end_s > 0.0)) throw std::invalid_argument("run: t_end must be > 0");
  if (!(spec.output_interval_s > 0.0)) throw std::invalid_argument("run: the output interval must be > 0");
  check_exact_applicable(spec);
  if (!basis.fits(spec)) throw std::invalid_argument("run_exact: the modal basis was built for another beam or probes");
  if (history != nullptr && history->wants_snapshots() && !basis.model_->every_mode) {
    throw std::invalid_argument("run_exact: snapshots need a basis built with every_mode = true");
  }
  const auto wall_start = std::chrono::steady_clock::now();
  ExactRun run(*basis.model_, spec, history, stop, progress);
  RunSummary summary = run.run();
  summary.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return summary;
}

}  // namespace vbi
