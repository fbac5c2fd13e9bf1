#pragma once
// E(t) − E(0) − ∫ P dt of a vehicle run, step by step: the energy test of the vehicle
// (vehicle_energy_test.cpp) and of the generalised-α method (alpha_method_test.cpp).

#include <algorithm>
#include <cmath>
#include <string>

#include "vbi/simulate/coupled_run.hpp"
#include "vbi/simulate/vehicle_bridge_system.hpp"

namespace vbi::testing {

struct EnergyBalance {
  double largest_error_J = 0.0;
  double largest_work_J = 0.0;
  long steps = 0;
  RunStatus status = RunStatus::Ok;
  std::string message;
};

// Integrates the system step by step with the run loop (CoupledRun: its events, restarts and
// re-partitions included) and tracks E(t) − E(0) − ∫ P dt by the trapezoid rule over the
// integrator's own steps; P is the guidance power of the first vehicle's wheels on the deck.
inline EnergyBalance energy_balance(const VehicleSimulationSpec& spec) {
  VehicleBridgeSystem system(spec);
  const RunControl control{spec.t_end_s, spec.output_interval_s, spec.integrator, {}};
  CoupledRun run(system, control);
  auto power = [&](double t, const Vector& state) {
    double p = 0.0;
    for (const WheelContact& c : system.wheels(0, t, state)) {
      if (c.on_beam) p += c.normal_N * c.vx * c.slope;
    }
    return p;
  };
  const Vector y0 = run.state();
  const double e0 = system.mechanical_energy(0.0, y0);
  double t_prev = 0.0, p_prev = power(0.0, y0), work = 0.0;
  EnergyBalance b;
  while (run.step()) {
    const double t = run.time();
    const Vector& state = run.state();
    const double p = power(t, state);
    work += 0.5 * (p + p_prev) * (t - t_prev);
    b.largest_error_J = std::max(b.largest_error_J, std::abs(system.mechanical_energy(t, state) - e0 - work));
    b.largest_work_J = std::max(b.largest_work_J, std::abs(work));
    t_prev = t;
    p_prev = p;
  }
  const RunSummary summary = run.finish();
  b.status = summary.status;
  b.message = summary.message;
  b.steps = summary.stats.steps;
  return b;
}

}  // namespace vbi::testing
