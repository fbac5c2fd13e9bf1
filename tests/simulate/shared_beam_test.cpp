// The specs hold the built beam through std::shared_ptr<const BeamModel>: copies of a spec share
// one beam, a run on a shared beam is the run on a beam of its own to the last bit, and a null
// beam is refused with a clear error instead of being dereferenced.
#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>

#include "simulate_fixtures.hpp"
#include "vbi/case/case_error.hpp"
#include "vbi/case/case_spec.hpp"
#include "vbi/case/load_case.hpp"
#include "vbi/simulate/exact_moving_load.hpp"
#include "vbi/simulate/moving_load_system.hpp"
#include "vbi/simulate/moving_mass_vehicle.hpp"
#include "vbi/simulate/vehicle_bridge_system.hpp"
#include "vehicle_fixtures.hpp"

namespace vbi {
namespace {

TEST(SharedBeam, CopiesOfASpecShareTheBeamAndRunAsOnABeamOfTheirOwn) {
  SimulationSpec a = testing::moving_force(8, 0.5);
  a.integrator.method = IntegrationMethod::Exact;
  SimulationSpec b = a;
  EXPECT_EQ(a.beam.get(), b.beam.get());
  b.load.path.speed_m_per_s *= 1.5;
  SimulationSpec own = b;
  own.beam = std::make_shared<const BeamModel>(*b.beam);  // an explicit copy: the same beam, not shared
  const ExactModalBasis basis(a);
  EXPECT_TRUE(basis.fits(b));
  EXPECT_TRUE(basis.fits(own));
  const RunSummary shared = run_exact(b, basis, nullptr);
  const RunSummary separate = run_exact(own, ExactModalBasis(own), nullptr);
  ASSERT_EQ(shared.status, RunStatus::Ok) << shared.message;
  ASSERT_EQ(separate.status, RunStatus::Ok) << separate.message;
  EXPECT_EQ(shared.probes.at(0).min.value, separate.probes.at(0).min.value);
  EXPECT_EQ(shared.probes.at(0).max.value, separate.probes.at(0).max.value);
}

TEST(SharedBeam, ANullBeamIsRefusedWithAClearError) {
  SimulationSpec s = testing::moving_force(4, 0.5);
  s.beam.reset();
  EXPECT_THROW((void)run_simulation(s, nullptr), std::invalid_argument);
  EXPECT_THROW(MovingLoadSystem{s}, std::invalid_argument);
  s.integrator.method = IntegrationMethod::Exact;
  EXPECT_THROW((void)run_exact(s, nullptr), ExactMethodError);
  EXPECT_THROW(ExactModalBasis{s}, ExactMethodError);
  s.load.kind = MovingSystemKind::MassHertz;
  s.load.mass_kg = 1.0;
  s.load.hertz_N_per_m1_5 = 1e9;
  EXPECT_THROW((void)moving_mass_vehicle(s), std::invalid_argument);

  VehicleSimulationSpec v = testing::vehicle_run(testing::three_span_bridge(), {testing::HalfCar{}.vehicle()}, 1.0);
  v.beam.reset();
  EXPECT_THROW((void)run_vehicle_simulation(v, nullptr), std::invalid_argument);
  v.rigid_bridge = true;  // the road's length is the beam's: a rigid bridge needs one too
  EXPECT_THROW((void)run_vehicle_simulation(v, nullptr), std::invalid_argument);

  const CaseSpec c = load_case(std::string(VBI_SOURCE_DIR) + "/cases/moving_load_ss.toml");
  EXPECT_THROW((void)make_simulation(c, nullptr), CaseError);
  const CaseSpec car = load_case(std::string(VBI_SOURCE_DIR) + "/cases/bridge_3span_vehicle.toml");
  EXPECT_THROW((void)make_vehicle_simulation(car, nullptr), CaseError);
}

}  // namespace
}  // namespace vbi
