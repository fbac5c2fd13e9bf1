#pragma once
// Private to VehicleBridgeSystem's translation units (vehicle_bridge_system.cpp: construction,
// evaluation, events, probes; vehicle_newton.cpp: the Newton blocks; vehicle_statics.cpp: the
// initial static equilibrium): a vehicle in the run's layout and the Newton data. The vehicle's
// own dynamics is the vehicle room's (vbi/vehicle/vehicle_state.hpp).

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>
#include <utility>

#include "vbi/mbd/partitioned_dynamics.hpp"
#include "vbi/vehicle/vehicle_model.hpp"
#include "vbi/vehicle/vehicle_state.hpp"
#include <fmt/format.h>

#include "vbi/simulate/vehicle_bridge_system.hpp"

namespace vbi {

// One vehicle in a run (vbi/vehicle/vehicle_state.hpp), where the run's layout puts it, and the
// coupling's state of its wheels.
struct VehicleBridgeSystem::Vehicle : VehicleState {
  Vehicle(const VehicleModel& m, const std::string& vehicle_name, const mbd::State& initial, Eigen::Index offset_in_y,
          std::size_t first_wheel_index)
      : VehicleState(m, vehicle_name, initial), first_wheel(first_wheel_index), offset(offset_in_y), bracket(m.wheels.size(), 0) {}
  const std::size_t first_wheel;  // global index of wheels[0]
  const Eigen::Index offset;      // of [q_i, q̇_i] in y
  std::vector<int> bracket;       // per wheel: the number of beam nodes at or behind the contact point
};

struct VehicleBridgeSystem::Newton {
  std::unique_ptr<BeamDynamics::NewtonBlock> beam;  // null for a rigid bridge
  double gamma = 0.0;
  // The force components of the wheels on the beam (2j, 2j + 1 for wheel j): the only ones
  // that load the beam, so the only columns of H, P and G P that are not zero.
  std::vector<Eigen::Index> active;
  Eigen::MatrixXd H;  // n × 2c: x_v response to each active contact force component
  Eigen::MatrixXd P;  // 4W × 2c: surface values of that response
  // One vehicle's blocks (its z rows, its wheels' force rows and surface columns):
  //   L = I − γ A (factored through its rate block S, vehicle_newton.cpp), E = L⁻¹ Bs, Ds, Cz;
  //   G = Ds + γ Cz E.
  // A, Bs, Cz, Ds are its difference-quotient Jacobian, kept across NewtonSetup::Refactor.
  struct VehicleBlock {
    Eigen::Index z0 = 0, nz = 0;  // of x_z
    Eigen::Index w0 = 0, nw = 0;  // first wheel, wheel count
    std::vector<bool> on_beam;    // its wheels' when A … Ds were taken
    bool on_deck = false;         // a wheel of it is on the beam now (E and G are then current)
    bool stale = false;           // an event changed its Jacobian: rebuilt at the next setup
    Eigen::Index a0 = 0, na = 0;  // its entries in Newton::active (its wheels on the beam)
    Eigen::PartialPivLU<Eigen::MatrixXd> lu;
    Eigen::MatrixXd A, Bs, E, Ds, Cz, G, S;
    Eigen::VectorXd work;
  };
  std::vector<VehicleBlock> blocks;
  // False after anything that changes the vehicles' Jacobians other than their motion: an event
  // that is not a node crossing, a repartition, a recovery.
  bool jacobians_valid = false;
  // The next setup follows an event's jump that made only the `stale` blocks' Jacobians invalid.
  bool event_rebuild = false;
  Eigen::PartialPivLU<Eigen::MatrixXd> schur;  // of I − G P in the active rows and columns (2c × 2c)
  Eigen::MatrixXd gp;                          // one vehicle's rows of G P (work array)
  std::vector<BeamDynamics::Shape> shapes;
  std::vector<bool> on_beam;
  Eigen::VectorXd s0, rhs, phi_active, surface, yz, dv;
  VehicleJacobianScales scales;  // of the vehicle Jacobian being taken
};

// The rigid wheels' coupling at one evaluation (all accelerations are affine in their forces).
struct VehicleBridgeSystem::RigidCoupling {
  Eigen::MatrixXd A;                      // ë_i per unit λ_j (= ė_i per unit impulse)
  Eigen::VectorXd e_acc0;                 // ë_i with λ = 0 (Baumgarte terms excluded)
  std::vector<Eigen::MatrixXd> vehicle;   // per vehicle: Δq̈ per unit λ of each rigid wheel (columns: all R)
  // Per vehicle: q̈ and its multipliers with λ = 0, and Δ(multipliers) per unit λ (columns: all R);
  // the evaluation's accelerations are then base + vehicle λ, without a third solve.
  std::vector<Eigen::VectorXd> base_qdd, base_multipliers;
  std::vector<Eigen::MatrixXd> vehicle_multipliers;
  Eigen::MatrixXd beam;                   // Δd̈ per unit λ_j
  // The wheel centres' accelerations: ÿ_i, ẍ_i with λ = 0, and per unit λ_j (Y, X).
  Eigen::VectorXd ydd0, xdd0;
  Eigen::MatrixXd Y, X;
  Eigen::VectorXd dd0;                    // d̈ with λ = 0
  // Work arrays of one evaluation.
  Eigen::VectorXd scratch, unit, b, lambda, force, qdd_change, multiplier_change, qdd, multipliers;
  std::vector<Eigen::Index> mine;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
};

namespace vehicle_detail {

/// Baumgarte rate of the rigid contact constraint (1/s): e'' + 2 a e' + a² e = 0 pulls the drift
/// of y − R − w back (critically damped, time constant 10 ms).
constexpr double rigid_drift_rate = 100.0;

inline void check_spec(const VehicleSimulationSpec& spec) {
  if (!spec.beam) {
    throw std::invalid_argument("vehicle run: no beam (VehicleSimulationSpec::beam is null; a rigid bridge needs one too)");
  }
  if (spec.vehicles.empty()) throw std::invalid_argument("vehicle run: no vehicles");
  for (std::size_t k = 0; k < spec.vehicles.size(); ++k) check_vehicle_spec(spec.vehicles[k], k);
  if (!(spec.t_end_s >= 0.0)) throw std::invalid_argument("vehicle run: t_end must be >= 0");
}

inline std::vector<Probe> beam_probe_list(const std::vector<VehicleProbe>& probes) {
  std::vector<Probe> out;
  for (const VehicleProbe& p : probes) {
    Probe q = p.beam;
    if (p.kind != VehicleProbeKind::Beam) q.quantity = ProbeQuantity::ContactForce;  // no beam functional
    out.push_back(q);
  }
  return out;
}

inline double total_weight(const VehicleSimulationSpec& spec) {
  double w = 0.0;
  for (const VehicleSpec& v : spec.vehicles) w += vehicle_load_N(v.model);
  return w > 0.0 ? w : 1.0;
}

/// The most weight that can stand on a beam of length L at once (N): each vehicle's load shared
/// equally by its wheels at their x at t = 0, summed over the heaviest window of length L. It
/// sets the beam's tolerance scale (the static deflection under the moving weight): a train
/// longer than the bridge never has all its weight on it, and its total weight would make the
/// scale, and with it atol, too large by the train's length over the span.
inline double bridge_load_scale(const VehicleSimulationSpec& spec, double length_m) {
  std::vector<std::pair<double, double>> axles;  // x, load
  for (const VehicleSpec& v : spec.vehicles) {
    const double share = vehicle_load_N(v.model) / static_cast<double>(std::max<std::size_t>(v.wheels.size(), 1));
    for (const WheelSpec& w : v.wheels) {
      axles.emplace_back(v.initial.q[mbd::coordinate_index(w.body, mbd::Coordinate::X)], share);
    }
  }
  std::sort(axles.begin(), axles.end());
  double best = 0.0, window = 0.0;
  std::size_t first = 0;
  for (const auto& [x, load] : axles) {
    window += load;
    while (axles[first].first < x - length_m) window -= axles[first++].second;
    best = std::max(best, window);
  }
  return best > 0.0 ? best : total_weight(spec);
}

}  // namespace vehicle_detail
}  // namespace vbi
