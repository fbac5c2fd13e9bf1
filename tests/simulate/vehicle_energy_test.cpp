// Energy of the undamped, frictionless vehicle–bridge system (no suspension or contact damping,
// free-rolling wheels):
//     E = ½ḋᵀMḋ + ½dᵀKd + Σ vehicles (½q̇ᵀNq̇ + V_gravity + V_springs) + Σ wheels V_contact(δ)
// with V_contact = (2/5) K_H δ^{5/2}. The contact force is taken vertical at the contact point
// (the slope of the deflected beam is neglected there), which does work at the rate
//     dE/dt = Σ wheels on the beam N ẋ ∂w/∂x(x)
// (the same "guidance work" as for the moving mass: the vehicle rolls into the deflection basin
// without speeding up, so the road's vertical-only force takes up the weight's work, of order
// W times the deflection). E − E₀ − ∫ that power must stay at the integrator's tolerance; on a
// rigid bridge the power is zero and E itself is constant.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "simulate_fixtures.hpp"
#include "energy_balance.hpp"
#include "vehicle_fixtures.hpp"

namespace vbi {
namespace {

testing::HalfCar undamped_car() {
  testing::HalfCar car;
  car.c = 0.0;
  car.start = -1.0;
  return car;
}

// Scale: the weight times the static mid-span deflection, W w_s = 11768 N × 0.017 m = 200 J
// (the kinetic energy of the vehicle, 1.2e5 J, is carried along unchanged). At rtol = atol =
// 1e-9 the balance closes to ~1e-6 of it (measured 9e-7); the guidance work itself reaches
// 120 J by mid-crossing, so leaving it out would fail by 5 orders of magnitude.
TEST(VehicleEnergy, UndampedFrictionlessCrossingConservesEnergyUpToTheGuidanceWork) {
  VehicleSimulationSpec spec = testing::vehicle_run(testing::three_span_bridge(), {undamped_car().vehicle()}, 0.9);
  spec.integrator.rtol = spec.integrator.atol = 1e-9;
  const testing::EnergyBalance b = testing::energy_balance(spec);
  ASSERT_EQ(b.status, RunStatus::Ok) << b.message;
  const double scale = 11768.0 * 0.017;
  EXPECT_LT(b.largest_error_J, 1e-5 * scale);
  std::printf("[ measured ] energy balance on the bridge: largest |E - E0 - W_guidance| = %.3e J (%.2e of W w_s), "
              "largest |W_guidance| = %.3e J, %ld steps\n",
              b.largest_error_J, b.largest_error_J / scale, b.largest_work_J, b.steps);
}

// On a rigid road nothing works on the vehicle: E is constant to the integrator's tolerance,
// relative to the suspension's elastic energy scale W × (W / k) ~ 70 J.
TEST(VehicleEnergy, UndampedVehicleOnARigidBridgeKeepsItsEnergy) {
  testing::HalfCar car = undamped_car();
  VehicleSimulationSpec spec = testing::vehicle_run(testing::three_span_bridge(), {car.vehicle()}, 0.5);
  spec.rigid_bridge = true;
  spec.integrator.rtol = spec.integrator.atol = 1e-9;
  // Give it something to do: no static start, the wheels just touching (δ = 0) and the sprung
  // body 5 mm above its static position: the vehicle drops onto its wheels and bounces.
  spec.vehicles[0].static_start = false;
  spec.vehicles[0].initial.q[1] += 0.005;
  const testing::EnergyBalance b = testing::energy_balance(spec);
  ASSERT_EQ(b.status, RunStatus::Ok) << b.message;
  EXPECT_EQ(b.largest_work_J, 0.0);
  EXPECT_LT(b.largest_error_J, 1e-6 * 70.0);
  std::printf("[ measured ] energy on a rigid bridge: largest |E - E0| = %.3e J, %ld steps\n", b.largest_error_J, b.steps);
}

}  // namespace
}  // namespace vbi

