// [[vehicles]], [bridge] and the probes of a vehicle case → VehicleCase; and the run it
// describes. The only code that knows the TOML layout of vehicles (docs/case-format.md).

#include "vehicle_reader.hpp"

#include "profile_reader.hpp"
#include "vbi/case/run_plan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <fmt/format.h>

#include "multibody_reader.hpp"
#include "vbi/loads/moving_load.hpp"

namespace vbi::detail {
namespace {

namespace dim = units::dim;

// Table 2 of the paper: steel wheel on a steel beam (the moving mass uses the same defaults).
constexpr double table2_E_wheel = 206.0e9, table2_nu_wheel = 0.29, table2_E_beam = 205.6e9, table2_nu_beam = 0.30;

// The beam's probe quantities (the others in probe_quantity_names belong to a moving mass).
std::vector<std::string> beam_quantities() {
  std::vector<std::string> names;
  for (const auto& e : probe_quantity_names) {
    if (e.value != ProbeQuantity::ContactForce && e.value != ProbeQuantity::MassDisplacement &&
        e.value != ProbeQuantity::Moment) {  // a moment is the exact method's, for moving forces
      names.emplace_back(e.name);
    }
  }
  return names;
}

bool is_identifier(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
  });
}

std::string name_of(TableReader& t, const std::string& fallback, const char* what) {
  std::string name = t.string_or("name", fallback);
  if (!is_identifier(name)) t.fail("name", fmt::format("a {} name uses letters, digits and '_' only", what));
  return name;
}

WheelSpec read_wheel(TableReader& w, const MultibodyTables& m) {
  WheelSpec s;
  s.body = m.names.body(w, "body", false);
  s.name = name_of(w, m.names.bodies()[static_cast<std::size_t>(s.body)], "wheel");
  s.radius_m = w.quantity("radius", dim::length, Range::positive());
  const ContactLaw law = w.enum_or("contact", contact_law_names, ContactLaw::Hertz);
  if (law == ContactLaw::Rigid) {
    s.law = RigidContact{};
    for (const char* key : {"stiffness", "damping", "E_wheel", "E_beam", "poisson_wheel", "poisson_beam"}) {
      if (w.has(key)) w.fail(key, "not for contact = \"rigid\" (the wheel stays on the surface)");
    }
  } else if (law == ContactLaw::Hertz) {
    if (auto k = w.optional_quantity("stiffness", dim::hertz_stiffness, Range::positive())) {
      s.law = HertzContact{*k};
      for (const char* key : {"E_wheel", "E_beam", "poisson_wheel", "poisson_beam"}) {
        if (w.has(key)) w.fail(key, "give either 'stiffness' or the materials, not both");
      }
    } else {
      const double E1 = w.quantity_or("E_wheel", dim::pressure, table2_E_wheel, Range::positive());
      const double n1 = w.quantity_or("poisson_wheel", dim::dimensionless, table2_nu_wheel, Range{-1.0, 0.5, false, false});
      const double E2 = w.quantity_or("E_beam", dim::pressure, table2_E_beam, Range::positive());
      const double n2 = w.quantity_or("poisson_beam", dim::dimensionless, table2_nu_beam, Range{-1.0, 0.5, false, false});
      s.law = HertzContact{hertz_constant(E1, n1, E2, n2, s.radius_m)};
    }
  } else {
    s.law = LinearContact{w.quantity("stiffness", dim::stiffness, Range::positive())};
    for (const char* key : {"E_wheel", "E_beam", "poisson_wheel", "poisson_beam"}) {
      if (w.has(key)) w.fail(key, "only for contact = \"hertz\"");
    }
  }
  s.damping_N_s_per_m = w.quantity_or("damping", dim::damping, 0.0, Range::non_negative());
  s.traction = w.enum_or("braking", wheel_traction_names, WheelTraction::FreeRolling);
  if (law == ContactLaw::Rigid && s.traction != WheelTraction::FreeRolling) {
    w.fail("braking", "rigid contact is for free-rolling wheels (braking and drive torques need \"hertz\" or "
                      "\"linear\" contact)");
  }
  if (s.traction == WheelTraction::FreeRolling) {
    for (const char* key : {"friction", "slip_velocity", "mount", "torque"}) {
      if (w.has(key)) w.fail(key, "only for braking = \"locked\" or \"torque\" (a free wheel has no tangential force)");
    }
  } else {
    s.friction_coefficient = w.quantity("friction", dim::dimensionless, Range::non_negative());
    s.slip_velocity_m_per_s = w.quantity_or("slip_velocity", dim::speed, 1e-3, Range::positive());
    s.mount = m.names.body(w, "mount", false, mbd::BodyIndex{0});
    if (s.mount == s.body) w.fail("mount", "must be another body (the one the wheel is locked to or driven from)");
    if (s.traction == WheelTraction::Torque) {
      s.drive_torque_N_m = w.quantity("torque", dim::moment, Range::any());
    } else if (w.has("torque")) {
      w.fail("torque", "only for braking = \"torque\"");
    }
  }
  w.finish();
  return s;
}

