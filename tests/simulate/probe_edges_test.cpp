// Probes at the edges of the beam: x = 0, every node (the interior support among them) and
// x = L, for every beam quantity and every method. A probe on a rigid support used to crash
// the exact method (an empty list of modes to evaluate); here each quantity there must be the
// physics': w, ẇ and ẅ vanish on a support, the bending moment at a pinned end, the slope and
// the axial motion do not, and the exact method and Adams agree everywhere.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "simulate_fixtures.hpp"
#include "vbi/simulate/exact_moving_load.hpp"

namespace vbi {
namespace {

using testing::EA;
using testing::EI;
using testing::L;
using testing::m_beam;
using testing::P;

// Two equal spans of the Table 1 beam (pinned, roller, roller), 3 elements a span, under the
// 349 kgf force at α = 0.3 of the first span.
SimulationSpec two_span_force(IntegrationMethod method) {
  SimulationSpec s = testing::moving_force(3, 0.3);
  BeamDescription d;
  d.spans = {{L, {EI, EA, m_beam}}, {L, {EI, EA, m_beam}}};
  d.elements_per_span = 3;
  d.supports = {{SupportKind::Pinned, {}}, {SupportKind::Roller, {}}, {SupportKind::Roller, {}}};
  d.rayleigh = RayleighDamping{20.0, 1e-6};
  s.beam = std::make_shared<const BeamModel>(BeamModel::build(d));
  s.t_end_s = 2 * (2 * L) / s.load.path.speed_m_per_s;
  s.output_interval_s = s.t_end_s / 400;
  s.integrator.method = method;
  s.integrator.rtol = 1e-10;
  s.integrator.atol = 1e-10;
  s.probes.clear();
  return s;
}

// Every node of the 2-span mesh (x = 0, the nodes, the interior support L, the end 2L).
std::vector<double> edge_positions() {
  std::vector<double> x;
  for (int i = 0; i <= 6; ++i) x.push_back(i * L / 3);
  return x;
}

bool on_support(double x) { return std::abs(x) < 1e-12 || std::abs(x - L) < 1e-12 || std::abs(x - 2 * L) < 1e-12; }

struct QuantityCase {
  ProbeQuantity quantity;
  const char* name;
};

class ProbeAtEveryNode : public ::testing::TestWithParam<QuantityCase> {};

TEST_P(ProbeAtEveryNode, ExactAndAdamsRunAndAgreeWithZeroMotionOnSupports) {
  const QuantityCase c = GetParam();
  SimulationSpec exact = two_span_force(IntegrationMethod::Exact);
  for (double x : edge_positions()) exact.probes.push_back({std::string(c.name) + "_" + std::to_string(x), c.quantity, x});
  const RunSummary e = run_simulation(exact, nullptr);
  ASSERT_EQ(e.status, RunStatus::Ok) << e.message;
  ASSERT_EQ(e.probes.size(), edge_positions().size());
  // The scale of the quantity: its largest magnitude over the nodes.
  double scale = 0.0;
  for (const auto& p : e.probes) scale = std::max({scale, std::abs(p.max.value), std::abs(p.min.value)});
  if (c.quantity == ProbeQuantity::Longitudinal) {
    // A vertical force without friction does no axial work: bending and axial motion are
    // uncoupled in the linear beam, so u = 0 at every point, for both methods.
    EXPECT_EQ(scale, 0.0);
    SimulationSpec adams = exact;
    adams.integrator.method = IntegrationMethod::Adams;
    const RunSummary a = run_simulation(adams, nullptr);
    ASSERT_EQ(a.status, RunStatus::Ok) << a.message;
    for (const auto& p : a.probes) EXPECT_EQ(std::max(std::abs(p.max.value), std::abs(p.min.value)), 0.0);
    return;
  }
  ASSERT_GT(scale, 0.0);
  for (std::size_t i = 0; i < e.probes.size(); ++i) {
    const double x = edge_positions()[i];
    const auto& p = e.probes[i];
    const double peak = std::max(std::abs(p.max.value), std::abs(p.min.value));
    const bool held = c.quantity == ProbeQuantity::Deflection || c.quantity == ProbeQuantity::Velocity ||
                      c.quantity == ProbeQuantity::Acceleration;
    if (held && on_support(x)) {
      // The support DOF is removed from the model: the value is zero, not rounding.
      EXPECT_EQ(peak, 0.0) << c.name << " at x = " << x;
      EXPECT_FALSE(p.impact_factor.has_value()) << "no impact factor where the static deflection is 0";
    }
    if (c.quantity == ProbeQuantity::Moment && (std::abs(x) < 1e-12 || std::abs(x - 2 * L) < 1e-12)) {
      // A pinned or roller end carries no moment: the element's end forces in equilibrium
      // with nothing, to the rounding of K u (1e-9 of the scale is far above it).
      EXPECT_LT(peak, 1e-9 * scale) << "moment at the end x = " << x;
    }
    if (c.quantity == ProbeQuantity::Rotation && on_support(x)) {
      EXPECT_GT(peak, 1e-3 * scale) << "a support does not hold the slope";
    }
  }
  if (c.quantity == ProbeQuantity::Moment) return;  // the time-stepping paths refuse moment probes
  SimulationSpec adams = exact;
  adams.integrator.method = IntegrationMethod::Adams;
  const RunSummary a = run_simulation(adams, nullptr);
  ASSERT_EQ(a.status, RunStatus::Ok) << a.message;
  ASSERT_EQ(a.probes.size(), e.probes.size());
  // Same FE model, every mode (exact) against Adams at rtol 1e-10: they differ by the Adams
  // error, ~1e-9 of the scale for w and θ measured; acceleration carries the highest modes'
  // content, which Adams resolves to ~1e-5 of its scale. Bounds: 1e-6 and 1e-3.
  const double tol = c.quantity == ProbeQuantity::Acceleration ? 1e-3 : 1e-6;
  for (std::size_t i = 0; i < e.probes.size(); ++i) {
    EXPECT_NEAR(a.probes[i].max.value, e.probes[i].max.value, tol * scale) << c.name << " max at x = " << edge_positions()[i];
    EXPECT_NEAR(a.probes[i].min.value, e.probes[i].min.value, tol * scale) << c.name << " min at x = " << edge_positions()[i];
  }
}

INSTANTIATE_TEST_SUITE_P(BeamQuantities, ProbeAtEveryNode,
                         ::testing::Values(QuantityCase{ProbeQuantity::Deflection, "deflection"},
                                           QuantityCase{ProbeQuantity::Velocity, "velocity"},
                                           QuantityCase{ProbeQuantity::Acceleration, "acceleration"},
                                           QuantityCase{ProbeQuantity::Rotation, "rotation"},
                                           QuantityCase{ProbeQuantity::Longitudinal, "longitudinal"},
                                           QuantityCase{ProbeQuantity::Moment, "moment"}),
                         [](const ::testing::TestParamInfo<QuantityCase>& param) { return std::string(param.param.name); });

// The only probe on a support: every mode is unseen, and the run must still give zeros (it
// crashed on an empty list of modes). The same for a moving mass, whose beam steps in time.
TEST(ProbeOnSupport, AloneGivesZeroDeflectionForTheExactMethodAndTheMovingMass) {
  SimulationSpec s = testing::moving_force(4, 0.3);
  s.integrator.method = IntegrationMethod::Exact;
  for (double x : {0.0, L}) {
    s.probes = {{"support", ProbeQuantity::Deflection, x}};
    const RunSummary r = run_simulation(s, nullptr);
    ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
    EXPECT_EQ(r.probes[0].max.value, 0.0);
    EXPECT_EQ(r.probes[0].min.value, 0.0);
    EXPECT_FALSE(r.probes[0].impact_factor.has_value());
  }
  SimulationSpec mass = testing::moving_force(4, 0.3);
  mass.load.kind = MovingSystemKind::MassContinuous;
  mass.load.forces.clear();
  mass.load.mass_kg = 349.0;
  mass.load.gravity_m_per_s2 = P / 349.0;
  mass.probes = {{"support", ProbeQuantity::Deflection, 0.0}, {"end", ProbeQuantity::Acceleration, L}};
  const RunSummary r = run_simulation(mass, nullptr);
  ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
  for (const auto& p : r.probes) {
    EXPECT_EQ(p.max.value, 0.0) << p.probe.name;
    EXPECT_EQ(p.min.value, 0.0) << p.probe.name;
  }
}

}  // namespace
}  // namespace vbi
