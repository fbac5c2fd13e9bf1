// [[vehicles]], [bridge] and the probes of a vehicle case → VehicleCase; and the run it
// describes. The only code that knows the TOML layout of vehicles (docs/case-format.md).

#include "vehicle_reader.hpp"

#include "profile_reader.hpp"
#include "vbi/case/run_plan.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <optional>
#include <tuple>
#include <utility>

#include <fmt/format.h>

#include "multibody_reader.hpp"
#include "vbi/loads/moving_load.hpp"
#include "vbi/vehicle/builders.hpp"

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

// The normal law of a wheel (contact, stiffness or materials, damping) from `w`, which is a
// [[vehicles.wheels]] table or, for a built vehicle, the [[vehicles]] table itself.
void read_wheel_law(TableReader& w, WheelSpec& s, ContactLaw fallback) {
  const ContactLaw law = w.enum_or("contact", contact_law_names, fallback);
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
}

// braking, friction, slip_velocity, torque (and, when `mount` is given, the mount key).
void read_wheel_traction(TableReader& w, WheelSpec& s, const MultibodyTables* m) {
  s.traction = w.enum_or("braking", wheel_traction_names, WheelTraction::FreeRolling);
  if (is_rigid(s.law) && s.traction != WheelTraction::FreeRolling) {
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
    if (m != nullptr) {
      s.mount = m->names.body(w, "mount", false, mbd::BodyIndex{0});
      if (s.mount == s.body) w.fail("mount", "must be another body (the one the wheel is locked to or driven from)");
    } else if (w.has("mount")) {
      w.fail("mount", "a built vehicle's wheels are locked to or driven from the body they hang from");
    }
    if (s.traction == WheelTraction::Torque) {
      s.drive_torque_N_m = w.quantity("torque", dim::moment, Range::any());
    } else if (w.has("torque")) {
      w.fail("torque", "only for braking = \"torque\"");
    }
  }
}

WheelSpec read_wheel(TableReader& w, const MultibodyTables& m) {
  WheelSpec s;
  s.body = m.names.body(w, "body", false);
  s.name = name_of(w, m.names.bodies()[static_cast<std::size_t>(s.body)], "wheel");
  s.radius_m = w.quantity("radius", dim::length, Range::positive());
  read_wheel_law(w, s, ContactLaw::Hertz);
  read_wheel_traction(w, s, &m);
  w.finish();
  return s;
}

const std::vector<std::string> vehicle_types{"multibody", "sprung_mass", "quarter_car", "half_car", "railcar", "train"};

// A value for both axles, or [front, rear].
std::pair<double, double> front_rear(TableReader& t, std::string_view key, units::Dimension d, Range r,
                                     std::optional<double> fallback) {
  if (!t.has(key)) {
    if (fallback) return {*fallback, *fallback};
    t.fail_here(fmt::format(": missing required key '{}' (one value for both axles, or [front, rear])", key));
  }
  const std::vector<double> v = t.quantity_list(key, d, r);
  if (v.size() == 1) return {v[0], v[0]};
  if (v.size() != 2) t.fail(key, "expected one value (both axles) or two, [front, rear]");
  return {v[0], v[1]};
}

