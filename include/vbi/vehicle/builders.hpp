#pragma once
// Vehicle builders: a VehicleSpec (vehicle_spec.hpp) from a handful of numbers, the model a case
// would otherwise write body by body ([[vehicles]] type = "sprung_mass", "quarter_car",
// "half_car", "railcar", "train"; docs/case-format.md).
//
// Every builder returns a plain multibody model (bodies, links, spring-dampers, wheels) standing
// at rest in static equilibrium on flat rigid ground at y = 0: springs at their drawn lengths
// under their static loads (the free lengths include the static compression, as the shipped
// by-hand cases compute them), and compliant wheels pressed by the overlap of their static load.
// A run's static start (VehicleSpec::static_start) then only adds the beam's deflection.
//
// The vertical models are the textbook ones:
//   moving mass    m on its wheel, driven along its path (paper section 2): 1 DOF
//   sprung mass    m on a spring-damper k, c over a light wheel (Yang & Yau 1997): 1 DOF
//   quarter car    sprung mass on the suspension (k, c) over an unsprung mass on the tyre (the
//                  wheel's contact law): 2 DOF
//   half car       body (bounce, pitch) on two suspensions over two unsprung masses: 4 DOF
//   railcar        body (bounce, pitch), two bogies (bounce, pitch) on the secondary
//                  suspension, four wheelsets (bounce) on the primary: 10 DOF
// plus, in every one, the free longitudinal motion and each wheel's free spin.
//
// Geometry (so that the multibody model linearises to the textbook one exactly):
//   - the longitudinal position of each lower body follows the body above it through a rigid
//     horizontal link between their centres, which sit at the same height (the wheel centre's):
//     a body's pitch drags nothing along x (a link point below the centre would add m h² of every
//     body it drags to the pitch inertia: 19 % for a by-hand ICE 3 bogie);
//   - each suspension of stiffness k and damping c is two vertical spring-dampers of k/2, c/2
//     from the lower body's centre to points a height h above and below it on the upper body, one
//     in compression and one in tension, carrying half the static load each: the geometric
//     stiffness of a preloaded spring that tilts as the upper body pitches (-F/l per spring) then
//     cancels between the two to first order. h is at least 0.5 m and twice the static deflection
//     (the tension spring's free length stays positive).
// Heights are therefore schematic (every centre at the wheel-centre height); the model carries
// no centre-of-mass height, hence no braking load transfer through it.

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "vbi/mbd/driving_profile.hpp"
#include "vbi/mbd/geometry.hpp"
#include "vbi/vehicle/vehicle_spec.hpp"

