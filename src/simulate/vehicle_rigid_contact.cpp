// VehicleBridgeSystem's rigid (continuous) wheel contact: the wheels' normal forces as
// multipliers of the coupled beam–vehicle accelerations, and the impulses where the road's slope
// jumps (theory.md, "Vehicles on the beam").

#include "vehicle_internal.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <string>
#include <vector>

namespace vbi {

using namespace vehicle_detail;

void VehicleBridgeSystem::rigid_coupling(double t, const ConstVectorRef& d, const ConstVectorRef& dv,
                                         RigidCoupling& out) const {
  // Unknowns: the normal forces λ of the rigid wheels. Every acceleration is affine in them: the
  // vehicles' through their augmented systems (a unit force on each rigid wheel of the same
  // vehicle), the beam's through M⁻¹ (a unit load at each wheel on it). The constraint
  // e = y − R − w(x) = 0 of each wheel, differentiated twice along the moving contact point:
  //   ë = ÿ − (N_w d̈ + 2 ẋ N_w' ḋ + ẋ² N_w'' d + ẍ N_w' d) − ẋ² r'' − ẍ r'  (the road's profile r).
  const auto R = static_cast<Eigen::Index>(rigid_wheels_.size());
  for (const auto& [k, i] : rigid_wheels_) vehicles_[k]->contact[i].normal_N = 0.0;
  rigid_vehicle_response(t, out);
  rigid_beam_response(d, dv, out);
  out.A = out.Y;
  out.e_acc0.resize(R);
  for (Eigen::Index r = 0; r < R; ++r) {
    const auto [k, i] = rigid_wheels_[static_cast<std::size_t>(r)];
    const Vehicle& v = *vehicles_[k];
    const WheelContact& c = v.contact[i];
    out.A.row(r) -= c.slope * out.X.row(r);
    // z̈ along the road without the ẍ z' term (it is in X): ẅ + 2ẋ ẇ' + ẋ² (w'' + r'').
    double surface = 0.0;
    if (beam_ && c.on_beam) {
      const BeamDynamics::Shape& s = shapes_[v.first_wheel + i];
      for (Eigen::Index j = 0; j < R; ++j) out.A(r, j) -= s.w_of(out.beam.col(j));
      surface = s.w_of(out.dd0) + 2.0 * c.vx * s.dot(s.dw, s.mdw, dv) + c.vx * c.vx * s.dot(s.ddw, s.mddw, d);
    }
    surface += c.vx * c.vx * c.profile_curvature;  // (0 on a smooth road)
    out.e_acc0(r) = out.ydd0(r) - surface - out.xdd0(r) * c.slope;
  }
}

// The vehicles through their augmented systems: a unit force on each rigid wheel of the same vehicle.
void VehicleBridgeSystem::rigid_vehicle_response(double t, RigidCoupling& out) const {
  const auto R = static_cast<Eigen::Index>(rigid_wheels_.size());
  Eigen::VectorXd& scratch = out.scratch;
  out.ydd0.resize(R);
  out.xdd0.resize(R);
  out.Y.setZero(R, R);
  out.X.setZero(R, R);
  out.vehicle.resize(vehicles_.size());
  out.base_qdd.resize(vehicles_.size());
  out.base_multipliers.resize(vehicles_.size());
  out.vehicle_multipliers.resize(vehicles_.size());
  for (std::size_t k = 0; k < vehicles_.size(); ++k) {
    Vehicle& v = *vehicles_[k];
    std::vector<Eigen::Index>& mine = out.mine;
    mine.clear();
    for (Eigen::Index r = 0; r < R; ++r) {
      if (rigid_wheels_[static_cast<std::size_t>(r)].first == k) mine.push_back(r);
    }
    if (mine.empty()) continue;  // (its column block stays empty: the rigid wheels never change)
    auto index_of = [&](Eigen::Index r, mbd::Coordinate c) {
      return mbd::coordinate_index(v.wheels[rigid_wheels_[static_cast<std::size_t>(r)].second].body, c);
    };
    v.contact_loads(!static_phase_);
    scratch.resize(v.ni);
    v.dynamics->solve_accelerations(t, v.external, scratch);
    const Eigen::VectorXd& base = v.dynamics->qdd();
    out.base_qdd[k] = base;
    out.base_multipliers[k] = v.dynamics->lambda();
    out.vehicle[k].setZero(base.size(), R);
    out.vehicle_multipliers[k].setZero(out.base_multipliers[k].size(), R);
    for (const Eigen::Index r : mine) {
      out.ydd0(r) = base[index_of(r, mbd::Coordinate::Y)];
      out.xdd0(r) = base[index_of(r, mbd::Coordinate::X)];
    }
    // A unit normal force on each rigid wheel, from the same factors.
    out.force.setZero(base.size());
    for (const Eigen::Index c : mine) {
      out.force[index_of(c, mbd::Coordinate::Y)] = 1.0;
      v.dynamics->force_response(out.force, out.qdd_change, out.multiplier_change);
      out.force[index_of(c, mbd::Coordinate::Y)] = 0.0;
      out.vehicle[k].col(c) = out.qdd_change;
      out.vehicle_multipliers[k].col(c) = out.multiplier_change;
      for (const Eigen::Index r : mine) {
        out.Y(r, c) = out.vehicle[k](index_of(r, mbd::Coordinate::Y), c);
        out.X(r, c) = out.vehicle[k](index_of(r, mbd::Coordinate::X), c);
      }
    }
  }
}

// The beam through M⁻¹: its acceleration without the rigid wheels' forces, and per unit force of each.
void VehicleBridgeSystem::rigid_beam_response(const ConstVectorRef& d, const ConstVectorRef& dv,
                                              RigidCoupling& out) const {
  const auto R = static_cast<Eigen::Index>(rigid_wheels_.size());
  Eigen::VectorXd& dd0 = out.dd0;
  dd0.setZero(n_);
  out.beam.setZero(n_, R);
  if (beam_) {
    beam_->internal_force(d, dv, dd0);
    for (const auto& vp : vehicles_) {
      for (std::size_t i = 0; i < vp->wheels.size(); ++i) {
        const WheelContact& c = vp->contact[i];
        if (c.on_beam && !is_rigid(vp->wheels[i].law)) {
          BeamDynamics::add_point_load(shapes_[vp->first_wheel + i], -c.tangential_N, -c.normal_N, dd0);
        }
      }
    }
    beam_->apply_inverse_mass(dd0);
    Eigen::VectorXd& unit = out.unit;
    unit.resize(n_);
    for (Eigen::Index r = 0; r < R; ++r) {
      const auto [k, i] = rigid_wheels_[static_cast<std::size_t>(r)];
      if (!vehicles_[k]->contact[i].on_beam) continue;
      unit.setZero();
      BeamDynamics::add_point_load(shapes_[vehicles_[k]->first_wheel + i], 0.0, -1.0, unit);
      beam_->apply_inverse_mass(unit);
      out.beam.col(r) = unit;
    }
  }
}

void VehicleBridgeSystem::solve_rigid_contacts(double t, const ConstVectorRef& d, const ConstVectorRef& dv) const {
  // (the coupling's arrays are kept: one evaluation does not allocate once they are sized)
  if (!rigid_work_) rigid_work_ = std::make_unique<RigidCoupling>();
  RigidCoupling& coupling = *rigid_work_;
  rigid_coupling(t, d, dv, coupling);
  // ë = −2a ė − a² e (Baumgarte: the drift of e decays, critically damped).
  const auto R = static_cast<Eigen::Index>(rigid_wheels_.size());
  Eigen::VectorXd& b = coupling.b;
  b.resize(R);
  const double a = rigid_drift_rate;
  for (Eigen::Index r = 0; r < R; ++r) {
    const auto [k, i] = rigid_wheels_[static_cast<std::size_t>(r)];
    const WheelContact& c = vehicles_[k]->contact[i];
    // e = y − R − w = −δ and ė = −δ̇, from contact_forces.
    b(r) = 2.0 * a * c.overlap_rate + a * a * c.overlap_m - coupling.e_acc0(r);
  }
  coupling.lu.compute(coupling.A);
  coupling.lambda = coupling.lu.solve(b);
  for (Eigen::Index r = 0; r < R; ++r) {
    const auto [k, i] = rigid_wheels_[static_cast<std::size_t>(r)];
    vehicles_[k]->contact[i].normal_N = coupling.lambda(r);
  }
}

// The accelerations are affine in λ: the coupling's base plus its unit-force responses times the
// solved λ are what a solve under those forces gives (to rounding), without that third solve.
void VehicleBridgeSystem::rigid_vehicle_rates(std::size_t k, VectorRef zdot) const {
  RigidCoupling& c = *rigid_work_;
  Vehicle& v = *vehicles_[k];
  c.qdd = c.base_qdd[k];
  c.qdd.noalias() += c.vehicle[k] * c.lambda;
  c.multipliers = c.base_multipliers[k];
  c.multipliers.noalias() += c.vehicle_multipliers[k] * c.lambda;
  v.dynamics->set_accelerations(c.qdd, c.multipliers, v.qddi);
  v.rates(zdot);
}

Eigen::VectorXd VehicleBridgeSystem::rigid_impact(double t, Vector& y, RigidImpactParts* parts) const {
  if (rigid_wheels_.empty()) return {};
  ensure(t, y);
  RigidCoupling coupling;
  rigid_coupling(t, y.head(n_), y.segment(n_, n_), coupling);
  const auto R = static_cast<Eigen::Index>(rigid_wheels_.size());
  Eigen::VectorXd overlap_rate(R);  // δ̇ = −ė, from contact_forces
  for (Eigen::Index r = 0; r < R; ++r) {
    const auto [k, i] = rigid_wheels_[static_cast<std::size_t>(r)];
    overlap_rate(r) = vehicles_[k]->contact[i].overlap_rate;
  }
  // Impulses P (N s) with A P = −ė = δ̇: the velocity jumps are the unit-force responses times P.
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(coupling.A);
  Eigen::VectorXd impulse = lu.solve(overlap_rate);
  if (parts != nullptr) {
    // ė against the surface the wheel leaves: the same as against the new one but at a deck end,
    // where the deck's ẇ + ẋ w' drops out or comes in. What that ė asks for is the drift the
    // integration left (Baumgarte keeps it at the tolerance's level); the rest is the kink's.
    Eigen::VectorXd drift = overlap_rate;
    for (Eigen::Index r = 0; r < R; ++r) {
      const auto [k, i] = rigid_wheels_[static_cast<std::size_t>(r)];
      const WheelContact& c = vehicles_[k]->contact[i];
      if (beam_ == nullptr || !road_.at_deck_end(c.x_m)) continue;
      BeamDynamics::Shape s;
      beam_->shape_at(c.x_m, s);
      const double deck_rate = s.w_of(y.segment(n_, n_)) + c.vx * s.dot(s.dw, s.mdw, y.head(n_));
      drift(r) += c.on_beam ? -deck_rate : deck_rate;
    }
    parts->from_kink = impulse - lu.solve(drift);
    parts->compliance = coupling.A.diagonal();
  }
  if (n_ > 0) y.segment(n_, n_) += coupling.beam * impulse;
  for (std::size_t k = 0; k < vehicles_.size(); ++k) {
    const Vehicle& v = *vehicles_[k];
    if (coupling.vehicle[k].size() == 0) continue;
    const Eigen::VectorXd jump = coupling.vehicle[k] * impulse;
    y.segment(v.offset + v.ni, v.ni) += mbd::gather(jump, v.dynamics->partition().independent);
  }
  invalidate_cache();
  return impulse;  // (not const above: returned by move)
}

void VehicleBridgeSystem::rigid_events(double t, Vector& y, const std::vector<int>& found, RunSummary& summary) const {
  if (rigid_wheels_.empty()) return;
  // The bilateral constraint would have to pull a wheel down from here on: the results after
  // the first lift-off are outside the model (as for a moving mass in continuous contact) and
  // are not used in the extremes; only that first one is reported. Event e = 3 × (global wheel
  // index) is the wheel's force root.
  const bool valid = !summary.valid_until_s.has_value();
  bool lift_off = false;
  for (const auto& [k, i] : rigid_wheels_) {
    if (!valid) break;
    const Vehicle& v = *vehicles_[k];
    const std::size_t e = 3 * (v.first_wheel + i);
    if (found.at(e) >= 0) continue;
    const std::string wheel = v.name + "." + v.wheels[i].name;
    const bool repeated = !summary.events.empty() && summary.events.back().wheel == wheel &&
                          summary.events.back().kind == ContactEventKind::LiftOff &&
                          t - summary.events.back().t_s <= 1e-9 * std::max(1.0, t);
    if (!repeated) summary.events.push_back({ContactEventKind::LiftOff, t, v.contact[i].x_m, wheel});
    lift_off = true;
  }
  // Where the road's slope jumps (onto and off the bridge) the impact keeps the wheels on it. A
  // wheel that needs a tensile impulse from the kink (the road falls away under it, e.g. onto a
  // sagging span), or whose force jumps to tension across the event (no root in between), would
  // leave the road right here. A tensile kink impulse P lifts the wheel for a flight of height
  // P² a / (2 N) (a: ė per unit impulse, N: the force that presses it back after the impact);
  // one below the run's resolution of positions (atol times the deck's deflection scale) is the
  // located crossing's own error: its interpolated beam state is off by about that much. Measured
  // on the 3-span deck with rigid wheels: a wheel entering the unloaded deck P = −0.016 N s,
  // 8e-11 m; the rear wheel onto the tilted deck end −4.5 N s, 6e-6 m.
  // (only there: an interior node is no kink, and the drift of ė is Baumgarte's to correct)
  bool at_end = false;
  for (const auto& [k, i] : rigid_wheels_) at_end = at_end || road_.at_deck_end(vehicles_[k]->contact[i].x_m);
  if (!at_end) {
    if (lift_off && valid) summary.valid_until_s = t;
    return;
  }
  RigidImpactParts parts;
  (void)rigid_impact(t, y, &parts);
  ensure(t, y);
  const double resolved_m = spec_.integrator.atol * (beam_ ? beam_->deflection_scale_m() : 1e-3);
  for (std::size_t r = 0; r < rigid_wheels_.size() && valid && !lift_off; ++r) {
    const auto [k, i] = rigid_wheels_[r];
    const Vehicle& v = *vehicles_[k];
    const WheelContact& c = v.contact[i];
    const auto ri = static_cast<Eigen::Index>(r);
    const double p = parts.from_kink(ri);
    const bool pulled = !spec_.moving_mass && p < 0.0 &&
                        (c.normal_N <= 0.0 || p * p * parts.compliance(ri) / (2.0 * c.normal_N) > resolved_m);
    if (pulled || c.normal_N < 0.0) {
      summary.events.push_back({ContactEventKind::LiftOff, t, c.x_m, v.name + "." + v.wheels[i].name});
      lift_off = true;
    }
  }
  if (lift_off && valid) summary.valid_until_s = t;
}

}  // namespace vbi