RailcarParameters read_railcar(TableReader& c) {
  RailcarParameters p;
  p.body_mass_kg = c.quantity("body_mass", dim::mass, Range::positive());
  p.body_pitch_inertia_kg_m2 = c.quantity("body_pitch_inertia", dim::moment_of_inertia, Range::positive());
  p.bogie_mass_kg = c.quantity("bogie_mass", dim::mass, Range::positive());
  p.bogie_pitch_inertia_kg_m2 = c.quantity("bogie_pitch_inertia", dim::moment_of_inertia, Range::positive());
  p.wheelset_mass_kg = c.quantity("wheelset_mass", dim::mass, Range::positive());
  p.bogie_spacing_m = c.quantity("bogie_spacing", dim::length, Range::positive());
  p.axle_spacing_m = c.quantity("axle_spacing", dim::length, Range::positive());
  if (!(p.axle_spacing_m < p.bogie_spacing_m)) {
    c.fail("axle_spacing", fmt::format("must be less than bogie_spacing = {} m (the two bogies' wheelsets would "
                                       "overlap)",
                                       p.bogie_spacing_m));
  }
  p.primary_stiffness_N_per_m = c.quantity("primary_stiffness", dim::stiffness, Range::positive());
  p.primary_damping_N_s_per_m = c.quantity_or("primary_damping", dim::damping, 0.0, Range::non_negative());
  p.secondary_stiffness_N_per_m = c.quantity("secondary_stiffness", dim::stiffness, Range::positive());
  p.secondary_damping_N_s_per_m = c.quantity_or("secondary_damping", dim::damping, 0.0, Range::non_negative());
  if (auto d = c.optional_quantity("centre_of_mass", dim::length, Range{0.0, p.bogie_spacing_m, false, false})) {
    p.centre_of_mass_m = *d;
  }
  p.length_m = c.quantity_or("length", dim::length, 0.0, Range::positive());
  if (c.has("length") && !(p.length_m >= p.bogie_spacing_m)) {
    c.fail("length", fmt::format("must be at least bogie_spacing = {} m (coupler to coupler)", p.bogie_spacing_m));
  }
  if (auto f = c.optional_quantity("front_overhang", dim::length, Range::non_negative())) {
    if (!c.has("length")) c.fail("front_overhang", "needs the car's 'length' (it places the car behind)");
    if (*f + p.bogie_spacing_m > p.length_m) {
      c.fail("front_overhang", fmt::format("the front overhang and bogie_spacing = {} m exceed length = {} m", p.bogie_spacing_m,
                                           p.length_m));
    }
    p.front_overhang_m = *f;
  }
  return p;
}

// The cars of a railcar (count) or a train ([[vehicles.cars]], each with its own count).
std::vector<RailcarParameters> read_cars(TableReader& v, const std::string& type) {
  std::vector<RailcarParameters> cars;
  auto add = [&](TableReader& t, const RailcarParameters& p, bool last_table) {
    const long long count = t.integer_or("count", 1, 1, 10000);
    if ((count > 1 || !last_table) && !(p.length_m > 0.0)) {
      t.fail_here(fmt::format(": missing required key 'length' (m, coupler to coupler): {} places the next car "
                              "behind this one",
                              t.key_path("length")));
    }
    for (long long k = 0; k < count; ++k) cars.push_back(p);
  };
  if (type == "railcar") {
    if (v.has("cars")) v.fail("cars", "only for type = \"train\" (a railcar is one car, repeated by 'count')");
    add(v, read_railcar(v), true);
  } else {
    for (const char* key : {"body_mass", "body_pitch_inertia", "bogie_mass", "bogie_pitch_inertia", "wheelset_mass",
                            "bogie_spacing", "axle_spacing", "primary_stiffness", "primary_damping",
                            "secondary_stiffness", "secondary_damping", "centre_of_mass", "length",
                            "front_overhang", "count"}) {
      if (v.has(key)) v.fail(key, "belongs to a car of the train: give it in [[vehicles.cars]]");
    }
    auto tables = v.tables("cars");
    if (tables.empty()) {
      v.fail_here(fmt::format(": a train needs its cars, front to rear ([[{}]], each a railcar's keys)", v.key_path("cars")));
    }
    for (std::size_t k = 0; k < tables.size(); ++k) {
      const RailcarParameters p = read_railcar(tables[k]);
      add(tables[k], p, k + 1 == tables.size());
      tables[k].finish();
    }
  }
  for (std::size_t k = 0; k < cars.size(); ++k) cars[k].name = fmt::format("car{}", k + 1);
  return cars;
}

// One [[vehicles]] table as the run takes it: one VehicleSpec, or, for a train (or a railcar with
// count > 1), one per car (out.vehicles[first .. first + count)), each with the same number of
// bodies, joints and wheels. `tables` holds the names probes read: the vehicle's own, or the
// whole train's ("car2.body", "car2.wheelset1").
struct VehicleGroup {
  std::string name;
  std::size_t first = 0, count = 1;
  MultibodyTables tables;
  std::size_t bodies_per_car = 0, joints_per_car = 0, wheels_per_car = 0;
  std::vector<std::string> wheel_names;
  bool built = false;  ///< by a builder (type other than "multibody")
  /// type = "railcar" or "train": the cars' parameters, their wheels' template and gravity (what
  /// the rail check's modal interaction model builds its linear cars from).
  std::vector<RailcarParameters> railcars;
  WheelSpec wheel;
  double gravity_m_per_s2 = 0.0;
};

