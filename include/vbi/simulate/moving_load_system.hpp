#pragma once
// The beam of Eq. (1) under a moving system, as a first-order ODE for CVODE.
//
// State layout (n generalized beam coordinates: active FE DOFs, or modal amplitudes):
//   y = [ d (n) | ḋ (n) | z, ż (Hertz mass only) ]
// Nodal:  M d̈ + C ḋ + K d = P(t)                       (M factored once by CHOLMOD)
// Modal:  q̈ + Φᵀ C Φ q̇ + Ω² q = Φᵀ P(t)                (Φ M-orthonormal)
// P(t) is the consistent nodal load of the contact forces at x_j(t) (Hermite shape functions).
//
// Mass in continuous contact (at x_c, on the beam): w_c = bᵀd follows the beam, with
//   ẅ_c = bᵀd̈ + 2 ẋ b'ᵀḋ + ẋ² b''ᵀd + ẍ b'ᵀd   (b' = ∂b/∂x: Coriolis and centripetal terms)
// and R = m (g + ẅ_c) pressing down: (M + m b bᵀ) d̈ = f − m b (g + 2ẋb'ᵀḋ + ẋ²b''ᵀd + ẍb'ᵀd),
// solved by Sherman–Morrison with the one factorisation of M.
//
// Mass on a Hertz spring: δ = w_surface(x_c) − z, F = K_H δ^{3/2} (δ > 0), m z̈ = F − m g;
// off the beam the surface is rigid ground (w_surface = 0).
//
// The mass rides the Road (simulate/road.hpp): with a profile r(x) its surface is w + r, and
// the continuous mass's g + ẅ_c gains ẋ² r'' + ẍ r' (on the ground too). Moving forces ride
// no profile.

#include <memory>
#include <vector>

#include <Eigen/Dense>

#include "vbi/simulate/beam_dynamics.hpp"
#include "vbi/simulate/coupled_system.hpp"
#include "vbi/simulate/road.hpp"
#include "vbi/simulate/simulation_spec.hpp"

namespace vbi {

class MovingLoadSystem final : public CoupledSystem {
 public:
  explicit MovingLoadSystem(const SimulationSpec& spec);
  ~MovingLoadSystem() override;

  [[nodiscard]] Eigen::Index size() const override { return 2 * n_ + (hertz() ? 2 : 0); }
  void rhs(double t, const ConstVectorRef& y, VectorRef ydot) override;
  [[nodiscard]] Vector tolerance_scales() const override { return scales_; }
  [[nodiscard]] int event_count() const override { return spec_.load.kind == MovingSystemKind::Forces ? 0 : 1; }
  /// Continuous contact: the contact force R (its sign change is lift-off).
  /// Hertz: the overlap δ (separation and re-contact).
  void events(double t, const ConstVectorRef& y, VectorRef g) override;
  [[nodiscard]] bool has_newton_solver() const override { return true; }
  void prepare_newton(double t, const ConstVectorRef& y, double gamma) override;
  void solve_newton(VectorRef b) override;

  // CoupledSystem
  [[nodiscard]] Vector initial_state() override;
  [[nodiscard]] const std::vector<ProbeInfo>& probe_infos() const override { return infos_; }
  /// Probe value from the state and its time derivative at t.
  [[nodiscard]] double probe(std::size_t index, double t, const Vector& y, const Vector& ydot) const override;
  /// d/dt of the probe when it is linear in (y, ẏ); false for contact force and the like.
  [[nodiscard]] bool probe_rate(std::size_t index, double t, const Vector& y, const Vector& ydot,
                                const Vector& yddot, double& rate) const override;
  [[nodiscard]] double position_m(double t, const Vector&) const override { return spec_.load.path.position_m(t); }
  [[nodiscard]] bool loaded(double t, const Vector&) const override;
  [[nodiscard]] std::optional<double> watched_contact_force(double t, const Vector& y) const override;
  [[nodiscard]] bool reports_validity() const override { return spec_.load.kind == MovingSystemKind::MassContinuous; }
  [[nodiscard]] std::vector<double> break_times(double t_end_s) const override;
  void on_event(double t, Vector& y, const std::vector<int>& found, RunSummary& summary) override;
  [[nodiscard]] std::pair<double, double> crossing_window(double t_end_s) const override;
  [[nodiscard]] int beam_coordinates() const override { return n_; }
  [[nodiscard]] std::vector<double> modal_frequencies_Hz() const override { return beam_.modal_frequencies_Hz(); }
  [[nodiscard]] bool snapshot(double t, const Vector& y, Snapshot& out) const override;
  [[nodiscard]] std::string state_name(Eigen::Index i) const override;

  [[nodiscard]] const SimulationSpec& spec() const { return spec_; }
  [[nodiscard]] bool modal() const { return spec_.reduction.enabled; }

  /// Force between the mass and the beam (compression +), 0 for moving forces.
  [[nodiscard]] double contact_force(double t, const Vector& y) const;
  [[nodiscard]] bool on_beam(double x) const { return road_.on_deck(x); }
  /// Times in (0, t_end) where a contact point crosses a node, enters or leaves the beam.
  [[nodiscard]] std::vector<double> break_times() const;
  /// The first and last time any contact point is on the beam.
  [[nodiscard]] std::pair<double, double> crossing_window() const;

 private:
  [[nodiscard]] bool hertz() const { return spec_.load.kind == MovingSystemKind::MassHertz; }
  void accelerations(double t, const ConstVectorRef& y, VectorRef ydot, double* contact) const;
  /// The loads on the beam now, for the static correction of probes.
  void loads_now(double t, const Vector& y, std::vector<BeamPointLoad>& loads) const;

  SimulationSpec spec_;
  double length_ = 0.0;
  BeamDynamics beam_;
  BeamDynamics::NewtonBlock beam_newton_{beam_};
  Road road_;  // what the mass rides (reads beam_)
  int n_ = 0;
  std::vector<ProbeInfo> infos_;
  Vector scales_;
  // Newton (I - γJ) solves
  double gamma_ = 0.0;
  double hertz_linear_stiffness_ = 0.0;
  mutable std::unique_ptr<BeamDynamics::Shape> scratch_;
  // Right-hand-side work vectors (the system is used by one integrator at a time).
  mutable Eigen::VectorXd work_force_, work_shape_, work_inverse_;
  mutable std::vector<BeamPointLoad> work_loads_;
  mutable std::vector<double> work_speeds_;
};

}  // namespace vbi
