#pragma once
// The beam half of every coupled system (paper Eq. 1 inside Eq. 4), shared by the moving-load
// system and the vehicle–bridge system: the generalized beam coordinates, their internal
// forces, inverse mass, shape functions at a point, tolerance scales, the beam block of the
// Newton matrix and the probe functionals with their static correction.
//
// Generalized coordinates d (n of them) and their rates v = ḋ:
//   nodal  d = v_a (active FE DOFs):  M v̇ = P − C v − K d          (M factored once, CHOLMOD)
//   modal  d = q (amplitudes of kept modes, Φ M-orthonormal):  v̇ = ΦᵀP − ΦᵀCΦ v − Ω² q
// A point force (F_x along the beam, F_y up +) at x enters P through the consistent load of
// the element shape functions there: P += N_u(x) F_x + N_w(x) F_y (nodal), Φᵀ of it (modal).
//
// Newton block of an implicit step, (I − γJ) x = b with J = [0 I; −M⁻¹K −M⁻¹C] and an extra
// generalized load L on the velocity rows (the coupling to what rides on the beam):
//   (M + γC + γ²K) x_v = M b_v − γ K b_d + γ L,   x_d = b_d + γ x_v          (modal: M = I, K = Ω²)

#include <memory>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Dense>

#include "vbi/beam/banded_cholesky.hpp"
#include "vbi/beam/spd_solver.hpp"
#include "vbi/integrate/ode_system.hpp"
#include "vbi/simulate/simulation_spec.hpp"
#include "vbi/simulate/snapshot.hpp"

namespace vbi {

struct BeamModes;

/// A force on the beam at x: along the beam (+x) and vertical (up +), in N.
struct BeamPointLoad {
  double x_m = 0.0;
  double fx_N = 0.0;
  double fy_N = 0.0;
};

class BeamDynamics {
 public:
  /// Shape functions of one point in generalized coordinates. Nodal: up to 6 active DOFs
  /// (sparse). Modal: dense vectors Φᵀ N.
  struct Shape {
    bool modal = false;
    int count = 0;
    std::array<int, 6> index{};
    std::array<double, 6> w{}, dw{}, ddw{}, u{};  // N_w, ∂N_w/∂x, ∂²N_w/∂x², N_u
    Eigen::VectorXd mw, mdw, mddw, mu;            // modal versions

    [[nodiscard]] double dot(const std::array<double, 6>& n, const Eigen::VectorXd& m, const ConstVectorRef& v) const {
      if (modal) return m.dot(v);
      double s = 0.0;
      for (int k = 0; k < count; ++k) s += n[static_cast<std::size_t>(k)] * v(index[static_cast<std::size_t>(k)]);
      return s;
    }
    void axpy(double a, const std::array<double, 6>& n, const Eigen::VectorXd& m, VectorRef out) const {
      if (modal) {
        out += a * m;
        return;
      }
      for (int k = 0; k < count; ++k) out(index[static_cast<std::size_t>(k)]) += a * n[static_cast<std::size_t>(k)];
    }
    /// w, ẇ or u, u̇ at the point from generalized displacements or rates.
    [[nodiscard]] double w_of(const ConstVectorRef& v) const { return dot(w, mw, v); }
    [[nodiscard]] double u_of(const ConstVectorRef& v) const { return dot(u, mu, v); }
  };

  /// `probes`: every probe of the run; the beam quantities among them get functionals.
  /// `load_scale_N`: the weight that rides on the beam, for the displacement scale.
  BeamDynamics(const BeamModel& beam, const BeamReduction& reduction, const std::vector<Probe>& probes,
               double load_scale_N);
  ~BeamDynamics();
  BeamDynamics(const BeamDynamics&) = delete;
  BeamDynamics& operator=(const BeamDynamics&) = delete;

  [[nodiscard]] const BeamModel& model() const { return beam_; }
  [[nodiscard]] int n() const { return n_; }
  [[nodiscard]] bool modal() const { return reduction_.enabled; }
  [[nodiscard]] double length_m() const { return length_; }
  [[nodiscard]] bool on_beam(double x) const { return x >= 0.0 && x <= length_; }
  [[nodiscard]] const std::vector<double>& modal_frequencies_Hz() const { return modal_f_Hz_; }

