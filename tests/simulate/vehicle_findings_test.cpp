// The paper's qualitative findings for the Table 3 vehicle on the 3-span bridge at 50 km/h
// (Park & Park, part II, section 3.1), as assertions with margins. The cases are those shipped
// in cases/ (the same model built in C++), run at rtol = atol = 1e-5, where the quantities
// asserted here are converged to ~1e-4 (they move by < 2e-4 between 1e-4 and 1e-10).
#include <gtest/gtest.h>

#include <cstdio>

#include "simulate_fixtures.hpp"
#include "vehicle_fixtures.hpp"

namespace vbi {
namespace {

BeamModel bridge_with(const std::function<void(BeamDescription&)>& change) {
  BeamDescription d = testing::three_span_bridge().description();
  change(d);
  return BeamModel::build(d);
}

struct Crossing {
  double mid2_min = 0.0;   ///< most negative mid-span deflection of the second span, m
  double bounce = 0.0;     ///< range of the sprung centre of mass's vertical position, m
  std::vector<MovingForce> axle_loads;
};

Crossing cross(const BeamModel& beam, const testing::HalfCar& car) {
  VehicleSimulationSpec spec = testing::vehicle_run(beam, {car.vehicle()}, (24.0 - car.start + 1.0) / car.speed);
  spec.integrator.rtol = spec.integrator.atol = 1e-5;
  spec.probes = {testing::beam_probe("mid2", 12.0), testing::body_probe("bounce", 0, MechanismQuantity::Y)};
  const RunSummary r = run_vehicle_simulation(spec, nullptr);
  EXPECT_EQ(r.status, RunStatus::Ok) << r.message;
  const VehicleBridgeSystem system(spec);
  return {r.probes[0].min.value, r.probes[1].max.value - r.probes[1].min.value, system.static_axle_loads()};
}

testing::HalfCar table3() {
  testing::HalfCar car;
  car.start = -2.0;
  return car;
}

// Fig. 9: the vehicle model deflects the second span more than the moving-load model of the
// same static axle loads (measured -0.0204 m against -0.0175 m, +17%; asserted: +5%).
TEST(VehicleFindings, VehicleModelDeflectsTheSecondSpanMoreThanItsMovingLoad) {
  const BeamModel beam = testing::three_span_bridge();
  const testing::HalfCar car = table3();
  const Crossing vehicle = cross(beam, car);
  SimulationSpec load;
  load.beam = std::make_shared<const BeamModel>(beam);  // a copy of the bridge the vehicle crossed
  load.load.kind = MovingSystemKind::Forces;
  load.load.forces = vehicle.axle_loads;  // offsets from the front wheel
  load.load.path = {car.start + car.b2, car.speed, 0.0};
  load.integrator.rtol = 1e-8;
  load.integrator.atol = 1e-6;
  load.probes = {{"mid2", ProbeQuantity::Deflection, 12.0}};
  load.t_end_s = (24.0 - car.start + 1.0) / car.speed;
  load.output_interval_s = load.t_end_s / 100;
  const RunSummary r = run_simulation(load, nullptr);
  ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
  EXPECT_LT(vehicle.mid2_min, 1.05 * r.probes[0].min.value);
  std::printf("[ measured ] mid-span of span 2: vehicle %.6e m, moving load %.6e m (ratio %.4f)\n", vehicle.mid2_min,
              r.probes[0].min.value, vehicle.mid2_min / r.probes[0].min.value);
}

// Fig. 11 and Fig. 12: a continuous vertical foundation (K_c = 10 kN/m², C_c = 5 kN s/m²) and
// discrete spring-dampers under each mid-span (80 kN/m, 40 kN s/m: the continuous one lumped
// over a span) both reduce the vertical motion of the vehicle (the range of its bounce:
// measured -15% and -27%; asserted: -5%).
TEST(VehicleFindings, ContinuousAndDiscreteFoundationsReduceTheVehiclesVerticalMotion) {
  const testing::HalfCar car = table3();
  const Crossing plain = cross(testing::three_span_bridge(), car);
  const Crossing continuous = cross(bridge_with([](BeamDescription& d) {
                                      d.continuous_foundations.push_back({0.0, 24.0, 10e3, 5e3, 0.0, 0.0});
                                    }),
                                    car);
  const Crossing discrete = cross(bridge_with([](BeamDescription& d) {
                                    for (double x : {4.0, 12.0, 20.0}) {
                                      PointSprings s;
                                      s.vertical_N_per_m = 80e3;
                                      s.vertical_damping_Ns_per_m = 40e3;
                                      d.discrete_foundations.push_back({x, s});
                                    }
                                  }),
                                  car);
  EXPECT_LT(continuous.bounce, 0.95 * plain.bounce);
  EXPECT_LT(discrete.bounce, 0.95 * plain.bounce);
  EXPECT_GT(continuous.mid2_min, plain.mid2_min);  // less deflection as well
  EXPECT_GT(discrete.mid2_min, plain.mid2_min);
  std::printf("[ measured ] bounce range: plain %.5e m, continuous foundation %.5e m (%.1f%%), discrete %.5e m "
              "(%.1f%%)\n",
              plain.bounce, continuous.bounce, 100 * (continuous.bounce / plain.bounce - 1), discrete.bounce,
              100 * (discrete.bounce / plain.bounce - 1));
}

// Fig. 10: with a longer wheelbase (b1, b2 doubled) the second span deflects less while the
// vehicle is on it (measured -1.2%; asserted: less, by at least 0.5%).
TEST(VehicleFindings, LongerWheelbaseDeflectsTheSecondSpanLess) {
  const BeamModel beam = testing::three_span_bridge();
  testing::HalfCar longer = table3();
  longer.b1 *= 2;
  longer.b2 *= 2;
  const Crossing short_base = cross(beam, table3());
  const Crossing long_base = cross(beam, longer);
  EXPECT_GT(long_base.mid2_min, 0.995 * short_base.mid2_min);
  std::printf("[ measured ] mid-span of span 2: wheelbase 0.6 m %.6e m, 1.2 m %.6e m\n", short_base.mid2_min,
              long_base.mid2_min);
}

}  // namespace
}  // namespace vbi
