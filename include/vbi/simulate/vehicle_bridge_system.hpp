#pragma once
// The combined system of paper Eq. (4): the beam's generalized coordinates and every vehicle's
// independent multibody coordinates integrated together as one ODE (one CVODE integrator):
//
//   y = [ d (n) | ḋ (n) | q_i, q̇_i of vehicle 0 | q_i, q̇_i of vehicle 1 | ... ]
//
// (the layout in full: vehicle_bridge_model.hpp). What does not change during a run is the
// VehicleBridgeModel; this system holds the state beside y (each vehicle's partition, the
// wheels' node brackets, the crossing window, the static start's result) and the workspace of
// one evaluation (the vehicles' PartitionedDynamics, the contact values, the Newton block).
//
// rhs(t, y), per vehicle (PartitionedDynamics, paper steps 3-5):
//   q_i, q̇_i → dependent q_d, q̇_d (Newton on Φ = 0, velocity equation)
//   wheel centre (x, y), rates, spin ω → surface at x: w, ∂w/∂x, ẇ, u̇ (shape functions)
//   overlap δ = R − (y − w), δ̇ = −ẏ + ẇ + ẋ ∂w/∂x → normal force N (Hertz K_H δ^{3/2} or
//   linear k δ, + c δ̇, never tensile); tangential T = −μ₀ N sat(v_slip / v_ε) for locked and
//   torque wheels (v_slip = ẋ + ω R − u̇), 0 for free rolling
//   generalized forces on the wheel body (T, N, R T) → [N Φ_qᵀ; Φ_q 0] [q̈; λ] = [g; γ] → q̈_i
// and the beam: M d̈ + C ḋ + K d = Σ_wheels on the beam N_u(x)(−T) + N_w(x)(−N).
// The surface under each wheel is the Road's (simulate/road.hpp): the deflected deck on
// 0 ≤ x ≤ L, rigid ground at y = 0 off it, plus the road's profile r(x) everywhere.
//
// Events (root functions, fixed in number): per wheel δ (separation / re-contact), x − x_lo and
// x_hi − x for the nodes around the contact point (a restart where it crosses a node, enters or
// leaves the beam); per friction wheel v_slip ∓ v_ε (where sat() has its kinks; the first
// downward crossing of +v_ε by a locked wheel is the stop time).
//
// Newton (BDF): the system's own solve of (I − γJ) x = b. J is the beam's exact linear block,
// plus per vehicle a difference-quotient block in (q_i, q̇_i) and in the surface values
// s = (w, ∂w/∂x, ẇ, u̇) of each wheel; the coupling is low rank (two force components per
// wheel), so the beam block (M + γC + γ²K) is factored by CHOLMOD and the rest is a small dense
// system in the contact forces and vehicle states (see the .cpp). The motion of the contact
// point along the beam within one Jacobian's life is neglected in J (not in f).

#include <array>
#include <atomic>
#include <memory>
#include <vector>

#include <Eigen/Dense>

#include "vbi/simulate/beam_dynamics.hpp"
#include "vbi/simulate/coupled_system.hpp"
#include "vbi/simulate/road.hpp"
#include "vbi/simulate/run.hpp"
#include "vbi/simulate/vehicle_bridge_model.hpp"
#include "vbi/simulate/vehicle_spec.hpp"
#include "vbi/vehicle/wheel_contact.hpp"

namespace vbi {

class VehicleBridgeSystem final : public CoupledSystem {
 public:
  /// Builds the vehicles (adding the lock constraints of locked wheels), and solves the
  /// initial static equilibrium of every vehicle with static_start. Throws
  /// std::invalid_argument for a bad specification, mbd errors when the vehicle cannot be
  /// assembled, std::runtime_error when the static equilibrium is not found.
  explicit VehicleBridgeSystem(const VehicleSimulationSpec& spec);
  /// A system on a model built before (it may be shared by several systems, one per run).
  explicit VehicleBridgeSystem(std::shared_ptr<const VehicleBridgeModel> model);
  ~VehicleBridgeSystem() override;

