#include "vbi/mbd/mechanism_probe.hpp"

#include "vbi/mbd/dynamics.hpp"
#include "vbi/mbd/geometry.hpp"

namespace vbi {

const char* to_string(MechanismQuantity q) { return name_of(mechanism_quantity_names, q).data(); }

const char* unit_of(MechanismQuantity q) {
  switch (q) {
    case MechanismQuantity::X:
    case MechanismQuantity::Y:
    case MechanismQuantity::ConstraintResidual: return "m";
    case MechanismQuantity::Phi: return "rad";
    case MechanismQuantity::Vx:
    case MechanismQuantity::Vy: return "m_per_s";
    case MechanismQuantity::Omega: return "rad_per_s";
    case MechanismQuantity::Ax:
    case MechanismQuantity::Ay: return "m_per_s2";
    case MechanismQuantity::Alpha: return "rad_per_s2";
    case MechanismQuantity::ReactionX:
    case MechanismQuantity::ReactionY: return "N";
    case MechanismQuantity::ReactionMoment: return "N_m";
  }
  return "?";
}


namespace {
using Q = MechanismQuantity;
using mbd::Vec2;
bool uses_joint(Q q) { return q == Q::ReactionX || q == Q::ReactionY || q == Q::ReactionMoment; }
}  // namespace

std::vector<double> mechanism_probe_values(const mbd::Model& model, const std::vector<MechanismProbe>& probes,
                                           const mbd::Sample& s) {
  std::vector<double> out;
  out.reserve(probes.size());
  std::vector<mbd::ConstraintReaction> reactions;  // computed once, if a probe needs them
  for (const MechanismProbe& p : probes) {
    if (p.quantity == Q::ConstraintResidual) {
      out.push_back(s.position_residual);
      continue;
    }
    if (uses_joint(p.quantity)) {
      if (reactions.empty()) reactions = mbd::constraint_reactions(model, s.q, s.t, s.lambda);
      Vec2 force = Vec2::Zero();
      double torque = 0.0;  // about the centre of mass
      for (const mbd::BodyReaction& r : reactions[p.joint].on_bodies) {
        if (r.body == p.body) {
          force = r.force_N;
          torque = r.torque_N_m;
        }
      }
      const double phi = s.q[mbd::coordinate_index(p.body, mbd::Coordinate::Phi)];
      // About the joint's point P: M_P = M_cm - (r_P - r) x F.
      const double moment = torque - mbd::cross(mbd::rotation(phi) * p.point_m, force);
      out.push_back(p.quantity == Q::ReactionX ? force.x() : p.quantity == Q::ReactionY ? force.y() : moment);
      continue;
    }
    const Eigen::Index k = mbd::coordinate_index(p.body, mbd::Coordinate::X);
    const Vec2 arm = mbd::rotation(s.q[k + 2]) * p.point_m;  // A s'
    switch (p.quantity) {
      case Q::X: out.push_back(s.q[k] + arm.x()); break;
      case Q::Y: out.push_back(s.q[k + 1] + arm.y()); break;
      case Q::Phi: out.push_back(s.q[k + 2]); break;
      case Q::Vx: out.push_back(s.qd[k] + s.qd[k + 2] * mbd::perp(arm).x()); break;
      case Q::Vy: out.push_back(s.qd[k + 1] + s.qd[k + 2] * mbd::perp(arm).y()); break;
      case Q::Omega: out.push_back(s.qd[k + 2]); break;
      case Q::Ax:
        out.push_back(s.qdd[k] + s.qdd[k + 2] * mbd::perp(arm).x() - s.qd[k + 2] * s.qd[k + 2] * arm.x());
        break;
      case Q::Ay:
        out.push_back(s.qdd[k + 1] + s.qdd[k + 2] * mbd::perp(arm).y() - s.qd[k + 2] * s.qd[k + 2] * arm.y());
        break;
      case Q::Alpha: out.push_back(s.qdd[k + 2]); break;
      case Q::ReactionX:
      case Q::ReactionY:
      case Q::ReactionMoment:
      case Q::ConstraintResidual: break;  // handled above
    }
  }
  return out;
}

}  // namespace vbi
