#include "vbi/simulate/moving_mass_vehicle.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "vbi/mbd/driving_profile.hpp"
#include "vbi/simulate/road.hpp"
#include "vbi/simulate/vehicle_bridge_system.hpp"
#include "vbi/vehicle/builders.hpp"

namespace vbi {
namespace {

// x(t) of the path: f'' = a from t = 0, and 0 after a braking stop.
mbd::DrivingProfile path_profile(const MovingPath& path) {
  mbd::DrivingProfile p = mbd::DrivingProfile::constant_rate(path.start_m, path.speed_m_per_s);
  if (path.acceleration_m_per_s2 != 0.0) p.segments.push_back({0.0, path.acceleration_m_per_s2});
  if (std::isfinite(path.stop_time_s())) p.segments.push_back({path.stop_time_s(), 0.0});
  return p;
}

}  // namespace

VehicleSimulationSpec moving_mass_vehicle(const SimulationSpec& spec) {
  const MovingLoadSpec& load = spec.load;
  if (load.kind == MovingSystemKind::Forces) throw std::invalid_argument("moving_mass_vehicle: the load is moving forces");
  if (!spec.beam) throw std::invalid_argument("moving_mass_vehicle: no beam (SimulationSpec::beam is null)");
  if (!(load.mass_kg > 0.0)) throw std::invalid_argument("moving mass: mass must be > 0");
  // At rest on the undeformed road at x₀ (its profile included), a Hertz wheel pressed by δ₀.
  VehicleBasics basics;
  basics.name = "mass";
  basics.start_m = load.path.start_m;
  basics.speed_m_per_s = load.path.speed_m_per_s;
  basics.gravity_m_per_s2 = load.gravity_m_per_s2;
  basics.static_start = false;
  basics.wheel = WheelSpec{};
  basics.wheel.radius_m = moving_mass_wheel_radius_m;
  if (load.kind == MovingSystemKind::MassHertz) {
    basics.wheel.law = HertzContact{load.hertz_N_per_m1_5};
  } else {
    basics.wheel.law = RigidContact{};
  }
  const Road road(nullptr, spec.beam->length_m(), spec.road_profile);
  const VehicleSpec v = build_moving_mass(basics, MovingMassParameters{load.mass_kg, path_profile(load.path)},
                                          road.profile(load.path.start_m).height_m);
  const double R = moving_mass_wheel_radius_m;

  VehicleSimulationSpec out;
  out.beam = spec.beam;  // shared
  out.reduction = spec.reduction;
  out.vehicles = {v};
  out.integrator = spec.integrator;
  out.t_end_s = spec.t_end_s;
  out.output_interval_s = spec.output_interval_s;
  out.restart_at_nodes = spec.restart_at_nodes;
  out.road_profile = spec.road_profile;
  out.moving_mass = true;
  for (const Probe& p : spec.probes) {
    VehicleProbe q;
    q.beam = p;
    if (p.quantity == ProbeQuantity::ContactForce) {
      q.kind = VehicleProbeKind::Wheel;
      q.wheel_quantity = WheelQuantity::ContactForce;
    } else if (p.quantity == ProbeQuantity::MassDisplacement) {
      q.kind = VehicleProbeKind::Body;
      q.body = MechanismProbe{p.name, MechanismQuantity::Y, 0, mbd::Vec2(0.0, -R), 0};
    }
    out.probes.push_back(q);
  }
  return out;
}

RunSummary run_moving_mass(const SimulationSpec& spec, HistorySink* history, const std::atomic<bool>* stop,
                           const RunProgress& progress) {
  const auto wall_start = std::chrono::steady_clock::now();
  const VehicleSimulationSpec vehicle = moving_mass_vehicle(spec);
  VehicleBridgeSystem system(vehicle);
  RunControl control{spec.t_end_s, spec.output_interval_s, spec.integrator, moving_load_static_extremes(spec)};
  const MovingPath& path = spec.load.path;
  const double fastest = std::max(path.speed_m_per_s, path.velocity_m_per_s(spec.t_end_s));
  control.integrator.max_step =
      tighter_step_limit(control.integrator.max_step, profile_step_limit_s(spec.road_profile.get(), fastest));
  RunSummary summary = run_coupled(system, control, history, stop, progress);
  // Named as the mass: its probes' quantities, and events without a wheel.
  for (std::size_t i = 0; i < summary.probes.size() && i < spec.probes.size(); ++i) {
    summary.probes[i].quantity = to_string(spec.probes[i].quantity);
  }
  for (ContactEvent& e : summary.events) e.wheel.clear();
  summary.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return summary;
}

}  // namespace vbi