  // OdeSystem
  [[nodiscard]] Eigen::Index size() const override { return size_; }
  void rhs(double t, const ConstVectorRef& y, VectorRef ydot) override;
  [[nodiscard]] Vector tolerance_scales() const override { return model_->tolerance_scales(); }
  [[nodiscard]] int event_count() const override { return model_->event_count(); }
  void events(double t, const ConstVectorRef& y, VectorRef g) override;
  [[nodiscard]] bool has_newton_solver() const override { return true; }
  [[nodiscard]] bool newton_matrix_varies() const override { return true; }
  /// Refactor keeps each vehicle's difference-quotient Jacobian blocks (until an event that is
  /// not a node crossing, a repartition or a recovery) and redoes the γ-dependent factors and the
  /// beam's coupling at the contact points of (t, y).
  void prepare_newton(double t, const ConstVectorRef& y, double gamma, NewtonSetup setup) override;
  void solve_newton(VectorRef b) override;

  // CoupledSystem
  [[nodiscard]] Vector initial_state() override { return initial_; }
  [[nodiscard]] const std::vector<ProbeInfo>& probe_infos() const override { return model_->probe_infos(); }
  [[nodiscard]] double probe(std::size_t index, double t, const Vector& y, const Vector& ydot) const override;
  [[nodiscard]] bool probe_rate(std::size_t index, double t, const Vector& y, const Vector& ydot,
                                const Vector& yddot, double& rate) const override;
  /// x of the contact point of the first vehicle's first wheel.
  [[nodiscard]] double position_m(double t, const Vector& y) const override;
  [[nodiscard]] bool loaded(double t, const Vector& y) const override;
  [[nodiscard]] std::optional<double> watched_contact_force(double t, const Vector& y) const override;
  /// Rigid (bilateral) wheels: a contact_valid column, 0 after the first lift-off.
  [[nodiscard]] bool reports_validity() const override { return !rigid_wheels_.empty(); }
  [[nodiscard]] std::vector<double> break_times(double) const override { return {}; }
  void on_event(double t, Vector& y, const std::vector<int>& found, RunSummary& summary) override;
  /// Kink when every event found is a contact point crossing an interior beam node (compliant
  /// wheels only): the shape functions are C¹ there. Entry, exit, contact and traction events
  /// are jumps.
  [[nodiscard]] Discontinuity event_discontinuity(const std::vector<int>& found) const override;
  bool after_step(double t, Vector& y, RunSummary& summary) override;
  bool recover(double t, Vector& y, RunSummary& summary) override;
  [[nodiscard]] std::pair<double, double> crossing_window(double t_end_s) const override;
  [[nodiscard]] int beam_coordinates() const override { return n_; }
  [[nodiscard]] std::vector<double> modal_frequencies_Hz() const override;
  [[nodiscard]] bool snapshot(double t, const Vector& y, Snapshot& out) const override;
  /// Vehicle states by their coordinate in the current partition ("car.front.y rate").
  [[nodiscard]] std::string state_name(Eigen::Index i) const override;

