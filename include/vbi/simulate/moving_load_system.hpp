#pragma once
// The beam of Eq. (1) under moving forces, as a first-order ODE for CVODE (the Adams and BDF
// paths; method = "exact" is exact_moving_load.hpp). A moving mass is a one-wheel vehicle
// (moving_mass_vehicle.hpp), not this system.
//
// State layout (n generalized beam coordinates: active FE DOFs, or modal amplitudes):
//   y = [ d (n) | ḋ (n) ]
// Nodal:  M d̈ + C ḋ + K d = P(t)                       (M factored once by CHOLMOD)
// Modal:  q̈ + Φᵀ C Φ q̇ + Ω² q = Φᵀ P(t)                (Φ M-orthonormal)
// P(t) is the consistent nodal load of the forces at x_j(t) (Hermite shape functions). Moving
// forces ride no road profile.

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
  /// Throws std::invalid_argument for a moving mass (run it with run_moving_mass).
  explicit MovingLoadSystem(const SimulationSpec& spec);
  ~MovingLoadSystem() override;

  [[nodiscard]] Eigen::Index size() const override { return 2 * n_; }
  void rhs(double t, const ConstVectorRef& y, VectorRef ydot) override;
  [[nodiscard]] Vector tolerance_scales() const override { return scales_; }
  [[nodiscard]] int event_count() const override { return 0; }
  void events(double, const ConstVectorRef&, VectorRef) override {}
  [[nodiscard]] bool has_newton_solver() const override { return true; }
  void prepare_newton(double t, const ConstVectorRef& y, double gamma, NewtonSetup setup) override;
  void solve_newton(VectorRef b) override;

  // CoupledSystem
  [[nodiscard]] Vector initial_state() override;
  [[nodiscard]] const std::vector<ProbeInfo>& probe_infos() const override { return infos_; }
  /// Probe value from the state and its time derivative at t.
  [[nodiscard]] double probe(std::size_t index, double t, const Vector& y, const Vector& ydot) const override;
  /// d/dt of the probe when it is linear in (y, ẏ).
  [[nodiscard]] bool probe_rate(std::size_t index, double t, const Vector& y, const Vector& ydot,
                                const Vector& yddot, double& rate) const override;
  [[nodiscard]] double position_m(double t, const Vector&) const override { return spec_.load.path.position_m(t); }
  [[nodiscard]] bool loaded(double t, const Vector&) const override;
  [[nodiscard]] std::optional<double> watched_contact_force(double, const Vector&) const override { return std::nullopt; }
  [[nodiscard]] bool reports_validity() const override { return false; }
  [[nodiscard]] std::vector<double> break_times(double t_end_s) const override;
  void on_event(double, Vector&, const std::vector<int>&, RunSummary&) override {}
  [[nodiscard]] std::pair<double, double> crossing_window(double t_end_s) const override;
  [[nodiscard]] int beam_coordinates() const override { return n_; }
  [[nodiscard]] std::vector<double> modal_frequencies_Hz() const override { return beam_.modal_frequencies_Hz(); }
  [[nodiscard]] bool snapshot(double t, const Vector& y, Snapshot& out) const override;
  [[nodiscard]] std::string state_name(Eigen::Index i) const override;

  [[nodiscard]] const SimulationSpec& spec() const { return spec_; }
  [[nodiscard]] bool modal() const { return spec_.reduction.enabled; }

  [[nodiscard]] bool on_beam(double x) const { return road_.on_deck(x); }
  /// Times in (0, t_end) where a contact point crosses a node, enters or leaves the beam.
  [[nodiscard]] std::vector<double> break_times() const;
  /// The first and last time any contact point is on the beam.
  [[nodiscard]] std::pair<double, double> crossing_window() const;

 private:
  void accelerations(double t, const ConstVectorRef& y, VectorRef ydot) const;
  /// The loads on the beam now, for the static correction of probes.
  void loads_now(double t, const Vector& y, std::vector<BeamPointLoad>& loads) const;

  SimulationSpec spec_;
  double length_ = 0.0;
  BeamDynamics beam_;
  BeamDynamics::NewtonBlock beam_newton_{beam_};
  Road road_;  // where the deck is, and its surface for snapshots (reads beam_)
  int n_ = 0;
  std::vector<ProbeInfo> infos_;
  Vector scales_;
  mutable std::unique_ptr<BeamDynamics::Shape> scratch_;
  // Right-hand-side work vectors (the system is used by one integrator at a time).
  mutable Eigen::VectorXd work_force_;
  mutable std::vector<BeamPointLoad> work_loads_;
  mutable std::vector<double> work_speeds_;
};

}  // namespace vbi