VehicleSpec read_vehicle(TableReader& v, std::size_t index, MultibodyTables& m, const SourceLocation& file) {
  VehicleSpec spec;
  spec.name = name_of(v, fmt::format("vehicle{}", index), "vehicle");
  const double start = v.quantity_or("start", dim::length, 0.0, Range::any());
  // 1000 m/s (3600 km/h): three times the fastest train; the multibody start solves nothing sane beyond.
  spec.speed_m_per_s = v.quantity("speed", dim::speed, Range::closed(0.0, 1000.0));
  spec.static_start = v.boolean_or("static_start", true);
  if (v.node("gravity") != nullptr) {
    const std::vector<double> g = v.quantity_list("gravity", dim::acceleration, Range::any());
    if (g.size() != 2) v.fail("gravity", "expected two numbers [gx, gy] in m/s^2");
    m.model.gravity_m_per_s2 = {g[0], g[1]};
  }
  read_ground(v, m);
  read_bodies(v, m);
  // Body x is measured from `start`: shift the initial positions before joints and forces
  // read them (driving profiles start where the body is).
  for (std::size_t b = 0; b < m.model.bodies.size(); ++b) {
    m.initial.q[mbd::coordinate_index(static_cast<mbd::BodyIndex>(b), mbd::Coordinate::X)] += start;
  }
  read_joints(v, m);
  read_forces(v, m);
  auto wheels = v.tables("wheels");
  if (wheels.empty()) v.fail_here(fmt::format(": a vehicle needs at least one wheel ([[{}]])", v.key_path("wheels")));
  for (auto& w : wheels) {
    WheelSpec s = read_wheel(w, m);
    for (const WheelSpec& other : spec.wheels) {
      if (other.body == s.body) w.fail("body", "another wheel is already on this body");
      if (other.name == s.name) w.fail("name", "another wheel already has this name");
    }
    spec.wheels.push_back(s);
  }
  if (auto solver = v.table("solver")) {
    spec.newton.tolerance = solver->quantity_or("newton_tolerance", dim::length, 1e-12, Range::positive());
    spec.newton.max_iterations = static_cast<int>(solver->integer_or("newton_max_iterations", 25, 1, 1000));
    spec.repartition.min_relative_pivot_ratio =
        solver->quantity_or("repartition_pivot_ratio", dim::dimensionless, 0.1, Range{0.0, 1.0, true, false});
    spec.repartition.max_newton_iterations =
        static_cast<int>(solver->integer_or("repartition_newton_iterations", 5, 1, 1000));
    solver->finish();
  }
  v.finish();
  try {
    mbd::validate(m.model);
  } catch (const mbd::ModelError& e) {
    throw CaseError(file, v.path(), fmt::format(": {}", e.what()));
  }
  spec.model = m.model;
  spec.initial = m.initial;
  return spec;
}

