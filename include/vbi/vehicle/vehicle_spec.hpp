#pragma once
// One vehicle as a run takes it, in SI: its planar multibody model (bodies, joints,
// suspension), its initial state, its wheels and their contact laws, its speed. Filled by hand,
// by a case reader ([[vehicles]], docs/case-format.md) or by a builder (builders.hpp).
//
// Road: the beam's undeformed top is y = 0 over 0 <= x <= L; before and after it the road is
// rigid ground at y = 0 (approach and exit). A wheel is a body of the vehicle with a radius:
// its centre is the body's centre of mass, the contact point is straight below it (the slope
// of the deflected beam is neglected for the contact point and the force directions).

#include <optional>
#include <string>
#include <vector>

#include "vbi/enum_names.hpp"
#include "vbi/mbd/assembly.hpp"
#include "vbi/mbd/model.hpp"
#include "vbi/mbd/partition.hpp"
#include "vbi/mbd/simulate.hpp"
#include "vbi/vehicle/contact_law.hpp"

namespace vbi {

/// Tangential behaviour of a wheel at its contact point (the bottom of the wheel):
///   FreeRolling  no longitudinal force; the wheel's spin is free;
///   Locked       full-lock braking: the wheel is locked to its mount (φ_w − φ_mount = const)
///                and slides with Coulomb friction T = −μ₀ N sat(v_slip / v_ε);
///   Torque       a drive (> 0) or brake (< 0) torque between the wheel and its mount, with
///                the same friction law as the traction limit (rolls while |T| < μ₀ N).
enum class WheelTraction { FreeRolling, Locked, Torque };
/// The case-file names ([[vehicles.wheels]] braking).
inline constexpr EnumNames<WheelTraction, 3> wheel_traction_names{
    {{WheelTraction::FreeRolling, "free"}, {WheelTraction::Locked, "locked"}, {WheelTraction::Torque, "torque"}}};

struct WheelSpec {
  std::string name;
  mbd::BodyIndex body = 0;  ///< the wheel body; its centre of mass is the wheel centre
  double radius_m = 0.0;
  NormalContactLaw law = HertzContact{};  ///< contact_law.hpp
  double damping_N_s_per_m = 0.0;   ///< Hertz, Linear: contact damping c (N = elastic + c δ̇, never < 0)
  WheelTraction traction = WheelTraction::FreeRolling;
  double friction_coefficient = 0.0;   ///< μ₀ (Locked, Torque)
  double slip_velocity_m_per_s = 1e-3;  ///< v_ε of the friction regularisation
  double drive_torque_N_m = 0.0;       ///< Torque: + drives forward (+x)
  mbd::BodyIndex mount = 0;            ///< body the lock / torque reacts on
  friend bool operator==(const WheelSpec&, const WheelSpec&) = default;
};

struct VehicleSpec {
  std::string name;
  mbd::Model model;    ///< bodies, joints, suspension (the lock constraints are added by the run)
  mbd::State initial;  ///< configuration at t = 0 in global x (velocities are set from `speed`)
  double speed_m_per_s = 0.0;  ///< initial forward velocity of every body (rolling wheels spin −v/R)
  std::vector<WheelSpec> wheels;
  /// Solve the static equilibrium (at rest, on the beam or the approach) before driving off.
  bool static_start = true;
  mbd::NewtonOptions newton{1e-12, 25};
  /// Use this partition at t = 0 instead of choosing one (validated; must be nonsingular there).
  std::optional<mbd::Partition> initial_partition;
  mbd::RepartitionPolicy repartition;
  double rank_threshold = mbd::default_rank_threshold;
};

}  // namespace vbi
