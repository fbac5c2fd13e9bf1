#pragma once
// Everything a vehicle–bridge run needs, in SI: the beam (or a rigid bridge), any number of
// planar multibody vehicles with wheels that roll on it, probes and integrator options.
// Built from a case ([[vehicles]], docs/case-format.md) or by hand in C++. One vehicle
// (WheelSpec, VehicleSpec) is the vehicle room's (vbi/vehicle/vehicle_spec.hpp, with the
// builders of vbi/vehicle/builders.hpp).
//
// Road: the beam's undeformed top is y = 0 over 0 <= x <= L; before and after it the road is
// rigid ground at y = 0 (approach and exit). A wheel is a body of the vehicle with a radius:
// its centre is the body's centre of mass, the contact point is straight below it (the slope
// of the deflected beam is neglected for the contact point and the force directions).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vbi/beam/beam_model.hpp"
#include "vbi/enum_names.hpp"
#include "vbi/mbd/mechanism_probe.hpp"
#include "vbi/integrate/integrator.hpp"
#include "vbi/mbd/assembly.hpp"
#include "vbi/mbd/model.hpp"
#include "vbi/mbd/simulate.hpp"
#include "vbi/simulate/simulation_spec.hpp"
#include "vbi/vehicle/vehicle_spec.hpp"

namespace vbi {

/// What a vehicle probe reads.
enum class WheelQuantity {
  ContactForce,   ///< normal force N (compression +), N
  FrictionForce,  ///< tangential force on the wheel T (+x), N
  SlipVelocity,   ///< velocity of the wheel's contact point relative to the surface, m/s
  Overlap,        ///< δ, m
  ContactX        ///< x of the contact point, m
};
/// The case-file names ([[probes]] quantity) and summary.json's.
inline constexpr EnumNames<WheelQuantity, 5> wheel_quantity_names{{{WheelQuantity::ContactForce, "contact_force"},
                                                                   {WheelQuantity::FrictionForce, "friction_force"},
                                                                   {WheelQuantity::SlipVelocity, "slip_velocity"},
                                                                   {WheelQuantity::Overlap, "overlap"},
                                                                   {WheelQuantity::ContactX, "contact_x"}}};
[[nodiscard]] const char* to_string(WheelQuantity q);
[[nodiscard]] const char* unit_of(WheelQuantity q);

enum class VehicleProbeKind { Beam, Body, Wheel };

struct VehicleProbe {
  VehicleProbeKind kind = VehicleProbeKind::Beam;
  Probe beam;  ///< name always; Beam: quantity and x
  std::size_t vehicle = 0;
  /// Body: a multibody probe of the vehicle (x, y, phi, vx, ..., reaction_y, ...).
  MechanismProbe body;
  /// Wheel
  std::size_t wheel = 0;
  WheelQuantity wheel_quantity = WheelQuantity::ContactForce;
};

/// The vehicles, probes and bridge option of a case ([[vehicles]], [bridge], [[probes]]).
struct VehicleCase {
  bool rigid_bridge = false;
  std::vector<VehicleSpec> vehicles;
  std::vector<VehicleProbe> probes;
  /// For each vehicle, the [[vehicles]] table it came from (a train, or a railcar with count > 1,
  /// is one vehicle per car), for messages; and whether that table built it (type other than
  /// "multibody": its wheel keys are the table's own).
  std::vector<std::size_t> table;
  std::vector<bool> built;
};

struct VehicleSimulationSpec {
  /// The built beam: shared and immutable, never null in a valid spec (a rigid bridge too: it
  /// gives the deck's length). Copies of a spec (the points of a sweep with the same beam) share
  /// one built beam instead of copying it.
  std::shared_ptr<const BeamModel> beam;
  /// Rigid bridge: the same road with no beam dynamics (the surface stays at y = 0).
  bool rigid_bridge = false;
  BeamReduction reduction;
  std::vector<VehicleSpec> vehicles;
  IntegratorOptions integrator;
  std::vector<VehicleProbe> probes;
  double t_end_s = 0.0;
  double output_interval_s = 0.0;
  /// Restart the integrator where a contact point crosses a node, enters or leaves the beam
  /// (located by root functions on the wheel positions).
  bool restart_at_nodes = true;
  /// The road's surface profile r(x) (approach, deck and exit) under every wheel; null: a
  /// smooth road.
  std::shared_ptr<const RoadProfile> road_profile;
  /// The moving mass's meanings (moving_mass_vehicle.hpp) instead of a vehicle's: the least
  /// contact force counts wheels on the deck only, and a rigid wheel is carried across a jump of
  /// the road's slope (onto and off the deck) without the tensile-impulse lift-off check.
  bool moving_mass = false;
};

}  // namespace vbi