std::size_t find_named(TableReader& t, std::string_view key, const std::vector<std::string>& names, const char* what,
                       std::optional<std::size_t> fallback) {
  const toml::node* n = t.node(key);
  if (n == nullptr) {
    if (fallback) return *fallback;
    t.fail_here(fmt::format(": missing required key '{}' (a {} name)", key, what));
  }
  if (!n->is_string()) t.fail_node(*n, t.key_path(key), fmt::format("expected a {} name (a string)", what));
  const std::string& name = n->as_string()->get();
  const auto it = std::find(names.begin(), names.end(), name);
  if (it != names.end()) return static_cast<std::size_t>(it - names.begin());
  const std::string suggestion = closest_match(name, names);
  std::string list;
  for (const auto& s : names) list += (list.empty() ? "" : ", ") + s;
  t.fail_node(*n, t.key_path(key),
              suggestion.empty() ? fmt::format("unknown {} '{}' ({}s: {})", what, name, what, list)
                                 : fmt::format("unknown {} '{}'; did you mean '{}'?", what, name, suggestion));
}

}  // namespace

VehicleCase read_vehicle_case(TableReader& top, const SourceLocation& file, double default_probe_x_m,
                              const BeamProbeReader& beam_probes) {
  VehicleCase out;
  if (auto bridge = top.table("bridge")) {
    out.rigid_bridge = bridge->boolean_or("rigid", false);
    bridge->finish();
  }
  std::vector<MultibodyTables> tables;
  std::vector<std::string> vehicle_names;
  auto vehicles = top.tables("vehicles");
  tables.resize(vehicles.size());
  for (std::size_t k = 0; k < vehicles.size(); ++k) {
    VehicleSpec v = read_vehicle(vehicles[k], k, tables[k], file);
    if (std::find(vehicle_names.begin(), vehicle_names.end(), v.name) != vehicle_names.end()) {
      vehicles[k].fail("name", "another vehicle already has this name");
    }
    vehicle_names.push_back(v.name);
    out.vehicles.push_back(std::move(v));
  }

  const std::vector<std::string> beam = beam_quantities();
  std::vector<std::string> all_quantities = beam;
  for (const auto& names : {names_of(wheel_quantity_names), names_of(mechanism_quantity_names)}) {
    all_quantities.insert(all_quantities.end(), names.begin(), names.end());
  }
  std::vector<std::string> names;
  for (TableReader& t : top.tables("probes")) {
    const std::string quantity = t.choice_or("quantity", all_quantities, "deflection");
    VehicleProbe p;
    if (std::find(beam.begin(), beam.end(), quantity) != beam.end()) {
      p.kind = VehicleProbeKind::Beam;
      p.beam = beam_probes({t}).front();
    } else {
      p.vehicle = find_named(t, "vehicle", vehicle_names, "vehicle", std::size_t{0});
      if (const auto w = value_of(wheel_quantity_names, quantity)) {
        p.kind = VehicleProbeKind::Wheel;
        p.wheel_quantity = *w;
        const toml::node* n = t.node("name");
        if (n == nullptr || !n->is_string()) t.fail_here(": every probe needs a 'name' (a string)");
        p.beam.name = n->as_string()->get();
        if (!is_identifier(p.beam.name)) t.fail("name", "use letters, digits and '_' only (it becomes a CSV column name)");
        std::vector<std::string> wheel_names;
        for (const WheelSpec& s : out.vehicles[p.vehicle].wheels) wheel_names.push_back(s.name);
        p.wheel = find_named(t, "wheel", wheel_names, "wheel", std::nullopt);
        t.finish();
      } else {
        p.kind = VehicleProbeKind::Body;
        p.body = read_multibody_probes({t}, tables[p.vehicle]).front();
        p.beam.name = p.body.name;
      }
    }
    p.beam.x_m = p.kind == VehicleProbeKind::Beam ? p.beam.x_m : std::nan("");
    if (std::find(names.begin(), names.end(), p.beam.name) != names.end()) {
      t.fail("name", "another probe already has this name");
    }
    names.push_back(p.beam.name);
    out.probes.push_back(p);
  }
  if (out.probes.empty()) {
    VehicleProbe p;
    p.beam = {"midspan", ProbeQuantity::Deflection, default_probe_x_m};
    out.probes.push_back(p);
  }
  return out;
}

}  // namespace vbi::detail

