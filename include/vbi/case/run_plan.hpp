#pragma once
// Plan before running: refuse a run whose cost no real study reaches, naming the key and the
// estimate, before any work (a 1e-12 s output interval, a speed that implies a year-long run).

#include <cstddef>

#include "vbi/beam/beam_model.hpp"
#include "vbi/case/case_spec.hpp"

namespace vbi {

/// Called by make_simulation and make_vehicle_simulation, and by vbi run for a [mechanism].
/// Throws CaseError when t_end or the history it implies is beyond the limits (case-format.md,
/// "Limits"). `columns` is the number of history columns (t_s and the probes' columns).
void check_run_plan(const CaseSpec& spec, double t_end_s, double interval_s, std::size_t probes, std::size_t columns);

/// Throws CaseError (key beam.supports) when the beam can move as a rigid body: vertically or
/// by rotation for any run, along x too when vehicles (friction, the static start) load it so.
void check_beam_is_held(const CaseSpec& spec, const BeamModel& beam, bool vehicles);

/// Throws CaseError (key beam.elements_per_span) when integrator.method = "exact" without a
/// [beam.reduction] would solve a dense eigenproblem beyond 4 GB: it keeps every vertical mode
/// of the FE beam, ~32 n² bytes for n vertical DOFs (matrices, eigenvectors).
void check_modal_plan(const CaseSpec& spec, const BeamModel& beam);

/// Throws CaseError (key load.axles, load.forces or beam.elements_per_span) when moving forces
/// crossing the nodes make more than 5e7 load events (the exact method's segments, every
/// method's event times: 0.4 GB): a train of 10^6 axles on 100 elements would be 10^8.
void check_load_event_plan(const CaseSpec& spec, const BeamModel& beam);

}  // namespace vbi