namespace vbi {

/// What every built vehicle shares: its name, where and how fast it starts, gravity, and the
/// wheels (one law, radius, damping and traction for all of them).
struct VehicleBasics {
  std::string name = "vehicle";
  /// x at t = 0 of the leading wheel's centre (railcar, train, half car) or of the single wheel.
  double start_m = 0.0;
  double speed_m_per_s = 0.0;
  double gravity_m_per_s2 = 9.80665;  ///< downward
  bool static_start = true;
  /// Every wheel's radius, contact law, damping and traction (drive torque per wheel); its
  /// name, body and mount are the builder's.
  WheelSpec wheel = [] {
    WheelSpec w;
    w.radius_m = 0.5;
    w.law = LinearContact{};
    return w;
  }();
};

/// The moving mass of paper section 2. Body: mass, its x driven along `path` and its angle held,
/// so that its one degree of freedom is its height; one wheel "wheel" on it (basics.wheel: a
/// Hertz wheel starts pressed by the overlap of its weight, a rigid one touching), starting at
/// rest at basics.start_m on a road of height `ground_height_m` there. Its pitch inertia never
/// acts (1 kg m²). Unlike the other builders' vehicles it starts where it is put: the paper's
/// moving mass has no static start (basics.static_start says whether the run solves one).
struct MovingMassParameters {
  double mass_kg = 0.0;
  mbd::DrivingProfile path;  ///< x(t) of the mass (basics.start_m at t = 0)
};

/// Bodies: mass (its pitch held), axle (slides vertically under it), wheel (on the axle).
struct SprungMassParameters {
  double mass_kg = 0.0;
  double stiffness_N_per_m = 0.0;
  double damping_N_s_per_m = 0.0;
  /// The axle and the wheel together (half each); Yang & Yau's contact point is massless.
  double wheel_mass_kg = 0.0;
};

/// Bodies: body (the sprung mass, its pitch held), wheel (the unsprung mass). The tyre is the
/// wheel's contact law (VehicleBasics::wheel: law, damping_N_s_per_m).
struct QuarterCarParameters {
  double sprung_mass_kg = 0.0;
  double unsprung_mass_kg = 0.0;
  double suspension_stiffness_N_per_m = 0.0;
  double suspension_damping_N_s_per_m = 0.0;
};

/// Bodies: body, front_axle, rear_axle (the unsprung masses are the wheels).
struct HalfCarParameters {
  double body_mass_kg = 0.0;
  double body_pitch_inertia_kg_m2 = 0.0;
  double wheelbase_m = 0.0;
  /// The body's centre of mass behind the front axle (0 < d < wheelbase).
  double centre_of_mass_m = 0.0;
  double front_unsprung_mass_kg = 0.0;
  double rear_unsprung_mass_kg = 0.0;
  double front_suspension_stiffness_N_per_m = 0.0;
  double front_suspension_damping_N_s_per_m = 0.0;
  double rear_suspension_stiffness_N_per_m = 0.0;
  double rear_suspension_damping_N_s_per_m = 0.0;
};

/// One railway car. Bodies: body, front_bogie, rear_bogie, wheelset1 ... wheelset4 (front to
/// rear). Stiffness and damping per wheelset (primary: both rails together) and per bogie
/// (secondary: both sides together).
struct RailcarParameters {
  std::string name;  ///< in a train: the prefix of its bodies ("car1" -> "car1.body")
  double body_mass_kg = 0.0;
  double body_pitch_inertia_kg_m2 = 0.0;
  double bogie_mass_kg = 0.0;
  double bogie_pitch_inertia_kg_m2 = 0.0;
  double wheelset_mass_kg = 0.0;
  double bogie_spacing_m = 0.0;  ///< between the bogie centres
  double axle_spacing_m = 0.0;   ///< between the two axles of a bogie
  double primary_stiffness_N_per_m = 0.0;
  double primary_damping_N_s_per_m = 0.0;
  double secondary_stiffness_N_per_m = 0.0;
  double secondary_damping_N_s_per_m = 0.0;
  /// The body's centre of mass behind the front bogie centre; NaN: midway between the bogies.
  double centre_of_mass_m = std::numeric_limits<double>::quiet_NaN();
  /// Coupler to coupler (0: not given; needed when the car has another behind it).
  double length_m = 0.0;
  /// From the car's front end to its front bogie centre; NaN: (length - bogie_spacing) / 2.
  double front_overhang_m = std::numeric_limits<double>::quiet_NaN();
};

/// The front overhang of a car (its own or the symmetric default).
[[nodiscard]] double front_overhang_of(const RailcarParameters& car);

/// Thrown by the builders for parameters outside their ranges (the message names the field).
class VehicleBuildError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

[[nodiscard]] VehicleSpec build_moving_mass(const VehicleBasics& basics, const MovingMassParameters& p,
                                            double ground_height_m = 0.0);
[[nodiscard]] VehicleSpec build_sprung_mass(const VehicleBasics& basics, const SprungMassParameters& p);
[[nodiscard]] VehicleSpec build_quarter_car(const VehicleBasics& basics, const QuarterCarParameters& p);
[[nodiscard]] VehicleSpec build_half_car(const VehicleBasics& basics, const HalfCarParameters& p);
/// One car; with count > 1, `count` identical cars one behind the other, car.length_m apart, named
/// car1, car2, ... (bodies car1.body, car2.front_bogie, ...).
[[nodiscard]] VehicleSpec build_railcar(const VehicleBasics& basics, const RailcarParameters& car, int count = 1);
/// Cars in order, front to rear, coupler to coupler (each car's length_m places the next), as one
/// vehicle; bodies "<car name>.<body>". The cars ride independently (no coupler forces: a
/// 2D train of separate cars, as TTB-2D models it). basics.start_m is the leading axle's x.
[[nodiscard]] VehicleSpec build_train(const VehicleBasics& basics, const std::vector<RailcarParameters>& cars);
/// The same cars, at the same places, as one vehicle each, named "<basics.name>.<car name>"
/// (bodies "body", "front_bogie", ...): what a run takes, since the cars do not interact and
/// one vehicle's multibody solve is dense (a 4-car vehicle costs ten times two 2-car ones).
[[nodiscard]] std::vector<VehicleSpec> build_train_cars(const VehicleBasics& basics,
                                                        const std::vector<RailcarParameters>& cars);
/// The leading axle's x of each car of a train whose first leading axle is at start_m.
[[nodiscard]] std::vector<double> leading_axles(double start_m, const std::vector<RailcarParameters>& cars);

}  // namespace vbi
