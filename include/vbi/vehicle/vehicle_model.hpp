#pragma once
// One kind of vehicle as a run integrates it, built once from a VehicleSpec and never changed: the
// multibody model with a relative-angle lock for each locked wheel, the wheels and their contact
// laws, and the partition chosen at the start. Identical vehicles (a train's equal coaches) share
// one. What is each vehicle's own is not here: its name, its initial state (where it stands) and,
// in a coupled run, where it sits in the state (vbi/simulate/vehicle_bridge_model.hpp).

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "vbi/mbd/model.hpp"
#include "vbi/mbd/partition.hpp"
#include "vbi/vehicle/vehicle_spec.hpp"

namespace vbi {

struct VehicleModel {
  mbd::Model model;  ///< the spec's, plus a relative-angle lock for each locked wheel
  std::vector<WheelSpec> wheels;
  bool static_start = true;
  mbd::NewtonOptions newton;
  mbd::RepartitionPolicy repartition;
  double rank_threshold = mbd::default_rank_threshold;
  mbd::Partition initial_partition;  ///< chosen at t = 0 (or the spec's, validated)
  Eigen::Index ni = 0;               ///< independent coordinates (the degrees of freedom)
  /// Rigid wheels in the static start: the stiffness of the linear spring that finds the loads.
  double rigid_static_N_per_m = 0.0;
};

/// Checks what a run needs of one vehicle (wheels on distinct bodies, radii, contact laws,
/// friction data); std::invalid_argument names vehicle `index` and the wheel at fault.
void check_vehicle_spec(const VehicleSpec& spec, std::size_t index);

/// Builds the vehicle: the wheel locks and the partition chosen at `initial`, the spec's initial
/// state at rest projected onto the constraints (written there). Throws std::invalid_argument for
/// a given partition that is singular at t = 0, mbd errors when the vehicle cannot be assembled.
[[nodiscard]] VehicleModel build_vehicle_model(const VehicleSpec& spec, mbd::State& initial);

/// The same vehicle: equal bodies, joints, force elements, gravity, wheels, solver options and
/// initial partition, so one model serves both. False for models with user forces (functions
/// cannot be compared).
[[nodiscard]] bool same_vehicle_model(const VehicleModel& a, const VehicleModel& b);

/// What presses a vehicle on the road: its weight and its constant applied forces (N).
[[nodiscard]] double vehicle_load_N(const mbd::Model& model);

}  // namespace vbi
