#pragma once
// One vehicle in a run: what changes beside its integrated state z = [q_i, q̇_i] and the workspace
// of one evaluation, on its immutable VehicleModel. Its PartitionedDynamics holds the partition
// (state: a re-partition changes it) and the dependent coordinates of the last configuration;
// `contact` the wheels' values at that evaluation.
//
// The vehicle's dynamics, given the road under its wheels (the caller writes the road's values
// into `contact`, see wheel_contact.hpp):
//   configure            z → q, q̇ (Newton on Φ = 0 for q_d, the velocity equation for q̇_d)
//   read_wheel_centres   q, q̇ → each wheel's centre and rates
//   update_contacts      overlap, normal and friction forces from the centres and the road
//   accelerate           the contact loads on the bodies, the augmented solve → ż = [q̇_i, q̈_i]
//   jacobian             difference quotients of ż and of the contact forces in z and in the
//                        road's values (w, ∂w/∂x, ẇ, u̇) under each wheel on the deck

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "vbi/mbd/partitioned_dynamics.hpp"
#include "vbi/vehicle/vehicle_model.hpp"
#include "vbi/vehicle/wheel_contact.hpp"

namespace vbi {

/// Perturbation sizes of VehicleState::jacobian: the typical deflection and deflection rate of
/// the road under the wheels, and of each entry of z (the run's tolerance scales).
struct VehicleJacobianScales {
  bool on_deck_columns = true;  ///< false on a rigid bridge: no road columns
  double length_m = 1e-3;
  double rate_m_per_s = 1e-2;
  Eigen::VectorXd state;        ///< 2 ni entries
};

struct VehicleState {
  /// Views `m`, which must outlive the state (and may serve other vehicles too); the vehicle
  /// called `name` starts at `initial`, a configuration of m.model on its constraints.
  VehicleState(const VehicleModel& m, std::string name, const mbd::State& initial);

  /// z → the configuration and velocities (the dependent coordinates solved).
  void configure(double t, const mbd::ConstVecRef& z);
  /// Each wheel's centre (x, y), its rates and spin from the configuration.
  void read_wheel_centres();
  /// The wheels' overlaps and forces from their centres and the road's values in `contact`.
  void update_contacts();
  /// `external` = the wheels' generalized forces (with `drive`, the drive torques too).
  void contact_loads(bool drive);
  /// ż = [q̇_i, q̈_i] at the configuration, under the contact forces in `contact`.
  void accelerate(double t, mbd::VecRef zdot, bool drive);
  /// ż = [q̇_i, q̈_i] from the dynamics' last accelerations (accelerate's last step).
  void rates(mbd::VecRef zdot) const;
  /// [q_i, q̇_i] of the current configuration in the current partition.
  [[nodiscard]] Eigen::VectorXd pack() const;
  /// Difference quotients at (t, z), ż being the evaluation there (`contact` holds its values),
  /// of ż and of the contact forces F = (N, T per wheel) in z and in the road's values
  /// s = (w, ∂w/∂x, ẇ, u̇ per wheel): A = ∂ż/∂z (2ni × 2ni), Bs = ∂ż/∂s (2ni × 4W, zero columns
  /// for wheels off the deck), Cz = ∂F/∂z (2W × 2ni), Ds = ∂F/∂s (2W × 4W). The road's values
  /// are held in the z columns (the contact point's motion along the road is left out). Leaves
  /// the workspace at a perturbed state: the caller evaluates again before reading it.
  void jacobian(double t, const mbd::ConstVecRef& z, const mbd::ConstVecRef& zdot, const VehicleJacobianScales& scales,
                bool drive, Eigen::MatrixXd& A, Eigen::MatrixXd& Bs, Eigen::MatrixXd& Cz, Eigen::MatrixXd& Ds);

  const std::string name;
  const mbd::Model& model;
  const std::vector<WheelSpec>& wheels;
  const bool static_start;
  const mbd::NewtonOptions& newton;
  const mbd::RepartitionPolicy& repartition;
  const double rank_threshold;
  const Eigen::Index ni;
  const double rigid_static_N_per_m;  // rigid wheels in the static start (rigid_static_overlap_m)
  std::unique_ptr<mbd::PartitionedDynamics> dynamics;
  Eigen::VectorXd external, qddi;
  std::vector<WheelContact> contact;
};

}  // namespace vbi
