#include "vbi/simulate/vehicle_bridge_system.hpp"

#include "vehicle_internal.hpp"

#include <Eigen/LU>
#include <Eigen/QR>

#include <variant>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "vbi/mbd/dynamics.hpp"
#include "vbi/mbd/generalized_force.hpp"
#include "vbi/mbd/partitioned_dynamics.hpp"
#include "vbi/mbd/mechanism_probe.hpp"

namespace vbi {

const char* to_string(WheelQuantity q) { return name_of(wheel_quantity_names, q).data(); }

const char* unit_of(WheelQuantity q) {
  switch (q) {
    case WheelQuantity::ContactForce:
    case WheelQuantity::FrictionForce: return "N";
    case WheelQuantity::SlipVelocity: return "m_per_s";
    case WheelQuantity::Overlap:
    case WheelQuantity::ContactX: return "m";
  }
  return "?";
}

using namespace vehicle_detail;

VehicleBridgeSystem::~VehicleBridgeSystem() = default;

VehicleBridgeSystem::VehicleBridgeSystem(const VehicleSimulationSpec& spec)
    : VehicleBridgeSystem(std::make_shared<const VehicleBridgeModel>(spec)) {}

VehicleBridgeSystem::VehicleBridgeSystem(std::shared_ptr<const VehicleBridgeModel> model)
    : model_(std::move(model)),
      spec_(model_->spec()),
      beam_(model_->beam()),
      road_(model_->road()),
      n_(model_->beam_coordinates()),
      size_(model_->size()),
      wheel_count_(model_->wheel_count()),
      rigid_wheels_(model_->rigid_wheels()),
      nodes_(model_->nodes()),
      newton_(std::make_unique<Newton>()) {
  for (std::size_t k = 0; k < model_->vehicle_count(); ++k) {
    vehicles_.push_back(std::make_unique<Vehicle>(model_->vehicle(k), spec_.vehicles[k].name, model_->initial_state(k),
                                                  model_->offset(k), model_->first_wheel(k)));
  }
  if (beam_) newton_->beam = std::make_unique<BeamDynamics::NewtonBlock>(*beam_);
  shapes_.resize(wheel_count_);
  work_force_.resize(n_);
  try {
    solve_static_start();
  } catch (const mbd::ConstraintSolveError& e) {
    // The joints' Newton fails when the weight pushes the bodies past what the links allow: an
    // overload, not a joint defect. Said first; the constraint detail follows.
    throw std::runtime_error(fmt::format(
        "static equilibrium of the vehicles at t = 0 not found: under their weight ({:.4g} N) the bodies move "
        "further than the joints allow, so the vehicle is overloaded for its suspension (or a spring is missing or "
        "too soft): check the masses and the spring stiffnesses [{}]",
        model_->total_weight_N(), e.what()));
  }
  // The warm starts of the configuration solves anchored at the start (after_step moves them).
  ensure_contacts(0.0, initial_);
  for (auto& vp : vehicles_) vp->dynamics->anchor_warm_start();
}

const mbd::Model& VehicleBridgeSystem::vehicle_model(std::size_t k) const { return vehicles_.at(k)->model; }
const mbd::Partition& VehicleBridgeSystem::partition(std::size_t k) const {
  return vehicles_.at(k)->dynamics->partition();
}

std::vector<double> VehicleBridgeSystem::modal_frequencies_Hz() const {
  return beam_ ? beam_->modal_frequencies_Hz() : std::vector<double>{};
}

// ---- one evaluation -------------------------------------------------------------------------

void VehicleBridgeSystem::kinematics(Vehicle& v) const {
  v.read_wheel_centres();
  for (WheelContact& c : v.contact) c.on_beam = road_.on_deck(c.x_m, c.vx);
}

void VehicleBridgeSystem::surface(const ConstVectorRef& d, const ConstVectorRef& dv, std::size_t wheel_index,
                                  WheelContact& c) const {
  const RoadSurface s = road_.surface(c.x_m, c.vx, d, dv, shapes_[wheel_index]);
  c.w = s.height_m;
  c.slope = s.slope;
  c.w_rate = s.height_rate_m_per_s;
  c.u_rate = s.axial_rate_m_per_s;
  c.profile_curvature = s.profile_curvature_per_m;
}

void VehicleBridgeSystem::evaluate_contacts(double t, const ConstVectorRef& y) const {
  const auto d = y.head(n_);
  const auto dv = y.segment(n_, n_);
  for (const auto& vp : vehicles_) {
    Vehicle& v = *vp;
    v.configure(t, y.segment(v.offset, 2 * v.ni));
    kinematics(v);
    for (std::size_t i = 0; i < v.wheels.size(); ++i) surface(d, dv, v.first_wheel + i, v.contact[i]);
    v.update_contacts();
  }
}

void VehicleBridgeSystem::evaluate(double t, const ConstVectorRef& y, Vector* ydot_out) const {
  Vector* const out = ydot_out != nullptr ? ydot_out : &work_rates_[0];
  Vector& ydot = *out;
  if (ydot.size() != size_) ydot.resize(size_);
  const auto d = y.head(n_);
  const auto dv = y.segment(n_, n_);
  // The configurations and contact values of an ensure_contacts() at this (t, y) stand (the
  // root functions' evaluation at an accepted step, before its probes ask for accelerations).
  if (!(contacts_valid_ && cached_at(t, y))) evaluate_contacts(t, y);
  const bool rigid = !rigid_wheels_.empty() && !static_phase_;
  if (rigid) solve_rigid_contacts(t, d, dv);
  for (std::size_t k = 0; k < vehicles_.size(); ++k) {
    Vehicle& v = *vehicles_[k];
    auto zdot = ydot.segment(v.offset, 2 * v.ni);
    if (rigid && rigid_work_->vehicle[k].size() != 0) {
      rigid_vehicle_rates(k, zdot);
    } else {
      v.accelerate(t, zdot, !static_phase_);
    }
  }
  if (n_ > 0) {
    ydot.head(n_) = dv;
    beam_->internal_force(d, dv, work_force_);
    for (const auto& vp : vehicles_) {
      for (std::size_t i = 0; i < vp->wheels.size(); ++i) {
        const WheelContact& c = vp->contact[i];
        if (c.on_beam) BeamDynamics::add_point_load(shapes_[vp->first_wheel + i], -c.tangential_N, -c.normal_N, work_force_);
      }
    }
    beam_->apply_inverse_mass(work_force_, &work_mass_);
    ydot.segment(n_, n_) = work_force_;
  }
  cached_t_ = t;
  cached_y_ = y;
  cache_valid_ = true;
  contacts_valid_ = true;
}

void VehicleBridgeSystem::ensure(double t, const Vector& y) const {
  if (cache_valid_ && cached_at(t, y)) return;
  evaluate(t, y, nullptr);
}

void VehicleBridgeSystem::ensure_contacts(double t, const ConstVectorRef& y) const {
  // (a full evaluation sets contacts_valid_ too)
  if (contacts_valid_ && cached_at(t, y)) return;
  if (!rigid_wheels_.empty()) {
    evaluate(t, y, nullptr);
    return;
  }
  evaluate_contacts(t, y);
  cached_t_ = t;
  cached_y_ = y;
  cache_valid_ = false;
  contacts_valid_ = true;
}

void VehicleBridgeSystem::rhs(double t, const ConstVectorRef& y, VectorRef ydot) {
  Vector& out = work_rates_[1];
  out.resize(size_);
  evaluate(t, y, &out);
  ydot = out;
  if (!ydot.allFinite()) {
    throw std::runtime_error(fmt::format("the vehicle-bridge state became non-finite at t = {:.9g} s", t));
  }
}

// ---- events, probes, partition ------------------------------------------------------------

void VehicleBridgeSystem::set_brackets(double t, const Vector& y) {
  ensure_contacts(t, y);
  for (auto& v : vehicles_) {
    for (std::size_t i = 0; i < v->wheels.size(); ++i) {
      const double x = v->contact[i].x_m;
      v->bracket[i] = static_cast<int>(std::upper_bound(nodes_.begin(), nodes_.end(), x) - nodes_.begin());
    }
  }
}

void VehicleBridgeSystem::events(double t, const ConstVectorRef& y, VectorRef g) {
  ensure_contacts(t, y);
  const bool nodes = beam_ && spec_.restart_at_nodes;
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::Index e = 0;
  for (const auto& v : vehicles_) {
    for (std::size_t i = 0; i < v->wheels.size(); ++i) {
      const WheelContact& c = v->contact[i];
      const int b = v->bracket[i];
      const double lo = nodes && b > 0 ? nodes_[static_cast<std::size_t>(b - 1)] : -inf;
      const double hi = nodes && b < static_cast<int>(nodes_.size()) ? nodes_[static_cast<std::size_t>(b)] : inf;
      // Rigid wheels stay on the surface (δ ≡ 0): their root is the force turning tensile.
      g(e++) = is_rigid(v->wheels[i].law) ? c.normal_N : c.overlap_m;
      g(e++) = std::isfinite(lo) ? c.x_m - lo : 1.0;
      g(e++) = std::isfinite(hi) ? hi - c.x_m : 1.0;
    }
  }
  for (const auto& v : vehicles_) {
    for (std::size_t i = 0; i < v->wheels.size(); ++i) {
      const WheelSpec& w = v->wheels[i];
      if (w.traction == WheelTraction::FreeRolling) continue;
      g(e++) = v->contact[i].slip_m_per_s - w.slip_velocity_m_per_s;
      g(e++) = v->contact[i].slip_m_per_s + w.slip_velocity_m_per_s;
    }
  }
}

Discontinuity VehicleBridgeSystem::event_discontinuity(const std::vector<int>& found) const {
  // (rigid wheels too: at an interior node the beam's surface is C¹, their velocities do not
  // jump, only the accelerations; rigid_events takes an impact only at the deck's ends)
  if (!beam_) return Discontinuity::Jump;
  const auto last_node = static_cast<int>(nodes_.size()) - 1;
  bool kink = false;
  for (const auto& v : vehicles_) {
    for (std::size_t i = 0; i < v->wheels.size(); ++i) {
      const std::size_t e = 3 * (v->first_wheel + i);
      if (found.at(e) != 0) return Discontinuity::Jump;  // the contact opened or closed
      const int b = v->bracket[i];
      for (const auto& [side, node] : {std::pair{1, b - 1}, std::pair{2, b}}) {
        if (found.at(e + static_cast<std::size_t>(side)) == 0) continue;
        if (node <= 0 || node >= last_node) return Discontinuity::Jump;  // onto or off the beam
        kink = true;
      }
    }
  }
  for (std::size_t e = 3 * wheel_count_; e < found.size(); ++e) {
    if (found[e] != 0) return Discontinuity::Jump;  // a wheel starts or stops sliding
  }
  return kink ? Discontinuity::Kink : Discontinuity::Jump;
}

// A jump at an event changes the Jacobians of the vehicles whose wheels it concerns (a contact
// that opened or closed, a wheel onto or off the beam); the others' are as good as before it, so
// the Rebuild that the integrator asks for after the restart takes only theirs anew. Sliding
// starting or stopping, and rigid wheels (one coupled solve), invalidate every block.
void VehicleBridgeSystem::mark_stale_jacobians(const std::vector<int>& found) const {
  Newton& nw = *newton_;
  bool all = !rigid_wheels_.empty() || nw.blocks.size() != vehicles_.size();
  for (std::size_t e = 3 * wheel_count_; e < found.size(); ++e) all = all || found[e] != 0;
  if (all) {
    nw.jacobians_valid = false;
    return;
  }
  for (std::size_t k = 0; k < vehicles_.size(); ++k) {
    const Vehicle& v = *vehicles_[k];
    for (std::size_t e = 3 * v.first_wheel; e < 3 * (v.first_wheel + v.wheels.size()); ++e) {
      if (found.at(e) != 0) nw.blocks[k].stale = true;
    }
  }
  nw.event_rebuild = true;
}

void VehicleBridgeSystem::on_event(double t, Vector& y, const std::vector<int>& found, RunSummary& summary) {
  if (event_discontinuity(found) == Discontinuity::Jump) mark_stale_jacobians(found);
  ensure_contacts(t, y);
  std::size_t e = 0;
  for (const auto& v : vehicles_) {
    for (std::size_t i = 0; i < v->wheels.size(); ++i, e += 3) {
      if (found.at(e) == 0) continue;
      const std::string wheel = v->name + "." + v->wheels[i].name;
      if (is_rigid(v->wheels[i].law)) continue;  // rigid_events below
      // δ' < 0: the wheel leaves the surface; δ' > 0: it lands again. A grazing wheel can
      // repeat a root at the restart point (the root at t0 is masked): report it once.
      const ContactEventKind kind = found[e] < 0 ? ContactEventKind::Separation : ContactEventKind::Recontact;
      bool repeated = false;
      for (auto it = summary.events.rbegin(); it != summary.events.rend(); ++it) {
        if (it->wheel != wheel || it->kind == ContactEventKind::Stop) continue;
        repeated = it->kind == kind && t - it->t_s <= 1e-9 * std::max(1.0, t);
        break;
      }
      if (!repeated) summary.events.push_back({kind, t, v->contact[i].x_m, wheel});
    }
  }
  for (const auto& v : vehicles_) {
    for (std::size_t i = 0; i < v->wheels.size(); ++i) {
      const WheelSpec& w = v->wheels[i];
      if (w.traction == WheelTraction::FreeRolling) continue;
      if (w.traction == WheelTraction::Locked && found.at(e) < 0 && !summary.stop_time_s) {
        summary.stop_time_s = t;
        summary.events.push_back({ContactEventKind::Stop, t, v->contact[i].x_m, v->name + "." + w.name});
      }
      e += 2;
    }
  }
  rigid_events(t, y, found, summary);
  set_brackets(t, y);
  // On the bridge between the crossings of x = 0 and x = L (the brackets, so that a root
  // located exactly at x = L counts as having left).
  bool on = false;
  for (const auto& v : vehicles_) {
    for (const int b : v->bracket) on |= b >= 1 && b < static_cast<int>(nodes_.size());
  }
  if (on && first_on_ < 0.0) first_on_ = t;
  if (!on && first_on_ >= 0.0) last_off_ = t;
  if (on) last_off_ = -1.0;
}

bool VehicleBridgeSystem::after_step(double t, Vector& y, RunSummary& summary) {
  bool changed = false;
  ensure_contacts(t, y);  // the root functions have seen the accepted state: usually a cache hit
  for (auto& vp : vehicles_) {
    Vehicle& v = *vp;
    // The next step's configuration solves start here, whatever is evaluated in between (probes,
    // samples, root searches): a run's answer does not depend on what it is asked to report.
    v.dynamics->anchor_warm_start();
    const int iterations = v.dynamics->max_newton_iterations();
    v.dynamics->reset_newton_monitor();
    // The usual step: the factor of the velocity solve at this configuration shows the current
    // partition healthy, and the full check (three rank-revealing factorisations) cannot switch.
    if (mbd::partition_healthy(v.dynamics->dependent_pivot_ratio(t), iterations, v.repartition)) continue;
    const mbd::PartitionCheck check = mbd::check_partition(v.model, v.dynamics->q(), t, v.dynamics->partition(),
                                                           iterations, false, v.repartition, v.rank_threshold);
    if (!check.change) continue;
    v.dynamics->set_partition(check.best);
    y.segment(v.offset, 2 * v.ni) = v.pack();
    ++summary.repartitions;
    changed = true;
  }
  if (changed) newton_->jacobians_valid = false;
  invalidate_cache();
  return changed;
}

bool VehicleBridgeSystem::recover(double t, Vector& y, RunSummary& summary) {
  bool changed = false;
  try {
    for (auto& vp : vehicles_) {
      Vehicle& v = *vp;
      v.configure(t, y.segment(v.offset, 2 * v.ni));
      const mbd::PartitionCheck check = mbd::check_partition(v.model, v.dynamics->q(), t, v.dynamics->partition(), 0,
                                                             true, v.repartition, v.rank_threshold);
      if (!check.change) continue;
      v.dynamics->set_partition(check.best);
      y.segment(v.offset, 2 * v.ni) = v.pack();
      ++summary.repartitions;
      changed = true;
    }
  } catch (const std::exception&) {
    changed = false;
  }
  newton_->jacobians_valid = false;
  invalidate_cache();
  return changed;
}

std::pair<double, double> VehicleBridgeSystem::crossing_window(double t_end_s) const {
  const double start = first_on_ < 0.0 ? t_end_s : first_on_;
  const double end = first_on_ < 0.0 ? 0.0 : last_off_ < 0.0 ? t_end_s : last_off_;
  return {start, end};
}

std::string VehicleBridgeSystem::state_name(Eigen::Index i) const {
  if (i < 2 * n_ && beam_) return beam_->coordinate_name(i);
  for (std::size_t k = 0; k < vehicles_.size(); ++k) {
    const Vehicle& v = *vehicles_[k];
    if (i >= v.offset && i < v.offset + 2 * v.ni) {
      const Eigen::Index j = i - v.offset;
      const Eigen::Index q = v.dynamics->partition().independent[static_cast<std::size_t>(j % v.ni)];
      return spec_.vehicles[k].name + "." + mbd::coordinate_name(vehicle_model(k), q) + (j >= v.ni ? " rate" : "");
    }
  }
  return CoupledSystem::state_name(i);
}

bool VehicleBridgeSystem::snapshot(double t, const Vector& y, Snapshot& out) const {
  if (beam_) {
    beam_->deformed_shape(y.head(n_), out);
  } else {  // a rigid bridge stays where it is
    for (const double x : spec_.beam->node_x()) {
      out.beam_x_m.push_back(x);
      out.beam_u_m.push_back(0.0);
      out.beam_w_m.push_back(0.0);
    }
  }
  for (std::size_t k = 0; k < vehicles_.size(); ++k) {
    const mbd::Model& model = vehicle_model(k);
    const Eigen::VectorXd q = vehicle_sample(k, t, y, false).q;
    const VehicleSpec& vs = spec_.vehicles[k];
    for (std::size_t b = 0; b < model.bodies.size(); ++b) {
      const auto i = static_cast<Eigen::Index>(3 * b);
      double radius = 0.0;
      for (const WheelSpec& w : vs.wheels) radius = w.body == static_cast<mbd::BodyIndex>(b) ? w.radius_m : radius;
      out.bodies.push_back({vs.name + "." + model.bodies[b].name, q(i), q(i + 1), q(i + 2), radius});
    }
    auto segment = [&](mbd::BodyIndex bi, const mbd::Vec2& si, mbd::BodyIndex bj, const mbd::Vec2& sj) {
      const mbd::Vec2 a = mbd::point_position(q, bi, si), b = mbd::point_position(q, bj, sj);
      out.segments.push_back({a.x(), a.y(), b.x(), b.y()});
    };
    for (const auto& f : model.forces.springs) segment(f.body_i, f.point_i_m, f.body_j, f.point_j_m);
    for (const auto& c : model.constraints) {
      if (const auto* d = std::get_if<mbd::DistanceConstraint>(&c)) segment(d->body_i, d->point_i_m, d->body_j, d->point_j_m);
    }
  }
  return true;
}

double VehicleBridgeSystem::position_m(double t, const Vector& y) const {
  ensure_contacts(t, y);
  return vehicles_.front()->contact.front().x_m;
}

bool VehicleBridgeSystem::loaded(double t, const Vector& y) const {
  ensure_contacts(t, y);
  for (const auto& v : vehicles_) {
    for (const WheelContact& c : v->contact) {
      if (c.on_beam) return true;
    }
  }
  return false;
}

std::optional<double> VehicleBridgeSystem::watched_contact_force(double t, const Vector& y) const {
  ensure_contacts(t, y);
  double least = std::numeric_limits<double>::infinity();
  bool any = false;
  for (const auto& v : vehicles_) {
    for (const WheelContact& c : v->contact) {
      if (spec_.moving_mass && !c.on_beam) continue;  // the mass's: while it is on the beam
      least = std::min(least, c.normal_N);
      any = true;
    }
  }
  if (!any) return std::nullopt;
  return least;
}

mbd::Sample VehicleBridgeSystem::vehicle_sample(std::size_t k, double t, const Vector& y, bool with_residuals) const {
  ensure(t, y);
  const Vehicle& v = *vehicles_.at(k);
  mbd::Sample s;
  s.t = t;
  s.q = v.dynamics->q();
  s.qd = v.dynamics->qd();
  s.qdd = v.dynamics->qdd();
  s.lambda = v.dynamics->lambda();
  if (with_residuals) {
    s.position_residual = mbd::position_residual(v.model, s.q, t);
    s.velocity_residual = mbd::velocity_residual(v.model, s.q, s.qd, t);
  }
  return s;
}

double VehicleBridgeSystem::body_probe(std::size_t k, const MechanismProbe& probe, double t, const Vector& y) const {
  using Q = MechanismQuantity;
  const Q q = probe.quantity;
  const bool kinematic = q == Q::X || q == Q::Y || q == Q::Phi || q == Q::Vx || q == Q::Vy || q == Q::Omega;
  // An independent coordinate of the body's centre (or its angle), or its rate, is an entry of
  // y itself: the configuration solve would copy it (the extremes' refinement asks for rates at
  // interpolated states, each a configuration solve otherwise).
  if (kinematic && (probe.point_m.isZero() || q == Q::Phi || q == Q::Omega)) {
    const bool rate = q == Q::Vx || q == Q::Vy || q == Q::Omega;
    const mbd::Coordinate c = q == Q::X || q == Q::Vx ? mbd::Coordinate::X
                              : q == Q::Y || q == Q::Vy ? mbd::Coordinate::Y
                                                        : mbd::Coordinate::Phi;
    const Vehicle& v = *vehicles_.at(k);
    const Eigen::Index index = mbd::coordinate_index(probe.body, c);
    const auto& independent = v.dynamics->partition().independent;
    for (std::size_t j = 0; j < independent.size(); ++j) {
      if (independent[j] == index) return y[v.offset + (rate ? v.ni : 0) + static_cast<Eigen::Index>(j)];
    }
  }
  if (kinematic) {
    ensure_contacts(t, y);  // (qdd and lambda below are then stale, and not read)
  } else if (rigid_wheels_.empty() && !(cache_valid_ && cached_at(t, y))) {
    // Compliant wheels: a vehicle's accelerations (and reactions) follow from its own
    // configuration and the road under its wheels, so only this vehicle is solved (a train's
    // body-acceleration probe would otherwise solve every car at every sample).
    ensure_contacts(t, y);
    Vehicle& solved = *vehicles_.at(k);
    work_rates_[5].resize(2 * solved.ni);
    solved.accelerate(t, work_rates_[5], !static_phase_);
  } else {
    ensure(t, y);
  }
  const Vehicle& v = *vehicles_.at(k);
  // The sample is reused (no allocation once sized); residuals only when the probe asks.
  mbd::Sample& s = work_sample_;
  s.t = t;
  s.q = v.dynamics->q();
  s.qd = v.dynamics->qd();
  s.qdd = v.dynamics->qdd();
  s.lambda = v.dynamics->lambda();
  const bool residuals = probe.quantity == MechanismQuantity::ConstraintResidual;
  s.position_residual = residuals ? mbd::position_residual(v.model, s.q, t) : 0.0;
  s.velocity_residual = residuals ? mbd::velocity_residual(v.model, s.q, s.qd, t) : 0.0;
  work_probe_.assign(1, probe);
  return mechanism_probe_values(v.model, work_probe_, s).front();
}

const std::vector<WheelContact>& VehicleBridgeSystem::wheels(std::size_t k, double t, const Vector& y) const {
  ensure_contacts(t, y);
  return vehicles_.at(k)->contact;
}

double VehicleBridgeSystem::probe(std::size_t index, double t, const Vector& y, const Vector& ydot) const {
  const VehicleProbe& p = spec_.probes[index];
  switch (p.kind) {
    case VehicleProbeKind::Beam: {
      if (!beam_) return 0.0;
      work_loads_.clear();
      if (beam_->probe_corrected(index)) {
        ensure_contacts(t, y);
        for (const auto& v : vehicles_) {
          for (const WheelContact& c : v->contact) work_loads_.push_back({c.x_m, -c.tangential_N, -c.normal_N});
        }
      }
      return beam_->probe(index, y.head(2 * n_), ydot.head(2 * n_), work_loads_);
    }
    case VehicleProbeKind::Body:
      return body_probe(p.vehicle, p.body, t, y);
    case VehicleProbeKind::Wheel: {
      ensure_contacts(t, y);
      const WheelContact& c = vehicles_[p.vehicle]->contact.at(p.wheel);
      switch (p.wheel_quantity) {
        case WheelQuantity::ContactForce: return c.normal_N;
        case WheelQuantity::FrictionForce: return c.tangential_N;
        case WheelQuantity::SlipVelocity: return c.slip_m_per_s;
        case WheelQuantity::Overlap: return c.overlap_m;
        case WheelQuantity::ContactX: return c.x_m;
      }
    }
  }
  return 0.0;
}

bool VehicleBridgeSystem::probe_rate(std::size_t index, double t, const Vector& y, const Vector& ydot,
                                     const Vector& yddot, double& rate) const {
  const VehicleProbe& p = spec_.probes[index];
  switch (p.kind) {
    case VehicleProbeKind::Beam:
      if (!beam_) {
        rate = 0.0;
        return true;
      }
      if (beam_->probe_corrected(index)) return false;  // the contact forces are not constant
      return beam_->probe_rate(index, ydot.head(2 * n_), yddot.head(2 * n_), {}, {}, rate);
    case VehicleProbeKind::Body: {
      MechanismProbe velocity = p.body;
      switch (p.body.quantity) {
        case MechanismQuantity::X: velocity.quantity = MechanismQuantity::Vx; break;
        case MechanismQuantity::Y: velocity.quantity = MechanismQuantity::Vy; break;
        case MechanismQuantity::Phi: velocity.quantity = MechanismQuantity::Omega; break;
        default: return false;
      }
      rate = body_probe(p.vehicle, velocity, t, y);
      return true;
    }
    case VehicleProbeKind::Wheel:
      if (p.wheel_quantity != WheelQuantity::ContactX) return false;
      ensure_contacts(t, y);
      rate = vehicles_[p.vehicle]->contact.at(p.wheel).vx;
      return true;
  }
  return false;
}

double VehicleBridgeSystem::highest_wheel_hop_Hz() const {
  double highest = 0.0;
  std::size_t index = 0;  // static_loads_ lists every wheel, vehicle by vehicle
  for (const auto& v : vehicles_) {
    for (const WheelSpec& w : v->wheels) {
      const double load = index < static_loads_.size() ? static_loads_[index].downward_N : 0.0;
      ++index;
      if (is_rigid(w.law) || !(load > 0.0)) continue;
      const double k = contact_stiffness_N_per_m(w.law, overlap_under_m(w.law, load));
      const double m = v->model.bodies[static_cast<std::size_t>(w.body)].mass_kg;
      highest = std::max(highest, std::sqrt(k / m) / (2.0 * std::numbers::pi));
    }
  }
  return highest;
}

double VehicleBridgeSystem::mechanical_energy(double t, const Vector& y) const {
  ensure_contacts(t, y);
  double e = beam_ ? beam_->energy(y.head(n_), y.segment(n_, n_)) : 0.0;
  for (const auto& v : vehicles_) {
    e += mbd::kinetic_energy(v->model, v->dynamics->qd()) + mbd::potential_energy(v->model, v->dynamics->q());
    for (std::size_t i = 0; i < v->wheels.size(); ++i) e += contact_potential_J(v->wheels[i].law, v->contact[i].overlap_m);
  }
  return e;
}

RunSummary run_vehicle_simulation(const VehicleSimulationSpec& spec, HistorySink* history,
                                  const std::atomic<bool>* stop, const RunProgress& progress) {
  if (!(spec.t_end_s > 0.0)) throw std::invalid_argument("run: t_end must be > 0");
  if (!(spec.output_interval_s > 0.0)) throw std::invalid_argument("run: the output interval must be > 0");
  const auto wall_start = std::chrono::steady_clock::now();
  std::unique_ptr<VehicleBridgeSystem> system;
  try {
    system = std::make_unique<VehicleBridgeSystem>(spec);
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::runtime_error& e) {
    RunSummary failed;
    failed.status = RunStatus::Failed;
    failed.message = e.what();
    return failed;
  }
  RunControl control{spec.t_end_s, spec.output_interval_s, spec.integrator, {}};
  // (the vehicles' starting speeds: one that speeds up past them has its steps held only by
  // the error test)
  double fastest = 0.0;
  for (const VehicleSpec& v : spec.vehicles) fastest = std::max(fastest, std::abs(v.speed_m_per_s));
  control.integrator.max_step =
      tighter_step_limit(control.integrator.max_step, profile_step_limit_s(spec.road_profile.get(), fastest));
  const std::vector<MovingForce> loads = system->static_axle_loads();
  for (const VehicleProbe& p : spec.probes) {
    std::optional<double> s;
    if (!spec.rigid_bridge && p.kind == VehicleProbeKind::Beam && p.beam.quantity == ProbeQuantity::Deflection) {
      s = static_extreme_deflection(*spec.beam, loads, p.beam.x_m);
      if (*s == 0.0) s.reset();
    }
    control.static_extremes.push_back(s);
  }
  RunSummary summary = run_coupled(*system, control, history, stop, progress);
  summary.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return summary;
}

}  // namespace vbi
