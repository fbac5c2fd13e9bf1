#pragma once
// Private to VehicleBridgeSystem's translation units (vehicle_bridge_system.cpp: construction,
// evaluation, events, probes; vehicle_newton.cpp: the Newton blocks; vehicle_statics.cpp: the
// initial static equilibrium): the per-vehicle workspace and the Newton data.

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>
#include <utility>

#include "vbi/mbd/partitioned_dynamics.hpp"
#include <fmt/format.h>

#include "vbi/simulate/vehicle_bridge_system.hpp"

namespace vbi {

// One vehicle in a run: views of its VehicleModel, then its state and workspace.
struct VehicleBridgeSystem::Vehicle {
  explicit Vehicle(const VehicleModel& m)
      : name(m.name),
        model(m.model),
        wheels(m.wheels),
        first_wheel(m.first_wheel),
        static_start(m.static_start),
        newton(m.newton),
        repartition(m.repartition),
        rank_threshold(m.rank_threshold),
        ni(m.ni),
        offset(m.offset),
        rigid_static_N_per_m(m.rigid_static_N_per_m),
        dynamics(std::make_unique<mbd::PartitionedDynamics>(m.model, m.initial_partition, m.initial, m.newton)),
        external(Eigen::VectorXd::Zero(mbd::coordinate_count(m.model))),
        qddi(Eigen::VectorXd::Zero(m.ni)),
        contact(m.wheels.size()),
        bracket(m.wheels.size(), 0) {
    dynamics->extrapolate_warm_start(true);
  }
  const std::string& name;
  const mbd::Model& model;
  const std::vector<WheelSpec>& wheels;
  const std::size_t first_wheel;  // global index of wheels[0]
  const bool static_start;
  const mbd::NewtonOptions& newton;
  const mbd::RepartitionPolicy& repartition;
  const double rank_threshold;
  const Eigen::Index ni;
  const Eigen::Index offset;  // of [q_i, q̇_i] in y
  const double rigid_static_N_per_m;  // rigid wheels in the static start (rigid_static_overlap_m)
  // The partition (inside dynamics) is state: a re-partition changes it.
  std::unique_ptr<mbd::PartitionedDynamics> dynamics;
  Eigen::VectorXd external, qddi;
  std::vector<WheelContact> contact;
  std::vector<int> bracket;  // per wheel: the number of beam nodes at or behind the contact point
};

struct VehicleBridgeSystem::Newton {
  std::unique_ptr<BeamDynamics::NewtonBlock> beam;  // null for a rigid bridge
  double gamma = 0.0;
  Eigen::MatrixXd H;  // n × 2W: x_v response to each contact force component
  Eigen::MatrixXd P;  // 4W × 2W: surface values of that response
  // One vehicle's blocks (its z rows, its wheels' force rows and surface columns):
  //   L = I − γ A (factored), E = L⁻¹ Bs, Ds, Cz; G = Ds + γ Cz E.
  // A, Bs, Cz, Ds are its difference-quotient Jacobian, kept across NewtonSetup::Refactor.
  struct VehicleBlock {
    Eigen::Index z0 = 0, nz = 0;  // of x_z
    Eigen::Index w0 = 0, nw = 0;  // first wheel, wheel count
    std::vector<bool> on_beam;    // its wheels' when A … Ds were taken
    Eigen::PartialPivLU<Eigen::MatrixXd> lu;
    Eigen::MatrixXd A, Bs, E, Ds, Cz, G, L;
  };
  std::vector<VehicleBlock> blocks;
  // False after anything that changes the vehicles' Jacobians other than their motion: an event
  // that is not a node crossing, a repartition, a recovery.
  bool jacobians_valid = false;
  Eigen::PartialPivLU<Eigen::MatrixXd> schur;  // of I − G P (2W × 2W)
  std::vector<BeamDynamics::Shape> shapes;
  std::vector<bool> on_beam;
  Eigen::VectorXd s0, rhs, phi, surface, yz, dv;
};

namespace vehicle_detail {

constexpr double relative_perturbation = 1e-7;

inline double saturate(double x) { return std::clamp(x, -1.0, 1.0); }

/// Rigid wheels in the static start: a stiff linear spring finds the loads (the overlap it
/// leaves, 1e-8 m of a wheel's share of the load, is what the constraint then closes).
constexpr double rigid_static_overlap_m = 1e-8;
/// Baumgarte rate of the rigid contact constraint (1/s): e'' + 2 a e' + a² e = 0 pulls the drift
/// of y − R − w back (critically damped, time constant 10 ms).
constexpr double rigid_drift_rate = 100.0;

/// The normal force of a wheel from its overlap and overlap rate: the elastic law plus contact
/// damping, never tensile. Rigid wheels in motion get theirs from the coupled solve; in the
/// static start they are springs of `rigid_static_N_per_m` (see rigid_static_overlap_m).
inline double normal_force(const WheelSpec& w, double delta, double rate, double rigid_static_N_per_m = 0.0) {
  if (!(delta > 0.0)) return 0.0;
  const double f = is_rigid(w.law) ? rigid_static_N_per_m * delta : elastic_force_N(w.law, delta);
  return std::max(0.0, f + w.damping_N_s_per_m * rate);
}

/// The overlap under a wheel load N, to start the static solution from a touching wheel.
inline double overlap_for(const WheelSpec& w, double load_N) {
  return is_rigid(w.law) ? rigid_static_overlap_m : overlap_under_m(w.law, load_N);
}

inline void check_spec(const VehicleSimulationSpec& spec) {
  if (spec.vehicles.empty()) throw std::invalid_argument("vehicle run: no vehicles");
  for (std::size_t k = 0; k < spec.vehicles.size(); ++k) {
    const VehicleSpec& v = spec.vehicles[k];
    const std::string where = fmt::format("vehicle {} ('{}')", k, v.name);
    if (v.wheels.empty()) throw std::invalid_argument(where + ": has no wheels");
    if (!std::isfinite(v.speed_m_per_s)) throw std::invalid_argument(where + ": speed must be finite");
    const auto nb = static_cast<mbd::BodyIndex>(v.model.bodies.size());
    std::vector<mbd::BodyIndex> used;
    for (const WheelSpec& w : v.wheels) {
      const std::string wh = fmt::format("{}: wheel '{}'", where, w.name);
      if (w.body < 0 || w.body >= nb) throw std::invalid_argument(fmt::format("{}: body {} is not a body", wh, w.body));
      if (std::find(used.begin(), used.end(), w.body) != used.end()) {
        throw std::invalid_argument(wh + ": another wheel is already on this body");
      }
      used.push_back(w.body);
      if (!(w.radius_m > 0.0)) throw std::invalid_argument(fmt::format("{}: radius {} m must be > 0", wh, w.radius_m));
      if (is_rigid(w.law)) {
        if (w.traction != WheelTraction::FreeRolling) {
          throw std::invalid_argument(wh + ": rigid contact is for free-rolling wheels (braking or a drive torque "
                                           "needs \"hertz\" or \"linear\" contact)");
        }
        if (w.damping_N_s_per_m != 0.0) throw std::invalid_argument(wh + ": rigid contact has no contact damping");
      }
      if (kind_of(w.law) == ContactLaw::Hertz && !(law_constant(w.law) > 0.0)) {
        throw std::invalid_argument(wh + ": the Hertz constant must be > 0");
      }
      if (kind_of(w.law) == ContactLaw::Linear && !(law_constant(w.law) > 0.0)) {
        throw std::invalid_argument(wh + ": the linear contact stiffness must be > 0");
      }
      if (!(w.damping_N_s_per_m >= 0.0)) throw std::invalid_argument(wh + ": the contact damping must be >= 0");
      if (w.traction != WheelTraction::FreeRolling) {
        if (!(w.friction_coefficient >= 0.0)) throw std::invalid_argument(wh + ": the friction coefficient must be >= 0");
        if (!(w.slip_velocity_m_per_s > 0.0)) throw std::invalid_argument(wh + ": the slip velocity v_eps must be > 0");
        if (w.mount < 0 || w.mount >= nb || w.mount == w.body) {
          throw std::invalid_argument(fmt::format("{}: mount {} must be another body of the vehicle", wh, w.mount));
        }
      }
    }
  }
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

// What presses a vehicle on the road: its weight and its constant applied forces (N).
inline double vehicle_load(const mbd::Model& model) {
  double w = 0.0;
  for (const mbd::Body& b : model.bodies) w += b.mass_kg * model.gravity_m_per_s2.norm();
  for (const mbd::AppliedForce& f : model.forces.applied_forces) w += f.force_N.norm();
  return w;
}

inline double total_weight(const VehicleSimulationSpec& spec) {
  double w = 0.0;
  for (const VehicleSpec& v : spec.vehicles) w += vehicle_load(v.model);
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
    const double share = vehicle_load(v.model) / static_cast<double>(std::max<std::size_t>(v.wheels.size(), 1));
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