  [[nodiscard]] const VehicleSimulationSpec& spec() const { return spec_; }
  [[nodiscard]] const VehicleBridgeModel& model() const { return *model_; }
  [[nodiscard]] std::size_t vehicle_count() const { return vehicles_.size(); }
  /// The vehicle model as integrated (with the lock constraints of locked wheels).
  [[nodiscard]] const mbd::Model& vehicle_model(std::size_t k) const;
  [[nodiscard]] const mbd::Partition& partition(std::size_t k) const;
  /// Full state (q, q̇, q̈, λ) of vehicle k at (t, y), with the constraint residuals if asked.
  [[nodiscard]] mbd::Sample vehicle_sample(std::size_t k, double t, const Vector& y, bool with_residuals = true) const;
  /// The wheels of vehicle k at (t, y).
  [[nodiscard]] const std::vector<WheelContact>& wheels(std::size_t k, double t, const Vector& y) const;
  /// Static wheel loads of the initial equilibrium (N, downward +) at their offsets from the
  /// first vehicle's first wheel: the moving-load model of the same axle loads.
  [[nodiscard]] std::vector<MovingForce> static_axle_loads() const { return static_loads_; }
  /// The highest wheel-hop frequency (Hz): √(k / m) / 2π of each compliant wheel, k its
  /// contact's tangent stiffness under its static load (1.5 K_H δ₀^{1/2} for Hertz) and m the
  /// mass of its body; 0 when no wheel is compliant or loaded. The rule for a modal beam under
  /// vehicles: [beam.reduction] cutoff at (or above) this frequency (docs/case-format.md).
  [[nodiscard]] double highest_wheel_hop_Hz() const;
  /// Mechanical energy (J): beam ½ḋᵀMḋ + ½dᵀKd, vehicles' kinetic energy and potential of
  /// gravity and springs, and the contact springs' potential ((2/5) K_H δ^{5/2}, ½ k δ²).
  /// Constant for an undamped, frictionless run (up to the work of the neglected slope terms).
  [[nodiscard]] double mechanical_energy(double t, const Vector& y) const;

 private:
  struct Vehicle;
  void evaluate(double t, const ConstVectorRef& y, Vector* ydot) const;
  // The vehicles' configurations and every wheel's contact values (rigid wheels' forces aside).
  void evaluate_contacts(double t, const ConstVectorRef& y) const;
  // What an evaluation at (t, y) leaves in the vehicles' workspaces: ensure() everything (the
  // accelerations too), ensure_contacts() the configurations and the compliant wheels' contact
  // values only (events, positions and forces of probes, the partition check: no augmented solve
  // and no beam forces; with rigid wheels, whose forces come from the coupled solve, it is ensure()).
  void ensure(double t, const Vector& y) const;
  void ensure_contacts(double t, const ConstVectorRef& y) const;
  /// The workspaces' evaluation (full or contacts only, see the flags) was at this (t, y).
  [[nodiscard]] bool cached_at(double t, const ConstVectorRef& y) const {
    return t == cached_t_ && y.size() == cached_y_.size() && y == cached_y_;
  }
  void invalidate_cache() const {
    cache_valid_ = false;
    contacts_valid_ = false;
  }
  /// The wheels' centres (VehicleState) and which of them are on the deck (the Road).
  void kinematics(Vehicle& v) const;
  void surface(const ConstVectorRef& d, const ConstVectorRef& dv, std::size_t wheel_index, WheelContact& c) const;
  /// Difference quotients of one vehicle's ż and contact forces at the last evaluation.
  void mark_stale_jacobians(const std::vector<int>& found) const;
  void vehicle_jacobian(Vehicle& v, double t, const ConstVectorRef& z, const ConstVectorRef& zdot,
                        Eigen::MatrixXd& a, Eigen::MatrixXd& bs, Eigen::MatrixXd& cz, Eigen::MatrixXd& ds) const;
  /// Rigid wheels: their normal forces from the coupled acceleration balance of the beam and
  /// every vehicle (the constraint y − R − w(x) = 0 at acceleration level, with Baumgarte terms).
  void solve_rigid_contacts(double t, const ConstVectorRef& d, const ConstVectorRef& dv) const;
  /// After solve_rigid_contacts: ż of vehicle k (one with rigid wheels) at the solved forces.
  void rigid_vehicle_rates(std::size_t k, VectorRef zdot) const;
  /// Where the road's slope jumps under a rigid wheel (onto and off the bridge), the contact
  /// velocity ė = ẏ − ẇ − ẋ w' jumps: an impulse P per rigid wheel (the same coupled operator as
  /// the accelerations) makes ė = 0 again. Changes y (vehicle and beam velocities); returns P (N s,
  /// pressing +). `parts`, if given: the part of P that the surface's kink asks for, without the
  /// part that corrects the drift of ė the integration left (0 at an interior node, where the
  /// beam's surface is smooth), and each wheel's ė per unit impulse.
  struct RigidImpactParts {
    Eigen::VectorXd from_kink, compliance;
  };
  Eigen::VectorXd rigid_impact(double t, Vector& y, RigidImpactParts* parts = nullptr) const;
  /// The rigid wheels at an event: lift-off roots, the impact where the road's slope jumps, and
  /// a tensile impulse or force right after it (vehicle_rigid_contact.cpp).
  void rigid_events(double t, Vector& y, const std::vector<int>& found, RunSummary& summary) const;
  struct RigidCoupling;
  /// The coupled response of the rigid wheels at the current evaluation: the matrix A (ë_i per
  /// unit λ_j, or ė_i per unit impulse), and what a unit force does to each vehicle and the beam.
  void rigid_coupling(double t, const ConstVectorRef& d, const ConstVectorRef& dv, RigidCoupling& out) const;
  void rigid_vehicle_response(double t, RigidCoupling& out) const;
  void rigid_beam_response(const ConstVectorRef& d, const ConstVectorRef& dv, RigidCoupling& out) const;
  // The initial state (vehicle_statics.cpp): the coupled static equilibrium at rest, then the
  // vehicles' speeds.
  void solve_static_start();
  void lower_onto_road(Vector& y);
  void solve_static_equilibrium(Vector& y);
  void drive_off(Vector& y);
  struct Statics;
  void set_brackets(double t, const Vector& y);
  [[nodiscard]] double body_probe(std::size_t k, const MechanismProbe& probe, double t, const Vector& y) const;

