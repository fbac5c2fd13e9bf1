#pragma once
// The moving mass of paper section 2 as a one-wheel vehicle, run through the same wheel code,
// road and coupled solve as every vehicle (vehicle_bridge_system.hpp):
//
//   one body of mass m, its x driven along the load's path (x(t) = x₀ + v t + a t²/2, at rest
//   after a braking stop) and its angle held at 0, so its one degree of freedom is its height;
//   one wheel on it: rigid contact for contact = "continuous" (the wheel centre stays R above
//   the road: the normal force is the multiplier of the coupled accelerations), Hertz contact
//   K_H δ^{3/2} for contact = "hertz".
//
// No static start: as the paper's moving mass, it starts on the undeformed beam (or on the
// approach), the Hertz wheel pressed by its static overlap δ₀ = (m g / K_H)^{2/3}.

#include <atomic>

#include "vbi/simulate/run.hpp"
#include "vbi/simulate/simulation_spec.hpp"
#include "vbi/simulate/vehicle_spec.hpp"

namespace vbi {

/// The radius of the mass's wheel. It only places the wheel centre above the contact point
/// (the Hertz constant is given, not derived from it); small, so that the height it adds does not
/// weigh in the integrator's relative error test.
inline constexpr double moving_mass_wheel_radius_m = 1e-3;

/// The one-wheel vehicle of a moving-mass spec (load.kind MassContinuous or MassHertz). Probes
/// map to the vehicle's: contact_force to the wheel's, mass_displacement to the height of the
/// wheel's lowest point; beam probes stay. Throws std::invalid_argument for moving forces.
[[nodiscard]] VehicleSimulationSpec moving_mass_vehicle(const SimulationSpec& spec);

/// A moving-mass run: the one-wheel vehicle run to spec.t_end_s, reported as the mass
/// (impact factors against the weight m g as a moving load, probes and events named as before).
[[nodiscard]] RunSummary run_moving_mass(const SimulationSpec& spec, HistorySink* history,
                                         const std::atomic<bool>* stop = nullptr, const RunProgress& progress = {});

}  // namespace vbi