namespace vbi {

VehicleSimulationSpec make_vehicle_simulation(const CaseSpec& spec, const BeamModel& beam) {
  const SourceLocation where{spec.info.source_file, 0, 0};
  if (!spec.vehicles) throw CaseError(where, "", "no [[vehicles]]: nothing drives on the beam");
  if (!spec.vehicles->rigid_bridge) check_beam_is_held(spec, beam, true);
  VehicleSimulationSpec sim;
  sim.beam = beam;
  sim.rigid_bridge = spec.vehicles->rigid_bridge;
  sim.reduction = spec.reduction;
  sim.vehicles = spec.vehicles->vehicles;
  sim.integrator = spec.integrator;
  sim.probes = spec.vehicles->probes;
  sim.restart_at_nodes = spec.restart_at_nodes;
  for (const VehicleSpec& v : sim.vehicles) {
    for (const WheelSpec& w : v.wheels) {
      if (is_rigid(w.law) &&
          (sim.integrator.method == IntegrationMethod::Bdf || sim.integrator.method == IntegrationMethod::GeneralizedAlpha) &&
          sim.integrator.linear == LinearSolverKind::SystemProvided) {
        if (!spec.integrator_linear_given) {  // the default then: the dense Jacobian models it
          sim.integrator.linear = LinearSolverKind::DenseDifferenceQuotient;
          continue;
        }
        throw CaseError(where, "integrator.linear",
                        ": rigid wheel contact couples the wheel forces algebraically, which vbi's structured "
                        "Newton solve does not model: use integrator.linear = \"dense\" with BDF, or the Adams "
                        "method");
      }
    }
  }
  // Default end: the last wheel leaves the bridge at the vehicles' initial speeds, plus as long
  // again for free vibration. A braked or parked vehicle needs output.t_end.
  double enter = std::numeric_limits<double>::infinity(), leave = 0.0;
  bool known = true;
  for (const VehicleSpec& v : sim.vehicles) {
    for (const WheelSpec& w : v.wheels) {
      const double x0 = v.initial.q[mbd::coordinate_index(w.body, mbd::Coordinate::X)];
      if (w.traction != WheelTraction::FreeRolling || !(v.speed_m_per_s > 0.0)) known = false;
      if (!known) break;
      enter = std::min(enter, x0 >= 0.0 ? 0.0 : -x0 / v.speed_m_per_s);
      leave = std::max(leave, (beam.length_m() - x0) / v.speed_m_per_s);
    }
  }
  if (spec.output.t_end_s) {
    sim.t_end_s = *spec.output.t_end_s;
  } else if (known && leave > 0.0) {
    sim.t_end_s = leave + spec.output.after_exit_s.value_or(leave - std::min(enter, leave));
  } else {
    throw CaseError(where, "output.t_end",
                    ": a vehicle that brakes, is driven by a torque or starts at rest has no known crossing time: "
                    "give output.t_end");
  }
  sim.output_interval_s = spec.output.interval_s.value_or(sim.t_end_s / spec.output.samples);
  check_run_plan(spec, sim.t_end_s, sim.output_interval_s, sim.probes.size(), 1 + 2 * sim.probes.size());
  const auto [first, last] = detail::contact_extent(sim);
  sim.road_profile = detail::build_case_profile(spec.profile, first, last, where);
  return sim;
}

}  // namespace vbi
