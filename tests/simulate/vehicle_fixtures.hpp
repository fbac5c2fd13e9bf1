#pragma once
// Shared set-up for the vehicle–bridge tests: the paper's 3-span bridge (section 3) and the
// Table 3 half-car, built through the public model types (the same numbers as
// cases/bridge_3span_vehicle.toml; docs/validation.md has the sketch).
//
// Geometry (vehicle frame: x forward from the sprung centre of mass, y up from the road):
//   wheels (unsprung bodies, 350 kg, 10 kg m²): centres at x = +b2 (front), −b1 (rear),
//     y = h3 = R = 0.1 m;
//   sprung body (500 kg, 70 kg m²): centre of mass at (0, h1 = 0.22 m);
//   suspension: vertical spring-dampers from each wheel centre to the sprung body point above
//     it at y = h2 = 0.2 m (length 0.1 m at static equilibrium);
//   links: two rigid horizontal links (distance constraints) at axle height from the sprung
//     body point (0, h3) to each wheel centre: they restrain the wheels' longitudinal motion
//     and leave their spin free.

#include <cmath>
#include <memory>
#include <optional>
#include <utility>

#include "vbi/loads/moving_load.hpp"
#include "vbi/simulate/vehicle_bridge_system.hpp"

namespace vbi::testing {

inline constexpr double g0 = 9.80665;

/// A wheel's contact law from its kind and the constant that kind reads.
inline NormalContactLaw law_of(ContactLaw kind, double hertz_N_per_m1_5, double linear_N_per_m) {
  switch (kind) {
    case ContactLaw::Hertz: return HertzContact{hertz_N_per_m1_5};
    case ContactLaw::Linear: return LinearContact{linear_N_per_m};
    case ContactLaw::Rigid: break;
  }
  return RigidContact{};
}

struct HalfCar {
  double m_v = 500.0, I_v = 70.0, m_w = 350.0, I_w = 10.0;
  double k = 2.0e6, c = 2.0e6;
  double h1 = 0.22, h2 = 0.2, h3 = 0.1, b1 = 0.15, b2 = 0.45;
  double radius = 0.1;
  ContactLaw law = ContactLaw::Hertz;
  double hertz = hertz_constant(206e9, 0.29, 205.6e9, 0.30, 0.1);  // Table 2, R = 0.1 m
  double linear = 0.0;
  WheelTraction front_traction = WheelTraction::FreeRolling;
  double mu = 0.85;
  double start = 0.0;  ///< x of the sprung centre of mass at t = 0
  double speed = 50.0 / 3.6;

  /// Static spring forces (links horizontal, so the sprung weight splits by the lever rule).
  [[nodiscard]] double front_spring_force() const { return m_v * g0 * b1 / (b1 + b2); }
  [[nodiscard]] double rear_spring_force() const { return m_v * g0 * b2 / (b1 + b2); }

