// [mechanism] cases: bodies, joints and forces by name, in SI, and errors that say where and what.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "vbi/case/load_case.hpp"

namespace vbi {
namespace {

// A crank on a bearing, a slider on a guide, and a rigid link between them (6 coordinates,
// 2 + 2 + 1 equations: one degree of freedom).
constexpr const char* crank_slider = R"(
[mechanism]

[[mechanism.bodies]]
name = "crank"
mass = "0.5 kg"
inertia = "2 kg m^2"
phi = "30 deg"
points = { pin = ["0.2 m", 0] }

[[mechanism.bodies]]
name = "slider"
mass = 3
inertia = 0.01
x = "600 mm"

[[mechanism.joints]]
name = "bearing"
type = "revolute"
body_i = "crank"

[[mechanism.joints]]
name = "guide"
type = "translational"
body_i = "slider"
axis = [2, 0]

[[mechanism.joints]]
name = "link"
type = "distance"
body_i = "crank"
point_i = "pin"
body_j = "slider"
distance = "0.45 m"

[output]
t_end = "1 s"
)";

// A cart driven along x (braking from 2 m/s at t = 1 s), kept level and at y = 0, carrying a
// wheel on a pin with a torsion spring; a spring-damper to the ground, a force and a torque.
constexpr const char* cart = R"(
[mechanism]
gravity = [0, "-9.81 m/s^2"]

[[mechanism.bodies]]
name = "cart"
mass = "1 t"
inertia = "100 kg m^2"
x = "1 m"
y = "0.5 m"
vx = "7.2 km/h"
points = { axle = ["0.3 m", "-0.1 m"] }

[[mechanism.bodies]]
name = "wheel"
mass = "20 kg"
inertia = "0.4 kg m^2"
x = "1.3 m"
y = "0.4 m"
omega = "60 rpm"

[[mechanism.joints]]
name = "drive"
type = "driving"
body = "cart"
direction = [1, 0]
rate = "2 m/s"
segments = [{start = "1 s", acceleration = "-1 m/s^2"}, {start = "3 s", acceleration = 0}]

[[mechanism.joints]]
name = "level"
type = "absolute"
body = "cart"
coordinate = "phi"

[[mechanism.joints]]
name = "height"
type = "absolute"
body = "cart"
coordinate = "y"
value = "0.5 m"

[[mechanism.joints]]
name = "axle"
type = "revolute"
body_i = "wheel"
body_j = "cart"
point_j = "axle"

[[mechanism.forces]]
type = "rotational_spring_damper"
body_i = "wheel"
body_j = "cart"
k = "50 N m/rad"
c = "2 N m s/rad"

[[mechanism.forces]]
name = "tether"
type = "spring_damper"
body_i = "wheel"
point_j = ["-2 m", "0.4 m"]
k = "1 kN/m"
c = "10 N s/m"
free_length = "3 m"
actuator_force = "5 N"

[[mechanism.forces]]
type = "force"
body = "cart"
fx = "-1 kN"

[[mechanism.forces]]
type = "torque"
body = "wheel"
torque = "-3 N m"

[mechanism.solver]
method = "ggl"
rtol = 1e-9
algebraic_atol = 1e-5

[output]
t_end = "4 s"
samples = 80

[[probes]]
name = "wheel_spin"
quantity = "omega"
body = "wheel"

[[probes]]
name = "axle_load"
quantity = "reaction_y"
joint = "axle"
)";

