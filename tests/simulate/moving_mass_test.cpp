// A mass crossing the Table 1 beam: limits that must hold whatever the numbers.
#include <gtest/gtest.h>

#include <cmath>

#include "simulate_fixtures.hpp"
#include "vbi/simulate/coupled_run.hpp"
#include "vbi/integrate/integrator.hpp"
#include "vbi/simulate/moving_mass_vehicle.hpp"
#include "vbi/simulate/vehicle_bridge_system.hpp"

namespace vbi {
namespace {

using testing::L;

SimulationSpec moving_mass(double alpha, MovingSystemKind kind, double mass_kg = 349.0) {
  SimulationSpec s = testing::moving_force(4, alpha);
  s.load.kind = kind;
  s.load.forces.clear();
  s.load.mass_kg = mass_kg;
  // Keep the weight at 349 kgf whatever the mass: only the inertia changes.
  s.load.gravity_m_per_s2 = testing::P / mass_kg;
  s.load.hertz_N_per_m1_5 = hertz_constant(206e9, 0.29, 205.6e9, 0.30, 0.1);
  s.probes.push_back({"contact", ProbeQuantity::ContactForce, 0.0});
  return s;
}

// With its inertia gone (m → 0 at fixed weight), the moving mass is the moving load. The
// inertia terms scale with m / (m_beam L) = 1e-6 / 31.5 here, so 1e-6 is generous.
TEST(MovingMass, ReducesToTheMovingLoadAsItsMassVanishes) {
  for (double alpha : {0.1, 0.5}) {
    const RunSummary load = run_simulation(testing::moving_force(4, alpha), nullptr);
    const RunSummary mass = run_simulation(moving_mass(alpha, MovingSystemKind::MassContinuous, 1e-6), nullptr);
    ASSERT_EQ(mass.status, RunStatus::Ok) << mass.message;
    EXPECT_NEAR(mass.probes[0].impact_factor->value, load.probes[0].impact_factor->value, 1e-6);
    EXPECT_NEAR(mass.probes[0].impact_factor_total->value, load.probes[0].impact_factor_total->value, 1e-6);
  }
}

// A real mass (11x the beam's) changes the response: its inertia adds to the beam's.
TEST(MovingMass, HeavyMassInertiaChangesTheImpactFactor) {
  const RunSummary load = run_simulation(testing::moving_force(4, 0.05), nullptr);
  const RunSummary mass = run_simulation(moving_mass(0.05, MovingSystemKind::MassContinuous), nullptr);
  ASSERT_EQ(mass.status, RunStatus::Ok) << mass.message;
  EXPECT_GT(std::abs(mass.probes[0].impact_factor->value - load.probes[0].impact_factor->value), 1e-3);
}

// Hertz contact tends to continuous contact as K_H grows: the contact compliance is that of
// the linearised spring k = 1.5 K_H δ₀^½ with δ₀ = (m g / K_H)^{2/3}, so k ∝ K_H^{2/3} and the
// gap should shrink ~21x per 100x in K_H once the contact frequency is well above the beam
// modes (below that, contact resonances make it non-monotonic: K_H = 1e11 is 10% off).
TEST(MovingMass, HertzContactTendsToContinuousContactAsStiffnessGrows) {
  const double alpha = 0.05;
  const RunSummary continuous = run_simulation(moving_mass(alpha, MovingSystemKind::MassContinuous), nullptr);
  const double reference = continuous.probes[0].impact_factor->value;
  std::vector<double> gaps;
  for (double k : {1e17, 1e19}) {  // contact frequencies 15 kHz and 72 kHz
    SimulationSpec spec = moving_mass(alpha, MovingSystemKind::MassHertz);
    spec.load.hertz_N_per_m1_5 = k;
    spec.integrator.method = IntegrationMethod::Bdf;  // a stiff contact spring
    spec.integrator.nonlinear = NonlinearSolverKind::Newton;
    spec.integrator.linear = LinearSolverKind::SystemProvided;
    const RunSummary hertz = run_simulation(spec, nullptr);
    ASSERT_EQ(hertz.status, RunStatus::Ok) << hertz.message;
    gaps.push_back(std::abs(hertz.probes[0].impact_factor->value - reference));
  }
  EXPECT_GT(gaps[0] / gaps[1], 10.0);  // measured 21
  EXPECT_LT(gaps[1], 1e-5);            // measured 2.9e-6
}

// For the heavy Table 1 mass, continuous contact needs a tensile force at moderate speed
// (here α ≈ 0.1, 500 km/h): the run reports lift-off, its time and place, and stops using
// the results after it. At α = 0.02 the mass stays pressed on.
TEST(MovingMass, LiftOffOfContinuousContactIsDetectedAndLimitsTheValidResults) {
  const RunSummary slow = run_simulation(moving_mass(0.02, MovingSystemKind::MassContinuous), nullptr);
  EXPECT_TRUE(slow.events.empty());
  EXPECT_FALSE(slow.valid_until_s);
  EXPECT_GT(*slow.min_contact_force_N, 0.0);

  const SimulationSpec spec = moving_mass(0.1, MovingSystemKind::MassContinuous);
  const RunSummary fast = run_simulation(spec, nullptr);
  ASSERT_EQ(fast.status, RunStatus::Ok) << fast.message;
  ASSERT_FALSE(fast.events.empty());
  EXPECT_EQ(fast.events[0].kind, ContactEventKind::LiftOff);
  ASSERT_TRUE(fast.valid_until_s);
  EXPECT_DOUBLE_EQ(*fast.valid_until_s, fast.events[0].t_s);
  EXPECT_GT(fast.events[0].x_m, 0.0);
  EXPECT_LT(fast.events[0].x_m, L);
  // The event is a root of the contact force, located to the integrator's accuracy.
  EXPECT_NEAR(*fast.min_contact_force_N, 0.0, 1e-6 * testing::P);
  // Extremes stop at lift-off.
  EXPECT_LE(fast.probes[0].min.t_s, *fast.valid_until_s);
}

// Energy of the undamped Hertz mass-beam system: E = ½ḋᵀMḋ + ½dᵀKd + ½mż² + m g z +
// (2/5) K_H δ^{5/2} changes only by the work of the guidance that keeps the mass moving
// along x on the sloped beam: dE/dt = F v ∂w/∂x(x_c). Integrated by the trapezoid rule over
// the integrator's own steps; the balance must close to 1e-6 of the work scale P·w_static.
// The mass is the one-wheel vehicle every moving-mass run uses: z is its wheel's lowest point.
TEST(MovingMass, UndampedHertzRunConservesEnergyUpToTheGuidanceWork) {
  SimulationSpec spec = moving_mass(0.1, MovingSystemKind::MassHertz);
  spec.integrator.rtol = 1e-10;
  spec.integrator.atol = 1e-10;
  spec.load.path.start_m = 0.0;
  VehicleBridgeSystem system(moving_mass_vehicle(spec));
  const BeamModel& beam = *spec.beam;
  const double m = spec.load.mass_kg, g = spec.load.gravity_m_per_s2, k = spec.load.hertz_N_per_m1_5;
  const int n = system.beam_coordinates();
  auto energy = [&](double t, const Vector& y) {
    const Eigen::VectorXd d = y.head(n), dv = y.segment(n, n);
    const mbd::Sample body = system.vehicle_sample(0, t, y, false);
    const double z = body.q[1] - moving_mass_wheel_radius_m, zv = body.qd[1];
    const double x = spec.load.path.position_m(t);
    const double surface = x >= 0.0 && x <= beam.length_m() ? beam.interpolate(x, d)(1) : 0.0;
    const double delta = std::max(0.0, surface - z);
    return 0.5 * dv.dot(beam.mass() * dv) + 0.5 * d.dot(beam.stiffness() * d) + 0.5 * m * zv * zv + m * g * z +
           0.4 * k * std::pow(delta, 2.5);
  };
  auto power = [&](double t, const Vector& y) {
    const double x = spec.load.path.position_m(t);
    if (x < 0.0 || x > beam.length_m()) return 0.0;
    const double slope = beam.interpolate(x, y.head(n))(2);
    return system.wheels(0, t, y).front().normal_N * spec.load.path.velocity_m_per_s(t) * slope;
  };
  // The run loop itself (restarts where the mass crosses a node, enters or leaves the beam).
  const RunControl control{spec.t_end_s, spec.output_interval_s, spec.integrator, {}};
  CoupledRun run(system, control);
  const double e0 = energy(0.0, run.state());
  double work = 0.0, t_prev = 0.0, p_prev = power(0.0, run.state());
  while (run.step()) {
    const double t = run.time();
    const double p = power(t, run.state());
    work += 0.5 * (p + p_prev) * (t - t_prev);
    p_prev = p;
    t_prev = t;
  }
  ASSERT_EQ(run.finish().status, RunStatus::Ok);
  const double scale = testing::P * 4.32e-6;  // P times the static mid-span deflection
  EXPECT_NEAR(energy(t_prev, run.state()) - e0, work, 1e-6 * scale);
}

}  // namespace
}  // namespace vbi