  /// Shape functions at x (clamped to the beam); `generalized` = false gives the FE rows even
  /// for a modal beam.
  void shape_at(double x, Shape& s, bool generalized = true) const;
  /// Nodal x, u and w of the beam for generalized displacements d (snapshot.hpp; a modal beam:
  /// the modal part only).
  void deformed_shape(const ConstVectorRef& d, Snapshot& out) const;
  /// "beam w at x = 4 m", "beam mode 3" (generalized coordinate k < n; rates of k - n add " rate").
  [[nodiscard]] std::string coordinate_name(Eigen::Index k) const;
  /// f = −K d − C v in generalized coordinates (f is resized).
  void internal_force(const ConstVectorRef& d, const ConstVectorRef& v, Eigen::VectorXd& f) const;
  /// f ← M⁻¹ f (nodal); nothing for a modal beam (M = I). `work`: the caller's scratch vector
  /// (no allocation on a small beam's dense inverse).
  void apply_inverse_mass(Eigen::Ref<Eigen::VectorXd> f, Eigen::VectorXd* work = nullptr) const;
  /// Adds the generalized load of a point force described by `s` (from shape_at).
  static void add_point_load(const Shape& s, double fx_N, double fy_N, VectorRef f) {
    if (fy_N != 0.0) s.axpy(fy_N, s.w, s.mw, f);
    if (fx_N != 0.0) s.axpy(fx_N, s.u, s.mu, f);
  }

  /// K⁻¹ f in generalized coordinates (statics; K is factored on first use). Throws
  /// NotPositiveDefinite when the supports leave a mechanism.
  [[nodiscard]] Eigen::VectorXd solve_stiffness(const Eigen::VectorXd& f) const;
  /// ½ vᵀ M v + ½ dᵀ K d (J).
  [[nodiscard]] double energy(const ConstVectorRef& d, const ConstVectorRef& v) const;

  /// Tolerance scales of [d, v] (2n entries): the static deflection (rotation) under the load
  /// scale for displacements, ω₁ times that for rates.
  [[nodiscard]] const Vector& scales() const { return scales_; }
  /// The largest static deflection under the load scale (m) and the lowest ω (rad/s).
  [[nodiscard]] double deflection_scale_m() const { return wmax_; }
  [[nodiscard]] double omega1_rad_per_s() const { return omega1_; }

  /// Probes. `index` is the position in the list given at construction; only beam quantities
  /// (deflection, velocity, acceleration, longitudinal, rotation) have a functional.
  [[nodiscard]] bool has_probe(std::size_t index) const;
  /// y = [d, v], ydot = [ḋ, v̇] (2n each); `loads` are the forces on the beam now (for the
  /// static correction of a modal beam).
  [[nodiscard]] double probe(std::size_t index, const ConstVectorRef& y, const ConstVectorRef& ydot,
                             std::span<const BeamPointLoad> loads) const;
  /// d/dt of the probe. With a static correction the loads must have constant magnitudes and
  /// move at `speeds_m_per_s`; pass an empty `speeds` when they do not: the rate is then
  /// unavailable (false).
  [[nodiscard]] bool probe_rate(std::size_t index, const ConstVectorRef& ydot, const ConstVectorRef& yddot,
                                std::span<const BeamPointLoad> loads, std::span<const double> speeds_m_per_s,
                                double& rate) const;
  /// True when the probe's value needs the static correction (a modal beam with it enabled).
  [[nodiscard]] bool probe_corrected(std::size_t index) const;
  /// An acceleration probe with a cut-off (Probe::cutoff_Hz): the vertical modes it counts
  /// (mode_cutoff.hpp's rule; of a modal beam, among the kept modes). 0 for other probes.
  [[nodiscard]] int probe_modes_counted(std::size_t index) const;

 private:
  struct ProbeFunctional;
  void compute_scales(double load_scale_N);
  /// `nodal_modes`: a nodal beam's modes through the highest cut-off of its probes.
  void filter_to_cutoff(ProbeFunctional& f, const Eigen::VectorXd& n, double cutoff_Hz,
                        const BeamModes* nodal_modes) const;
  /// N_w(x)·a (or ∂N_w/∂x·a, or N_u(x)·a) for a vector a on the active FE DOFs.
  [[nodiscard]] double active_dot(double x, int row, const Eigen::VectorXd& active) const;

