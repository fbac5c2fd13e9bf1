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
  for (const auto& f : load.forces) total += std::abs(f.downward_N);
  return total;
}

const SimulationSpec& checked(const SimulationSpec& spec) {
  if (!spec.beam) throw std::invalid_argument("MovingLoadSystem: no beam (SimulationSpec::beam is null)");
  if (spec.load.kind != MovingSystemKind::Forces) {
    throw std::invalid_argument("MovingLoadSystem: a moving mass runs as a one-wheel vehicle (run_moving_mass)");
  }
  return spec;
}

}  // namespace

MovingLoadSystem::~MovingLoadSystem() = default;

MovingLoadSystem::MovingLoadSystem(const SimulationSpec& spec)
    : spec_(checked(spec)),
      length_(spec_.beam->length_m()),
      beam_(*spec_.beam, spec_.reduction, spec_.probes, load_scale(spec_.load)),
      road_(&beam_, length_, spec_.road_profile),
      n_(beam_.n()),
      scratch_(std::make_unique<BeamDynamics::Shape>()) {
  for (std::size_t index = 0; index < spec_.probes.size(); ++index) {
    const Probe& p = spec_.probes[index];
    if (p.quantity == ProbeQuantity::ContactForce || p.quantity == ProbeQuantity::MassDisplacement) {
      throw std::invalid_argument(fmt::format("probe '{}': {} needs a moving mass", p.name, to_string(p.quantity)));
    }
    if (p.quantity == ProbeQuantity::Moment) {
      throw std::invalid_argument(fmt::format("probe '{}': a bending moment needs integrator.method = \"exact\"", p.name));
    }
    ProbeInfo info;
    info.probe = p;
    info.quantity = to_string(p.quantity);
    info.unit = unit_of(p.quantity);
    info.needs_second_derivative = p.quantity == ProbeQuantity::Acceleration;
    info.deflection = p.quantity == ProbeQuantity::Deflection;
    info.modes_counted = beam_.probe_modes_counted(index);
    infos_.push_back(info);
  }
  scales_ = beam_.scales();
  work_force_.resize(n_);
}

void MovingLoadSystem::accelerations(double t, const ConstVectorRef& y, VectorRef ydot) const {
  const auto d = y.head(n_);
  const auto dv = y.segment(n_, n_);
  ydot.head(n_) = dv;
  // M d̈ = P − C ḋ − K d
  Eigen::VectorXd& f = work_force_;
  beam_.internal_force(d, dv, f);
  const double xr = spec_.load.path.position_m(t);
  BeamDynamics::Shape& s = *scratch_;
  for (const auto& load : spec_.load.forces) {
    const double x = xr + load.offset_m;
    if (!on_beam(x)) continue;
    beam_.shape_at(x, s);
    s.axpy(-load.downward_N, s.w, s.mw, f);
  }
  beam_.apply_inverse_mass(f);
  ydot.segment(n_, n_) = f;
}

void MovingLoadSystem::rhs(double t, const ConstVectorRef& y, VectorRef ydot) {
  accelerations(t, y, ydot);
  if (!ydot.allFinite()) {
    throw std::runtime_error(fmt::format("the beam state became non-finite at t = {:.9g} s", t));
  }
}

std::string MovingLoadSystem::state_name(Eigen::Index i) const { return beam_.coordinate_name(i); }

bool MovingLoadSystem::snapshot(double t, const Vector& y, Snapshot& out) const {
  beam_.deformed_shape(y.head(n_), out);
  const double xr = spec_.load.path.position_m(t);
  // Each force at the beam's surface (the rigid ground off the beam).
  for (std::size_t i = 0; i < spec_.load.forces.size(); ++i) {
    const double x = xr + spec_.load.forces[i].offset_m;
    out.bodies.push_back({fmt::format("force {}", i), x, road_.height_m(x, y.head(n_), *scratch_), 0.0, 0.0});
  }
  return true;
}

void MovingLoadSystem::prepare_newton(double, const ConstVectorRef&, double gamma, NewtonSetup) { beam_newton_.prepare(gamma); }

void MovingLoadSystem::solve_newton(VectorRef b) { beam_newton_.solve(b.head(n_), b.segment(n_, n_)); }

Vector MovingLoadSystem::initial_state() { return Vector::Zero(size()); }

void MovingLoadSystem::loads_now(double t, const Vector&, std::vector<BeamPointLoad>& loads) const {
  loads.clear();
  const double xr = spec_.load.path.position_m(t);
  for (const auto& f : spec_.load.forces) loads.push_back({xr + f.offset_m, 0.0, -f.downward_N});
}

double MovingLoadSystem::probe(std::size_t index, double t, const Vector& y, const Vector& ydot) const {
  if (beam_.probe_corrected(index)) loads_now(t, y, work_loads_);
  return beam_.probe(index, y.head(2 * n_), ydot.head(2 * n_),
                     beam_.probe_corrected(index) ? std::span<const BeamPointLoad>(work_loads_)
                                                  : std::span<const BeamPointLoad>());
}

bool MovingLoadSystem::probe_rate(std::size_t index, double t, const Vector& y, const Vector& ydot,
                                  const Vector& yddot, double& rate) const {
  if (!beam_.has_probe(index)) return false;
  if (beam_.probe_corrected(index)) {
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

std::vector<double> MovingLoadSystem::break_times(double t_end_s) const {
  if (spec_.restart_at_nodes) return break_times();
  const double stop_time = spec_.load.path.stop_time_s();
  if (stop_time < t_end_s) return {stop_time};
  return {};
}

std::vector<double> MovingLoadSystem::break_times() const {
  return load_event_times(spec_.load, spec_.beam->node_x(), spec_.t_end_s);
}

std::pair<double, double> MovingLoadSystem::crossing_window(double) const { return crossing_window(); }

std::pair<double, double> MovingLoadSystem::crossing_window() const {
  return vbi::crossing_window(spec_.load, length_, spec_.t_end_s);
}

}  // namespace vbi
