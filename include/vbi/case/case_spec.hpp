#pragma once
// A case file, parsed once and validated: plain structs in SI. No TOML type escapes the
// case loader. Every key, its unit, default and range: docs/case-format.md.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vbi/beam/beam_description.hpp"
#include "vbi/beam/modes.hpp"
#include "vbi/beam/static_response.hpp"
#include "vbi/case/rail_check_spec.hpp"
#include "vbi/case_info.hpp"
#include "vbi/enum_names.hpp"
#include "vbi/mbd/mechanism_spec.hpp"
#include "vbi/profile/profile_spec.hpp"
#include "vbi/integrate/integrator.hpp"
#include "vbi/loads/moving_load.hpp"
#include "vbi/simulate/simulation_spec.hpp"
#include "vbi/simulate/vehicle_spec.hpp"

namespace vbi {

/// output.format: the file the history of vbi run goes to (history.csv or history.h5).
enum class HistoryFormat { Csv, Hdf5 };
inline constexpr EnumNames<HistoryFormat, 2> history_format_names{{{HistoryFormat::Csv, "csv"},
                                                                   {HistoryFormat::Hdf5, "hdf5"}}};

/// [output]: when the run ends, how often the history is sampled and in which format.
struct OutputSpec {
  std::optional<double> t_end_s;       ///< default: crossing end + after_exit
  std::optional<double> after_exit_s;  ///< default: as long as the crossing
  std::optional<double> interval_s;    ///< default: t_end / samples
  int samples = 400;
  long long max_rows = 10'000'000;  ///< history rows a run may write (a plan check, output.max_rows)
  HistoryFormat format = HistoryFormat::Csv;
  /// error_estimate: the run again on refined meshes and at rtol / 10, every probe's values with
  /// an error bar (vbi/case/error_estimate_runs.hpp; vbi run --error-estimate does the same).
  bool error_estimate = false;
  /// error_estimate_meshes: 2 (N, 2N) or 3 (N, 2N, 4N); 0 = the default (3 for the exact method,
  /// 2 for step-integrated runs, whose 4N run costs 4-5 runs).
  int error_estimate_meshes = 0;
  /// error_tolerance (relative): a physics warning when an estimate exceeds it.
  std::optional<double> error_tolerance;
};

struct CaseSpec {
  CaseInfo info;
  BeamDescription beam;                        ///< [beam]; empty (no spans) in a [mechanism] case
  std::optional<StaticLoadCase> static_loads;  ///< [static]
  ModeOptions modes;                           ///< [modes]
  std::optional<MovingLoadSpec> load;          ///< [load]: moving forces or a moving mass
  IntegratorOptions integrator;                ///< [integrator]
  /// [integrator] linear was written. When it was not, an implicit method (BDF, alpha) on a rigid
  /// wheel or a mass in continuous contact, which the structured Newton solve does not model,
  /// takes "dense" instead of being refused.
  bool integrator_linear_given = false;
  /// [integrator] rho_infinity was written for a method other than "alpha": the case tunes α
  /// and is run with another method (--set integrator.method=adams): ignored, with a warning
  /// (physics_check.hpp), so that such a case still runs with the paper's method.
  bool rho_infinity_ignored = false;
  bool restart_at_nodes = true;
  BeamReduction reduction;                     ///< [beam.reduction]
  OutputSpec output;                           ///< [output]
  std::vector<Probe> probes;                   ///< [[probes]] of a beam case (not a vehicle case)
  /// [[vehicles]] on the beam ([bridge], their [[probes]]); exclusive with [load].
  std::optional<VehicleCase> vehicles;
  /// [mechanism]: a multibody system on rigid ground (no beam, no [load]); its [[probes]] are
  /// in mechanism->probes and [output] t_end is required.
  std::optional<MultibodyCase> mechanism;
  /// [rail]: the EN 1991-2 dynamic check (vbi rail); the trains replace [load].
  std::optional<RailCheckSpec> rail;
  /// [profile]: the road or track profile every wheel and a moving mass ride over. Its extent,
  /// when not given, is set by make_simulation / make_vehicle_simulation from the run.
  std::optional<profile::ProfileSpec> profile;
};

/// The transient run a case describes (needs [load]); throws CaseError if it has none. The run
/// shares `beam` (built from spec.beam; not copied); a null beam throws CaseError.
[[nodiscard]] SimulationSpec make_simulation(const CaseSpec& spec, const std::shared_ptr<const BeamModel>& beam);
/// The vehicle–bridge run a case describes (needs [[vehicles]]); throws CaseError if it has none.
/// The run shares `beam`, as make_simulation's does.
[[nodiscard]] VehicleSimulationSpec make_vehicle_simulation(const CaseSpec& spec,
                                                            const std::shared_ptr<const BeamModel>& beam);

}  // namespace vbi
