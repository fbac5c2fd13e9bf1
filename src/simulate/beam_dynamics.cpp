#include "vbi/simulate/beam_dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "vbi/beam/mode_cutoff.hpp"
#include "vbi/beam/modes.hpp"
#include "vbi/beam/static_response.hpp"
#include "beam_modes_through.hpp"

namespace vbi {

// A probe as c·d (+ c·ḋ) on the generalized coordinates, plus what derivative it reads.
struct BeamDynamics::ProbeFunctional {
  ProbeQuantity quantity;
  Eigen::VectorXd on_displacement;  // generalized (n)
  int derivative = 0;               // 0: c·d, 1: c·ḋ, 2: c·d̈
  Eigen::VectorXd active_shape;     // residual flexibility (K⁻¹ − Φ Ω⁻² Φᵀ) N_p, or empty
  int modes_counted = 0;            // acceleration with a cut-off: the vertical modes it counts
};

namespace {

constexpr double pi = 3.14159265358979323846;
constexpr int dense_limit = 150;  // nodal beams up to this many DOFs use a dense Cholesky factor
// The Newton block M + γC + γ²K is solved once or twice a step: beyond ~60 DOFs CHOLMOD's banded
// factor beats two dense triangular solves (the 3-span vehicle case at 16 elements a span, 141
// DOFs: 77 -> 46 µs a step; at 8 elements, 69 DOFs, the same).
constexpr int newton_dense_limit = 60;

Eigen::VectorXd active_shape_row(const BeamModel& beam, double x, int row) {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(beam.active_dof_count());
  const BeamLocation loc = beam.locate(x);
  const auto dofs = beam.element_active_dofs(loc.element);
  const auto n = element_shape_functions(loc.xi, beam.elements()[static_cast<std::size_t>(loc.element)].length_m);
  for (int k = 0; k < 6; ++k) {
    if (dofs[static_cast<std::size_t>(k)] >= 0) v(dofs[static_cast<std::size_t>(k)]) += n(row, k);
  }
  return v;
}

}  // namespace

void BeamDynamics::Factor::factor(const Eigen::SparseMatrix<double>& a, bool small) {
  const Eigen::Index b = BandedCholesky::half_bandwidth(a);
  banded = b <= banded_limit;
  dense = !banded && small;
  if (banded) {
    band.factor(a, b);
    return;
  }
  if (dense) {
    const Eigen::LLT<Eigen::MatrixXd> llt{Eigen::MatrixXd(a)};
    if (llt.info() != Eigen::Success) throw NotPositiveDefinite("beam matrix is not positive definite");
    inverse = llt.solve(Eigen::MatrixXd::Identity(a.rows(), a.cols()));
    return;
  }
  if (pattern_ready) {
    sparse.refactor(a);
  } else {
    sparse.factor(a);
    pattern_ready = true;
  }
}

Eigen::VectorXd BeamDynamics::Factor::solve(const Eigen::Ref<const Eigen::VectorXd>& b) const {
  if (banded) {
    Eigen::VectorXd x = b;
    band.solve_in_place(x);
    return x;
  }
  return dense ? Eigen::VectorXd(inverse * b) : sparse.solve(b);
}

BeamDynamics::~BeamDynamics() = default;

BeamDynamics::BeamDynamics(const BeamModel& beam, const BeamReduction& reduction, const std::vector<Probe>& probes,
                           double load_scale_N)
    : beam_(beam), reduction_(reduction), length_(beam.length_m()), scratch_(std::make_unique<Shape>()) {
  if (reduction_.enabled) {
    // Vertical and longitudinal modes are uncoupled and interleaved in frequency: compute
    // more until `wanted` modes of the kept kinds are below the last computed one.
    const int wanted = reduction_.mode_count > 0 ? reduction_.mode_count : beam.active_dof_count();
    ModeOptions options;
    options.count = std::min(beam.active_dof_count(), wanted + 8);
    std::vector<int> keep;
    BeamModes modes;
    for (;;) {
      modes = compute_beam_modes(beam, options);
      keep.clear();
      const auto f = modes.frequencies_Hz();
      for (std::size_t i = 0; i < f.size(); ++i) {
        if (!reduction_.include_longitudinal && modes.kind[i] != BeamModeKind::Vertical) continue;
        if (reduction_.mode_count == 0 && !mode_within_cutoff(f[i], reduction_.cutoff_Hz)) continue;
        if (reduction_.mode_count > 0 && static_cast<int>(keep.size()) >= reduction_.mode_count) continue;
        keep.push_back(static_cast<int>(i));
      }
      const bool enough =
          reduction_.mode_count > 0 ? static_cast<int>(keep.size()) >= wanted : !mode_within_cutoff(f.back(), reduction_.cutoff_Hz);
      if (enough || options.count >= beam.active_dof_count()) break;
      options.count = std::min(beam.active_dof_count(), 2 * options.count);
    }
    if (keep.empty()) throw std::invalid_argument("beam reduction keeps no mode: raise the count or the cut-off");
    n_ = static_cast<int>(keep.size());
    phi_.resize(beam.active_dof_count(), n_);
    omega2_.resize(n_);
    for (int j = 0; j < n_; ++j) {
      phi_.col(j) = modes.basis.shapes.col(keep[static_cast<std::size_t>(j)]);
      const double w = modes.basis.omega_rad_per_s[static_cast<std::size_t>(keep[static_cast<std::size_t>(j)])];
      omega2_(j) = w * w;
      modal_f_Hz_.push_back(w / (2 * pi));
      modal_vertical_.push_back(modes.kind[static_cast<std::size_t>(keep[static_cast<std::size_t>(j)])] ==
                                BeamModeKind::Vertical);
    }
    modal_damping_ = phi_.transpose() * (beam.damping() * phi_);
    Eigen::MatrixXd off = modal_damping_;
    off.diagonal().setZero();
    modal_damping_diagonal_ = (off.array() == 0.0).all();
    phi_t_ = phi_.transpose();
  } else {
    n_ = beam.active_dof_count();
    mass_solver_.factor(beam.mass(), n_ <= dense_limit);
  }

  const bool correct = reduction_.enabled && reduction_.static_correction;
  SpdSolver stiffness_solver;
  if (correct) stiffness_solver.factor(beam.stiffness());
  // A nodal beam's acceleration probes with a cut-off share one set of modes, through the highest.
  std::optional<BeamModes> nodal_modes;
  if (!reduction_.enabled) {
    double highest = 0.0;
    for (const Probe& p : probes) {
      if (p.quantity == ProbeQuantity::Acceleration) highest = std::max(highest, p.cutoff_Hz);
    }
    ModeOptions options;
    options.count = 16;
    if (highest > 0.0) nodal_modes = simulate_detail::beam_modes_through(beam, highest, options);
  }
  for (const Probe& p : probes) {
    int row = -1;
    int derivative = 0;
    switch (p.quantity) {
      case ProbeQuantity::Deflection: row = 1; break;
      case ProbeQuantity::Velocity: row = 1; derivative = 1; break;
      case ProbeQuantity::Acceleration: row = 1; derivative = 2; break;
      case ProbeQuantity::Longitudinal: row = 0; break;
      case ProbeQuantity::Rotation: row = 2; break;
      default: break;
    }
    if (row < 0) {
      probes_.push_back(nullptr);
      continue;
    }
    auto f = std::make_unique<ProbeFunctional>();
    f->quantity = p.quantity;
    f->derivative = derivative;
    const Eigen::VectorXd n = active_shape_row(beam, p.x_m, row);
    f->on_displacement = reduction_.enabled ? Eigen::VectorXd(phi_.transpose() * n) : n;
    if (p.quantity == ProbeQuantity::Acceleration && p.cutoff_Hz > 0.0) {
      filter_to_cutoff(*f, n, p.cutoff_Hz, nodal_modes ? &*nodal_modes : nullptr);
    }
    if (correct && derivative == 0) {
      // Residual flexibility of the truncated modes seen by this probe.
      Eigen::VectorXd r = stiffness_solver.solve(n);
      for (int j = 0; j < n_; ++j) r -= phi_.col(j) * (phi_.col(j).dot(n) / omega2_(j));
      f->active_shape = r;
    }
    probes_.push_back(std::move(f));
  }
  compute_scales(load_scale_N);
}

// EN 1991-2's deck acceleration counts the vertical modes up to a cut-off (mode_cutoff.hpp's
// inclusive rule). Modal beam: the kept modes above it drop out of the functional. Nodal beam:
// the functional becomes nᵀ Φ_c Φ_cᵀ M over the vertical modes Φ_c within the cut-off
// (M-orthonormal), so that it reads the modal part of v̇ = M⁻¹(P − Cv − Kd) that they carry.
void BeamDynamics::filter_to_cutoff(ProbeFunctional& f, const Eigen::VectorXd& n, double cutoff_Hz,
                                    const BeamModes* nodal_modes) const {
  f.modes_counted = 0;
  if (reduction_.enabled) {
    for (int j = 0; j < n_; ++j) {
      const auto k = static_cast<std::size_t>(j);
      if (modal_vertical_[k] && mode_within_cutoff(modal_f_Hz_[k], cutoff_Hz)) {
        ++f.modes_counted;
      } else {
        f.on_displacement(j) = 0.0;
      }
    }
    return;
  }
  const BeamModes& modes = *nodal_modes;
  const auto fs = modes.frequencies_Hz();
  Eigen::VectorXd weights = Eigen::VectorXd::Zero(n.size());
  for (std::size_t i = 0; i < fs.size(); ++i) {
    if (modes.kind[i] != BeamModeKind::Vertical || !mode_within_cutoff(fs[i], cutoff_Hz)) continue;
    const auto phi = modes.basis.shapes.col(static_cast<Eigen::Index>(i));
    weights += phi * phi.dot(n);
    ++f.modes_counted;
  }
  f.on_displacement = beam_.mass() * weights;
}

int BeamDynamics::probe_modes_counted(std::size_t index) const {
  return has_probe(index) ? probes_[index]->modes_counted : 0;
}

void BeamDynamics::compute_scales(double load_scale_N) {
  // Displacement scale: the static response to the total weight at mid-beam (per DOF type).
  const double total = load_scale_N == 0.0 ? 1.0 : load_scale_N;
  Eigen::VectorXd static_d;
  try {
    static_d = solve_static(beam_, {{{0.5 * length_, 0.0, -total, 0.0}}, 0.0}).active;
  } catch (const BeamError&) {
    static_d = Eigen::VectorXd::Ones(beam_.active_dof_count()) * 1e-3;  // unrestrained: a generic scale
  }
  double wmax = 0.0, tmax = 0.0;
  for (int a = 0; a < beam_.active_dof_count(); ++a) {
    const int type = beam_.active_to_full()[static_cast<std::size_t>(a)] % 3;
    if (type == 1) wmax = std::max(wmax, std::abs(static_d(a)));
    if (type == 2) tmax = std::max(tmax, std::abs(static_d(a)));
  }
  if (wmax == 0.0) wmax = 1e-3;
  if (tmax == 0.0) tmax = wmax / length_;
  ModeOptions one;
  one.count = 1;
  double omega1 = 1.0;
  if (reduction_.enabled) {
    omega1 = std::sqrt(omega2_(0));
  } else {
    omega1 = compute_modes(beam_.stiffness(), beam_.mass(), one).omega_rad_per_s.at(0);
  }
  omega1 = std::max(omega1, 1e-3);
  wmax_ = wmax;
  omega1_ = omega1;
  scales_.resize(2 * n_);
  if (reduction_.enabled) {
    // Mass-normalised amplitudes: |q| ~ w / |φ|max.
    const double qscale = wmax / std::max(phi_.cwiseAbs().maxCoeff(), 1e-300);
    scales_.head(n_).setConstant(qscale);
  } else {
    for (int a = 0; a < n_; ++a) {
      const int type = beam_.active_to_full()[static_cast<std::size_t>(a)] % 3;
      scales_(a) = type == 2 ? tmax : wmax;
    }
  }
  scales_.tail(n_) = scales_.head(n_) * omega1;
}

std::string BeamDynamics::coordinate_name(Eigen::Index k) const {
  const bool rate = k >= n_;
  const Eigen::Index i = rate ? k - n_ : k;
  std::string name;
  if (modal()) {
    name = fmt::format("beam mode {}", i + 1);
  } else {
    static constexpr const char* dof_names[] = {"u", "w", "theta"};
    name = fmt::format("beam dof {}", i);
    for (int node = 0; node < beam_.node_count(); ++node) {
      for (int d = 0; d < 3; ++d) {
        if (beam_.active_index(node, static_cast<BeamDof>(d)) == i) {
          name = fmt::format("beam {} at x = {:.6g} m", dof_names[d], beam_.node_x()[static_cast<std::size_t>(node)]);
        }
      }
    }
  }
  return rate ? name + " rate" : name;
}

void BeamDynamics::deformed_shape(const ConstVectorRef& d, Snapshot& out) const {
  Shape s;
  for (const double x : beam_.node_x()) {
    shape_at(x, s);
    out.beam_x_m.push_back(x);
    out.beam_u_m.push_back(s.u_of(d));
    out.beam_w_m.push_back(s.w_of(d));
  }
}

void BeamDynamics::shape_at(double x, Shape& s, bool generalized) const {
  const BeamLocation loc = beam_.locate(std::clamp(x, 0.0, length_));
  const auto dofs = beam_.element_active_dofs(loc.element);
  const auto n = element_shape_functions(loc.xi, beam_.elements()[static_cast<std::size_t>(loc.element)].length_m);
  s.modal = reduction_.enabled && generalized;
  s.count = 0;
  for (int k = 0; k < 6; ++k) {
    const int a = dofs[static_cast<std::size_t>(k)];
    if (a < 0) continue;
    const auto c = static_cast<std::size_t>(s.count++);
    s.index[c] = a;
    s.u[c] = n(0, k);
    s.w[c] = n(1, k);
    s.dw[c] = n(2, k);
    s.ddw[c] = n(3, k);
  }
  if (s.modal) {
    s.mw.setZero(n_);
    s.mdw.setZero(n_);
    s.mddw.setZero(n_);
    s.mu.setZero(n_);
    // An element's axial DOFs have N_u only, its vertical ones N_w and its derivatives only: the
    // zero terms are skipped (adding them changes no bit).
    for (int k = 0; k < s.count; ++k) {
      const auto c = static_cast<std::size_t>(k);
      const auto row = phi_t_.col(s.index[c]);
      if (s.w[c] != 0.0 || s.dw[c] != 0.0 || s.ddw[c] != 0.0) {
        s.mw += s.w[c] * row;
        s.mdw += s.dw[c] * row;
        s.mddw += s.ddw[c] * row;
      }
      if (s.u[c] != 0.0) s.mu += s.u[c] * row;
    }
  }
}

void BeamDynamics::internal_force(const ConstVectorRef& d, const ConstVectorRef& v, Eigen::VectorXd& f) const {
  // (written into f without temporaries: this is every right-hand side's beam part)
  f.resize(n_);
  if (reduction_.enabled) {
    f.noalias() = modal_damping_ * v;
    f += omega2_.cwiseProduct(d);
  } else {
    f.noalias() = beam_.stiffness() * d;
    f.noalias() += beam_.damping() * v;
  }
  f = -f;
}

void BeamDynamics::apply_inverse_mass(Eigen::Ref<Eigen::VectorXd> f, Eigen::VectorXd* work) const {
  if (reduction_.enabled) return;
  if (mass_solver_.banded) {
    mass_solver_.band.solve_in_place(f);
    return;
  }
  if (mass_solver_.dense && work != nullptr) {
    work->noalias() = mass_solver_.inverse * f;
    f = *work;
    return;
  }
  f = mass_solver_.solve(f);
}

Eigen::VectorXd BeamDynamics::solve_stiffness(const Eigen::VectorXd& f) const {
  if (reduction_.enabled) return f.cwiseQuotient(omega2_);
  if (!stiffness_ready_) {
    stiffness_solver_.factor(beam_.stiffness(), n_ <= dense_limit);
    stiffness_ready_ = true;
  }
  return stiffness_solver_.solve(f);
}

double BeamDynamics::energy(const ConstVectorRef& d, const ConstVectorRef& v) const {
  if (reduction_.enabled) return 0.5 * v.squaredNorm() + 0.5 * d.dot(omega2_.cwiseProduct(d));
  return 0.5 * v.dot(beam_.mass() * v) + 0.5 * d.dot(beam_.stiffness() * d);
}

void BeamDynamics::NewtonBlock::prepare(double gamma) {
  gamma_ = gamma;
  // (I − γJ) with J = [0 I; −M⁻¹K −M⁻¹C] reduces to (M + γC + γ²K) x₂ = M b₂ − γ K b₁.
  if (beam_.reduction_.enabled && beam_.modal_damping_diagonal_) {
    modal_diagonal_ = Eigen::VectorXd::Ones(beam_.n_) + gamma * beam_.modal_damping_.diagonal() +
                      (gamma * gamma) * beam_.omega2_;
    return;
  }
  modal_diagonal_.resize(0);
  if (beam_.reduction_.enabled) {
    Eigen::MatrixXd a = gamma * beam_.modal_damping_;
    a.diagonal() += Eigen::VectorXd::Ones(beam_.n_) + gamma * gamma * beam_.omega2_;
    modal_.compute(a);
    return;
  }
  const BeamModel& model = beam_.beam_;
  if (bandwidth_ < 0) {
    bandwidth_ = std::max({BandedCholesky::half_bandwidth(model.mass()), BandedCholesky::half_bandwidth(model.damping()),
                           BandedCholesky::half_bandwidth(model.stiffness())});
    if (bandwidth_ <= banded_limit) {
      band_m_ = BandedCholesky::lower_band(model.mass(), bandwidth_);
      band_c_ = BandedCholesky::lower_band(model.damping(), bandwidth_);
      band_k_ = BandedCholesky::lower_band(model.stiffness(), bandwidth_);
    }
  }
  if (banded()) {
    band_a_.resize(band_m_.size());
    const double g2 = gamma * gamma;
    for (std::size_t i = 0; i < band_a_.size(); ++i) band_a_[i] = band_m_[i] + gamma * band_c_[i] + g2 * band_k_[i];
    banded_.factor_band(band_a_, beam_.n_, bandwidth_);
    return;
  }
  if (beam_.n_ <= newton_dense_limit) {
    const BeamModel& m = beam_.beam_;
    if (!dense_) {
      dense_m_ = Eigen::MatrixXd(m.mass());
      dense_c_ = Eigen::MatrixXd(m.damping());
      dense_k_ = Eigen::MatrixXd(m.stiffness());
      dense_ = true;
    }
    dense_a_ = dense_m_ + gamma * dense_c_ + (gamma * gamma) * dense_k_;
    dense_llt_.compute(dense_a_);
    if (dense_llt_.info() != Eigen::Success) throw NotPositiveDefinite("beam matrix is not positive definite");
    // Lᵀ kept column-major: its solve then runs down columns as L's does (through the LLT's
    // row-major view of Lᵀ it took twice as long, a tenth of a vehicle run).
    dense_u_ = dense_llt_.matrixU();
  } else {
    const BeamModel& m = beam_.beam_;
    const Eigen::SparseMatrix<double> a = m.mass() + gamma * m.damping() + (gamma * gamma) * m.stiffness();
    nodal_.factor(a, false);
  }
}

void BeamDynamics::NewtonBlock::solve(VectorRef b_d, VectorRef b_v) const {
  Eigen::VectorXd& x2 = x_;
  Eigen::VectorXd& r = r_;
  if (beam_.reduction_.enabled) {
    r = b_v - gamma_ * beam_.omega2_.cwiseProduct(b_d);
    if (modal_diagonal_.size() > 0) {
      x2 = r.cwiseQuotient(modal_diagonal_);
    } else {
      x2 = modal_.solve(r);
    }
  } else {
    r.noalias() = beam_.beam_.mass() * b_v;
    r.noalias() -= gamma_ * (beam_.beam_.stiffness() * b_d);
    if (banded()) {
      x2 = r;
      banded_.solve_in_place(x2);
    } else if (dense_) {
      x2 = r;
      dense_llt_.matrixL().solveInPlace(x2);
      dense_u_.triangularView<Eigen::Upper>().solveInPlace(x2);
    } else {
      x2 = nodal_.solve(r);
    }
  }
  b_d += gamma_ * x2;
  b_v = x2;
}

Eigen::VectorXd BeamDynamics::NewtonBlock::load_response(const Eigen::VectorXd& load) const {
  if (beam_.reduction_.enabled) {
    return modal_diagonal_.size() > 0 ? Eigen::VectorXd(gamma_ * load.cwiseQuotient(modal_diagonal_))
                                      : Eigen::VectorXd(gamma_ * modal_.solve(load));
  }
  if (banded()) {
    Eigen::VectorXd x = load;
    banded_.solve_in_place(x);
    return gamma_ * x;
  }
  return gamma_ * (dense_ ? Eigen::VectorXd(dense_llt_.solve(load)) : nodal_.solve(load));
}

bool BeamDynamics::has_probe(std::size_t index) const { return index < probes_.size() && probes_[index] != nullptr; }

bool BeamDynamics::probe_corrected(std::size_t index) const {
  return has_probe(index) && probes_[index]->active_shape.size() > 0;
}

double BeamDynamics::active_dot(double x, int row, const Eigen::VectorXd& active) const {
  Shape& s = *scratch_;
  shape_at(x, s, false);
  double sum = 0.0;
  for (int k = 0; k < s.count; ++k) {
    const auto c = static_cast<std::size_t>(k);
    const double nk = row == 0 ? s.u[c] : row == 1 ? s.w[c] : s.dw[c];
    sum += nk * active(s.index[c]);
  }
  return sum;
}

double BeamDynamics::probe(std::size_t index, const ConstVectorRef& y, const ConstVectorRef& ydot,
                           std::span<const BeamPointLoad> loads) const {
  const ProbeFunctional& p = *probes_[index];
  double value = 0.0;
  if (p.derivative == 0) value = p.on_displacement.dot(y.head(n_));
  if (p.derivative == 1) value = p.on_displacement.dot(y.segment(n_, n_));
  if (p.derivative == 2) value = p.on_displacement.dot(ydot.segment(n_, n_));
  if (p.active_shape.size() > 0) {
    // Static correction: residual flexibility times the loads now on the beam.
    for (const BeamPointLoad& f : loads) {
      if (!on_beam(f.x_m)) continue;
      value += f.fy_N * active_dot(f.x_m, 1, p.active_shape);
      if (f.fx_N != 0.0) value += f.fx_N * active_dot(f.x_m, 0, p.active_shape);
    }
  }
  return value;
}

bool BeamDynamics::probe_rate(std::size_t index, const ConstVectorRef& ydot, const ConstVectorRef& yddot,
                              std::span<const BeamPointLoad> loads, std::span<const double> speeds_m_per_s,
                              double& rate) const {
  const ProbeFunctional& p = *probes_[index];
  if (p.active_shape.size() > 0 && speeds_m_per_s.size() != loads.size()) return false;
  if (p.derivative == 0) rate = p.on_displacement.dot(ydot.head(n_));
  if (p.derivative == 1) rate = p.on_displacement.dot(ydot.segment(n_, n_));
  if (p.derivative == 2) rate = p.on_displacement.dot(yddot.segment(n_, n_));
  if (p.active_shape.size() > 0) {
    for (std::size_t k = 0; k < loads.size(); ++k) {
      const BeamPointLoad& f = loads[k];
      if (!on_beam(f.x_m)) continue;
      rate += f.fy_N * speeds_m_per_s[k] * active_dot(f.x_m, 2, p.active_shape);
    }
  }
  return true;
}

}  // namespace vbi
