#pragma once
// Private to the case room: the vehicle tables of a beam case → VehicleCase (docs/case-format.md,
// "Vehicles on the beam"):
//
//   [bridge]                 rigid = false
//   [[vehicles]]             name, start, speed, gravity, static_start
//   [[vehicles.bodies]]      as [[mechanism.bodies]], x measured from `start`
//   [[vehicles.joints]]      as [[mechanism.joints]]
//   [[vehicles.forces]]      as [[mechanism.forces]]
//   [[vehicles.wheels]]      body, radius, contact, stiffness or materials, damping, braking, ...
//   [vehicles.solver]        Newton and re-partition settings
//   [[probes]]               beam quantities (with x), body quantities (vehicle, body, point),
//                            wheel quantities (vehicle, wheel)
//
// Bodies, joints and forces go through multibody_reader's functions, so their keys, names and
// messages are the same as a [mechanism]'s.

#include <functional>
#include <vector>

#include "toml_reader.hpp"
#include "vbi/case/case_spec.hpp"

namespace vbi::detail {

/// Reads beam probes ([[probes]] tables with beam quantities) the way a beam case does.
using BeamProbeReader = std::function<std::vector<Probe>(std::vector<TableReader>)>;

/// [bridge], [[vehicles]] and [[probes]] of `top`. With no probes, a deflection probe
/// "midspan" at `default_probe_x_m` (the middle of the first span) is added.
[[nodiscard]] VehicleCase read_vehicle_case(TableReader& top, const SourceLocation& file, double default_probe_x_m,
                                            const BeamProbeReader& beam_probes);

/// [rail] interaction_trains = ["trains/ice3.toml", ...]: each file (relative to the case file's
/// folder) is parsed as TOML and only its [[vehicles]] are read, as a vehicle case reads them: one
/// table of type "train" or "railcar" (its beam, probes, integrator and output are the file's own
/// business, not the check's). Errors name the key and the list item (a missing file, a file
/// with no train or more than one) or the train file's own line (a bad key in its cars).
[[nodiscard]] std::vector<RailInteractionTrain> read_interaction_trains(TableReader& rail);

}  // namespace vbi::detail
