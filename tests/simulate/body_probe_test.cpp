// A body probe of an independent coordinate (or its rate) is read from the state vector itself
// (VehicleBridgeSystem::body_probe's shortcut); every other body probe goes through the
// configuration solve and mechanism_probe_values. The shortcut against that reference path.

#include <gtest/gtest.h>

#include <algorithm>

#include "vbi/mbd/mechanism_probe.hpp"

#include "vehicle_fixtures.hpp"

namespace vbi {
namespace {

TEST(BodyProbes, IndependentCoordinatesReadFromTheStateEqualTheConfigurationSolve) {
  const BeamModel beam = testing::three_span_bridge();
  VehicleSimulationSpec spec = testing::vehicle_run(beam, {testing::HalfCar{}.vehicle()}, 1.0);
  using Q = MechanismQuantity;
  const std::vector<Q> quantities{Q::X, Q::Y, Q::Phi, Q::Vx, Q::Vy, Q::Omega};
  spec.probes.clear();
  for (mbd::BodyIndex body = 0; body < 3; ++body) {
    for (const Q q : quantities) spec.probes.push_back(testing::body_probe("p", body, q));
  }
  // A point off the centre: not an entry of the state (the reference path).
  VehicleProbe off_centre = testing::body_probe("front_corner", 0, Q::Y);
  off_centre.body.point_m = mbd::Vec2(1.2, 0.3);
  spec.probes.push_back(off_centre);
  VehicleBridgeSystem system(spec);

  // The static start, moved: every vehicle state off its rest value, so rates are not zero.
  Vector y = system.initial_state();
  const Eigen::Index n = system.beam_coordinates();
  for (Eigen::Index i = 2 * n; i < y.size(); ++i) y[i] += 1e-3 * static_cast<double>(i - 2 * n + 1);
  const double t = 0.05;
  Vector ydot(y.size());
  system.rhs(t, y, ydot);
  const mbd::Sample sample = system.vehicle_sample(0, t, y, false);
  int from_state = 0;
  for (std::size_t i = 0; i < spec.probes.size(); ++i) {
    const MechanismProbe& probe = spec.probes[i].body;
    const double reference = mechanism_probe_values(system.vehicle_model(0), {probe}, sample).front();
    // Exact: the configuration solve copies q_i and q̇_i from the state.
    EXPECT_EQ(system.probe(i, t, y, ydot), reference) << "body " << probe.body << " " << to_string(probe.quantity);
    const Eigen::Index c = mbd::coordinate_index(probe.body, probe.quantity == Q::X || probe.quantity == Q::Vx   ? mbd::Coordinate::X
                                                             : probe.quantity == Q::Y || probe.quantity == Q::Vy ? mbd::Coordinate::Y
                                                                                                                 : mbd::Coordinate::Phi);
    const auto& ind = system.partition(0).independent;
    if (probe.point_m.isZero() && std::find(ind.begin(), ind.end(), c) != ind.end()) ++from_state;
  }
  // Both paths are exercised: some probes are independent coordinates, some are not.
  EXPECT_GT(from_state, 0);
  EXPECT_LT(from_state, static_cast<int>(spec.probes.size()));
}

}  // namespace
}  // namespace vbi
