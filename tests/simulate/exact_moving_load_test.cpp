// integrator.method = "exact": the closed-form modal solution of the FE beam under moving
// forces, checked against (1) the Adams path on the same FE model, (2) the exact Timoshenko
// series, (3) linearity, (4) modal truncation with the static correction, and its extremes
// against dense sampling.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "simulate_fixtures.hpp"
#include "vbi/simulate/exact_moving_load.hpp"

namespace vbi {
namespace {

using testing::L;
using testing::P;

SimulationSpec exact_force(int elements, double alpha) {
  SimulationSpec s = testing::moving_force(elements, alpha);
  s.integrator.method = IntegrationMethod::Exact;
  return s;
}

double static_deflection() { return P * L * L * L / (48 * testing::EI); }

// Max |a − b| over the rows of one history column, and the two runs' row counts must agree.
double worst_difference(const testing::Collect& a, const testing::Collect& b, const std::string& column) {
  EXPECT_EQ(a.rows.size(), b.rows.size());
  const std::size_t ca = a.column(column), cb = b.column(column);
  EXPECT_LT(ca, a.columns.size()) << column;
  EXPECT_LT(cb, b.columns.size()) << column;
  double worst = 0.0;
  for (std::size_t i = 0; i < std::min(a.rows.size(), b.rows.size()); ++i) {
    EXPECT_DOUBLE_EQ(a.rows[i][0], b.rows[i][0]);
    worst = std::max(worst, std::abs(a.rows[i][ca] - b.rows[i][cb]));
  }
  return worst;
}

struct AdamsCase {
  const char* name;
  int forces;         // 1 or 3
  bool braking;
  int damping;        // 0 none, 1 Rayleigh, 2 modal ratios
};

class ExactAgainstAdams : public ::testing::TestWithParam<AdamsCase> {};

// The same 8-element FE model, all DOFs, integrated by CVODE Adams at rtol = atol = 1e-11
// (scaled): the two agree to the Adams error. Measured on the one-force case, the mid-span
// difference falls with the Adams tolerance, 4.8e-10, 7.6e-11, 1.6e-11 of w_static at 1e-9,
// 1e-10, 1e-11, and stays at 1.6e-11 at 1e-12 (the rounding floor of the two paths). The bound
// asserted is the 1e-8 of w_static (the larger of it and the Adams error); the printed
// differences are 1.6e-11 to 2.9e-10.
TEST_P(ExactAgainstAdams, HistoryAndImpactFactorMatchTheTimeSteppingPath) {
  const AdamsCase c = GetParam();
  SimulationSpec s = testing::moving_force(8, 0.5);
  if (c.forces == 3) s.load.forces = {{0.0, P}, {-0.1, 0.5 * P}, {-0.25, 1.5 * P}};
  if (c.braking) {
    // Enters at v and brakes at a constant rate; stops at 0.8 L (the last force on the beam).
    const double v = s.load.path.speed_m_per_s;
    s.load.path.acceleration_m_per_s2 = -v * v / (2 * 0.8 * L);
    s.t_end_s = 1.5 * s.load.path.stop_time_s();
    s.output_interval_s = s.t_end_s / 400;
  }
  BeamDescription d = s.beam->description();
  if (c.damping == 1) d.rayleigh = RayleighDamping{40.0, 2e-6};
  if (c.damping == 2) d.modal_damping = ModalDampingRatios{1, 3, 0.02, 0.05};
  s.beam = std::make_shared<const BeamModel>(BeamModel::build(d));
  s.probes = {{"mid", ProbeQuantity::Deflection, L / 2},
              {"quarter_v", ProbeQuantity::Velocity, 0.3 * L},
              {"rot", ProbeQuantity::Rotation, 0.1 * L},
              {"acc", ProbeQuantity::Acceleration, 0.6 * L}};
  s.integrator.rtol = 1e-11;
  s.integrator.atol = 1e-11;
  s.integrator.max_order = 12;
  testing::Collect adams, exact;
  const RunSummary ra = run_simulation(s, &adams);
  ASSERT_EQ(ra.status, RunStatus::Ok) << ra.message;
  s.integrator.method = IntegrationMethod::Exact;
  const RunSummary re = run_simulation(s, &exact);
  ASSERT_EQ(re.status, RunStatus::Ok) << re.message;

  const double ws = static_deflection();
  const double w = worst_difference(adams, exact, "mid_m") / ws;
  const double daf = worst_difference(adams, exact, "mid_daf");
  // Rates scale with ω₁: velocity by ω₁ w_s, rotation by w_s / L.
  const double omega1 = 2 * M_PI * re.modal_frequencies_Hz.at(0);
  const double v = worst_difference(adams, exact, "quarter_v_m_per_s") / (omega1 * ws);
  const double rot = worst_difference(adams, exact, "rot_rad") / (ws / L);
  std::printf("%s: mid %.2e, daf %.2e, velocity %.2e, rotation %.2e of the scales; IF %.12f vs %.12f\n", c.name, w,
              daf, v, rot, ra.probes[0].impact_factor->value, re.probes[0].impact_factor->value);
  EXPECT_LT(w, 1e-8);
  EXPECT_LT(daf, 1e-8);
  EXPECT_LT(v, 1e-8);
  EXPECT_LT(rot, 1e-8);
  EXPECT_NEAR(re.probes[0].impact_factor->value, ra.probes[0].impact_factor->value, 1e-8);
  EXPECT_NEAR(re.probes[0].impact_factor_total->value, ra.probes[0].impact_factor_total->value, 1e-8);
  // Extremes: the located maximum is never below a sample (it is the maximum of the same function).
  for (std::size_t p = 0; p < re.probes.size(); ++p) {
    const std::size_t col = p + 2 + (p > 0 ? 1 : 0);  // t, position, mid, mid_daf, ...
    double sampled_max = -1e300;
    for (const auto& row : exact.rows) sampled_max = std::max(sampled_max, row[col]);
    EXPECT_GE(re.probes[p].max.value, sampled_max - 1e-15 * std::abs(sampled_max)) << exact.columns[col];
  }
}

std::string case_name(const ::testing::TestParamInfo<AdamsCase>& c) { return c.param.name; }

INSTANTIATE_TEST_SUITE_P(MovingForces, ExactAgainstAdams,
                         ::testing::Values(AdamsCase{"OneForceUndamped", 1, false, 0},
                                           AdamsCase{"OneForceRayleigh", 1, false, 1},
                                           AdamsCase{"ThreeForcesModalRatios", 3, false, 2},
                                           AdamsCase{"OneForceBraking", 1, true, 0},
                                           AdamsCase{"ThreeForcesBrakingRayleigh", 3, true, 1}),
                         case_name);

// Against the exact Timoshenko series (Euler–Bernoulli, 1487 modes): the FE floor. At 32
// elements the IF error is below 1e-5 for α ≤ 1; the error falls with the element count at
// about the h⁴ rate of Hermite elements (frequencies converge at order 4).
TEST(ExactMethodTimoshenkoRegression, ImpactFactorMatchesTheSeriesAndConvergesWithElements) {
  const std::vector<double> alphas{0.05, 0.1, 0.25, 0.5, 0.75, 1.0};
  std::vector<double> worst_by_mesh;
  for (const int elements : {4, 8, 16, 32}) {
    double worst = 0.0;
    for (const double alpha : alphas) {
      const SimulationSpec s = exact_force(elements, alpha);
      const RunSummary r = run_simulation(s, nullptr);
      ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
      const analytic::MovingForceSeries exact(testing::table1(), P, s.load.path.speed_m_per_s, 1487);
      const double e1 = std::abs(r.probes[0].impact_factor->value - exact.impact_factor_during_crossing(L / 2).value);
      const double e2 =
          std::abs(r.probes[0].impact_factor_total->value - exact.impact_factor_until(L / 2, s.t_end_s).value);
      worst = std::max({worst, e1, e2});
    }
    worst_by_mesh.push_back(worst);
    std::printf("%2d elements: max |IF - IF_exact| over alpha <= 1 = %.3e\n", elements, worst);
  }
  EXPECT_LT(worst_by_mesh.back(), 1e-5);  // the bound at 32 elements
  for (std::size_t i = 1; i < worst_by_mesh.size(); ++i) {
    const double rate = std::log2(worst_by_mesh[i - 1] / worst_by_mesh[i]);
    std::printf("  rate %d -> %d elements: %.2f\n", 4 << (i - 1), 4 << i, rate);
    EXPECT_GT(rate, 2.0) << "the FE error must fall with the mesh";
  }
}

// A train is the sum of its axles: the model is linear, and the exact path is exact for each.
TEST(ExactMovingForce, TrainEqualsTheSumOfItsAxlesRunOneByOne) {
  SimulationSpec s = exact_force(16, 0.4);
  BeamDescription d = s.beam->description();
  d.rayleigh = RayleighDamping{20.0, 1e-6};
  s.beam = std::make_shared<const BeamModel>(BeamModel::build(d));
  s.load.forces = {{0.0, P}, {-0.07, 0.8 * P}, {-0.2, 1.3 * P}, {-0.31, P}};
  s.t_end_s = 3 * L / s.load.path.speed_m_per_s;
  s.output_interval_s = s.t_end_s / 300;
  s.probes.push_back({"acc", ProbeQuantity::Acceleration, 0.4 * L});
  testing::Collect train;
  ASSERT_EQ(run_simulation(s, &train).status, RunStatus::Ok);
  std::vector<std::vector<double>> sum(train.rows.size(), std::vector<double>(train.columns.size(), 0.0));
  const auto forces = s.load.forces;
  for (const MovingForce& f : forces) {
    s.load.forces = {f};
    testing::Collect one;
    ASSERT_EQ(run_simulation(s, &one).status, RunStatus::Ok);
    ASSERT_EQ(one.rows.size(), train.rows.size());
    for (std::size_t i = 0; i < one.rows.size(); ++i) {
      sum[i][one.column("midspan_m")] += one.rows[i][one.column("midspan_m")];
      sum[i][one.column("acc_m_per_s2")] += one.rows[i][one.column("acc_m_per_s2")];
    }
  }
  for (const char* col : {"midspan_m", "acc_m_per_s2"}) {
    const std::size_t c = train.column(col);
    double scale = 0.0, worst = 0.0;
    for (std::size_t i = 0; i < train.rows.size(); ++i) {
      scale = std::max(scale, std::abs(train.rows[i][c]));
      worst = std::max(worst, std::abs(train.rows[i][c] - sum[i][c]));
    }
    std::printf("%s: train vs sum of axles %.2e relative\n", col, worst / scale);
    EXPECT_LT(worst, 1e-12 * scale) << col;
  }
}

// [beam.reduction] with the static correction converges to the all-modes result as more modes
// are kept (32 elements, α = 0.5; measured: 4.5e-3, 3.9e-4, 8.0e-5, 8.0e-6, 7.7e-7, 3.7e-8 of
// w_static at 1, 3, 5, 9, 17, 33 modes: about k⁻⁴ for the mode-acceleration method).
TEST(ExactMovingForce, ModalTruncationWithStaticCorrectionConvergesToAllModes) {
  SimulationSpec s = exact_force(32, 0.5);
  testing::Collect all;
  const RunSummary full = run_simulation(s, &all);
  ASSERT_EQ(full.status, RunStatus::Ok);
  const double ws = static_deflection();
  double previous = 1e300;
  for (const int modes : {1, 3, 5, 9, 17, 33, 64}) {
    s.reduction.enabled = true;
    s.reduction.mode_count = modes;
    testing::Collect reduced;
    const RunSummary r = run_simulation(s, &reduced);
    ASSERT_EQ(r.status, RunStatus::Ok);
    const double history = worst_difference(all, reduced, "midspan_m") / ws;
    const double if_error = std::abs(r.probes[0].impact_factor->value - full.probes[0].impact_factor->value);
    std::printf("%2d modes: history %.2e of w_static, IF %.2e\n", modes, history, if_error);
    EXPECT_LT(history, previous);
    previous = history;
  }
  // 64 = every vertical mode of the 32-element beam: the correction is then zero and the run
  // is the all-modes one, to rounding.
  EXPECT_LT(previous, 1e-12);
}

// The extremes are roots of the exact derivative: sampling the same run 100x more densely never
// finds a larger value, and the located one lies within the curvature bound of the best sample.
TEST(ExactMovingForce, ExtremesAreLocatedAtRootsOfTheDerivative) {
  for (const double alpha : {0.1, 1.0, 2.0}) {
    SimulationSpec s = exact_force(16, alpha);
    const RunSummary coarse = run_simulation(s, nullptr);
    s.output_interval_s /= 100;
    testing::Collect dense;
    const RunSummary r = run_simulation(s, &dense);
    const std::size_t c = dense.column("midspan_m");
    double lowest = 1e300;
    for (const auto& row : dense.rows) lowest = std::min(lowest, row[c]);
    EXPECT_LE(coarse.probes[0].min.value, lowest * (1 - 1e-14));
    EXPECT_NEAR(coarse.probes[0].min.value, r.probes[0].min.value, 1e-14 * std::abs(lowest));
    EXPECT_NEAR(coarse.probes[0].min.value / lowest, 1.0, 1e-6);
  }
}

// A cut-off on an acceleration probe drops exactly the modes above it: the result equals a beam
// reduced to the modes below it (acceleration has no static correction), and the summary says so.
TEST(ExactMovingForce, AccelerationCutoffCountsOnlyTheModesBelowIt) {
  SimulationSpec s = exact_force(16, 0.5);
  s.probes = {{"acc", ProbeQuantity::Acceleration, 0.5 * L, 0.0}};
  const RunSummary all = run_simulation(s, nullptr);
  const double f3 = all.modal_frequencies_Hz.at(2), f4 = all.modal_frequencies_Hz.at(3);
  s.probes[0].cutoff_Hz = 0.5 * (f3 + f4);
  testing::Collect cut;
  const RunSummary rc = run_simulation(s, &cut);
  ASSERT_TRUE(rc.probes[0].cutoff_Hz);
  EXPECT_EQ(rc.probes[0].modes_counted, 3);
  s.probes[0].cutoff_Hz = 0.0;
  s.reduction.enabled = true;
  s.reduction.mode_count = 3;
  testing::Collect reduced;
  const RunSummary rr = run_simulation(s, &reduced);
  const double scale = std::abs(rr.probes[0].max.value) + std::abs(rr.probes[0].min.value);
  EXPECT_LT(worst_difference(cut, reduced, "acc_m_per_s2"), 1e-12 * scale);
  EXPECT_NEAR(rc.probes[0].max.value, rr.probes[0].max.value, 1e-12 * scale);
  // and the high modes do matter for the unfiltered FE acceleration
  EXPECT_GT(std::abs(all.probes[0].max.value - rc.probes[0].max.value), 1e-3 * scale);
}

TEST(ExactMovingForce, RefusesMovingMassAndCoupledDampingWithTheCause) {
  SimulationSpec s = exact_force(8, 0.5);
  s.load.kind = MovingSystemKind::MassContinuous;
  s.load.mass_kg = 10;
  EXPECT_THROW((void)run_simulation(s, nullptr), ExactMethodError);
  s = exact_force(8, 0.5);
  BeamDescription d = s.beam->description();
  d.discrete_foundations.push_back({0.2, PointSprings{1e6, 0, 0, 500.0, 0, 0}});
  s.beam = std::make_shared<const BeamModel>(BeamModel::build(d));
  try {
    (void)run_simulation(s, nullptr);
    FAIL() << "expected ExactMethodError";
  } catch (const ExactMethodError& e) {
    EXPECT_NE(std::string(e.what()).find("foundation.discrete[0].cv"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("adams"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vbi
