#include "vbi/simulate/moving_load_system.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "vbi/simulate/run.hpp"

namespace vbi {
namespace {

double load_scale(const MovingLoadSpec& load) {
  double total = 0.0;
  if (load.kind == MovingSystemKind::Forces) {
    for (const auto& f : load.forces) total += std::abs(f.downward_N);
  } else {
    total = load.mass_kg * load.gravity_m_per_s2;
  }
  return total;
}

const SimulationSpec& checked(const SimulationSpec& spec) {
  if (spec.load.kind != MovingSystemKind::Forces && spec.load.mass_kg <= 0.0) {
    throw std::invalid_argument("moving mass: mass must be > 0");
  }
  return spec;
}

}  // namespace

MovingLoadSystem::~MovingLoadSystem() = default;

MovingLoadSystem::MovingLoadSystem(const SimulationSpec& spec)
    : spec_(checked(spec)),
      length_(spec.beam.length_m()),
      beam_(spec_.beam, spec_.reduction, spec_.probes, load_scale(spec_.load)),
      road_(&beam_, length_, spec_.road_profile),
      n_(beam_.n()),
      scratch_(std::make_unique<BeamDynamics::Shape>()) {
  for (const Probe& p : spec_.probes) {
    ProbeInfo info;
    info.probe = p;
    info.quantity = to_string(p.quantity);
    info.unit = unit_of(p.quantity);
    info.needs_second_derivative = p.quantity == ProbeQuantity::Acceleration;
    info.deflection = p.quantity == ProbeQuantity::Deflection;
    infos_.push_back(info);
  }
  if (hertz()) {
    const double weight = spec_.load.mass_kg * spec_.load.gravity_m_per_s2;
    const double delta0 = std::cbrt(std::pow(weight / spec_.load.hertz_N_per_m1_5, 2.0));
    hertz_linear_stiffness_ = 1.5 * spec_.load.hertz_N_per_m1_5 * std::sqrt(delta0);
  }
  scales_.resize(size());
  scales_.head(2 * n_) = beam_.scales();
  if (hertz()) {
    scales_(2 * n_) = beam_.deflection_scale_m();
    scales_(2 * n_ + 1) = beam_.deflection_scale_m() * beam_.omega1_rad_per_s();
  }
  work_force_.resize(n_);
  work_shape_.resize(n_);
  work_inverse_.resize(n_);
}

void MovingLoadSystem::accelerations(double t, const ConstVectorRef& y, VectorRef ydot, double* contact) const {
  const auto d = y.head(n_);
  const auto dv = y.segment(n_, n_);
  auto dd = ydot.segment(n_, n_);
  ydot.head(n_) = dv;
  // f = P − C ḋ − K d
  Eigen::VectorXd& f = work_force_;
  beam_.internal_force(d, dv, f);
  const MovingPath& path = spec_.load.path;
  const double xr = path.position_m(t);
  BeamDynamics::Shape& s = *scratch_;
  double force = 0.0;
  switch (spec_.load.kind) {
    case MovingSystemKind::Forces:
      for (const auto& load : spec_.load.forces) {
        const double x = xr + load.offset_m;
        if (!on_beam(x)) continue;
        beam_.shape_at(x, s);
        s.axpy(-load.downward_N, s.w, s.mw, f);
      }
      beam_.apply_inverse_mass(f);
      dd = f;
      break;
    case MovingSystemKind::MassContinuous: {
      const double m = spec_.load.mass_kg;
      const double g = spec_.load.gravity_m_per_s2;
      const RoadSurface z = road_.surface(xr, d, dv, s);
      const double v = path.velocity_m_per_s(t);
      const double a = path.acceleration_at(t);
      if (!z.on_deck) {
        beam_.apply_inverse_mass(f);
        dd = f;
        force = m * (g + v * v * z.profile_curvature_per_m + a * z.slope);  // carried by rigid ground
        break;
      }
      const double g_eff = g + 2.0 * v * s.dot(s.dw, s.mdw, dv) +
                           v * v * (s.dot(s.ddw, s.mddw, d) + z.profile_curvature_per_m) + a * z.slope;
      s.axpy(-m * g_eff, s.w, s.mw, f);
      beam_.apply_inverse_mass(f);  // u = M⁻¹ (f − m b g_eff)
      Eigen::VectorXd& b = work_shape_;
      b.setZero();
      s.axpy(1.0, s.w, s.mw, b);
      Eigen::VectorXd& minv_b = work_inverse_;
      minv_b = b;
      beam_.apply_inverse_mass(minv_b);
      const double btu = b.dot(f);
      const Eigen::VectorXd acc = f - minv_b * (m * btu / (1.0 + m * b.dot(minv_b)));
      dd = acc;
      force = m * (g_eff + b.dot(acc));
      break;
    }
    case MovingSystemKind::MassHertz: {
      const double m = spec_.load.mass_kg;
      const double z = y(2 * n_);
      const double delta = road_.height_m(xr, d, s) - z;
      force = delta > 0.0 ? spec_.load.hertz_N_per_m1_5 * delta * std::sqrt(delta) : 0.0;
      if (on_beam(xr)) s.axpy(-force, s.w, s.mw, f);
      beam_.apply_inverse_mass(f);
      dd = f;
      ydot(2 * n_) = y(2 * n_ + 1);
      ydot(2 * n_ + 1) = force / m - spec_.load.gravity_m_per_s2;
      break;
    }
  }
  if (contact != nullptr) *contact = force;
}

void MovingLoadSystem::rhs(double t, const ConstVectorRef& y, VectorRef ydot) {
  accelerations(t, y, ydot, nullptr);
  if (!ydot.allFinite()) {
    throw std::runtime_error(fmt::format("the beam state became non-finite at t = {:.9g} s", t));
  }
}

std::string MovingLoadSystem::state_name(Eigen::Index i) const {
  if (i < 2 * n_) return beam_.coordinate_name(i);
  return i == 2 * n_ ? "mass y" : "mass y rate";
}

bool MovingLoadSystem::snapshot(double t, const Vector& y, Snapshot& out) const {
  beam_.deformed_shape(y.head(n_), out);
  const double xr = spec_.load.path.position_m(t);
  // Each contact point at the beam's surface (the rigid ground off the beam); a Hertz mass at
  // its own height.
  auto surface = [&](double x) { return road_.height_m(x, y.head(n_), *scratch_); };
  if (spec_.load.kind == MovingSystemKind::Forces) {
    for (std::size_t i = 0; i < spec_.load.forces.size(); ++i) {
      const double x = xr + spec_.load.forces[i].offset_m;
      out.bodies.push_back({fmt::format("force {}", i), x, surface(x), 0.0, 0.0});
    }
  } else {
    out.bodies.push_back({"mass", xr, hertz() ? y(2 * n_) : surface(xr), 0.0, 0.0});
  }
  return true;
}

void MovingLoadSystem::events(double t, const ConstVectorRef& y, VectorRef g) {
  if (spec_.load.kind == MovingSystemKind::MassContinuous) {
    Vector ydot(size());
    double force = 0.0;
    accelerations(t, y, ydot, &force);
    g(0) = force;
  } else if (hertz()) {
    const double xr = spec_.load.path.position_m(t);
    g(0) = road_.height_m(xr, y.head(n_), *scratch_) - y(2 * n_);
  }
}

double MovingLoadSystem::contact_force(double t, const Vector& y) const {
  if (spec_.load.kind == MovingSystemKind::Forces) return 0.0;
  Vector ydot(size());
  double force = 0.0;
  accelerations(t, y, ydot, &force);
  return force;
}

void MovingLoadSystem::prepare_newton(double, const ConstVectorRef&, double gamma) {
  gamma_ = gamma;
  beam_newton_.prepare(gamma);
}

void MovingLoadSystem::solve_newton(VectorRef b) {
  beam_newton_.solve(b.head(n_), b.segment(n_, n_));
  if (hertz()) {
    // The mass's own 2x2 block with the linearised contact stiffness k: z̈ ≈ −(k/m) z.
    const double k_over_m = hertz_linear_stiffness_ / spec_.load.mass_kg;
    const double z = b(2 * n_), zv = b(2 * n_ + 1);
    const double det = 1.0 + gamma_ * gamma_ * k_over_m;
    const double x1 = (z + gamma_ * zv) / det;
    b(2 * n_) = x1;
    b(2 * n_ + 1) = zv - gamma_ * k_over_m * x1;
  }
}

Vector MovingLoadSystem::initial_state() {
  Vector y = Vector::Zero(size());
  if (hertz()) {
    // At rest on the rigid approach, statically compressed: δ₀ = (m g / K_H)^{2/3}.
    const double weight = spec_.load.mass_kg * spec_.load.gravity_m_per_s2;
    y(2 * n_) = -std::pow(weight / spec_.load.hertz_N_per_m1_5, 2.0 / 3.0);
    y(2 * n_) += road_.profile(spec_.load.path.position_m(0.0)).height_m;  // on the road's profile there
  }
  return y;
}

void MovingLoadSystem::loads_now(double t, const Vector& y, std::vector<BeamPointLoad>& loads) const {
  loads.clear();
  const double xr = spec_.load.path.position_m(t);
  if (spec_.load.kind == MovingSystemKind::Forces) {
    for (const auto& f : spec_.load.forces) loads.push_back({xr + f.offset_m, 0.0, -f.downward_N});
  } else {
    loads.push_back({xr, 0.0, -contact_force(t, y)});
  }
}

double MovingLoadSystem::probe(std::size_t index, double t, const Vector& y, const Vector& ydot) const {
  switch (spec_.probes[index].quantity) {
    case ProbeQuantity::ContactForce:
      return contact_force(t, y);
    case ProbeQuantity::MassDisplacement: {
      if (hertz()) return y(2 * n_);
      return road_.height_m(spec_.load.path.position_m(t), y.head(n_), *scratch_);
    }
    default:
      break;
  }
  if (beam_.probe_corrected(index)) loads_now(t, y, work_loads_);
  return beam_.probe(index, y.head(2 * n_), ydot.head(2 * n_),
                     beam_.probe_corrected(index) ? std::span<const BeamPointLoad>(work_loads_)
                                                  : std::span<const BeamPointLoad>());
}

bool MovingLoadSystem::probe_rate(std::size_t index, double t, const Vector& y, const Vector& ydot,
                                  const Vector& yddot, double& rate) const {
  if (!beam_.has_probe(index)) return false;
  if (beam_.probe_corrected(index)) {
    if (spec_.load.kind != MovingSystemKind::Forces) return false;
    loads_now(t, y, work_loads_);
    work_speeds_.assign(work_loads_.size(), spec_.load.path.velocity_m_per_s(t));
  } else {
    work_loads_.clear();
    work_speeds_.clear();
  }
  return beam_.probe_rate(index, ydot.head(2 * n_), yddot.head(2 * n_), work_loads_, work_speeds_, rate);
}

bool MovingLoadSystem::loaded(double t, const Vector&) const {
  const auto [start, end] = crossing_window();
  return t >= start * (1 - 1e-12) && t <= end * (1 + 1e-12);
}

std::optional<double> MovingLoadSystem::watched_contact_force(double t, const Vector& y) const {
  if (spec_.load.kind == MovingSystemKind::Forces || !on_beam(spec_.load.path.position_m(t))) return std::nullopt;
  return contact_force(t, y);
}

void MovingLoadSystem::on_event(double t, Vector&, const std::vector<int>& found, RunSummary& summary) {
  const double x = spec_.load.path.position_m(t);
  if (spec_.load.kind == MovingSystemKind::MassContinuous) {
    if (!summary.valid_until_s) {
      summary.events.push_back({ContactEventKind::LiftOff, t, x, ""});
      summary.valid_until_s = t;
    }
  } else {
    // δ' < 0: the mass leaves the surface; δ' > 0: it lands again.
    summary.events.push_back({found.at(0) < 0 ? ContactEventKind::Separation : ContactEventKind::Recontact, t, x, ""});
  }
}

std::vector<double> MovingLoadSystem::break_times(double t_end_s) const {
  if (spec_.restart_at_nodes) return break_times();
  const double stop_time = spec_.load.path.stop_time_s();
  if (stop_time < t_end_s) return {stop_time};
  return {};
}

std::vector<double> MovingLoadSystem::break_times() const {
  return load_event_times(spec_.load, spec_.beam.node_x(), spec_.t_end_s);
}

std::pair<double, double> MovingLoadSystem::crossing_window(double) const { return crossing_window(); }

std::pair<double, double> MovingLoadSystem::crossing_window() const {
  return vbi::crossing_window(spec_.load, length_, spec_.t_end_s);
}

}  // namespace vbi