  std::shared_ptr<const VehicleBridgeModel> model_;
  // Views of the model, which does not change while the system lives.
  const VehicleSimulationSpec& spec_;
  const BeamDynamics* beam_;  // null for a rigid bridge
  const Road& road_;          // what every wheel rolls on (reads beam_)
  const int n_;
  const Eigen::Index size_;
  const std::size_t wheel_count_;
  const std::vector<std::pair<std::size_t, std::size_t>>& rigid_wheels_;  // (vehicle, wheel) with rigid contact
  const std::vector<double>& nodes_;
  // State and workspace, per vehicle
  std::vector<std::unique_ptr<Vehicle>> vehicles_;
  // The static start's result
  Vector initial_;
  std::vector<MovingForce> static_loads_;
  // Crossing window recorded from the node events.
  double first_on_ = -1.0, last_off_ = -1.0;
  bool static_phase_ = false;  // solving the initial statics: drive torques off
  // Evaluation cache: the vehicles' workspaces hold the evaluation at (cached_t_, cached_y_).
  mutable bool cache_valid_ = false;
  mutable bool contacts_valid_ = false;  // configurations and contact values only
  mutable double cached_t_ = 0.0;
  mutable Vector cached_y_;
  mutable std::vector<BeamDynamics::Shape> shapes_;  // per wheel (global index)
  mutable Eigen::VectorXd work_force_, work_mass_;
  mutable std::array<Vector, 6> work_rates_;  // ẏ of evaluations that are not the integrator's
  mutable mbd::Sample work_sample_;
  mutable std::vector<MechanismProbe> work_probe_;
  mutable std::vector<BeamPointLoad> work_loads_;
  mutable std::unique_ptr<RigidCoupling> rigid_work_;  // the rigid wheels' coupled solve
  // Newton
  struct Newton;
  std::unique_ptr<Newton> newton_;
};

/// Runs a vehicle–bridge simulation to spec.t_end_s through run_coupled. Deflection probes get
/// the static extreme of the vehicles' static axle loads (moving-load influence line) as the
/// reference of their DAF and impact factors.
[[nodiscard]] RunSummary run_vehicle_simulation(const VehicleSimulationSpec& spec, HistorySink* history,
                                                const std::atomic<bool>* stop = nullptr,
                                                const RunProgress& progress = {});

}  // namespace vbi
