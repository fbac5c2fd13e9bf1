#pragma once
// The EN 1991-2 §6.4.6 dynamic check of a [rail] case: what it derives from the case (modes,
// the acceleration cut-off, Table 6.6 damping, the speed grid, α · LM71 on influence lines),
// every train at every speed on one modal basis, each train's result and the texts of
// envelope.csv, summary.json and report.md. vbi rail adds its run records and --resume
// through RailRunHooks; vbi.rail calls the same functions. docs/rail.md.

#include <atomic>
#include <cstddef>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vbi/beam/beam_model.hpp"
#include "vbi/case/case_spec.hpp"
#include "vbi/simulate/exact_moving_load.hpp"
#include "vbi/simulate/modal_train.hpp"
#include "vbi/simulate/vehicle_spec.hpp"

namespace vbi {

/// A real train of interaction_trains (RailCheckSpec), ready to run at any speed.
struct RailInteractionSetup {
  std::string name;
  /// Its cars with the leading wheel rail_interaction_lead_in_m before the deck (x < 0); each
  /// run sets their speed.
  std::vector<VehicleSpec> cars;
  std::vector<std::string> car_names;  ///< "car1", "car2", ... (a single railcar: its name)
  std::vector<int> car_body;           ///< the index of each car's "body" in its model
  double length_m = 0.0;               ///< from the leading wheel to the last
  /// The static wheel loads of the same train at rest on level ground, as a train of moving
  /// axle forces (the modal model's statics, or the multibody start's: the same to 1e-9).
  Train axle_loads;
  /// interaction_model = "modal": the cars' linear model on the beam without Δζ (null otherwise).
  std::shared_ptr<const ModalTrainModel> modal;
};

/// How far before the deck (x = 0) the leading wheel of a real train starts, m.
inline constexpr double rail_interaction_lead_in_m = 1.0;

/// What the check derives from the case before any train runs.
struct RailSetup {
  CaseSpec spec;                 ///< with the code's damping, reduction and probes
  std::shared_ptr<const BeamModel> beam;
  std::vector<double> frequencies_Hz;  ///< vertical modes, ascending
  double cutoff_Hz = 0.0;
  int modes_counted = 0;         ///< the modes within the cut-off (mode_within_cutoff)
  double damping_ratio = 0.0;    ///< ζ used (Table 6.6 [+ Δζ]); NaN when [beam.damping] gives it
  double span_for_damping_m = 0.0;
  double determinant_length_m = 0.0;
  std::vector<double> speeds_m_per_s;
  std::vector<double> resonance_speeds_m_per_s;  ///< f_k D / i inside the grid: counted modes, all trains
  double after_exit_s = 0.0;
  /// α · LM71's static deflection extreme at each deck probe (from its influence line).
  std::vector<double> lm71_defl_m;
  /// The bending moment's influence line at each deck probe, sampled every il_step_m; empty
  /// (with moment_note saying why) when the beam has a continuous foundation.
  std::vector<std::vector<double>> moment_il;
  double il_step_m = 0.0;
  std::vector<double> lm71_moment_Nm;  ///< α · LM71's moment extreme at each deck probe
  std::string moment_note;
  // The interaction model (interaction_trains; empty otherwise).
  std::vector<RailInteractionSetup> interaction;
  /// The beam with Table 6.6's ζ (without Δζ) or [beam.damping]'s: the vehicle runs and the
  /// moving loads "without Δζ". Null without interaction trains.
  std::shared_ptr<const BeamModel> beam_without_dzeta;
  /// With ζ + Δζ (§6.4.6.3.1(3)): the moving loads "with Δζ". Null without interaction trains
  /// and when [beam.damping] gives the damping (no Table 6.6 ζ to add Δζ to).
  std::shared_ptr<const BeamModel> beam_with_dzeta;
  double zeta_without_dzeta = std::numeric_limits<double>::quiet_NaN();  ///< Table 6.6's ζ
  double delta_zeta = std::numeric_limits<double>::quiet_NaN();          ///< Δζ for L
  /// interaction_model = "multibody": the vehicle runs' beam reduction (the case's
  /// [beam.reduction], not the exact method's) and integrator (generalised-α, rtol = atol = 1e-5).
  BeamReduction vehicle_reduction;
  IntegratorOptions vehicle_integrator;
};

/// One train at one speed: its status and the peaks over the deck probes.
struct RailPoint {
  std::string status;
  std::string message;
  double acc = std::numeric_limits<double>::quiet_NaN();   ///< max |a| over the deck probes
  double defl = std::numeric_limits<double>::quiet_NaN();  ///< max |w| over the deck probes
  std::vector<double> defl_at;    ///< max |w| at each deck probe
  std::vector<double> static_at;  ///< |the static extreme| at each deck probe (0: none)
  std::vector<double> moment;  ///< max |M| at each deck probe (none with a continuous foundation)
};

/// One real train (interaction_trains) at one speed: the vehicle run's status and peaks, and the
/// same train's static axle loads as moving forces without and with Δζ (exact method).
struct RailInteractionPoint {
  std::string status;   ///< the vehicle run's ("ok", "failed", "error", "interrupted", "not_run")
  std::string message;
  double acc = std::numeric_limits<double>::quiet_NaN();       ///< deck, with the EN cut-off
  double defl = std::numeric_limits<double>::quiet_NaN();      ///< deck
  double body_acc = std::numeric_limits<double>::quiet_NaN();  ///< max |ay| over the car bodies
  int body_car = 0;                                            ///< which car (1-based; 0: none)
  double forces_acc = std::numeric_limits<double>::quiet_NaN();   ///< moving axle forces, ζ
  double forces_defl = std::numeric_limits<double>::quiet_NaN();
  double dzeta_acc = std::numeric_limits<double>::quiet_NaN();    ///< moving axle forces, ζ + Δζ
  double dzeta_defl = std::numeric_limits<double>::quiet_NaN();
};

/// One real train over every speed: each peak and the speed it is at (NaN speeds: none).
struct RailInteractionResult {
  struct Peak {
    double value = 0.0, speed = std::numeric_limits<double>::quiet_NaN();
    int car = 0;  ///< body acceleration: the car (1-based)
  };
  Peak acc, defl, body_acc, forces_acc, forces_defl, dzeta_acc, dzeta_defl;
  /// The resonance the interaction lowers most: a local peak of the moving forces' deck
  /// acceleration (half their envelope's peak or more) at `speed` (NaN: none), and the
  /// interaction's and Δζ's peaks within ±5 % of that speed.
  struct Reduction {
    double speed = std::numeric_limits<double>::quiet_NaN();
    double acc = 0.0, forces_acc = 0.0, dzeta_acc = std::numeric_limits<double>::quiet_NaN();
  } largest_reduction;
  int failed = 0;  ///< interaction runs not ok
};

/// One train over every speed: its peaks, the speeds they are at, φ'dyn, static values.
struct RailTrainResult {
  double max_acc = 0.0, speed_at_max_acc = 0.0, max_defl = 0.0, speed_at_max_defl = 0.0, phi_dyn = 0.0;
  double static_defl = 0.0;
  std::vector<double> static_moment_Nm;  ///< the train standing on each deck probe's moment line
  std::vector<double> max_moment_Nm;     ///< max |M| over the speeds at each deck probe
  double phi_dyn_moment = std::numeric_limits<double>::quiet_NaN();  ///< max |M_dyn / M_stat| − 1
  int failed = 0;
};

/// The check's set-up. Throws CaseError (fewer than 3 vertical modes, ...), BeamError, and
/// vbi::Interrupted when `stop` is raised during the modes.
[[nodiscard]] RailSetup setup_rail(CaseSpec spec, const std::atomic<bool>* stop = nullptr);
/// The moving-force run of `train` at `speed` (no history: the extremes come from the closed form).
[[nodiscard]] SimulationSpec rail_point_simulation(const RailSetup& s, const Train& train, double speed);
/// A run's record hash: the case as loaded (CaseInfo::content_hash), the train's axles and the speed.
[[nodiscard]] std::string rail_point_hash(const CaseInfo& info, const Train& train, double speed);
/// One run; an exception becomes status "error" with its message.
[[nodiscard]] RailPoint run_rail_point(const RailSetup& s, const ExactModalBasis& basis, const Train& train,
                                       double speed, const std::atomic<bool>* stop = nullptr);
[[nodiscard]] RailTrainResult rail_train_result(const RailSetup& s, const Train& train, const std::vector<RailPoint>& runs);

/// interaction_model = "multibody": the vehicle run of real train `i` at `speed`: its cars on the
/// beam without Δζ, the deck probes (acceleration with Probe::cutoff_Hz = the check's cut-off,
/// deflection) and each car body's vertical acceleration; to the last wheel's leaving plus after_exit.
[[nodiscard]] VehicleSimulationSpec rail_interaction_simulation(const RailSetup& s, std::size_t i, double speed);
/// The moving-force run of real train `i`'s static axle loads at `speed` on `beam` (exact method;
/// the run shares `beam`).
[[nodiscard]] SimulationSpec rail_interaction_forces_simulation(const RailSetup& s,
                                                                const std::shared_ptr<const BeamModel>& beam,
                                                                std::size_t i, double speed);
/// A real train's record hash: the case as loaded (its inputs include the train file), the train and the speed.
[[nodiscard]] std::string rail_interaction_hash(const CaseInfo& info, const RailInteractionSetup& train, double speed);
/// The exact bases of the moving-force comparison (without, with Δζ: null when not applicable).
struct RailInteractionBases {
  std::unique_ptr<ExactModalBasis> without_dzeta, with_dzeta;
};
[[nodiscard]] RailInteractionBases rail_interaction_bases(const RailSetup& s);
/// Real train `i` at `speed`: the interaction run (modal or multibody) and the two moving-force
/// runs; an exception becomes status "error" with its message.
[[nodiscard]] RailInteractionPoint run_rail_interaction_point(const RailSetup& s, const RailInteractionBases& bases,
                                                              std::size_t i, double speed,
                                                              const std::atomic<bool>* stop = nullptr);
[[nodiscard]] RailInteractionResult rail_interaction_result(const RailSetup& s, const std::vector<RailInteractionPoint>& runs);

/// What vbi rail adds to the runs. Point k is train k / speeds at speed k % speeds; with
/// interaction trains, point trains × speeds + m is real train m / speeds at speed m % speeds
/// (rail_point_count). Called from the worker threads, at the same time for different k.
struct RailRunHooks {
  /// A result to take instead of running point k (a run record), or none.
  std::function<std::optional<RailPoint>(std::size_t k)> reuse;
  /// Point k was run (not reused).
  std::function<void(std::size_t k, const RailPoint& p)> finished;
  /// The same for real train m / speeds at speed m % speeds (point trains × speeds + m).
  std::function<std::optional<RailInteractionPoint>(std::size_t m)> interaction_reuse;
  std::function<void(std::size_t m, const RailInteractionPoint& p)> interaction_finished;
  /// `done` of `total` points are finished, k the last.
  std::function<void(std::size_t done, std::size_t total, std::size_t k)> progress;
};

/// Every point of the check: trains × speeds, then real trains × speeds.
[[nodiscard]] std::size_t rail_point_count(const RailSetup& s);
/// The name of point k's train (HSLM or real).
[[nodiscard]] const std::string& rail_point_train(const RailSetup& s, std::size_t k);

struct RailCheckRuns {
  std::vector<std::vector<RailPoint>> points;  ///< [train][speed]; "not_run" where a stop came first
  std::vector<RailTrainResult> trains;
  std::vector<std::vector<RailInteractionPoint>> interaction_points;  ///< [real train][speed]
  std::vector<RailInteractionResult> interaction;
  bool interrupted = false;  ///< `stop` was raised
  double wall_s = 0.0;
  int threads = 1;
};

/// Every train at every speed, `jobs` at a time (at most the hardware's threads), on one
/// modal basis. `stop` ends it between runs and inside them.
[[nodiscard]] RailCheckRuns run_rail_check(const RailSetup& s, int jobs, const std::atomic<bool>* stop = nullptr,
                                           const RailRunHooks& hooks = {});

/// envelope.csv: speed, then each train's peak acceleration and deflection.
[[nodiscard]] std::string rail_envelope_csv(const RailSetup& s, const std::vector<std::vector<RailPoint>>& points);
/// interaction.csv (interaction trains only): speed, then per real train the vehicle run's
/// deck acceleration (cut-off), deflection, car-body acceleration and its car, and the moving
/// axle forces' acceleration and deflection without and with Δζ.
[[nodiscard]] std::string rail_interaction_csv(const RailSetup& s, const std::vector<std::vector<RailInteractionPoint>>& points);
struct RailErrorEstimate;  // rail_error_estimate.hpp
/// summary.json: verdict, margin, the static side, per train; "interaction" per real train; with
/// an estimate, each train's error bars and the governing peak's ("error_estimate").
[[nodiscard]] std::string rail_summary_json(const RailSetup& s, const std::vector<RailTrainResult>& results,
                                            double wall_s, bool interrupted,
                                            const std::vector<RailInteractionResult>& interaction = {},
                                            const RailErrorEstimate* estimate = nullptr);
/// Whether report.md links the figures vbi plot draws, says how to make them (matplotlib
/// missing, --no-plot), or, for a report without a directory (vbi.rail), which command draws them.
enum class RailFigures { Linked, HowToMake, NoDirectory };
[[nodiscard]] std::string rail_report_md(const RailSetup& s, const std::vector<RailTrainResult>& results,
                                         RailFigures figures, const std::vector<RailInteractionResult>& interaction = {},
                                         const RailErrorEstimate* estimate = nullptr);

}  // namespace vbi