namespace vbi {
namespace {

// The re-partition hook of the run loop: a 1 kg pendulum (1 m, on a revolute joint at the
// centre of a 100 kg wheel standing on a rigid road, free rolling: no horizontal force) released
// 30 degrees below the horizontal, with its y given as independent: at the bottom the dependent
// block becomes singular (dx/dy of the bob is unbounded there; paper step 6), vbi re-partitions
// and the swing goes on through it. With no damping the energy stays constant to 3e-5 of the
// pendulum's m g L = 9.8 J (measured 8e-6 at rtol 1e-9: most of it accumulates while the old
// dependent block approaches the re-partition threshold) and horizontal momentum is conserved.
TEST(VehicleRepartition, APendulumSwingingOnACartIsRepartitionedAndKeepsItsEnergy) {
  VehicleSpec cart;
  cart.name = "cart";
  cart.model.bodies = {mbd::Body{"wheel", 100.0, 0.5}, mbd::Body{"bob", 1.0, 1e-3}};
  cart.model.constraints.emplace_back(mbd::RevoluteJoint{"pivot", 1, mbd::Vec2(-1.0, 0.0), 0, mbd::Vec2::Zero()});
  cart.initial = mbd::zero_state(cart.model);
  mbd::set_body(cart.initial, 0, mbd::Vec2(-5.0, 0.1), 0.0);
  const double angle = -std::numbers::pi / 6;  // the bob 30 degrees below the horizontal, to the right
  mbd::set_body(cart.initial, 1, mbd::Vec2(-5.0 + std::cos(angle), 0.1 + std::sin(angle)), angle);
  cart.initial_partition = mbd::Partition{{0, 1, 2, 4}, {3, 5}};  // wheel x, y, phi and the bob's y
  cart.speed_m_per_s = 0.0;
  cart.static_start = false;  // the wheel starts just touching; the swing is the motion
  WheelSpec w;
  w.name = "w";
  w.body = 0;
  w.radius_m = 0.1;
  w.law = LinearContact{1e8};
  cart.wheels = {w};
  VehicleSimulationSpec spec = testing::vehicle_run(testing::three_span_bridge(), {cart}, 2.5);
  spec.rigid_bridge = true;
  spec.integrator.rtol = spec.integrator.atol = 1e-9;
  spec.probes = {testing::body_probe("bob_y", 1, MechanismQuantity::Y)};
  VehicleBridgeSystem system(spec);
  const RunControl control{spec.t_end_s, spec.output_interval_s, spec.integrator, {}};
  CoupledRun run(system, control);
  const double e0 = system.mechanical_energy(0.0, run.state());
  double worst = 0.0, momentum = 0.0, lowest = 1.0;
  while (run.step()) {
    const double t = run.time();
    const Vector& state = run.state();
    worst = std::max(worst, std::abs(system.mechanical_energy(t, state) - e0));
    const mbd::Sample s = system.vehicle_sample(0, t, state);
    momentum = std::max(momentum, std::abs(100.0 * s.qd[0] + 1.0 * s.qd[3]));
    lowest = std::min(lowest, s.q[4]);
  }
  const RunSummary summary = run.finish();
  ASSERT_EQ(summary.status, RunStatus::Ok) << summary.message;
  EXPECT_GE(summary.repartitions, 1);
  EXPECT_LT(lowest, -0.89);  // it swung through the bottom (y = 0.1 − 1 m at the lowest)
  EXPECT_LT(worst, 3e-5 * 9.80665);
  EXPECT_LT(momentum, 1e-6);
  std::printf("[ measured ] pendulum on a cart: %ld re-partitions, lowest bob y %.4f m, largest |E - E0| = %.2e J, "
              "largest |p_x| = %.2e kg m/s\n",
              summary.repartitions, lowest, worst, momentum);
}

// The model is immutable: a run changes nothing in it. Two systems built one after the other on
// the same VehicleBridgeModel (the second after the first has crossed, braked wheels and all)
// start from the same static equilibrium and reach the same extremes, bit for bit; a system
// built from the spec alone agrees with them too.
TEST(VehicleModel, OneModelDrivesTwoRunsToTheSameAnswer) {
  testing::HalfCar car;
  car.start = -1.0;
  car.front_traction = WheelTraction::Locked;  // a lock constraint lives in the model
  VehicleSimulationSpec spec = testing::vehicle_run(testing::three_span_bridge(), {car.vehicle()}, 0.4);
  spec.integrator.rtol = spec.integrator.atol = 1e-6;
  spec.probes = {testing::beam_probe("mid1", 4.0), testing::wheel_probe("front_force", 0, WheelQuantity::ContactForce)};
  const auto model = std::make_shared<const VehicleBridgeModel>(spec);
  const RunControl control{spec.t_end_s, spec.output_interval_s, spec.integrator, {}};
  std::vector<RunSummary> runs;
  std::vector<Vector> starts;
  for (int k = 0; k < 3; ++k) {
    VehicleBridgeSystem system = k < 2 ? VehicleBridgeSystem(model) : VehicleBridgeSystem(spec);
    starts.push_back(system.initial_state());
    runs.push_back(run_coupled(system, control, nullptr));
    ASSERT_EQ(runs.back().status, RunStatus::Ok) << runs.back().message;
  }
  for (int k = 1; k < 3; ++k) {
    EXPECT_EQ(starts[k], starts[0]);
    EXPECT_EQ(runs[k].stats.steps, runs[0].stats.steps);
    for (std::size_t p = 0; p < runs[0].probes.size(); ++p) {
      EXPECT_EQ(runs[k].probes[p].min.value, runs[0].probes[p].min.value) << runs[0].probes[p].probe.name;
      EXPECT_EQ(runs[k].probes[p].max.value, runs[0].probes[p].max.value) << runs[0].probes[p].probe.name;
    }
  }
  EXPECT_LT(runs[0].probes[0].min.value, -1e-3);  // the car did load the first span
}

}  // namespace
}  // namespace vbi
