#pragma once
// The immutable description of a vehicle–bridge run, built once from its spec: the beam (its
// matrices, modes and probe functionals), the road, every vehicle's multibody model with its
// wheels, and the layout of the state. VehicleBridgeSystem (vehicle_bridge_system.hpp) holds
// what integrates or switches (the state y, each vehicle's partition, the contact brackets, the
// crossing window) and the per-run workspace, and reads this model only.
//
// The state vector y (paper Eq. 4):
//
//   y = [ d (n) | ḋ (n) | z_0 | z_1 | ... ],   z_k = [ q_i (ni_k) | q̇_i (ni_k) ] at offset_k
//
//   d      the beam's generalized coordinates: active FE DOFs (u, w, θ per node, less the
//          supported ones) or, with [beam.reduction], the kept modes' amplitudes; n = 0 on a
//          rigid bridge
//   q_i    vehicle k's independent coordinates (ni_k = its degrees of freedom). Which of the
//          body coordinates (x, y, φ per body) they are is the partition: state, not model,
//          since a re-partition changes it (and repacks z_k); ni_k and offset_k never change.

#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "vbi/mbd/model.hpp"
#include "vbi/mbd/partition.hpp"
#include "vbi/simulate/beam_dynamics.hpp"
#include "vbi/simulate/coupled_system.hpp"
#include "vbi/simulate/road.hpp"
#include "vbi/simulate/vehicle_spec.hpp"
#include "vbi/vehicle/vehicle_model.hpp"

namespace vbi {

class VehicleBridgeModel {
 public:
  /// Validates the spec (std::invalid_argument names the vehicle and wheel at fault).
  explicit VehicleBridgeModel(const VehicleSimulationSpec& spec);
  ~VehicleBridgeModel();
  VehicleBridgeModel(const VehicleBridgeModel&) = delete;
  VehicleBridgeModel& operator=(const VehicleBridgeModel&) = delete;

  [[nodiscard]] const VehicleSimulationSpec& spec() const { return spec_; }
  /// Null for a rigid bridge.
  [[nodiscard]] const BeamDynamics* beam() const { return beam_.get(); }
  [[nodiscard]] const Road& road() const { return *road_; }
  [[nodiscard]] std::size_t vehicle_count() const { return vehicles_.size(); }
  /// Vehicle k's model; identical vehicles (same_vehicle_model) share one.
  [[nodiscard]] const VehicleModel& vehicle(std::size_t k) const { return *vehicles_.at(k); }
  [[nodiscard]] const std::shared_ptr<const VehicleModel>& vehicle_model_pointer(std::size_t k) const {
    return vehicles_.at(k);
  }
  /// How many distinct vehicle models the run holds (eight equal coaches: one).
  [[nodiscard]] std::size_t distinct_vehicle_models() const { return distinct_models_; }
  /// Vehicle k's own start: its spec's initial state at rest, projected onto its constraints.
  [[nodiscard]] const mbd::State& initial_state(std::size_t k) const { return initial_.at(k); }
  /// Where vehicle k's z = [q_i, q̇_i] starts in y.
  [[nodiscard]] Eigen::Index offset(std::size_t k) const { return offsets_.at(k); }
  /// The global index of vehicle k's first wheel (wheels are numbered vehicle by vehicle).
  [[nodiscard]] std::size_t first_wheel(std::size_t k) const { return first_wheels_.at(k); }
  [[nodiscard]] int beam_coordinates() const { return n_; }
  [[nodiscard]] Eigen::Index size() const { return size_; }
  [[nodiscard]] std::size_t wheel_count() const { return wheel_count_; }
  /// (vehicle, wheel) of every wheel with rigid contact.
  [[nodiscard]] const std::vector<std::pair<std::size_t, std::size_t>>& rigid_wheels() const { return rigid_wheels_; }
  /// x of the beam's nodes (empty for a rigid bridge).
  [[nodiscard]] const std::vector<double>& nodes() const { return nodes_; }
  /// Root functions: per wheel δ and the two node brackets; per friction wheel the two kinks of sat().
  [[nodiscard]] int event_count() const { return event_count_; }
  /// The states' tolerance scales: the beam's, and for every vehicle coordinate the beam's
  /// deflection scale (positions and angles alike, so a re-partition keeps them valid) and ω₁ times it.
  [[nodiscard]] const Vector& tolerance_scales() const { return scales_; }
  [[nodiscard]] const std::vector<ProbeInfo>& probe_infos() const { return infos_; }
  /// What presses the vehicles on the road: their weights and constant applied forces (N).
  [[nodiscard]] double total_weight_N() const { return total_weight_N_; }

 private:
  void set_tolerance_scales();
  void set_probe_infos();

  VehicleSimulationSpec spec_;
  std::unique_ptr<BeamDynamics> beam_;
  std::unique_ptr<Road> road_;
  std::vector<std::shared_ptr<const VehicleModel>> vehicles_;
  std::vector<mbd::State> initial_;
  std::size_t distinct_models_ = 0;
  std::vector<Eigen::Index> offsets_;
  std::vector<std::size_t> first_wheels_;
  int n_ = 0;
  Eigen::Index size_ = 0;
  std::size_t wheel_count_ = 0;
  std::vector<std::pair<std::size_t, std::size_t>> rigid_wheels_;
  std::vector<double> nodes_;
  int event_count_ = 0;
  Vector scales_;
  std::vector<ProbeInfo> infos_;
  double total_weight_N_ = 0.0;
};

}  // namespace vbi
