#include "vbi/simulate/run.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "vbi/simulate/coupled_run.hpp"
#include "vbi/simulate/exact_moving_load.hpp"
#include "vbi/simulate/moving_load_system.hpp"
#include "vbi/simulate/road.hpp"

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

RunSummary run_simulation(const SimulationSpec& spec, HistorySink* history, const std::atomic<bool>* stop,
                          const RunProgress& progress) {
  if (!(spec.t_end_s > 0.0)) throw std::invalid_argument("run: t_end must be > 0");
  if (!(spec.output_interval_s > 0.0)) throw std::invalid_argument("run: the output interval must be > 0");
  if (spec.integrator.method == IntegrationMethod::Exact) return run_exact(spec, history, stop, progress);
  const auto wall_start = std::chrono::steady_clock::now();
  MovingLoadSystem system(spec);
  RunControl control{spec.t_end_s, spec.output_interval_s, spec.integrator, {}};
  if (spec.load.kind != MovingSystemKind::Forces) {  // a mass rides the road's profile
    const MovingPath& path = spec.load.path;
    const double fastest = std::max(path.speed_m_per_s, path.velocity_m_per_s(spec.t_end_s));
    control.integrator.max_step =
        tighter_step_limit(control.integrator.max_step, profile_step_limit_s(spec.road_profile.get(), fastest));
  }
  for (const Probe& p : spec.probes) {
    std::optional<double> s;
    if (p.quantity == ProbeQuantity::Deflection) {
      s = static_extreme_deflection(spec.beam, spec.load, p.x_m);
      if (*s == 0.0) s.reset();
    }
    control.static_extremes.push_back(s);
  }
  RunSummary summary = run_coupled(system, control, history, stop, progress);
  summary.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return summary;
}

}  // namespace vbi
