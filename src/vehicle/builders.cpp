// The vehicle builders (vbi/vehicle/builders.hpp): bodies, links, suspension pairs and wheels at
// rest in static equilibrium on flat rigid ground.

#include "vbi/vehicle/builders.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "vbi/mbd/driving_profile.hpp"

namespace vbi {
namespace {

using mbd::BodyIndex;
using mbd::Vec2;

void require_positive(double v, const char* field) {
  if (!(v > 0.0) || !std::isfinite(v)) throw VehicleBuildError(fmt::format("{} = {} must be > 0 and finite", field, v));
}
void require_non_negative(double v, const char* field) {
  if (!(v >= 0.0) || !std::isfinite(v)) throw VehicleBuildError(fmt::format("{} = {} must be >= 0 and finite", field, v));
}

// The drawn half-height of a suspension pair: at least 0.5 m and twice the static deflection, so
// that the tension spring's free length h - F/k stays above h/2.
double pair_height(double static_force_N, double stiffness_N_per_m) {
  return std::max(0.5, 2.0 * static_force_N / stiffness_N_per_m);
}

// The height of an upper body carried by two suspensions whose lower centres sit at `heights`
// (different static overlaps): their mean weighted by the static forces. Under the upper body's
// pitch θ the suspension springs tilt and push the lower body along x with F θ, which its link
// returns to the upper body at the lower centre's height Δy (the links are horizontal): a
// pitch stiffness Σ F Δy that this height makes zero.
double balanced_height(const double (&forces)[2], const double (&heights)[2]) {
  return (forces[0] * heights[0] + forces[1] * heights[1]) / (forces[0] + forces[1]);
}

// Bodies, links, suspension and wheels appended to one VehicleSpec.
class Assembly {
 public:
  explicit Assembly(const VehicleBasics& basics) : basics_(basics) {
    require_positive(basics.wheel.radius_m, "wheel radius");
    require_non_negative(basics.speed_m_per_s, "speed");
    require_non_negative(basics.wheel.damping_N_s_per_m, "contact damping");
    if (!std::isfinite(basics.start_m)) throw VehicleBuildError("start must be finite");
    spec_.name = basics.name;
    spec_.speed_m_per_s = basics.speed_m_per_s;
    spec_.static_start = basics.static_start;
    spec_.model.gravity_m_per_s2 = Vec2(0.0, -basics.gravity_m_per_s2);
    spec_.initial.q.resize(0);
    spec_.initial.qd.resize(0);
  }

  [[nodiscard]] double g() const { return basics_.gravity_m_per_s2; }
  [[nodiscard]] double radius() const { return basics_.wheel.radius_m; }

  /// The height of a wheel centre carrying `load_N` (R less the static overlap).
  [[nodiscard]] double wheel_centre_height(double load_N) const {
    return basics_.wheel.radius_m - overlap_under_m(basics_.wheel.law, load_N);
  }

  BodyIndex body(const std::string& name, double mass_kg, double inertia_kg_m2, const Vec2& position) {
    spec_.model.bodies.push_back(mbd::Body{name, mass_kg, inertia_kg_m2});
    const auto n = mbd::coordinate_count(spec_.model);
    spec_.initial.q.conservativeResize(n);
    spec_.initial.qd.conservativeResize(n);
    const auto b = static_cast<BodyIndex>(spec_.model.bodies.size() - 1);
    mbd::set_body(spec_.initial, b, position, 0.0);
    return b;
  }

  /// Moves the bodies from `first` on by dx along the road.
  void shift_bodies(BodyIndex first, double dx) {
    for (auto b = first; b < static_cast<BodyIndex>(spec_.model.bodies.size()); ++b) {
      spec_.initial.q[mbd::coordinate_index(b, mbd::Coordinate::X)] += dx;
    }
  }

  [[nodiscard]] Vec2 position(BodyIndex b) const {
    return {spec_.initial.q[mbd::coordinate_index(b, mbd::Coordinate::X)],
            spec_.initial.q[mbd::coordinate_index(b, mbd::Coordinate::Y)]};
  }