// [[vehicles]] type = "sprung_mass", "quarter_car", "half_car", "railcar", "train": the builder's
// keys, the common ones and the wheels' (vbi/vehicle/builders.hpp).
std::vector<VehicleSpec> read_built_vehicle(TableReader& v, const std::string& type, const std::string& name,
                                            VehicleGroup& group, const SourceLocation& file) {
  for (const char* key : {"bodies", "joints", "forces", "wheels", "ground", "solver"}) {
    if (v.has(key)) {
      v.fail(key, fmt::format("only for type = \"multibody\" (a {} builds its own bodies, joints, suspension and "
                              "wheels)",
                              type));
    }
  }
  VehicleBasics basics;
  basics.name = name;
  basics.start_m = v.quantity_or("start", dim::length, 0.0, Range::any());
  basics.speed_m_per_s = v.quantity("speed", dim::speed, Range::closed(0.0, 1000.0));
  basics.static_start = v.boolean_or("static_start", true);
  if (v.node("gravity") != nullptr) {
    const std::vector<double> gv = v.quantity_list("gravity", dim::acceleration, Range::any());
    if (gv.size() != 2) v.fail("gravity", "expected two numbers [gx, gy] in m/s^2");
    if (gv[0] != 0.0 || !(gv[1] < 0.0)) {
      v.fail("gravity", fmt::format("a {} is built standing on level ground: give [0, -g] with g > 0", type));
    }
    basics.gravity_m_per_s2 = -gv[1];
  }
  WheelSpec& wheel = basics.wheel;  // every wheel's: the builder names and places each
  wheel = WheelSpec{};
  wheel.radius_m = v.quantity("radius", dim::length, Range::positive());
  const ContactLaw fallback = type == "sprung_mass"                           ? ContactLaw::Rigid
                              : type == "quarter_car" || type == "half_car" ? ContactLaw::Linear
                                                                            : ContactLaw::Hertz;
  read_wheel_law(v, wheel, fallback);
  read_wheel_traction(v, wheel, nullptr);

  group.built = true;
  VehicleSpec spec;  // the vehicle, or the whole train for its names
  std::vector<VehicleSpec> cars_out;
  try {
    if (type == "sprung_mass") {
      SprungMassParameters p;
      p.mass_kg = v.quantity("mass", dim::mass, Range::positive());
      p.stiffness_N_per_m = v.quantity("suspension_stiffness", dim::stiffness, Range::positive());
      p.damping_N_s_per_m = v.quantity_or("suspension_damping", dim::damping, 0.0, Range::non_negative());
      p.wheel_mass_kg = v.quantity_or("wheel_mass", dim::mass, 1e-5 * p.mass_kg, Range::positive());
      v.finish();
      spec = build_sprung_mass(basics, p);
    } else if (type == "quarter_car") {
      QuarterCarParameters p;
      p.sprung_mass_kg = v.quantity("sprung_mass", dim::mass, Range::positive());
      p.unsprung_mass_kg = v.quantity("unsprung_mass", dim::mass, Range::positive());
      p.suspension_stiffness_N_per_m = v.quantity("suspension_stiffness", dim::stiffness, Range::positive());
      p.suspension_damping_N_s_per_m = v.quantity_or("suspension_damping", dim::damping, 0.0, Range::non_negative());
      v.finish();
      spec = build_quarter_car(basics, p);
    } else if (type == "half_car") {
      HalfCarParameters p;
      p.body_mass_kg = v.quantity("body_mass", dim::mass, Range::positive());
      p.body_pitch_inertia_kg_m2 = v.quantity("body_pitch_inertia", dim::moment_of_inertia, Range::positive());
      p.wheelbase_m = v.quantity("wheelbase", dim::length, Range::positive());
      p.centre_of_mass_m = v.quantity("centre_of_mass", dim::length, Range{0.0, p.wheelbase_m, false, false});
      std::tie(p.front_unsprung_mass_kg, p.rear_unsprung_mass_kg) =
          front_rear(v, "unsprung_mass", dim::mass, Range::positive(), std::nullopt);
      std::tie(p.front_suspension_stiffness_N_per_m, p.rear_suspension_stiffness_N_per_m) =
          front_rear(v, "suspension_stiffness", dim::stiffness, Range::positive(), std::nullopt);
      std::tie(p.front_suspension_damping_N_s_per_m, p.rear_suspension_damping_N_s_per_m) =
          front_rear(v, "suspension_damping", dim::damping, Range::non_negative(), 0.0);
      v.finish();
      spec = build_half_car(basics, p);
    } else {
      const std::vector<RailcarParameters> cars = read_cars(v, type);
      v.finish();
      group.railcars = cars;
      group.wheel = basics.wheel;
      group.gravity_m_per_s2 = basics.gravity_m_per_s2;
      if (type == "railcar" && cars.size() == 1) {
        spec = build_railcar(basics, cars.front());
      } else {
        spec = build_train(basics, cars);
        cars_out = build_train_cars(basics, cars);
      }
    }
  } catch (const VehicleBuildError& e) {
    throw CaseError(file, v.path(), fmt::format(": {}", e.what()));
  }
  // The names probes resolve against: every body (no named points) and every joint.
  MultibodyTables& m = group.tables;
  m.model = spec.model;
  m.initial = spec.initial;
  for (const mbd::Body& b : spec.model.bodies) m.names.add_body(b.name, {});
  for (const mbd::Constraint& c : spec.model.constraints) m.names.add_joint(mbd::name_of(c));
  for (const WheelSpec& w : spec.wheels) group.wheel_names.push_back(w.name);
  if (cars_out.empty()) {
    cars_out.push_back(std::move(spec));
  } else {
    // One vehicle per car: the cars do not interact, and a vehicle's multibody solve is dense.
    group.count = cars_out.size();
    group.bodies_per_car = cars_out.front().model.bodies.size();
    group.joints_per_car = cars_out.front().model.constraints.size();
    group.wheels_per_car = cars_out.front().wheels.size();
  }
  return cars_out;
}

