#pragma once
// The road that every wheel and the moving mass roll on, along the bridge axis x:
//   x < 0        the approach, rigid ground at height 0;
//   0 ≤ x ≤ L    the deck, deflected by the beam (w, its slope and its rates at x);
//   x > L        the exit, rigid ground at height 0;
// plus a surface profile r(x) over all three (irregularity, local defects). The surface
// under a contact point is
//   z(x, t) = w(x, t) + r(x),   z' = w' + r',   z'' = w'' + r'',   ∂z/∂t = ẇ(x, t),
// and a point moving along the road sees ż = ẇ + ẋ z' and z̈ = ẅ + 2ẋ ẇ' + ẋ² z'' + ẍ z'.
// Every contact point's surface comes from here (the node and crossing events still use the
// beam's own length and nodes), and nothing else reads the profile.
//
// A Road is immutable; the beam's shape-function workspace (BeamDynamics::Shape) is the
// caller's, one per contact point.

#include <memory>

#include "vbi/loads/road_profile.hpp"
#include "vbi/simulate/beam_dynamics.hpp"

namespace vbi {

/// The surface under one contact point at one evaluation.
struct RoadSurface {
  bool on_deck = false;               ///< the deck carries this contact's force
  double height_m = 0.0;              ///< z = w + r
  double slope = 0.0;                 ///< z' = w' + r'
  double height_rate_m_per_s = 0.0;   ///< ∂z/∂t at fixed x: the deck's ẇ
  double axial_rate_m_per_s = 0.0;    ///< the deck's u̇ (what a wheel's slip is relative to)
  double profile_curvature_per_m = 0.0;  ///< r'' (the deck's w'' is in the shape functions)
};

class Road {
 public:
  /// `deck`: the beam's dynamics, or null for a rigid deck (the same road, w ≡ 0 on it).
  /// `profile`: null for a smooth road (r ≡ 0).
  Road(const BeamDynamics* deck, double deck_length_m, std::shared_ptr<const RoadProfile> profile = nullptr);

  [[nodiscard]] bool on_deck(double x_m) const { return x_m >= 0.0 && x_m <= deck_length_m_; }
  /// The same for a contact point moving at vx, which at an end of the deck (within 1e-10 of its
  /// length: the rounding of a located crossing) is on the side it moves to. A crossing's event
  /// state then belongs to the road after it, whichever side of the end its x rounded to: a rigid
  /// wheel's impact where the slope jumps (rigid_impact) and the restart's rates see that road.
  [[nodiscard]] bool on_deck(double x_m, double vx_m_per_s) const;
  /// x within that band of either end of the deck.
  [[nodiscard]] bool at_deck_end(double x_m) const;
  [[nodiscard]] double deck_length_m() const { return deck_length_m_; }
  /// A surface profile on the road (false: smooth, r ≡ 0).
  [[nodiscard]] bool has_profile() const { return profile_ != nullptr; }
  /// A flexible deck under the road (false for a rigid bridge).
  [[nodiscard]] bool flexible() const { return deck_ != nullptr; }

  /// The surface at x from the beam's generalized displacements d and rates dv. On a flexible
  /// deck `shape` is left holding the shape functions at x (for loads and accelerations).
  [[nodiscard]] RoadSurface surface(double x_m, double vx_m_per_s, const ConstVectorRef& d, const ConstVectorRef& dv,
                                    BeamDynamics::Shape& shape) const;
  /// z(x) alone (no rates).
  [[nodiscard]] double height_m(double x_m, const ConstVectorRef& d, BeamDynamics::Shape& shape) const;
  /// r and its derivatives at x (zero without a profile).
  [[nodiscard]] ProfilePoint profile(double x_m) const { return profile_ ? profile_->at(x_m) : ProfilePoint{}; }

 private:
  const BeamDynamics* deck_;
  double deck_length_m_;
  std::shared_ptr<const RoadProfile> profile_;
};

/// The longest integrator step (s) for a contact point at up to `speed_m_per_s` on this
/// profile: an eighth of the time it takes to cross the profile's shortest wavelength, so that
/// no step can jump over a feature the error test has not yet seen. 0 (no limit) for a smooth
/// road or a standing contact point.
[[nodiscard]] double profile_step_limit_s(const RoadProfile* profile, double speed_m_per_s);

/// The tighter of two step limits, 0 meaning none.
[[nodiscard]] double tighter_step_limit(double a_s, double b_s);

}  // namespace vbi
