#pragma once
// [rail]: the EN 1991-2 §6.4.6 dynamic check of a railway bridge that `vbi rail` runs: which
// trains, over which speeds, on which track, with which damping, at which deck points.

#include <optional>
#include <string>
#include <vector>

#include "vbi/loads/train.hpp"
#include "vbi/rail/damping.hpp"
#include "vbi/enum_names.hpp"
#include "vbi/vehicle/builders.hpp"
#include "vbi/vehicle/vehicle_spec.hpp"

namespace vbi {

/// The most speeds a check's grid may hold (`speeds`' COUNT, and the default grid that
/// max_line_speed makes): 100,000 speeds × 10 trains is hours of runs.
inline constexpr int rail_max_speeds = 100000;

/// A real train of interaction_trains: the [[vehicles]] table (type = "train" or "railcar") of a
/// train file, built as the vehicle reader builds it (one vehicle per car), at the file's start
/// and speed; the check moves it to each speed of the grid (docs/rail.md, "The interaction model").
struct RailInteractionTrain {
  std::string name;         ///< the [[vehicles]] name ("ice3"): the columns and summary.json's key
  std::string source_file;  ///< the train file, resolved against the case file's folder
  std::string key;          ///< "rail.interaction_trains" (CaseInput::key)
  std::vector<VehicleSpec> cars;  ///< front to rear, one vehicle per car
  /// The same cars as the builder's parameters, their wheels (law, contact damping, traction)
  /// and gravity: what the modal interaction model makes its linear cars of.
  std::vector<RailcarParameters> railcars;
  WheelSpec wheel;
  double gravity_m_per_s2 = 9.80665;
};

/// How the real trains cross: the cars' linear model on the modal beam (fast: milliseconds a
/// run), or the multibody cars on the FE beam as `vbi run` integrates them (seconds a run).
enum class RailInteractionModel { Modal, Multibody };
/// The case-file names ([rail] interaction_model).
inline constexpr EnumNames<RailInteractionModel, 2> rail_interaction_model_names{
    {{RailInteractionModel::Modal, "modal"}, {RailInteractionModel::Multibody, "multibody"}}};

struct RailCheckSpec {
  /// default: HSLM-A1 … A10 (and HSLM-B when hslm_b is given); HSLM-B alone for a single
  /// span under 7 m (EN 1991-2 Table 6.4)
  std::vector<Train> trains;
  /// speeds = "FROM:TO:COUNT" (m/s); default 40 m/s to 1.2 × max_line_speed, steps of
  /// at most 2.5 km/h, with the resonance speeds f_k D / i of the counted modes added.
  std::optional<double> speed_from_m_per_s, speed_to_m_per_s;
  int speed_count = 0;                  ///< 0: the default grid
  double max_line_speed_m_per_s = 0.0;
  bool ballasted = true;                ///< track = "ballasted" (3.5 m/s²) or "direct" (5 m/s²)
  /// Table 6.6 damping by bridge type; unless [beam.damping] is given, required.
  std::optional<RailBridgeType> bridge_type;
  bool interaction_damping = false;     ///< add Δζ (L < 30 m), §6.4.6.3.1(3)
  std::vector<double> deck_x_m;         ///< deck probes; default: every mid-span
  /// LΦ for Φ₂, Φ₃ and φ'' (Table 6.2); default: the longest span.
  std::optional<double> determinant_length_m;
  double lm71_alpha = 1.0;              ///< α of LM71 (§6.3.2(3)) for the static comparison
  /// Bending-moment probes in every run, for the moment's own φ'dyn; false (the default): the
  /// moment side with the deflection's φ'dyn, and the check a sixth to a fifth faster.
  bool dynamic_moment = false;
  /// interaction_trains = ["trains/ice3.toml", ...]: real trains as multibody vehicles at every
  /// speed beside the trains above, with the same trains as moving axle forces (with and
  /// without Δζ) for comparison; results in interaction.csv and summary.json's "interaction".
  std::vector<RailInteractionTrain> interaction_trains;
  RailInteractionModel interaction_model = RailInteractionModel::Modal;
};

}  // namespace vbi
