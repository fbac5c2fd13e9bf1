#include "vbi/simulate/run.hpp"

#include <chrono>
#include <stdexcept>

#include "vbi/simulate/coupled_run.hpp"
#include "vbi/simulate/exact_moving_load.hpp"
#include "vbi/simulate/moving_mass_vehicle.hpp"
#include "vbi/simulate/moving_load_system.hpp"

namespace vbi {

const char* to_string(ContactEventKind kind) { return name_of(contact_event_kind_names, kind).data(); }

const char* to_string(RunStatus s) { return name_of(run_status_names, s).data(); }

RunSummary run_coupled(CoupledSystem& system, const RunControl& control, HistorySink* history,
                       const std::atomic<bool>* stop, const RunProgress& progress) {
  CoupledRun run(system, control, history, stop, progress);
  while (run.step()) {
  }
  return run.finish();
}

std::vector<std::optional<double>> moving_load_static_extremes(const SimulationSpec& spec) {
  std::vector<std::optional<double>> out;
  for (const Probe& p : spec.probes) {
    std::optional<double> s;
    if (p.quantity == ProbeQuantity::Deflection) {
      s = static_extreme_deflection(*spec.beam, spec.load, p.x_m);  // masses: their weight m g
      if (*s == 0.0) s.reset();
    }
    out.push_back(s);
  }
  return out;
}

RunSummary run_simulation(const SimulationSpec& spec, HistorySink* history, const std::atomic<bool>* stop,
                          const RunProgress& progress) {
  if (!spec.beam) throw std::invalid_argument("run: no beam (SimulationSpec::beam is null)");
  if (!(spec.t_end_s > 0.0)) throw std::invalid_argument("run: t_end must be > 0");
  if (!(spec.output_interval_s > 0.0)) throw std::invalid_argument("run: the output interval must be > 0");
  if (spec.integrator.method == IntegrationMethod::Exact) return run_exact(spec, history, stop, progress);
  if (spec.load.kind != MovingSystemKind::Forces) return run_moving_mass(spec, history, stop, progress);
  const auto wall_start = std::chrono::steady_clock::now();
  MovingLoadSystem system(spec);
  const RunControl control{spec.t_end_s, spec.output_interval_s, spec.integrator, moving_load_static_extremes(spec)};
  RunSummary summary = run_coupled(system, control, history, stop, progress);
  summary.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return summary;
}

}  // namespace vbi
