// A vehicle built in code: the sprung-mass benchmark of Yang & Yau (1997) — a 25 m simply
// supported beam crossed at 100 km/h by 5750 kg on a 1595 kN/m spring — as a planar multibody
// model: the sprung body (held level), a light axle sliding vertically under it, and a wheel
// pinned to the axle that rolls on the beam with Hertz contact. Beam and vehicle are
// integrated together (BDF). Prints the extremes; exit code 0 when the static reference the
// impact factor uses equals the closed form (M g L³ / 48 EI) and the wheel never left the beam.
#include <cmath>
#include <cstdio>
#include <memory>

#include "vbi/beam/beam_model.hpp"
#include "vbi/loads/moving_load.hpp"
#include "vbi/simulate/vehicle_bridge_system.hpp"

int main() {
  const double L = 25.0, E = 2.87e9, I = 2.9, m = 2303.0, Mv = 5750.0, kv = 1595e3, g = 9.80665;
  const double R = 0.5, h = 1.0, light = 0.5;  // wheel radius, sprung-mass height, axle and wheel masses

  vbi::BeamDescription beam;
  beam.spans = {{L, {E * I, 1e12, m}}};
  beam.elements_per_span = 8;
  beam.supports = {{vbi::SupportKind::Pinned, {}}, {vbi::SupportKind::Roller, {}}};

  // The vehicle: bodies 0 (mass), 1 (axle), 2 (wheel); Cartesian coordinates (x, y, φ) each.
  vbi::VehicleSpec car;
  car.name = "car";
  namespace mbd = vbi::mbd;
  car.model.bodies = {mbd::Body{"mass", Mv, 100.0}, mbd::Body{"axle", light, 1e-3}, mbd::Body{"wheel", light, 1e-3}};
  car.model.constraints.emplace_back(  // the axle slides along the mass's vertical axis
      mbd::TranslationalJoint{"guide", 1, mbd::Vec2::Zero(), 0, mbd::Vec2(0.0, R - h), mbd::Vec2(0.0, 1.0), 0.0});
  car.model.constraints.emplace_back(mbd::RevoluteJoint{"hub", 2, mbd::Vec2::Zero(), 1, mbd::Vec2::Zero()});
  car.model.constraints.emplace_back(
      mbd::AbsoluteConstraint{"no pitch", 0, mbd::Coordinate::Phi, mbd::DrivingProfile::constant(0.0)});
  // The spring's free length puts the static equilibrium at the drawn geometry.
  car.model.forces.springs.push_back(
      mbd::SpringDamperActuator{"spring", 1, mbd::Vec2::Zero(), 0, mbd::Vec2::Zero(), h - R + Mv * g / kv, kv, 0.0, 0.0});
  car.initial = mbd::zero_state(car.model);
  const double start = -1.0;  // the wheel starts 1 m before the bridge
  mbd::set_body(car.initial, 0, mbd::Vec2(start, h), 0.0);
  mbd::set_body(car.initial, 1, mbd::Vec2(start, R), 0.0);
  mbd::set_body(car.initial, 2, mbd::Vec2(start, R), 0.0);
  car.speed_m_per_s = 100.0 / 3.6;
  vbi::WheelSpec wheel;
  wheel.name = "wheel";
  wheel.body = 2;
  wheel.radius_m = R;
  wheel.law = vbi::HertzContact{vbi::hertz_constant(206e9, 0.29, 205.6e9, 0.30, R)};
  wheel.damping_N_s_per_m = 7e4;  // keeps the 1 kg under the Hertz spring (~6 kHz) from ringing
  car.wheels = {wheel};

  vbi::VehicleSimulationSpec spec;
  spec.beam = std::make_shared<const vbi::BeamModel>(vbi::BeamModel::build(beam));
  spec.vehicles = {car};
  spec.integrator.method = vbi::IntegrationMethod::Bdf;
  spec.integrator.nonlinear = vbi::NonlinearSolverKind::Newton;
  spec.integrator.linear = vbi::LinearSolverKind::SystemProvided;  // vbi's structured Newton solve
  spec.integrator.rtol = spec.integrator.atol = 1e-6;
  spec.t_end_s = (L - start) / car.speed_m_per_s;
  spec.output_interval_s = spec.t_end_s / 200;
  vbi::VehicleProbe mid;
  mid.kind = vbi::VehicleProbeKind::Beam;
  mid.beam = {"midspan", vbi::ProbeQuantity::Deflection, L / 2};
  vbi::VehicleProbe force;
  force.kind = vbi::VehicleProbeKind::Wheel;
  force.beam.name = "wheel_force";
  force.wheel = 0;
  force.wheel_quantity = vbi::WheelQuantity::ContactForce;
  spec.probes = {mid, force};

  const vbi::RunSummary r = vbi::run_vehicle_simulation(spec, nullptr);  // no history kept
  if (r.status != vbi::RunStatus::Ok) {
    std::fprintf(stderr, "run failed: %s\n", r.message.c_str());
    return 1;
  }
  const vbi::ProbeSummary& w = r.probes[0];
  const vbi::ProbeSummary& n = r.probes[1];
  const double static_closed_form = -(Mv + 2 * light) * g * L * L * L / (48 * E * I);
  std::printf("mid-span: min %.6e m at t = %.4f s, impact factor %.4f (static %.6e m, closed form %.6e m)\n",
              w.min.value, w.min.t_s, w.impact_factor->value, *w.static_extreme, static_closed_form);
  std::printf("wheel force: %.1f … %.1f N; %ld steps, %.3f s wall\n", n.min.value, n.max.value, r.stats.steps,
              r.wall_time_s);
  // Hermite elements are nodally exact in statics and mid-span is a node: 1e-9 is rounding.
  const bool static_ok = std::abs(*w.static_extreme / static_closed_form - 1.0) < 1e-9;
  const bool in_contact = r.events.empty() && n.min.value > 0.0;
  return static_ok && in_contact ? 0 : 1;
}
