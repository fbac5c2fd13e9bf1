// History samples at the edges of the run's events: an output time that coincides with a
// contact point crossing a node (the integrator restarts there) must be as accurate as any
// other sample. At 300 km/h, 1 ms sampling and 0.5 m elements, a wheel sits on a node at a
// sampled instant every 6 ms.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "simulate_fixtures.hpp"
#include "vbi/case/case_spec.hpp"
#include "vbi/case/load_case.hpp"
#include "vbi/simulate/run.hpp"
#include "vbi/simulate/vehicle_bridge_system.hpp"

namespace vbi {
namespace {

// One ICE 3 coach (cases/trains/ice3.toml's car, linear wheels of 1e9 N/m) over the 20 m deck of
// cases/rail_ss_20m.toml at 40 elements (a node every 0.5 m), the leading axle 0.5 m before it:
// at t = 0.114 s and 0.120 s both front wheelsets stand on nodes.
const char* const coach_on_40_elements = R"(
[beam]
elements_per_span = 40
supports = ["pinned", "roller"]
[beam.section]
EI = "8.0e10 N m^2"
E = "35 GPa"
A = "8 m^2"
mass_per_length = "25000 kg/m"
[[beam.spans]]
length = "20 m"
[beam.damping]
ratios = 0.01
[integrator]
method = "bdf"
rtol = 1e-6
atol = 1e-6
[output]
t_end = "0.3 s"
interval = "0.001 s"
[[probes]]
name = "midspan_acc"
quantity = "acceleration"
x = "10 m"
[[vehicles]]
name = "coach"
type = "railcar"
start = "-0.5 m"
speed = "300 km/h"
radius = "0.46 m"
contact = "linear"
stiffness = "1e9 N/m"
body_mass = "47800 kg"
body_pitch_inertia = "1957888 kg m^2"
bogie_mass = "3500 kg"
bogie_pitch_inertia = "1715 kg m^2"
wheelset_mass = "1800 kg"
bogie_spacing = "17.375 m"
axle_spacing = "2.5 m"
primary_stiffness = "2400 kN/m"
primary_damping = "20 kN s/m"
secondary_stiffness = "700 kN/m"
secondary_damping = "40 kN s/m"
)";

std::vector<double> acceleration_history(const std::vector<std::string>& overrides) {
  const CaseSpec spec = load_case_from_string(coach_on_40_elements, "coach.toml", overrides);
  const auto beam = std::make_shared<const BeamModel>(BeamModel::build(spec.beam));
  testing::Collect h;
  const RunSummary r = run_vehicle_simulation(make_vehicle_simulation(spec, beam), &h);
  EXPECT_EQ(r.status, RunStatus::Ok) << r.message;
  const std::size_t c = h.column("midspan_acc_m_per_s2");
  std::vector<double> a;
  for (const auto& row : h.rows) a.push_back(row.at(c));
  return a;
}

// The shipped-style run (BDF at rtol 1e-6, restarts at the nodes) against the same at rtol 1e-8:
// every sample of the mid-span acceleration within 1 % of its peak (measured 0.15 % at the worst
// sample, as without restarts at the nodes). Before, the samples on the nodes came from the
// restart's first step, 3e-8 s long, whose interpolant's derivative carries its Newton error
// times 1/h: 2.3 % and 5.1 % of the peak at 0.114 s and 0.120 s.
TEST(HistoryEdges, DeckAccelerationSampledWhileWheelsStandOnNodesIsAsAccurateAsElsewhere) {
  const std::vector<double> run = acceleration_history({});
  const std::vector<double> ref = acceleration_history({"integrator.rtol=1e-8", "integrator.atol=1e-8"});
  ASSERT_EQ(run.size(), ref.size());
  double peak = 0.0, worst = 0.0;
  std::size_t worst_at = 0;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    peak = std::max(peak, std::abs(ref[k]));
    if (std::abs(run[k] - ref[k]) > worst) {
      worst = std::abs(run[k] - ref[k]);
      worst_at = k;
    }
  }
  std::printf("[ measured ] worst sample %.2e of the peak %.4f m/s2, at t = %.3f s\n", worst / peak, peak,
              static_cast<double>(worst_at) * 1e-3);
  for (const std::size_t k : {std::size_t{114}, std::size_t{120}}) {
    EXPECT_LT(std::abs(run.at(k) - ref.at(k)), 1e-2 * peak) << "t = " << static_cast<double>(k) * 1e-3 << " s";
  }
  EXPECT_LT(worst, 1e-2 * peak);
}

}  // namespace
}  // namespace vbi
