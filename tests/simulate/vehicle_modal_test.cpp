// The modal beam under vehicles: the cut-off rule of docs/case-format.md ([beam.reduction]:
// keep every mode up to the highest wheel-hop frequency) against the full FE model.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "vbi/case/case_spec.hpp"
#include "vbi/case/load_case.hpp"
#include "vbi/simulate/run.hpp"
#include "vbi/simulate/vehicle_bridge_system.hpp"

namespace vbi {
namespace {

// The Table 3 vehicle on the 3-span bridge (cases/bridge_3span_vehicle.toml) on the full FE
// model (the file ships a modal beam cut at 1.5 times the hop: shipped_alpha_test.cpp), against
// the same case on the modes below its wheel-hop frequency (the Hertz wheels on 350 kg axles:
// 154 and 166 Hz) with the static correction, both with the file's method. The bound on the impact
// factors is 1 %; measured 0.17 % (12 modes; 0.21 % under BDF at 1e-8).
// Below the rule the error grows: 9 modes (80 Hz)
// leave 0.9 %, 8 modes 1 %.
TEST(VehicleModalBeam, WheelHopCutoffKeepsTheThreeSpanImpactFactorsWithinOnePercentOfFullFe) {
  const std::string path = std::string(VBI_SOURCE_DIR) + "/cases/bridge_3span_vehicle.toml";
  const CaseSpec full_case = load_case(path, {"beam.reduction.enabled=false"});
  const auto beam = std::make_shared<const BeamModel>(BeamModel::build(full_case.beam));
  const VehicleSimulationSpec full = make_vehicle_simulation(full_case, beam);
  const double hop_Hz = VehicleBridgeSystem(full).highest_wheel_hop_Hz();
  // √(1.5 K_H δ₀^½ / m) / 2π with the rear wheel's 7111 N on 350 kg: 166 Hz (to 1 %).
  EXPECT_NEAR(hop_Hz, 166.0, 2.0);

  const CaseSpec modal_case = load_case(path, {"beam.reduction.cutoff=" + std::to_string(hop_Hz)});
  const VehicleSimulationSpec modal = make_vehicle_simulation(modal_case, beam);
  const RunSummary reference = run_vehicle_simulation(full, nullptr);
  const RunSummary reduced = run_vehicle_simulation(modal, nullptr);
  ASSERT_EQ(reference.status, RunStatus::Ok) << reference.message;
  ASSERT_EQ(reduced.status, RunStatus::Ok) << reduced.message;
  int compared = 0;
  for (std::size_t p = 0; p < reference.probes.size(); ++p) {
    if (!reference.probes[p].impact_factor) continue;
    ASSERT_TRUE(reduced.probes[p].impact_factor.has_value());
    const double a = reference.probes[p].impact_factor->value, b = reduced.probes[p].impact_factor->value;
    EXPECT_NEAR(b / a, 1.0, 1e-2) << reference.probes[p].probe.name;
    std::printf("[ measured ] %s: IF %.5f full FE (%ld steps), %.5f on %d modes (%ld steps): %.2e\n",
                reference.probes[p].probe.name.c_str(), a, reference.stats.steps, b, reduced.beam_coordinates,
                reduced.stats.steps, b / a - 1.0);
    ++compared;
  }
  EXPECT_EQ(compared, 3);  // the three mid-spans
}

}  // namespace
}  // namespace vbi