  const BeamModel& beam_;
  BeamReduction reduction_;
  double length_ = 0.0;
  int n_ = 0;
  // Nodal representation: small beams keep the explicit inverse of the (SPD, well-conditioned)
  // matrix, applied as a dense product (below ~150 DOFs that beats a CHOLMOD or a triangular
  // solve call), larger ones a CHOLMOD factor.
  // A banded matrix (every beam's, node-major) takes the banded Cholesky factor instead: at most
  // this half-bandwidth (a beam's is 4), its n b² / 2 factor and 2 n b solve beat the dense
  // inverse's n² product from n ≈ 4 b up, and a CHOLMOD call's overhead at every size.
  static constexpr Eigen::Index banded_limit = 16;
  struct Factor {
    bool dense = false;
    bool banded = false;
    Eigen::MatrixXd inverse;
    BandedCholesky band;
    SpdSolver sparse;
    bool pattern_ready = false;
    void factor(const Eigen::SparseMatrix<double>& a, bool small);
    [[nodiscard]] Eigen::VectorXd solve(const Eigen::Ref<const Eigen::VectorXd>& b) const;
  };
  Factor mass_solver_;

 public:
  /// The beam block of the Newton matrix, M + γC + γ²K (or its modal counterpart) factored at
  /// one γ: per-run workspace beside the BeamDynamics, which does not change once built.
  class NewtonBlock {
   public:
    explicit NewtonBlock(const BeamDynamics& beam) : beam_(beam) {}
    void prepare(double gamma);
    /// In place: [b_d, b_v] ← [x_d, x_v] of the Newton block with no coupling load.
    void solve(VectorRef b_d, VectorRef b_v) const;
    /// x_v response to a unit generalized load column L: γ (M + γC + γ²K)⁻¹ L (x_d = γ x_v).
    [[nodiscard]] Eigen::VectorXd load_response(const Eigen::VectorXd& load) const;

   private:
    const BeamDynamics& beam_;
    double gamma_ = 0.0;
    Factor nodal_;
    // Small nodal beams (up to 60 DOFs; CHOLMOD beyond): M, C, K as dense matrices (made on
    // the first prepare) and the Cholesky factor of M + γC + γ²K, refactored at every new γ
    // without the inverse that Factor keeps (a γ lives a few steps; the inverse would cost
    // three factorisations).
    Eigen::MatrixXd dense_m_, dense_c_, dense_k_, dense_a_, dense_u_;
    Eigen::LLT<Eigen::MatrixXd> dense_llt_;
    bool dense_ = false;
    // Banded nodal beams (all of them, in node-major order): the lower bands of M, C, K (made
    // on the first prepare) and the banded factor of M + γC + γ²K.
    std::vector<double> band_m_, band_c_, band_k_, band_a_;
    Eigen::Index bandwidth_ = -1;  // -1: not yet known
    BandedCholesky banded_;
    [[nodiscard]] bool banded() const { return bandwidth_ >= 0 && bandwidth_ <= banded_limit; }
    Eigen::PartialPivLU<Eigen::MatrixXd> modal_;
    // A modal beam whose Φᵀ C Φ is diagonal (no damping, or modal damping ratios): the block is
    // the diagonal 1 + γ c_j + γ² ω_j², solved by division (its LU gives the same to rounding).
    Eigen::VectorXd modal_diagonal_;
    mutable Eigen::VectorXd x_, r_;  // solve()'s work vectors
  };

 private:
  // Modal representation
  Eigen::MatrixXd phi_;            // active DOFs × modes
  Eigen::MatrixXd phi_t_;          // Φᵀ, modes × active DOFs: one DOF's modal values contiguous (shape_at)
  Eigen::VectorXd omega2_;         // ω²
  Eigen::MatrixXd modal_damping_;  // Φᵀ C Φ
  bool modal_damping_diagonal_ = false;  // its off-diagonal entries are all exactly 0
  std::vector<double> modal_f_Hz_;
  std::vector<bool> modal_vertical_;  // per kept mode: a vertical (bending) mode
  std::vector<std::unique_ptr<ProbeFunctional>> probes_;
  Vector scales_;
  double wmax_ = 0.0;
  double omega1_ = 1.0;
  // Caches filled on first use (not thread-safe: a BeamDynamics belongs to one run).
  mutable Factor stiffness_solver_;
  mutable bool stiffness_ready_ = false;
  mutable std::unique_ptr<Shape> scratch_;
};

}  // namespace vbi
