#include "vbi/rail/damping.hpp"

#include <algorithm>
#include <stdexcept>

namespace vbi {

std::optional<RailBridgeType> rail_bridge_type_from(std::string_view name) {
  if (name == "steel" || name == "composite") return RailBridgeType::SteelComposite;
  if (name == "prestressed") return RailBridgeType::PrestressedConcrete;
  if (name == "reinforced" || name == "filler_beam") return RailBridgeType::FillerBeamReinforced;
  return std::nullopt;
}

const char* to_string(RailBridgeType type) {
  switch (type) {
    case RailBridgeType::SteelComposite: return "steel";
    case RailBridgeType::PrestressedConcrete: return "prestressed";
    case RailBridgeType::FillerBeamReinforced: return "reinforced";
  }
  return "?";
}

double en1991_2_damping_ratio(RailBridgeType type, double L) {
  if (!(L > 0.0)) throw std::invalid_argument("the span must be positive");
  const double below = L < 20.0 ? 20.0 - L : 0.0;
  double percent = 0.0;
  switch (type) {
    case RailBridgeType::SteelComposite: percent = 0.5 + 0.125 * below; break;
    case RailBridgeType::PrestressedConcrete: percent = 1.0 + 0.07 * below; break;
    case RailBridgeType::FillerBeamReinforced: percent = 1.5 + 0.07 * below; break;
  }
  return percent / 100.0;
}

double en1991_2_interaction_damping(double L) {
  if (!(L > 0.0)) throw std::invalid_argument("the span must be positive");
  if (L >= 30.0) return 0.0;
  const double percent = (0.0187 * L - 0.00064 * L * L) / (1.0 - 0.0441 * L - 0.0044 * L * L + 0.000255 * L * L * L);
  // The formula's numerator changes sign at L = 0.0187 / 0.00064 = 29.2 m, before the 30 m where
  // the code stops adding: from there to 30 m it would take damping away (down to −0.006 %).
  // Fig. 6.15 shows an addition that falls to zero; it stays at zero (the safe side).
  return std::max(percent, 0.0) / 100.0;
}

}  // namespace vbi
