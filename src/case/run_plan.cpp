#include "vbi/case/run_plan.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "vbi/beam/rigid_modes.hpp"
#include "vbi/case/case_error.hpp"

namespace vbi {

void check_run_plan(const CaseSpec& spec, double t_end_s, double interval_s, std::size_t probes, std::size_t columns) {
  const SourceLocation file{spec.info.source_file, 0, 0};
  // A month of simulated time: a crossing at walking pace over a 10 km viaduct takes hours.
  constexpr double max_t_end_s = 30.0 * 24.0 * 3600.0;
  if (!(t_end_s <= max_t_end_s)) {
    const char* key = spec.output.t_end_s ? "output.t_end" : "load.speed";
    throw CaseError(file, key,
                    fmt::format(": the run would last {:.3g} s of simulated time (more than 30 days); {}", t_end_s,
                                spec.output.t_end_s ? "give a shorter output.t_end"
                                                    : "the speed is too low to cross the beam; raise it or give output.t_end"));
  }
  // 1000 probes: far past any study's output, and each one is evaluated at every step.
  if (probes > 1000) throw CaseError(file, "probes", fmt::format(": {} probes; a run takes at most 1000", probes));
  // A nanosecond: shorter than any structural dynamics (a lab beam's highest FE mode is ~1e-6 s),
  // and where a time underflows a speed of 1e300 m/s would otherwise surface as an integrator error.
  constexpr double min_t_end_s = 1e-9;
  if (!(t_end_s >= min_t_end_s)) {
    const char* key = spec.output.t_end_s ? "output.t_end" : "load.speed";
    throw CaseError(file, key,
                    fmt::format(": the run would last {:.3g} s of simulated time (less than 1 ns); {}", t_end_s,
                                spec.output.t_end_s ? "give a longer output.t_end"
                                                    : "the speed is beyond any vehicle; lower it or give output.t_end"));
  }
  const double rows = std::floor(t_end_s / interval_s) + 1.0;
  const double bytes = rows * static_cast<double>(columns) * 17.0;  // ~17 characters a value
  if (rows > static_cast<double>(spec.output.max_rows)) {
    throw CaseError(file, spec.output.interval_s ? "output.interval" : "output.samples",
                    fmt::format(": the history would have {:.3g} rows (~{:.3g} GB); raise output.interval or lower "
                                "output.samples (or raise output.max_rows, now {})",
                                rows, bytes / 1e9, spec.output.max_rows));
  }
}

void check_beam_is_held(const CaseSpec& spec, const BeamModel& beam, bool vehicles) {
  std::string what;
  for (const RigidBodyMode& m : unrestrained_rigid_modes(beam)) {
    // Vertical forces do not load the axial DOFs: a beam free to slide still carries them.
    if (m.kind == RigidBodyMode::Kind::Longitudinal && !vehicles) continue;
    what += (what.empty() ? "" : " and ") + m.describe();
  }
  if (what.empty()) return;
  throw CaseError(SourceLocation{spec.info.source_file, 0, 0}, "beam.supports",
                  fmt::format(": the beam {} with nothing to resist it (no support, spring or foundation); {} needs "
                              "a beam that is held (e.g. supports = [\"pinned\", \"roller\"])",
                              what, vehicles ? "a vehicle's static start" : "the static reference of the impact factor"));
}

void check_modal_plan(const CaseSpec& spec, const BeamModel& beam) {
  if (spec.integrator.method != IntegrationMethod::Exact || spec.reduction.enabled) return;
  const double n = 2.0 * beam.active_dof_count() / 3.0;  // the w and θ DOFs
  const double bytes = 32.0 * n * n;
  constexpr double most_bytes = 4e9;
  if (bytes > most_bytes) {
    throw CaseError(SourceLocation{spec.info.source_file, 0, 0}, "beam.elements_per_span",
                    fmt::format(": integrator.method = \"exact\" keeps every vertical mode of the FE beam, a dense "
                                "eigenproblem of {:.0f} DOFs (~{:.3g} GB, more than {:g}); give [beam.reduction] (modes or "
                                "cutoff: the static correction keeps the deflection exact) or fewer elements",
                                n, bytes / 1e9, most_bytes / 1e9));
  }
}

void check_load_event_plan(const CaseSpec& spec, const BeamModel& beam) {
  if (!spec.load || spec.load->kind != MovingSystemKind::Forces) return;
  const double events = static_cast<double>(spec.load->forces.size()) * static_cast<double>(beam.node_count());
  constexpr double most_events = 5e7;
  if (events <= most_events) return;
  const bool from_file = std::any_of(spec.info.inputs.begin(), spec.info.inputs.end(),
                                     [](const CaseInput& in) { return in.key == "load.axles"; });
  throw CaseError(SourceLocation{spec.info.source_file, 0, 0}, from_file ? "load.axles" : "load",
                  fmt::format(": {} forces crossing {} nodes are {:.3g} load events (the exact method's segments; "
                              "limit {:.0e}, ~{:.2g} GB of event times): a shorter train, or fewer elements "
                              "(beam.elements_per_span)",
                              spec.load->forces.size(), beam.node_count(), events, most_events, 8.0 * events / 1e9));
}

}  // namespace vbi
