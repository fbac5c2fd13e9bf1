#pragma once
// The transient run: integrate, stream the history, locate extremes, report events.

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "vbi/enum_names.hpp"
#include "vbi/integrate/integrator.hpp"
#include "vbi/simulate/coupled_system.hpp"
#include "vbi/simulate/error_estimate.hpp"
#include "vbi/simulate/simulation_spec.hpp"

namespace vbi {

/// Receives the history as it is computed (one row per output time).
class HistorySink {
 public:
  HistorySink() = default;
  HistorySink(const HistorySink&) = delete;
  HistorySink& operator=(const HistorySink&) = delete;
  virtual ~HistorySink() = default;
  virtual void begin(const std::vector<std::string>& columns) = 0;
  virtual void row(const std::vector<double>& values) = 0;
  /// True when the sink also takes a Snapshot with each row (animation output).
  [[nodiscard]] virtual bool wants_snapshots() const { return false; }
  virtual void snapshot(const Snapshot& /*s*/) {}
};

struct Extreme {
  double value = 0.0;
  double t_s = 0.0;
};

struct ProbeSummary {
  Probe probe;           ///< name (and for beam quantities: quantity and x)
  std::string quantity;  ///< as written in the case: "deflection", "y", "contact_force", ...
  std::string unit;      ///< "m", "m_per_s", "N", ...
  Extreme max, min;
  /// Static reference: the static value at the probe with the largest magnitude over all
  /// positions of the moving system (deflection probes only).
  std::optional<double> static_extreme;
  std::optional<Extreme> impact_factor;        ///< max of value / static_extreme while on the beam
  std::optional<Extreme> impact_factor_total;  ///< the same over the whole run
  std::optional<double> cutoff_Hz;  ///< modes above it were left out (Probe::cutoff_Hz)
  int modes_counted = 0;            ///< with a cut-off: the modes that were counted
};

enum class ContactEventKind {
  LiftOff,     ///< continuous contact turned tensile (the model's validity ends)
  Separation,  ///< a compliant contact opened
  Recontact,   ///< and closed again
  Stop,        ///< a sliding wheel came to rest
};
/// The names in summary.json and on the terminal.
inline constexpr EnumNames<ContactEventKind, 4> contact_event_kind_names{{{ContactEventKind::LiftOff, "lift_off"},
                                                                          {ContactEventKind::Separation, "separation"},
                                                                          {ContactEventKind::Recontact, "recontact"},
                                                                          {ContactEventKind::Stop, "stop"}}};
[[nodiscard]] const char* to_string(ContactEventKind kind);

struct ContactEvent {
  ContactEventKind kind = ContactEventKind::LiftOff;
  double t_s = 0.0;
  double x_m = 0.0;
  std::string wheel;  ///< "vehicle.wheel" for vehicles, empty for a moving mass
};

enum class RunStatus { Ok, Failed, Interrupted };
/// summary.json's "status".
inline constexpr EnumNames<RunStatus, 3> run_status_names{
    {{RunStatus::Ok, "ok"}, {RunStatus::Failed, "failed"}, {RunStatus::Interrupted, "interrupted"}}};

struct RunSummary {
  RunStatus status = RunStatus::Ok;
  std::string message;  ///< why it failed, with t, h and a hint
  std::vector<ProbeSummary> probes;
  std::vector<ContactEvent> events;
  /// Continuous contact: results after this time violate the model's assumption (the
  /// contact force would be tensile); extremes and impact factors stop here.
  std::optional<double> valid_until_s;
  std::optional<double> min_contact_force_N;
  /// Vehicles: the first time a sliding (locked) wheel came to rest (|slip| = v_ε).
  std::optional<double> stop_time_s;
  /// Vehicles: re-partitions of the multibody coordinates (each restarts the integrator).
  long repartitions = 0;
  double crossing_start_s = 0.0;
  double crossing_end_s = 0.0;
  double t_reached_s = 0.0;
  int beam_coordinates = 0;
  std::vector<double> modal_frequencies_Hz;
  IntegratorStats stats;
  /// Solved in closed form (integrator.method = "exact"): stats.steps counts the segments
  /// between events, nothing was integrated step by step.
  bool closed_form = false;
  /// The states whose local error limited the steps most: each one's share of Σ over accepted
  /// steps of (|e_i| w_i)², largest first (at most 5; names from CoupledSystem::state_name at
  /// the end of the run).
  struct ErrorDriver {
    std::string state;
    double share = 0.0;
  };
  std::vector<ErrorDriver> error_drivers;
  double wall_time_s = 0.0;
  /// Physics warnings ("key: message"), filled by the caller's sanity pass (vbi/case/physics_check.hpp).
  std::vector<std::string> warnings;
  /// The error bar of the probes' values, when asked for (vbi/case/error_estimate_runs.hpp).
  std::optional<ErrorEstimate> error_estimate;
};

/// What run_coupled needs besides the system.
struct RunControl {
  double t_end_s = 0.0;
  double output_interval_s = 0.0;
  IntegratorOptions integrator;
  /// Per probe: the static reference of impact factors and the DAF column (deflection probes).
  std::vector<std::optional<double>> static_extremes;
};

/// Progress of a run for a caller that shows it (the library never prints): `callback(t_s,
/// t_end_s)` with the simulated time reached, at most once per `interval_s` of wall time, from
/// the thread that runs the integration. The callback must not throw.
struct RunProgress {
  std::function<void(double t_s, double t_end_s)> callback;
  double interval_s = 0.1;
};

/// The run loop shared by every coupled system (coupled_system.hpp). Integration failures end
/// the run with status Failed (the history so far is kept); `stop` (e.g. set by a signal
/// handler) ends it with Interrupted. Bad controls throw std::invalid_argument.
[[nodiscard]] RunSummary run_coupled(CoupledSystem& system, const RunControl& control, HistorySink* history,
                                     const std::atomic<bool>* stop = nullptr, const RunProgress& progress = {});

/// A moving load (MovingLoadSystem, or the exact modal solution) or a moving mass (a one-wheel
/// vehicle: moving_mass_vehicle.hpp) run to spec.t_end_s.
[[nodiscard]] RunSummary run_simulation(const SimulationSpec& spec, HistorySink* history,
                                        const std::atomic<bool>* stop = nullptr, const RunProgress& progress = {});

/// The static extreme used by impact factors: max |w_static(x_probe)| over all positions of
/// the moving system's forces (mass weights for masses), found from one influence line
/// (Maxwell: w at x_p due to a unit load at s is w at s due to a unit load at x_p).
[[nodiscard]] double static_extreme_deflection(const BeamModel& beam, const MovingLoadSpec& load, double x_probe);
/// Per probe of `spec`: the static extreme of a deflection probe (none where it is 0 or for
/// other quantities), the impact factors' reference of a moving-load or moving-mass run.
[[nodiscard]] std::vector<std::optional<double>> moving_load_static_extremes(const SimulationSpec& spec);
/// The same for a group of downward forces at fixed offsets from a moving reference point.
[[nodiscard]] double static_extreme_deflection(const BeamModel& beam, const std::vector<MovingForce>& forces,
                                               double x_probe);

[[nodiscard]] const char* to_string(RunStatus s);

}  // namespace vbi