  /// A rigid horizontal link from the lower body's centre to the point of the upper body below
  /// (or above) its centre at the lower centre's height. The centres differ in height by the
  /// difference of static wheel overlaps only (mm), so the upper body's pitch drags the lower
  /// one along x with that lever: m Δh², below 1e-6 of any pitch inertia.
  void link(const std::string& name, BodyIndex lower, BodyIndex upper) {
    const Vec2 point(0.0, position(lower).y() - position(upper).y());
    const double d = std::abs(position(lower).x() - position(upper).x());
    spec_.model.constraints.emplace_back(mbd::DistanceConstraint{name, lower, Vec2::Zero(), upper, point, d});
  }

  /// A suspension of stiffness k, damping c carrying `static_force_N` from `lower` (its centre) up
  /// to `upper`: two vertical spring-dampers k/2, c/2 to the upper body's points h above
  /// (compression) and h below (tension) the lower centre, each carrying half the force.
  void suspension(const std::string& name, BodyIndex lower, BodyIndex upper, double k, double c, double static_force_N) {
    const double h = pair_height(static_force_N, k);
    const Vec2 rel = position(lower) - position(upper);  // the lower centre in the upper body's frame (phi = 0)
    const double deflection = static_force_N / k;        // of each half: (F/2) / (k/2)
    mbd::SpringDamperActuator top{name + "_top", lower, Vec2::Zero(), upper, rel + Vec2(0.0, h), h + deflection,
                                  0.5 * k, 0.5 * c, 0.0};
    mbd::SpringDamperActuator bottom{name + "_bottom", lower, Vec2::Zero(), upper, rel - Vec2(0.0, h), h - deflection,
                                     0.5 * k, 0.5 * c, 0.0};
    spec_.model.forces.springs.push_back(top);
    spec_.model.forces.springs.push_back(bottom);
  }

  /// A single vertical spring-damper from the lower centre to the upper centre (no pitch to tilt it).
  void spring(const std::string& name, BodyIndex lower, BodyIndex upper, double k, double c, double static_force_N) {
    const double length = (position(upper) - position(lower)).norm();
    spec_.model.forces.springs.push_back(
        mbd::SpringDamperActuator{name, lower, Vec2::Zero(), upper, Vec2::Zero(), length + static_force_N / k, k, c, 0.0});
  }

  /// A rigid link between two body points (at their initial distance).
  void link_points(const std::string& name, BodyIndex i, const Vec2& pi, BodyIndex j, const Vec2& pj) {
    const double d = (mbd::point_position(spec_.initial.q, i, pi) - mbd::point_position(spec_.initial.q, j, pj)).norm();
    spec_.model.constraints.emplace_back(mbd::DistanceConstraint{name, i, pi, j, pj, d});
  }

  /// Body i's centre slides along the vertical through body j's point pj, without turning.
  void guide(const std::string& name, BodyIndex i, BodyIndex j, const Vec2& pj) {
    spec_.model.constraints.emplace_back(mbd::TranslationalJoint{name, i, Vec2::Zero(), j, pj, Vec2(0.0, 1.0), 0.0});
  }

  /// Body i turns on body j about their common centre.
  void hub(const std::string& name, BodyIndex i, BodyIndex j) {
    spec_.model.constraints.emplace_back(mbd::RevoluteJoint{name, i, Vec2::Zero(), j, Vec2::Zero()});
  }

  void hold_pitch(const std::string& name, BodyIndex b) {
    spec_.model.constraints.emplace_back(
        mbd::AbsoluteConstraint{name, b, mbd::Coordinate::Phi, mbd::DrivingProfile::constant(0.0)});
  }

  void wheel(BodyIndex b, BodyIndex mount) {
    WheelSpec w = basics_.wheel;
    w.name = spec_.model.bodies[static_cast<std::size_t>(b)].name;
    w.body = b;
    w.mount = mount;
    spec_.wheels.push_back(w);
  }