std::string error_of(std::string_view text, const std::vector<std::string>& overrides = {}) {
  try {
    (void)load_case_from_string(text, "case.toml", overrides);
  } catch (const CaseError& e) {
    return e.what();
  }
  return "no error";
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

double deg(double d) { return d * std::numbers::pi / 180.0; }

TEST(MultibodyCase, MechanismNeedsNoBeamAndReadsBodiesInSi) {
  const CaseSpec spec = load_case_from_string(crank_slider, "case.toml");
  ASSERT_TRUE(spec.mechanism.has_value());
  EXPECT_TRUE(spec.beam.spans.empty());
  const MultibodyCase& c = *spec.mechanism;
  ASSERT_EQ(c.model.bodies.size(), 2U);
  EXPECT_EQ(c.model.bodies[0].name, "crank");
  EXPECT_DOUBLE_EQ(c.model.bodies[0].mass_kg, 0.5);
  EXPECT_DOUBLE_EQ(c.model.bodies[0].inertia_kg_m2, 2.0);
  EXPECT_DOUBLE_EQ(c.initial.q[2], deg(30.0));  // "30 deg" in rad
  EXPECT_DOUBLE_EQ(c.initial.q[3], 0.6);        // "600 mm"
  EXPECT_EQ(c.model.gravity_m_per_s2, mbd::Vec2(0.0, -9.80665));  // the default
  EXPECT_DOUBLE_EQ(*spec.output.t_end_s, 1.0);
}

TEST(MultibodyCase, JointsResolveBodiesAndNamedPointsAndDefaultToTheGround) {
  const MultibodyCase c = *load_case_from_string(crank_slider, "case.toml").mechanism;
  ASSERT_EQ(c.model.constraints.size(), 3U);
  const auto& bearing = std::get<mbd::RevoluteJoint>(c.model.constraints[0]);
  EXPECT_EQ(bearing.body_i, 0);
  EXPECT_EQ(bearing.body_j, mbd::ground);  // body_j defaults to the ground
  const auto& guide = std::get<mbd::TranslationalJoint>(c.model.constraints[1]);
  EXPECT_EQ(guide.axis_j, mbd::Vec2(1.0, 0.0));  // [2, 0] normalised: only the direction counts
  const auto& link = std::get<mbd::DistanceConstraint>(c.model.constraints[2]);
  EXPECT_EQ(link.point_i_m, mbd::Vec2(0.2, 0.0));  // the crank's point "pin"
  EXPECT_EQ(link.body_j, 1);
  EXPECT_DOUBLE_EQ(link.distance_m, 0.45);
}

TEST(MultibodyCase, WithoutProbesEveryBodyPositionAndTheResidualAreRecorded) {
  const MultibodyCase c = *load_case_from_string(crank_slider, "case.toml").mechanism;
  std::vector<std::string> names;
  for (const auto& p : c.probes) names.push_back(p.name);
  EXPECT_EQ(names, (std::vector<std::string>{"crank_x", "crank_y", "crank_phi", "slider_x", "slider_y", "slider_phi",
                                             "constraint_residual"}));
  EXPECT_EQ(c.solver.method, MechanismMethod::Partitioned);
  EXPECT_DOUBLE_EQ(c.solver.partitioned.integrator.rtol, 1e-8);
  EXPECT_DOUBLE_EQ(c.solver.partitioned.newton.tolerance, 1e-10);
  EXPECT_EQ(c.solver.partitioned.integrator.method, IntegrationMethod::Adams);  // the paper's method
}

TEST(MultibodyCase, DrivingProfilesForceElementsAndSolverOptionsAreReadInSi) {
  const CaseSpec spec = load_case_from_string(cart, "case.toml");
  const MultibodyCase& c = *spec.mechanism;
  EXPECT_EQ(c.model.gravity_m_per_s2, mbd::Vec2(0.0, -9.81));
  EXPECT_DOUBLE_EQ(c.model.bodies[0].mass_kg, 1000.0);        // "1 t"
  EXPECT_DOUBLE_EQ(c.initial.qd[0], 2.0);                     // "7.2 km/h"
  EXPECT_DOUBLE_EQ(c.initial.qd[5], 2.0 * std::numbers::pi);  // "60 rpm" in rad/s

  const auto& drive = std::get<mbd::DrivingConstraint>(c.model.constraints[0]);
  EXPECT_DOUBLE_EQ(drive.profile.initial_value, 1.0);  // default: where the point starts along x
  EXPECT_DOUBLE_EQ(drive.profile.initial_rate, 2.0);
  ASSERT_EQ(drive.profile.segments.size(), 2U);
  EXPECT_DOUBLE_EQ(drive.profile.segments[0].start_time_s, 1.0);
  EXPECT_DOUBLE_EQ(drive.profile.segments[0].acceleration, -1.0);
  EXPECT_DOUBLE_EQ(drive.profile.rate(3.0), 0.0);  // braked to rest by t = 3 s
  const auto& level = std::get<mbd::AbsoluteConstraint>(c.model.constraints[1]);
  EXPECT_EQ(level.coordinate, mbd::Coordinate::Phi);
  EXPECT_DOUBLE_EQ(level.profile.initial_value, 0.0);  // default: the initial phi
  const auto& axle = std::get<mbd::RevoluteJoint>(c.model.constraints[3]);
  EXPECT_EQ(axle.point_j_m, mbd::Vec2(0.3, -0.1));

  const mbd::ForceElements& f = c.model.forces;
  ASSERT_EQ(f.rotational_springs.size(), 1U);
  EXPECT_DOUBLE_EQ(f.rotational_springs[0].stiffness_N_m_per_rad, 50.0);
  EXPECT_EQ(f.rotational_springs[0].name, "rotational_spring_damper 0");  // default name: type and index
  ASSERT_EQ(f.springs.size(), 1U);
  EXPECT_EQ(f.springs[0].body_j, mbd::ground);
  EXPECT_EQ(f.springs[0].point_j_m, mbd::Vec2(-2.0, 0.4));
  EXPECT_DOUBLE_EQ(f.springs[0].stiffness_N_per_m, 1000.0);
  EXPECT_DOUBLE_EQ(f.springs[0].free_length_m, 3.0);
  EXPECT_DOUBLE_EQ(f.springs[0].actuator_force_N, 5.0);
  EXPECT_EQ(f.applied_forces[0].force_N, mbd::Vec2(-1000.0, 0.0));
  EXPECT_DOUBLE_EQ(f.applied_torques[0].torque_N_m, -3.0);

  EXPECT_EQ(c.solver.method, MechanismMethod::Ggl);
  EXPECT_DOUBLE_EQ(c.solver.ggl.integrator.rtol, 1e-9);
  EXPECT_DOUBLE_EQ(c.solver.ggl.algebraic_atol, 1e-5);
  ASSERT_EQ(c.probes.size(), 2U);
  EXPECT_EQ(c.probes[1].quantity, MechanismQuantity::ReactionY);
  EXPECT_EQ(c.probes[1].joint, 3U);
  EXPECT_EQ(c.probes[1].body, 1);  // the joint's body_i (the wheel) by default
}

// The mechanism reader takes its defaults from mbd::SimulationOptions; the GGL solver's own
// defaults must be the same tolerances, or switching method would silently change them.
TEST(MultibodyCase, PartitionedAndGglMethodsShareTheirDefaultTolerances) {
  const mbd::SimulationOptions partitioned;
  const mbd::GglOptions ggl;
  EXPECT_EQ(partitioned.integrator.rtol, ggl.integrator.rtol);
  EXPECT_EQ(partitioned.integrator.atol, ggl.integrator.atol);
  EXPECT_EQ(partitioned.newton.tolerance, ggl.projection.tolerance);
}

TEST(MultibodyCase, GivenIndependentCoordinatesBecomeTheInitialPartition) {
  const std::string fixed = replace(crank_slider, "[output]", "[mechanism.solver]\nindependent = [\"slider.x\"]\n\n[output]");
  const MultibodyCase c = *load_case_from_string(fixed, "case.toml").mechanism;
  ASSERT_TRUE(c.solver.partitioned.initial_partition.has_value());
  EXPECT_EQ(c.solver.partitioned.initial_partition->independent, std::vector<Eigen::Index>{3});
  EXPECT_EQ(c.solver.partitioned.initial_partition->dependent, (std::vector<Eigen::Index>{0, 1, 2, 4, 5}));
}

TEST(MultibodyCase, SetOverridesAMechanismKeyWithTheSameChecks) {
  const CaseSpec spec = load_case_from_string(crank_slider, "case.toml", {"mechanism.bodies[1].mass=7.5 kg"});
  EXPECT_DOUBLE_EQ(spec.mechanism->model.bodies[1].mass_kg, 7.5);
  EXPECT_EQ(error_of(crank_slider, {"mechanism.bodies[1].mass=-1"}),
            "--set mechanism.bodies[1].mass=-1: mechanism.bodies[1].mass = -1: must be > 0 (in kg)");
}

// ---- errors ----------------------------------------------------------------------------

TEST(MultibodyCase, CaseWithNeitherBeamNorMechanismIsAnError) {
  EXPECT_EQ(error_of("[case]\ntitle = \"nothing\"\n"),
            "case.toml: missing required table [beam] (or [mechanism] for a multibody system on rigid ground)");
}

TEST(MultibodyCase, UnknownBodySuggestsTheClosestName) {
  EXPECT_EQ(error_of(replace(crank_slider, "body_i = \"crank\"\npoint_i", "body_i = \"crnak\"\npoint_i")),
            "case.toml:31:10: mechanism.joints[2].body_i = \"crnak\": unknown body 'crnak'; did you mean 'crank'?");
  EXPECT_EQ(error_of(replace(crank_slider, "point_i = \"pin\"", "point_i = \"pn\"")),
            "case.toml:32:11: mechanism.joints[2].point_i = \"pn\": unknown point 'pn' of body 'crank'; did you mean "
            "'pin'?");
}

TEST(MultibodyCase, BadJointTypeListsTheKnownTypes) {
  EXPECT_EQ(error_of(replace(crank_slider, "type = \"revolute\"", "type = \"hinge\"")),
            "case.toml:19:8: mechanism.joints[0].type = \"hinge\": expected one of \"revolute\", \"translational\", "
            "\"distance\", \"absolute\", \"driving\"");
}

TEST(MultibodyCase, MissingMassNamesTheBody) {
  EXPECT_EQ(error_of(replace(crank_slider, "mass = 3\n", "")),
            "case.toml:11:1: mechanism.bodies[1]: missing required key 'mass' (a mass [M] in kg)");
}

TEST(MultibodyCase, NegativeInertiaIsRejected) {
  EXPECT_EQ(error_of(replace(crank_slider, "inertia = \"2 kg m^2\"", "inertia = \"-2 kg m^2\"")),
            "case.toml:7:11: mechanism.bodies[0].inertia = \"-2 kg m^2\": must be > 0 (in kg m^2)");
}

TEST(MultibodyCase, UnknownJointInAReactionProbeSuggestsTheClosestName) {
  const std::string text =
      std::string(crank_slider) + "\n[[probes]]\nname = \"f\"\nquantity = \"reaction_x\"\njoint = \"bearng\"\n";
  EXPECT_EQ(error_of(text), "case.toml:42:9: probes[0].joint = \"bearng\": unknown joint 'bearng'; did you mean 'bearing'?");
}

TEST(MultibodyCase, BeamTablesNextToAMechanismAreRejected) {
  const std::string text = std::string(crank_slider) + "\n[load]\nspeed = \"10 m/s\"\nforce = \"1 kN\"\n";
  EXPECT_EQ(error_of(text), "case.toml:39:1: load: [load] is not used next to [mechanism], a multibody system on "
                            "rigid ground without a beam; remove one of the two");
}

TEST(MultibodyCase, IndependentCoordinatesMustMatchTheDegreesOfFreedom) {
  const std::string text =
      replace(crank_slider, "[output]", "[mechanism.solver]\nindependent = [\"slider.x\", \"crank.phi\"]\n\n[output]");
  EXPECT_EQ(error_of(text), "case.toml:37:15: mechanism.solver.independent = [\"slider.x\", \"crank.phi\"]: 2 "
                            "coordinates given; the mechanism has 1 degrees of freedom (6 coordinates, 5 constraint "
                            "equations)");
  EXPECT_EQ(error_of(replace(crank_slider, "[output]", "[mechanism.solver]\nindependent = [\"slider.xx\"]\n\n[output]")),
            "case.toml:37:16: mechanism.solver.independent[0] = \"slider.xx\": unknown coordinate 'slider.xx'; did you "
            "mean 'slider.x'?");
}

TEST(MultibodyCase, TooManyConstraintsAreReportedAgainstTheMechanism) {
  const std::string text = replace(crank_slider, "[output]",
                                   "[[mechanism.joints]]\nname = \"lock\"\ntype = \"absolute\"\nbody = \"crank\"\n"
                                   "coordinate = \"phi\"\n\n[output]");
  EXPECT_EQ(error_of(text), "case.toml:2:1: mechanism: model: 6 constraint equations for 6 coordinates leave no degree "
                            "of freedom (need fewer equations than coordinates)");
}

TEST(MultibodyCase, SpringWithStiffnessNeedsAFreeLength) {
  EXPECT_EQ(error_of(replace(cart, "free_length = \"3 m\"\n", "")),
            "case.toml:57:1: mechanism.forces[1]: a spring with k > 0 needs 'free_length' (a length [L] in m)");
}

TEST(MultibodyCase, ShippedMechanismCasesLoad) {
  for (const char* name : {"pendulum.toml", "slider_crank.toml"}) {
    const CaseSpec spec = load_case(std::string(VBI_SOURCE_DIR) + "/cases/" + name);
    EXPECT_TRUE(spec.mechanism.has_value()) << name;
  }
}

}  // namespace
}  // namespace vbi