std::vector<VehicleSpec> read_vehicle(TableReader& v, std::size_t index, VehicleGroup& group, const SourceLocation& file) {
  const std::string name = name_of(v, fmt::format("vehicle{}", index), "vehicle");
  group.name = name;
  // Bodies given by hand (today's form) are type = "multibody", the default.
  const std::string type = v.choice_or("type", vehicle_types, "multibody");
  if (type != "multibody") return read_built_vehicle(v, type, name, group, file);
  MultibodyTables& m = group.tables;
  VehicleSpec spec;
  spec.name = name;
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
  for (const WheelSpec& w : spec.wheels) group.wheel_names.push_back(w.name);
  std::vector<VehicleSpec> out;
  out.push_back(std::move(spec));
  return out;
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
  std::vector<VehicleGroup> groups;
  std::vector<std::string> vehicle_names;
  auto vehicles = top.tables("vehicles");
  groups.resize(vehicles.size());
  for (std::size_t k = 0; k < vehicles.size(); ++k) {
    std::vector<VehicleSpec> specs = read_vehicle(vehicles[k], k, groups[k], file);
    if (std::find(vehicle_names.begin(), vehicle_names.end(), groups[k].name) != vehicle_names.end()) {
      vehicles[k].fail("name", "another vehicle already has this name");
    }
    vehicle_names.push_back(groups[k].name);
    groups[k].first = out.vehicles.size();
    const bool built = groups[k].built;
    for (VehicleSpec& v : specs) {
      out.vehicles.push_back(std::move(v));
      out.table.push_back(k);
      out.built.push_back(built);
    }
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
      // body = "ice3.car2.body" (or wheel, joint) without a `vehicle` key names the vehicle before
      // the first dot, when the rest names one of its bodies (wheels, joints) and the whole does
      // not name one of the first vehicle's: read the probe again with the rest as the key's value.
      std::optional<std::size_t> named_vehicle;
      std::optional<toml::table> rewritten_table;
      std::optional<TableReader> rewritten;
      if (!t.has("vehicle") && !groups.empty()) {
        const bool wheel = value_of(wheel_quantity_names, quantity).has_value();
        for (const char* key : {"body", "wheel", "joint"}) {
          const toml::node* n = t.raw().get(key);
          if (n == nullptr || !n->is_string() || (std::string_view(key) == "wheel") != wheel) continue;
          const std::string& text = n->as_string()->get();
          const auto names_in = [&](const VehicleGroup& g) {
            if (std::string_view(key) == "wheel") return g.wheel_names;
            if (std::string_view(key) == "body") return g.tables.names.bodies();
            std::vector<std::string> joints;
            for (const mbd::Constraint& c : g.tables.model.constraints) joints.push_back(mbd::name_of(c));
            return joints;
          };
          const auto in = [](const std::vector<std::string>& list, const std::string& x) {
            return std::find(list.begin(), list.end(), x) != list.end();
          };
          if (in(names_in(groups.front()), text)) break;
          const auto dot = text.find('.');
          if (dot == std::string::npos) break;
          const auto k = std::find(vehicle_names.begin(), vehicle_names.end(), text.substr(0, dot));
          if (k == vehicle_names.end()) break;
          const std::string rest = text.substr(dot + 1);
          if (!in(names_in(groups[static_cast<std::size_t>(k - vehicle_names.begin())]), rest)) break;
          named_vehicle = static_cast<std::size_t>(k - vehicle_names.begin());
          rewritten_table = t.raw();
          rewritten_table->insert_or_assign(key, rest);
          rewritten.emplace(*rewritten_table, t.path(), t.file());
          (void)rewritten->choice_or("quantity", all_quantities, "deflection");
          break;
        }
      }
      TableReader& r = rewritten ? *rewritten : t;
      const VehicleGroup& group =
          groups.at(named_vehicle ? *named_vehicle : find_named(r, "vehicle", vehicle_names, "vehicle", std::size_t{0}));
      p.vehicle = group.first;
      if (const auto w = value_of(wheel_quantity_names, quantity)) {
        p.kind = VehicleProbeKind::Wheel;
        p.wheel_quantity = *w;
        const toml::node* n = r.node("name");
        if (n == nullptr || !n->is_string()) r.fail_here(": every probe needs a 'name' (a string)");
        p.beam.name = n->as_string()->get();
        if (!is_identifier(p.beam.name)) r.fail("name", "use letters, digits and '_' only (it becomes a CSV column name)");
        p.wheel = find_named(r, "wheel", group.wheel_names, "wheel", std::nullopt);
        if (group.count > 1) {  // "car3.wheelset2": the third car's second wheel
          p.vehicle += p.wheel / group.wheels_per_car;
          p.wheel %= group.wheels_per_car;
        }
        r.finish();
      } else {
        p.kind = VehicleProbeKind::Body;
        p.body = read_multibody_probes({r}, group.tables).front();
        p.beam.name = p.body.name;
        if (group.count > 1) {  // "car3.body": the third car's body; a joint's car for reactions
          const bool reaction = p.body.quantity == MechanismQuantity::ReactionX ||
                                p.body.quantity == MechanismQuantity::ReactionY ||
                                p.body.quantity == MechanismQuantity::ReactionMoment;
          const std::size_t car = reaction ? p.body.joint / group.joints_per_car
                                           : static_cast<std::size_t>(std::max(p.body.body, 0)) / group.bodies_per_car;
          p.vehicle += car;
          if (p.body.body != mbd::ground) {
            p.body.body = static_cast<mbd::BodyIndex>(static_cast<std::size_t>(p.body.body) % group.bodies_per_car);
          }
          p.body.joint %= group.joints_per_car;
        }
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

std::vector<RailInteractionTrain> read_interaction_trains(TableReader& rail) {
  std::vector<RailInteractionTrain> out;
  const toml::node* list_node = rail.node("interaction_trains");
  if (list_node == nullptr) return out;
  const std::string key = rail.key_path("interaction_trains");
  const auto* list = list_node->as_array();
  if (list == nullptr || list->empty()) {
    rail.fail("interaction_trains", "expected a list of train files, e.g. [\"trains/ice3.toml\"] (each with a [[vehicles]] "
                                    "type = \"train\")");
  }
  for (const auto& item : *list) {
    const auto* text = item.as_string();
    if (text == nullptr) rail.fail_node(item, key, "expected a train file's path (a string)");
    std::filesystem::path p(text->get());
    if (p.is_relative()) p = std::filesystem::path(rail.file().file).parent_path() / p;
    const std::string path = p.lexically_normal().string();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(p, ec)) {
      rail.fail_node(item, key, fmt::format("cannot open the train file {} (a case file with a [[vehicles]] type = \"train\")",
                                            path));
    }
    constexpr std::uintmax_t max_bytes = 16u << 20;  // as read_case_text
    if (std::filesystem::file_size(p, ec) > max_bytes) rail.fail_node(item, key, fmt::format("{} is larger than 16 MiB", path));
    std::ifstream in(p, std::ios::binary);
    if (!in) rail.fail_node(item, key, fmt::format("cannot open the train file {}", path));
    std::ostringstream bytes;
    bytes << in.rdbuf();
    const std::string train_text = bytes.str();
    toml::table root;
    try {
      root = toml::parse(train_text, path);
    } catch (const toml::parse_error& e) {
      const auto& src = e.source();
      throw CaseError(SourceLocation{path, static_cast<int>(src.begin.line), static_cast<int>(src.begin.column)}, "",
                      fmt::format("TOML syntax error: {}", e.description()));
    }
    const SourceLocation file{path, 0, 0};
    TableReader top(root, "", file);  // only [[vehicles]] is read: no finish()
    std::vector<TableReader> vehicles = top.tables("vehicles");
    if (vehicles.size() != 1) {
      rail.fail_node(item, key,
                     vehicles.empty() ? fmt::format("{} has no [[vehicles]]: a train file holds one [[vehicles]] type = "
                                                    "\"train\" (see cases/trains/)",
                                                    path)
                                      : fmt::format("{} has {} [[vehicles]]: a train file holds one train", path,
                                                    vehicles.size()));
    }
    const toml::node* type = vehicles.front().raw().get("type");
    const std::string type_name = type != nullptr && type->is_string() ? type->as_string()->get() : "multibody";
    if (type_name != "train" && type_name != "railcar") {
      rail.fail_node(item, key, fmt::format("{}: its [[vehicles]] is of type \"{}\", not a train (type = \"train\" or "
                                            "\"railcar\")",
                                            path, type_name));
    }
    VehicleGroup group;
    RailInteractionTrain train;
    train.cars = read_vehicle(vehicles.front(), 0, group, file);
    train.name = group.name;
    train.railcars = group.railcars;
    train.wheel = group.wheel;
    train.gravity_m_per_s2 = group.gravity_m_per_s2;
    train.source_file = path;
    train.key = key;
    for (const RailInteractionTrain& other : out) {
      if (other.name == train.name) {
        rail.fail_node(item, key, fmt::format("{}: another interaction train is named \"{}\" (the names label the "
                                              "columns): give its [[vehicles]] another name",
                                              path, train.name));
      }
    }
    out.push_back(std::move(train));
  }
  return out;
}

}  // namespace vbi::detail

namespace vbi {

VehicleSimulationSpec make_vehicle_simulation(const CaseSpec& spec,
                                              const std::shared_ptr<const BeamModel>& beam_model) {
  const SourceLocation where{spec.info.source_file, 0, 0};
  if (!spec.vehicles) throw CaseError(where, "", "no [[vehicles]]: nothing drives on the beam");
  if (!beam_model) throw CaseError(where, "", "make_vehicle_simulation: no beam (null)");
  const BeamModel& beam = *beam_model;
  if (!spec.vehicles->rigid_bridge) check_beam_is_held(spec, beam, true);
  VehicleSimulationSpec sim;
  sim.beam = beam_model;  // shared, not copied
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
