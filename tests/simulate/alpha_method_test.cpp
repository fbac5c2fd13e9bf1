// integrator.method = "alpha" (the first-order generalised-α method, vbi/integrate/
// generalized_alpha.hpp) on the coupled runs, each against the slow reference path (BDF or
// Adams at a tight tolerance) with the error stated: the Table 3 vehicle on the 3-span bridge,
// full-lock braking, the moving mass, and the energy of an undamped crossing with ρ∞ = 1 (no
// numerical damping).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "simulate_fixtures.hpp"
#include "energy_balance.hpp"
#include "vehicle_fixtures.hpp"

namespace vbi {
namespace {

IntegratorOptions alpha(double tolerance, double rho_infinity = 0.5) {
  IntegratorOptions o;
  o.method = IntegrationMethod::GeneralizedAlpha;
  o.nonlinear = NonlinearSolverKind::Newton;
  o.linear = LinearSolverKind::SystemProvided;
  o.rtol = o.atol = tolerance;
  o.rho_infinity = rho_infinity;
  return o;
}

VehicleSimulationSpec half_car_crossing() {
  testing::HalfCar car;
  car.start = -1.0;
  VehicleSimulationSpec spec = testing::vehicle_run(testing::three_span_bridge(), {car.vehicle()}, 2.0);
  spec.probes = {testing::beam_probe("mid1", 4.0), testing::beam_probe("mid2", 12.0), testing::beam_probe("mid3", 20.0)};
  return spec;
}

// The Table 3 half car at 50 km/h over the paper's 3-span bridge (4 elements a span, Hertz
// wheels, the stiff suspension damper): the impact factor at each mid-span by α at rtol 1e-3
// against BDF at 1e-8. Measured: 1.1e-4, 2.7e-4 and 3.1e-5 relative in 2101 steps (BDF at
// 1e-8: 44,338; at the shipped case's 1e-6: 24,609). Bound: the 0.5 %.
TEST(AlphaMethod, ThreeSpanVehicleImpactFactorsMatchTightBdf) {
  VehicleSimulationSpec reference = half_car_crossing();
  const RunSummary ref = run_vehicle_simulation(reference, nullptr);
  ASSERT_EQ(ref.status, RunStatus::Ok) << ref.message;
  VehicleSimulationSpec fast = half_car_crossing();
  fast.integrator = alpha(1e-3);
  const RunSummary a = run_vehicle_simulation(fast, nullptr);
  ASSERT_EQ(a.status, RunStatus::Ok) << a.message;
  for (std::size_t i = 0; i < ref.probes.size(); ++i) {
    const double r = ref.probes[i].impact_factor->value, v = a.probes[i].impact_factor->value;
    std::printf("[ measured ] %s: IF %.7f (BDF 1e-8: %.7f, %.1e); %ld steps against %ld\n", ref.probes[i].probe.name.c_str(),
                v, r, v / r - 1, a.stats.steps, ref.stats.steps);
    EXPECT_NEAR(v, r, 5e-3 * r) << ref.probes[i].probe.name;
  }
  EXPECT_LT(a.stats.steps, ref.stats.steps / 5) << "the step is set by accuracy, not by the stiff damper";
}

// Full-lock braking from 50 km/h (front wheel locked, μ₀ = 0.85) on the elastic bridge: the
// stop event located by α at rtol 1e-4 against BDF at 1e-7 (measured 0.45 ms later, in a tenth
// of the steps). The bound on the stop time is 1 ms; the peak mid-span deflection
// within 1e-3 of it.
TEST(AlphaMethod, BrakingStopsAtTheTimeOfTheTightReference) {
  testing::HalfCar car;
  car.front_traction = WheelTraction::Locked;
  car.start = -0.46;
  auto run = [&](const IntegratorOptions& o) {
    VehicleSimulationSpec spec = testing::vehicle_run(testing::three_span_bridge(), {car.vehicle()}, 4.0);
    spec.integrator = o;
    spec.probes = {testing::beam_probe("mid1", 4.0)};
    return run_vehicle_simulation(spec, nullptr);
  };
  IntegratorOptions tight = testing::vehicle_run(testing::three_span_bridge(), {}, 1.0).integrator;
  tight.rtol = tight.atol = 1e-7;
  const RunSummary ref = run(tight), a = run(alpha(1e-4));
  ASSERT_EQ(ref.status, RunStatus::Ok) << ref.message;
  ASSERT_EQ(a.status, RunStatus::Ok) << a.message;
  auto stop_time = [](const RunSummary& s) {
    for (const auto& e : s.events) {
      if (e.kind == ContactEventKind::Stop) return e.t_s;
    }
    return -1.0;
  };
  const double t_ref = stop_time(ref), t_a = stop_time(a);
  std::printf("[ measured ] stop at %.6f s (BDF 1e-8: %.6f s); %ld steps against %ld\n", t_a, t_ref, a.stats.steps,
              ref.stats.steps);
  ASSERT_GT(t_ref, 0.0);
  EXPECT_NEAR(t_a, t_ref, 1e-3);
  const double w_ref = std::abs(ref.probes[0].min.value);
  EXPECT_NEAR(std::abs(a.probes[0].min.value), w_ref, 1e-3 * w_ref);
}

// The Table 1 moving mass (Hertz contact, 4 elements) at α = 0.1: α at rtol 1e-5 against Adams
// at 1e-10. Measured: impact factor 2.5e-5 relative in 16,750 steps (Adams: 32,611; on the
// shipped case at α = 0.05, 11,769 against 188,245). Bound 5e-4 on the impact factor and the
// peak contact force.
TEST(AlphaMethod, MovingMassMatchesTightAdams) {
  SimulationSpec s = testing::moving_force(4, 0.1);
  s.load.kind = MovingSystemKind::MassHertz;
  s.load.forces.clear();
  s.load.mass_kg = 349.0;
  s.load.gravity_m_per_s2 = testing::P / 349.0;
  s.load.hertz_N_per_m1_5 = hertz_constant(206e9, 0.29, 205.6e9, 0.30, 0.1);
  s.probes.push_back({"contact", ProbeQuantity::ContactForce, 0.0});
  s.integrator.rtol = s.integrator.atol = 1e-10;
  const RunSummary ref = run_simulation(s, nullptr);
  ASSERT_EQ(ref.status, RunStatus::Ok) << ref.message;
  s.integrator = alpha(1e-5);
  s.integrator.linear = LinearSolverKind::DenseDifferenceQuotient;
  const RunSummary a = run_simulation(s, nullptr);
  ASSERT_EQ(a.status, RunStatus::Ok) << a.message;
  const double r = ref.probes[0].impact_factor->value, v = a.probes[0].impact_factor->value;
  std::printf("[ measured ] moving mass IF %.7f (Adams 1e-10: %.7f, %.1e); %ld steps against %ld\n", v, r, v / r - 1,
              a.stats.steps, ref.stats.steps);
  EXPECT_NEAR(v, r, 5e-4 * r);
  EXPECT_NEAR(a.probes[1].max.value, ref.probes[1].max.value, 5e-4 * ref.probes[1].max.value);
}

// ρ∞ = 1 is the trapezoidal rule: no numerical damping, so the undamped, frictionless crossing
// keeps E − E₀ − (the guidance work) at its tolerance, as Adams does (vehicle_energy_test.cpp).
// Scale W w_s = 200 J; at rtol 1e-6 the balance closes to 1e-4 of it. With ρ∞ = 0.5 the method
// removes energy from the resolved modes too (of order h³), which the same bound would see.
TEST(AlphaMethod, WithoutNumericalDampingTheUndampedCrossingKeepsItsEnergy) {
  testing::HalfCar car;
  car.c = 0.0;
  car.start = -1.0;
  VehicleSimulationSpec spec = testing::vehicle_run(testing::three_span_bridge(), {car.vehicle()}, 0.9);
  spec.integrator = alpha(1e-6, 1.0);
  const testing::EnergyBalance b = testing::energy_balance(spec);
  ASSERT_EQ(b.status, RunStatus::Ok) << b.message;
  const double worst = b.largest_error_J;
  const double scale = 11768.0 * 0.017;
  std::printf("[ measured ] energy balance %.2e of W w_s in %ld steps\n", worst / scale, b.steps);
  EXPECT_LT(worst, 1e-4 * scale);
}

}  // namespace
}  // namespace vbi
