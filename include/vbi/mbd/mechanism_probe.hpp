#pragma once
// A probe on a multibody system: what it measures (a body point's position, velocity or
// acceleration, a joint's reaction, the constraint residual) and its value at one sample.
// The case-file names and units are part of vbi's command contract (docs/case-format.md).

#include <cstddef>
#include <string>
#include <vector>

#include "vbi/enum_names.hpp"
#include "vbi/mbd/model.hpp"
#include "vbi/mbd/simulate.hpp"

namespace vbi {

/// What a multibody probe measures. Body quantities are of a body point (its centre of mass
/// unless a point is given), in global axes; angles are counter-clockwise positive.
enum class MechanismQuantity {
  X,                  ///< position x of the point, m
  Y,                  ///< position y of the point, m
  Phi,                ///< body angle, rad
  Vx,                 ///< velocity of the point, m/s
  Vy,
  Omega,              ///< angular velocity, rad/s
  Ax,                 ///< acceleration of the point, m/s^2
  Ay,
  Alpha,              ///< angular acceleration, rad/s^2
  ReactionX,          ///< force a joint exerts on one of its bodies, global x, N
  ReactionY,          ///< global y, N
  ReactionMoment,     ///< moment of that reaction about the joint's point on the body, N m
  ConstraintResidual  ///< ||Phi||_inf over all equations, m (rad for angle equations)
};
/// The case-file names ([[probes]] quantity), also the history columns' and summary.json's.
inline constexpr EnumNames<MechanismQuantity, 13> mechanism_quantity_names{
    {{MechanismQuantity::X, "x"},
     {MechanismQuantity::Y, "y"},
     {MechanismQuantity::Phi, "phi"},
     {MechanismQuantity::Vx, "vx"},
     {MechanismQuantity::Vy, "vy"},
     {MechanismQuantity::Omega, "omega"},
     {MechanismQuantity::Ax, "ax"},
     {MechanismQuantity::Ay, "ay"},
     {MechanismQuantity::Alpha, "alpha"},
     {MechanismQuantity::ReactionX, "reaction_x"},
     {MechanismQuantity::ReactionY, "reaction_y"},
     {MechanismQuantity::ReactionMoment, "reaction_moment"},
     {MechanismQuantity::ConstraintResidual, "constraint_residual"}}};

/// "x", "y", "phi", "vx", ..., "reaction_moment", "constraint_residual" (the case-file names).
[[nodiscard]] const char* to_string(MechanismQuantity q);
/// "m", "m_per_s", "m_per_s2", "rad", "rad_per_s", "rad_per_s2", "N", "N_m" (history column suffix).
[[nodiscard]] const char* unit_of(MechanismQuantity q);

struct MechanismProbe {
  std::string name;  ///< letters, digits and '_': the history column is "<name>_<unit>"
  MechanismQuantity quantity = MechanismQuantity::X;
  /// Body quantities: the body. Reactions: the body the reaction acts on (never the ground).
  mbd::BodyIndex body = mbd::ground;
  /// Body quantities: the point (body frame, m). Reactions: the joint's point on `body`, the
  /// reference of reaction_moment (the centre of mass for absolute constraints).
  mbd::Vec2 point_m = mbd::Vec2::Zero();
  std::size_t joint = 0;  ///< reactions: index in Model::constraints
};

/// The probes at one sample, each in unit_of(probe.quantity). Body quantities of a point P
/// (body frame s'): r_P = r + A s', v_P = r' + omega perp(A s'), a_P = r'' + alpha perp(A s')
/// - omega^2 A s'. Reactions are the force -Phi_q^T lambda a joint exerts on the probe's body
/// and its moment about the joint's point on that body.
[[nodiscard]] std::vector<double> mechanism_probe_values(const mbd::Model& model,
                                                         const std::vector<MechanismProbe>& probes,
                                                         const mbd::Sample& sample);

}  // namespace vbi