  VehicleSpec finish() {
    spec_.initial.qd.setZero();
    try {
      mbd::validate(spec_.model);
    } catch (const mbd::ModelError& e) {
      throw VehicleBuildError(e.what());
    }
    return std::move(spec_);
  }

 private:
  VehicleBasics basics_;
  VehicleSpec spec_;
};

// One railcar into the assembly, its leading axle at x_lead; `prefix` "" or "car1.". Built with
// its leading axle at x = 0, then moved to x_lead: its links' lengths and its springs' points come
// from the car's own geometry only, never from where it stands, so equal cars of a train are
// equal to the last bit and share one model in a run.
void add_railcar(Assembly& a, const RailcarParameters& p, double x_lead, const std::string& prefix) {
  require_positive(p.body_mass_kg, "body_mass");
  require_positive(p.body_pitch_inertia_kg_m2, "body_pitch_inertia");
  require_positive(p.bogie_mass_kg, "bogie_mass");
  require_positive(p.bogie_pitch_inertia_kg_m2, "bogie_pitch_inertia");
  require_positive(p.wheelset_mass_kg, "wheelset_mass");
  require_positive(p.bogie_spacing_m, "bogie_spacing");
  require_positive(p.axle_spacing_m, "axle_spacing");
  require_positive(p.primary_stiffness_N_per_m, "primary_stiffness");
  require_non_negative(p.primary_damping_N_s_per_m, "primary_damping");
  require_positive(p.secondary_stiffness_N_per_m, "secondary_stiffness");
  require_non_negative(p.secondary_damping_N_s_per_m, "secondary_damping");
  if (!(p.axle_spacing_m < p.bogie_spacing_m)) {
    throw VehicleBuildError(fmt::format("axle_spacing = {} m must be less than bogie_spacing = {} m (the bogies' "
                                        "wheelsets would overlap)",
                                        p.axle_spacing_m, p.bogie_spacing_m));
  }
  const double S = p.bogie_spacing_m, s = p.axle_spacing_m;
  const double d = std::isnan(p.centre_of_mass_m) ? 0.5 * S : p.centre_of_mass_m;
  if (!(d > 0.0 && d < S)) {
    throw VehicleBuildError(fmt::format("centre_of_mass = {} m must lie between the bogie centres (0 to {} m)", d, S));
  }
  const double g = a.g();
  // Static loads: the body on the secondaries by the lever rule, each bogie on its two primaries.
  const double secondary[2] = {p.body_mass_kg * g * (S - d) / S, p.body_mass_kg * g * d / S};
  double primary[2], wheel_y[2];
  for (int k = 0; k < 2; ++k) {
    primary[k] = 0.5 * (secondary[k] + p.bogie_mass_kg * g);
    wheel_y[k] = a.wheel_centre_height(primary[k] + p.wheelset_mass_kg * g);
  }
  const double bogie_x[2] = {-0.5 * s, -0.5 * s - S};
  const double body_x = bogie_x[0] - d;
  const BodyIndex body = a.body(prefix + "body", p.body_mass_kg, p.body_pitch_inertia_kg_m2,
                                Vec2(body_x, balanced_height(secondary, wheel_y)));
  const char* bogie_names[2] = {"front_bogie", "rear_bogie"};
  BodyIndex bogies[2];
  for (int k = 0; k < 2; ++k) {
    bogies[k] = a.body(prefix + bogie_names[k], p.bogie_mass_kg, p.bogie_pitch_inertia_kg_m2, Vec2(bogie_x[k], wheel_y[k]));
  }
  BodyIndex wheelsets[4];
  for (int w = 0; w < 4; ++w) {
    const int k = w / 2;
    const double x = bogie_x[k] + (w % 2 == 0 ? 0.5 * s : -0.5 * s);
    // A wheelset spins: its polar inertia (a disc's, m R² / 2) only enters its free spin and a
    // locked brake.
    wheelsets[w] = a.body(fmt::format("{}wheelset{}", prefix, w + 1), p.wheelset_mass_kg,
                          0.5 * p.wheelset_mass_kg * a.radius() * a.radius(), Vec2(x, wheel_y[k]));
  }
  for (int k = 0; k < 2; ++k) {
    a.link(prefix + bogie_names[k] + "_link", bogies[k], body);
    a.suspension(prefix + bogie_names[k] + "_secondary", bogies[k], body, p.secondary_stiffness_N_per_m,
                 p.secondary_damping_N_s_per_m, secondary[k]);
  }
  for (int w = 0; w < 4; ++w) {
    const int k = w / 2;
    a.link(fmt::format("{}wheelset{}_link", prefix, w + 1), wheelsets[w], bogies[k]);
    a.suspension(fmt::format("{}wheelset{}_primary", prefix, w + 1), wheelsets[w], bogies[k],
                 p.primary_stiffness_N_per_m, p.primary_damping_N_s_per_m, primary[k]);
  }
  for (int w = 0; w < 4; ++w) a.wheel(wheelsets[w], bogies[w / 2]);
  a.shift_bodies(body, x_lead);
}

}  // namespace

double front_overhang_of(const RailcarParameters& car) {
  return std::isnan(car.front_overhang_m) ? 0.5 * (car.length_m - car.bogie_spacing_m) : car.front_overhang_m;
}

VehicleSpec build_moving_mass(const VehicleBasics& basics, const MovingMassParameters& p, double ground_height_m) {
  require_positive(p.mass_kg, "mass");
  require_positive(basics.wheel.radius_m, "radius");
  VehicleSpec v;
  v.name = basics.name;
  mbd::Model& m = v.model;
  m.gravity_m_per_s2 = Vec2(0.0, -basics.gravity_m_per_s2);
  m.bodies = {mbd::Body{"mass", p.mass_kg, 1.0}};  // its angle is held: the inertia never acts
  m.constraints.emplace_back(mbd::AbsoluteConstraint{"path", 0, mbd::Coordinate::X, p.path});
  m.constraints.emplace_back(mbd::AbsoluteConstraint{"upright", 0, mbd::Coordinate::Phi, mbd::DrivingProfile::constant(0.0)});
  WheelSpec w = basics.wheel;
  w.name = "wheel";
  w.body = 0;
  w.mount = 0;
  const double weight = p.mass_kg * basics.gravity_m_per_s2;
  const double overlap = is_rigid(w.law) ? 0.0 : overlap_under_m(w.law, weight);
  v.initial = mbd::zero_state(m);
  mbd::set_body(v.initial, 0, Vec2(basics.start_m, w.radius_m + ground_height_m - overlap), 0.0);
  v.speed_m_per_s = basics.speed_m_per_s;
  v.static_start = basics.static_start;
  v.wheels = {w};
  return v;
}

VehicleSpec build_sprung_mass(const VehicleBasics& basics, const SprungMassParameters& p) {
  require_positive(p.mass_kg, "mass");
  require_positive(p.stiffness_N_per_m, "suspension_stiffness");
  require_non_negative(p.damping_N_s_per_m, "suspension_damping");
  require_positive(p.wheel_mass_kg, "wheel_mass");
  Assembly a(basics);
  const double g = a.g();
  const double part = 0.5 * p.wheel_mass_kg;  // the axle and the wheel
  const double R = basics.wheel.radius_m;
  const double y_wheel = a.wheel_centre_height((p.mass_kg + p.wheel_mass_kg) * g);
  const double h = std::max(0.5, 2.0 * p.mass_kg * g / p.stiffness_N_per_m);
  const double x = basics.start_m;
  const BodyIndex mass = a.body("mass", p.mass_kg, p.mass_kg * 0.25, Vec2(x, y_wheel + h));
  const BodyIndex axle = a.body("axle", part, 0.5 * part * R * R, Vec2(x, y_wheel));
  const BodyIndex wheel = a.body("wheel", part, 0.5 * part * R * R, Vec2(x, y_wheel));
  // As cases/yang_yau_1997.toml: the axle slides vertically under the mass, the wheel turns on it,
  // the mass only moves vertically.
  a.guide("guide", axle, mass, Vec2(0.0, -h));
  a.hub("hub", wheel, axle);
  a.hold_pitch("no_pitch", mass);
  a.spring("spring", axle, mass, p.stiffness_N_per_m, p.damping_N_s_per_m, p.mass_kg * g);
  a.wheel(wheel, axle);
  return a.finish();
}

VehicleSpec build_quarter_car(const VehicleBasics& basics, const QuarterCarParameters& p) {
  require_positive(p.sprung_mass_kg, "sprung_mass");
  require_positive(p.unsprung_mass_kg, "unsprung_mass");
  require_positive(p.suspension_stiffness_N_per_m, "suspension_stiffness");
  require_non_negative(p.suspension_damping_N_s_per_m, "suspension_damping");
  Assembly a(basics);
  const double g = a.g();
  const double R = basics.wheel.radius_m;
  const double y_wheel = a.wheel_centre_height((p.sprung_mass_kg + p.unsprung_mass_kg) * g);
  const double static_force = p.sprung_mass_kg * g;
  const double h = std::max(0.5, 2.0 * static_force / p.suspension_stiffness_N_per_m);
  const double x = basics.start_m;
  const BodyIndex body = a.body("body", p.sprung_mass_kg, p.sprung_mass_kg * 0.25, Vec2(x, y_wheel + h));
  const BodyIndex wheel = a.body("wheel", p.unsprung_mass_kg, 0.5 * p.unsprung_mass_kg * R * R, Vec2(x, y_wheel));
  // The body's pitch is held, so the link may sit at the wheel centre's height: from a body point
  // 1 m behind the wheel centre, horizontal.
  a.hold_pitch("no_pitch", body);
  a.link_points("link", wheel, Vec2::Zero(), body, Vec2(-1.0, -h));
  a.spring("suspension", wheel, body, p.suspension_stiffness_N_per_m, p.suspension_damping_N_s_per_m, static_force);
  a.wheel(wheel, body);
  return a.finish();
}

VehicleSpec build_half_car(const VehicleBasics& basics, const HalfCarParameters& p) {
  require_positive(p.body_mass_kg, "body_mass");
  require_positive(p.body_pitch_inertia_kg_m2, "body_pitch_inertia");
  require_positive(p.wheelbase_m, "wheelbase");
  require_positive(p.front_unsprung_mass_kg, "front unsprung_mass");
  require_positive(p.rear_unsprung_mass_kg, "rear unsprung_mass");
  require_positive(p.front_suspension_stiffness_N_per_m, "front suspension_stiffness");
  require_positive(p.rear_suspension_stiffness_N_per_m, "rear suspension_stiffness");
  require_non_negative(p.front_suspension_damping_N_s_per_m, "front suspension_damping");
  require_non_negative(p.rear_suspension_damping_N_s_per_m, "rear suspension_damping");
  const double L = p.wheelbase_m, d = p.centre_of_mass_m;
  if (!(d > 0.0 && d < L)) {
    throw VehicleBuildError(fmt::format("centre_of_mass = {} m must lie between the axles (0 to {} m)", d, L));
  }
  Assembly a(basics);
  const double g = a.g();
  const double R = basics.wheel.radius_m;
  const double front_force = p.body_mass_kg * g * (L - d) / L, rear_force = p.body_mass_kg * g * d / L;
  const double y_front = a.wheel_centre_height(front_force + p.front_unsprung_mass_kg * g);
  const double y_rear = a.wheel_centre_height(rear_force + p.rear_unsprung_mass_kg * g);
  const double x_front = basics.start_m;
  const double forces[2] = {front_force, rear_force}, heights[2] = {y_front, y_rear};
  const BodyIndex body =
      a.body("body", p.body_mass_kg, p.body_pitch_inertia_kg_m2, Vec2(x_front - d, balanced_height(forces, heights)));
  const BodyIndex front = a.body("front_axle", p.front_unsprung_mass_kg, 0.5 * p.front_unsprung_mass_kg * R * R,
                                 Vec2(x_front, y_front));
  const BodyIndex rear = a.body("rear_axle", p.rear_unsprung_mass_kg, 0.5 * p.rear_unsprung_mass_kg * R * R,
                                Vec2(x_front - L, y_rear));
  a.link("front_link", front, body);
  a.link("rear_link", rear, body);
  a.suspension("front_suspension", front, body, p.front_suspension_stiffness_N_per_m,
               p.front_suspension_damping_N_s_per_m, front_force);
  a.suspension("rear_suspension", rear, body, p.rear_suspension_stiffness_N_per_m, p.rear_suspension_damping_N_s_per_m,
               rear_force);
  a.wheel(front, body);
  a.wheel(rear, body);
  return a.finish();
}

VehicleSpec build_railcar(const VehicleBasics& basics, const RailcarParameters& car, int count) {
  if (count < 1) throw VehicleBuildError(fmt::format("count = {} must be >= 1", count));
  if (count == 1) {
    Assembly a(basics);
    add_railcar(a, car, basics.start_m, "");
    return a.finish();
  }
  std::vector<RailcarParameters> cars(static_cast<std::size_t>(count), car);
  for (int k = 0; k < count; ++k) cars[static_cast<std::size_t>(k)].name = fmt::format("car{}", k + 1);
  return build_train(basics, cars);
}

std::vector<double> leading_axles(double start_m, const std::vector<RailcarParameters>& cars) {
  if (cars.empty()) throw VehicleBuildError("a train needs at least one car");
  std::vector<double> x;
  // The front end of the first car from its leading axle, then coupler to coupler.
  double front = start_m + front_overhang_of(cars.front()) - 0.5 * cars.front().axle_spacing_m;
  for (std::size_t k = 0; k < cars.size(); ++k) {
    const RailcarParameters& car = cars[k];
    if (car.name.empty()) throw VehicleBuildError(fmt::format("car {} has no name", k + 1));
    for (std::size_t j = 0; j < k; ++j) {
      if (cars[j].name == car.name) throw VehicleBuildError(fmt::format("two cars are named '{}'", car.name));
    }
    const double overhang = front_overhang_of(car);
    if (k + 1 < cars.size()) require_positive(car.length_m, "length (a car with another behind it)");
    if (!std::isfinite(overhang)) throw VehicleBuildError(fmt::format("car '{}': give its length or front_overhang", car.name));
    if (car.length_m > 0.0 && !(overhang >= 0.0 && overhang + car.bogie_spacing_m <= car.length_m * (1.0 + 1e-12))) {
      throw VehicleBuildError(fmt::format("car '{}': front_overhang = {} m and bogie_spacing = {} m do not fit in "
                                          "length = {} m",
                                          car.name, overhang, car.bogie_spacing_m, car.length_m));
    }
    x.push_back(front - overhang + 0.5 * car.axle_spacing_m);
    front -= car.length_m;
  }
  return x;
}

VehicleSpec build_train(const VehicleBasics& basics, const std::vector<RailcarParameters>& cars) {
  const std::vector<double> x = leading_axles(basics.start_m, cars);
  Assembly a(basics);
  for (std::size_t k = 0; k < cars.size(); ++k) add_railcar(a, cars[k], x[k], cars[k].name + ".");
  return a.finish();
}

std::vector<VehicleSpec> build_train_cars(const VehicleBasics& basics, const std::vector<RailcarParameters>& cars) {
  const std::vector<double> x = leading_axles(basics.start_m, cars);
  std::vector<VehicleSpec> out;
  for (std::size_t k = 0; k < cars.size(); ++k) {
    VehicleBasics b = basics;
    b.name = basics.name + "." + cars[k].name;
    Assembly a(b);
    add_railcar(a, cars[k], x[k], "");
    out.push_back(a.finish());
  }
  return out;
}

}  // namespace vbi
