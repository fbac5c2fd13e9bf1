// The acceleration cut-off of EN 1991-2 (§6.4.6.1.2(3)) in every method (issue 25 §3): an
// acceleration probe with `cutoff` counts the vertical modes up to it, whether the beam is solved
// by the exact modal method, integrated node by node (Adams, BDF, α) or reduced to modes.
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

using testing::L;

double peak_to_peak(const RunSummary& r, std::size_t p) { return r.probes[p].max.value - r.probes[p].min.value; }

// Max |a − b| of one column over rows at the same times.
double worst_difference(const testing::Collect& a, const testing::Collect& b, const std::string& column) {
  EXPECT_EQ(a.rows.size(), b.rows.size());
  const std::size_t ca = a.column(column), cb = b.column(column);
  EXPECT_LT(ca, a.columns.size()) << column;
  EXPECT_LT(cb, b.columns.size()) << column;
  double worst = 0.0;
  for (std::size_t i = 0; i < std::min(a.rows.size(), b.rows.size()); ++i) {
    worst = std::max(worst, std::abs(a.rows[i][ca] - b.rows[i][cb]));
  }
  return worst;
}

// The 16-element Table 1 beam under a moving force, the cut-off between the third and fourth
// modes: the nodal FE model integrated by BDF and by α at rtol 1e-8 must give the exact method's
// three-mode acceleration (the same FE modes, closed form), to the integration tolerance; and
// both must differ from the all-mode acceleration, which the higher FE modes change. Bound: 1e-5
// of the peak-to-peak acceleration (the integrators' local error at 1e-8, accumulated over the
// ~400 outputs and amplified by the difference quotient of y'' the acceleration reads).
TEST(AccelerationCutoff, StepByStepMethodsCountTheSameModesAsTheExactMethod) {
  SimulationSpec s = testing::moving_force(16, 0.5);
  s.probes = {{"acc", ProbeQuantity::Acceleration, 0.4 * L, 0.0}};
  s.integrator.method = IntegrationMethod::Exact;
  const RunSummary all = run_simulation(s, nullptr);
  const double f3 = all.modal_frequencies_Hz.at(2), f4 = all.modal_frequencies_Hz.at(3);
  s.probes[0].cutoff_Hz = 0.5 * (f3 + f4);
  testing::Collect exact;
  const RunSummary re = run_simulation(s, &exact);
  ASSERT_EQ(re.status, RunStatus::Ok) << re.message;
  ASSERT_EQ(re.probes[0].modes_counted, 3);
  const double scale = peak_to_peak(re, 0);
  for (const IntegrationMethod method : {IntegrationMethod::Bdf, IntegrationMethod::GeneralizedAlpha}) {
    s.integrator.method = method;
    testing::Collect stepped;
    const RunSummary rs = run_simulation(s, &stepped);
    ASSERT_EQ(rs.status, RunStatus::Ok) << rs.message;
    EXPECT_EQ(rs.probes[0].modes_counted, 3);
    ASSERT_TRUE(rs.probes[0].cutoff_Hz.has_value());
    EXPECT_DOUBLE_EQ(*rs.probes[0].cutoff_Hz, 0.5 * (f3 + f4));
    const double history = worst_difference(exact, stepped, "acc_m_per_s2") / scale;
    const double peak = std::abs(rs.probes[0].max.value - re.probes[0].max.value) / scale;
    std::printf("[ measured ] %s: cut-off acceleration %.2e (history), %.2e (peak) of the peak-to-peak\n",
                to_string(method), history, peak);
    EXPECT_LT(history, 1e-5);
    EXPECT_LT(peak, 1e-5);
  }
  // The cut-off is not a no-op here: the modes above it change the FE acceleration.
  EXPECT_GT(std::abs(peak_to_peak(all, 0) - scale), 1e-3 * scale);
}

// A vehicle run (cases/yang_yau_1997.toml's sprung mass, full FE, α at rtol 1e-6) with a
// mid-span deck acceleration probe. With a 30 Hz cut-off (the first two modes of the 25 m beam,
// 4.8 and 19 Hz; the third is at 43 Hz) the peak moves by less than 1e-3 from 8 to 16 elements
// a span: the FE frequencies of the counted modes move by ~1e-4 (h⁴ convergence), the
// integration error at rtol 1e-6 is smaller. Measured: 4.2e-5. Without the cut-off the peak moves
// by 1.2 % (the modes above 30 Hz, which each mesh has differently); the test asks for 0.3 %.
TEST(AccelerationCutoff, VehicleRunDeckAccelerationWithACutoffIsMeshIndependent) {
  auto run = [](int elements, double cutoff_Hz) {
    const std::string file = std::string(VBI_SOURCE_DIR) + "/cases/yang_yau_1997.toml";
    CaseSpec spec = load_case(file, {"beam.elements_per_span=" + std::to_string(elements), "beam.reduction.enabled=false",
                                     "integrator.method=\"alpha\"", "integrator.rtol=1e-6", "integrator.atol=1e-6"});
    VehicleProbe p;  // kind Beam
    p.beam.name = "deck_acc";
    p.beam.quantity = ProbeQuantity::Acceleration;
    p.beam.x_m = 12.5;
    p.beam.cutoff_Hz = cutoff_Hz;
    spec.vehicles->probes.push_back(p);
    const auto beam = std::make_shared<const BeamModel>(BeamModel::build(spec.beam));
    RunSummary r = run_vehicle_simulation(make_vehicle_simulation(spec, beam), nullptr);
    EXPECT_EQ(r.status, RunStatus::Ok) << r.message;
    return r;
  };
  auto deck = [](const RunSummary& r) {
    for (const ProbeSummary& p : r.probes) {
      if (p.probe.name == "deck_acc") return std::max(std::abs(p.max.value), std::abs(p.min.value));
    }
    ADD_FAILURE() << "no deck_acc probe";
    return 0.0;
  };
  const RunSummary coarse = run(8, 30.0), fine = run(16, 30.0);
  const double cut8 = deck(coarse), cut16 = deck(fine);
  const double all8 = deck(run(8, 0.0)), all16 = deck(run(16, 0.0));
  std::printf("[ measured ] peak deck acceleration: cut-off 30 Hz %.6f / %.6f m/s2 (8 / 16 elements, %.1e); all "
              "modes %.6f / %.6f (%.1e)\n",
              cut8, cut16, cut16 / cut8 - 1.0, all8, all16, all16 / all8 - 1.0);
  for (const ProbeSummary& p : coarse.probes) {
    if (p.probe.name == "deck_acc") {
      EXPECT_EQ(p.modes_counted, 2);  // modes 1 and 2 (4.8, 19 Hz) below 30 Hz
    }
  }
  EXPECT_NEAR(cut16 / cut8, 1.0, 1e-3);
  EXPECT_GT(std::abs(all16 / all8 - 1.0), 3e-3);
}

}  // namespace
}  // namespace vbi