  [[nodiscard]] VehicleSpec vehicle(const std::string& name = "car") const {
    VehicleSpec v;
    v.name = name;
    mbd::Model& m = v.model;
    m.bodies = {mbd::Body{"sprung", m_v, I_v}, mbd::Body{"front", m_w, I_w}, mbd::Body{"rear", m_w, I_w}};
    const double length = h2 - h3;  // spring length at the drawn geometry
    const double x[2] = {b2, -b1};
    const double preload[2] = {front_spring_force(), rear_spring_force()};
    for (int w = 0; w < 2; ++w) {
      const mbd::BodyIndex wheel = w + 1;
      const mbd::Vec2 top(x[w], h2 - h1);  // sprung-body point above the wheel
      m.forces.springs.push_back(mbd::SpringDamperActuator{w == 0 ? "front suspension" : "rear suspension", wheel,
                                                           mbd::Vec2::Zero(), 0, top,
                                                           k > 0.0 ? length + preload[w] / k : length, k,
                                                           c, 0.0});
      m.constraints.emplace_back(mbd::DistanceConstraint{w == 0 ? "front link" : "rear link", 0,
                                                         mbd::Vec2(0.0, h3 - h1), wheel, mbd::Vec2::Zero(),
                                                         std::abs(x[w])});
    }
    v.initial = mbd::zero_state(m);
    mbd::set_body(v.initial, 0, mbd::Vec2(start, h1), 0.0);
    mbd::set_body(v.initial, 1, mbd::Vec2(start + b2, h3), 0.0);
    mbd::set_body(v.initial, 2, mbd::Vec2(start - b1, h3), 0.0);
    v.speed_m_per_s = speed;
    for (int w = 0; w < 2; ++w) {
      WheelSpec s;
      s.name = w == 0 ? "front" : "rear";
      s.body = w + 1;
      s.radius_m = radius;
      s.law = law_of(law, hertz, linear);
      s.traction = w == 0 ? front_traction : WheelTraction::FreeRolling;
      s.friction_coefficient = mu;
      s.mount = 0;
      v.wheels.push_back(s);
    }
    return v;
  }
};

/// The 3-span bridge of section 3: three 8 m spans, Table 1 section, pinned ends, inner rollers
/// (undamped, as the paper's, unless `rayleigh` is given).
inline BeamModel three_span_bridge(int elements_per_span = 4, std::optional<RayleighDamping> rayleigh = std::nullopt) {
  BeamDescription d;
  const SectionProperties section{4.03e6, 205.6e9 * 6.4e-3, 50.47};
  d.spans = {{8.0, section}, {8.0, section}, {8.0, section}};
  d.elements_per_span = elements_per_span;
  d.supports = {{SupportKind::Pinned, {}}, {SupportKind::Roller, {}}, {SupportKind::Roller, {}}, {SupportKind::Pinned, {}}};
  d.rayleigh = rayleigh;
  return BeamModel::build(d);
}

inline VehicleSimulationSpec vehicle_run(std::shared_ptr<const BeamModel> beam, std::vector<VehicleSpec> vehicles,
                                         double t_end) {
  VehicleSimulationSpec s;
  s.beam = std::move(beam);
  s.vehicles = std::move(vehicles);
  s.integrator.method = IntegrationMethod::Bdf;
  s.integrator.nonlinear = NonlinearSolverKind::Newton;
  s.integrator.linear = LinearSolverKind::SystemProvided;
  s.integrator.rtol = 1e-8;
  s.integrator.atol = 1e-8;
  s.t_end_s = t_end;
  s.output_interval_s = t_end / 200;
  return s;
}
/// The same on a beam of its own (`beam` moved or copied into a new shared_ptr).
inline VehicleSimulationSpec vehicle_run(BeamModel beam, std::vector<VehicleSpec> vehicles, double t_end) {
  return vehicle_run(std::make_shared<const BeamModel>(std::move(beam)), std::move(vehicles), t_end);
}

inline VehicleProbe beam_probe(const std::string& name, double x, ProbeQuantity q = ProbeQuantity::Deflection) {
  VehicleProbe p;
  p.kind = VehicleProbeKind::Beam;
  p.beam = {name, q, x};
  return p;
}

inline VehicleProbe body_probe(const std::string& name, mbd::BodyIndex body, MechanismQuantity q,
                               std::size_t vehicle = 0) {
  VehicleProbe p;
  p.kind = VehicleProbeKind::Body;
  p.beam.name = name;
  p.vehicle = vehicle;
  p.body.name = name;
  p.body.quantity = q;
  p.body.body = body;
  return p;
}

inline VehicleProbe wheel_probe(const std::string& name, std::size_t wheel, WheelQuantity q, std::size_t vehicle = 0) {
  VehicleProbe p;
  p.kind = VehicleProbeKind::Wheel;
  p.beam.name = name;
  p.vehicle = vehicle;
  p.wheel = wheel;
  p.wheel_quantity = q;
  return p;
}

}  // namespace vbi::testing
