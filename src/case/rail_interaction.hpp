#pragma once
// Private to the case room: the interaction model of a [rail] check (interaction_trains,
// docs/rail.md "The interaction model"), which setup_rail and run_rail_check call.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vbi/case/rail_check.hpp"

namespace vbi::detail {

/// The real trains' cars placed before the deck, their static axle loads, the beams without and
/// with Δζ and the vehicle runs' reduction and integrator. `counted`: the modes within the cut-off
/// (the Rayleigh damping's second mode, as setup_rail uses it).
void setup_rail_interaction(RailSetup& s, int counted);

/// summary.json's "interaction": per real train its peaks, the speeds they are at, the deck
/// acceleration against the limit, the comfort level of the car bodies and the moving forces.
[[nodiscard]] nlohmann::ordered_json rail_interaction_json(const RailSetup& s, const std::vector<RailInteractionResult>& results);
/// report.md's section on the interaction model: a table and what Δζ assumed against it.
[[nodiscard]] std::string rail_interaction_report(const RailSetup& s, const std::vector<RailInteractionResult>& results);
/// EN 1990 A2.4.4.3.2 (Table A2.9): "very good" (b_v <= 1.0 m/s²), "good" (1.3), "acceptable" (2.0),
/// or "beyond acceptable".
[[nodiscard]] const char* en1990_comfort_level(double body_acc_m_per_s2);

}  // namespace vbi::detail
