// The classic sprung-mass benchmark of vehicle–bridge interaction (Yang & Yau, "Vehicle-bridge
// interaction element for dynamic analysis", J. Struct. Eng. 123(11), 1997; also in Yang, Yau
// & Wu, "Vehicle-Bridge Interaction Dynamics", 2004): a simply supported beam L = 25 m,
// E = 2.87 GPa, I = 2.9 m⁴, m = 2303 kg/m (ω₁ = (π/L)² √(EI/m) = 30.02 rad/s), crossed at
// 100 km/h by a sprung mass M_v = 5750 kg on a spring k_v = 1595 kN/m, undamped, starting in
// static equilibrium.
//
// Reference: an independent modal solution written here (not vbi's beam): the beam in its
// first 20 modes sin(nπx/L) (the static deflection at mid-span is converged to ~1/21⁴ = 5e-6),
// the contact point massless and in continuous contact,
//     M_v z̈ = k_v (w_c − z),                           z: the mass's displacement from rest
//     q̈_n + ω_n² q_n = −(2 / m L) [M_v g + k_v (w_c − z)] sin(nπ x_c / L),   x_c = v t,
//     w_c = Σ q_n sin(nπ x_c / L),
// integrated with vbi::Integrator (Adams, rtol 1e-11). No published numbers are used (none were
// at hand in a form to compare digits with); the solution above is the reference.
//
// vbi: the beam as 8 Hermite elements, the vehicle as a multibody model (sprung body held
// level, a light axle sliding under it, a wheel pinned to the axle) with a stiff linear contact,
// BDF at rtol = atol = 1e-6. Differences: the FE discretisation (measured 3.4e-4 of the peaks at
// 8 elements, 1.9e-4 at 16; the same at rtol 1e-9), the 1 kg of axle and wheel (2e-4 of M_v)
// and the contact compliance (M_v g / k_c = 6e-7 m, 2e-5 of the spring's static deflection).
// Tolerance: 2e-3 of each response's peak.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>
#include <string>
#include <sstream>
#include <limits>
#include <fstream>
#include <cstdio>

#include "simulate_fixtures.hpp"
#include "vbi/case/case_spec.hpp"
#include "vbi/case/load_case.hpp"
#include "vbi/integrate/integrator.hpp"
#include "vehicle_fixtures.hpp"

namespace vbi {
namespace {

constexpr double L = 25.0, E = 2.87e9, I = 2.9, m = 2303.0, Mv = 5750.0, kv = 1595e3, g = 9.80665;
constexpr double v = 100.0 / 3.6, pi = 3.14159265358979323846;
constexpr int modes = 20;

template <int modes>
class ModalSprungMassOf final : public OdeSystem {
 public:
  [[nodiscard]] Eigen::Index size() const override { return 2 * modes + 2; }
  void rhs(double t, const ConstVectorRef& y, VectorRef ydot) override {
    const double x = v * t;
    const bool on = x >= 0.0 && x <= L;
    double wc = 0.0;
    for (int n = 1; n <= modes; ++n) wc += on ? y(n - 1) * std::sin(n * pi * x / L) : 0.0;
    const double z = y(2 * modes), force = Mv * g + kv * (wc - z);
    for (int n = 1; n <= modes; ++n) {
      const double w = omega(n);
      ydot(n - 1) = y(modes + n - 1);
      ydot(modes + n - 1) = -w * w * y(n - 1) - (on ? 2.0 / (m * L) * force * std::sin(n * pi * x / L) : 0.0);
    }
    ydot(2 * modes) = y(2 * modes + 1);
    ydot(2 * modes + 1) = kv * (wc - z) / Mv;
  }
  [[nodiscard]] Vector tolerance_scales() const override {
    Vector s = Vector::Ones(size()) * 1e-3;
    s.segment(modes, modes) *= 30.0;
    s(2 * modes + 1) *= 30.0;
    return s;
  }
  static double omega(int n) { return std::pow(n * pi / L, 2) * std::sqrt(E * I / m); }
  static double midspan(const Vector& y) {
    double w = 0.0;
    for (int n = 1; n <= modes; ++n) w += y(n - 1) * std::sin(n * pi / 2);
    return w;
  }
  /// The mass's vertical acceleration, k_v (w_c − z) / M_v.
  static double acceleration(double t, const Vector& y) {
    const double x = v * t;
    double wc = 0.0;
    for (int n = 1; n <= modes; ++n) wc += (x >= 0.0 && x <= L) ? y(n - 1) * std::sin(n * pi * x / L) : 0.0;
    return kv * (wc - y(2 * modes)) / Mv;
  }
};
using ModalSprungMass = ModalSprungMassOf<modes>;

// The wheel of the vbi model: a stiff linear spring standing in for continuous contact, or the
// rigid (continuous, bilateral) contact itself.
void run_benchmark(bool rigid_wheel, double tolerance);

TEST(YangYauBenchmark, SprungMassCrossingMatchesAnIndependentModalSolution) { run_benchmark(false, 2e-3); }

// Rigid contact is the reference's own assumption (the contact point follows the beam): only
// the FE discretisation (3.4e-4 at 8 elements) and the 1 kg of axle and wheel remain.
TEST(YangYauBenchmark, SprungMassOnARigidWheelMatchesTheIndependentModalSolution) { run_benchmark(true, 1e-3); }

void run_benchmark(bool rigid_wheel, double tolerance) {
  const double t_end = L / v;
  const int samples = 200;
  // Reference.
  ModalSprungMass reference;
  IntegratorOptions tight;
  tight.rtol = 1e-11;
  tight.atol = 1e-11;
  Integrator integrator(reference, 0.0, Vector::Zero(reference.size()), tight);
  std::vector<double> w_ref, z_ref;
  for (int i = 0; i <= samples; ++i) {
    const double t = t_end * i / samples;
    if (i > 0) integrator.advance(t, t_end);
    const Vector& y = integrator.state();
    w_ref.push_back(ModalSprungMass::midspan(y));
    z_ref.push_back(y(2 * modes));
  }
  EXPECT_NEAR(ModalSprungMass::omega(1), 30.02, 0.005);

  // vbi.
  BeamDescription d;
  d.spans = {{L, {E * I, 1e12, m}}};
  d.elements_per_span = 8;
  d.supports = {{SupportKind::Pinned, {}}, {SupportKind::Roller, {}}};
  const BeamModel beam = BeamModel::build(d);
  VehicleSpec car;
  car.name = "sprung_mass";
  const double R = 0.5, h = 1.0, k_contact = 1e11;
  car.model.bodies = {mbd::Body{"mass", Mv, 100.0}, mbd::Body{"axle", 0.5, 1e-3}, mbd::Body{"wheel", 0.5, 1e-3}};
  car.model.constraints.emplace_back(mbd::TranslationalJoint{"guide", 1, mbd::Vec2::Zero(), 0, mbd::Vec2(0.0, R - h),
                                                             mbd::Vec2(0.0, 1.0), 0.0});
  car.model.constraints.emplace_back(mbd::RevoluteJoint{"hub", 2, mbd::Vec2::Zero(), 1, mbd::Vec2::Zero()});
  // The benchmark's mass only moves vertically: no pitch (it would stand on its axle like an
  // inverted pendulum).
  car.model.constraints.emplace_back(
      mbd::AbsoluteConstraint{"no pitch", 0, mbd::Coordinate::Phi, mbd::DrivingProfile::constant(0.0)});
  car.model.forces.springs.push_back(mbd::SpringDamperActuator{"spring", 1, mbd::Vec2::Zero(), 0, mbd::Vec2::Zero(),
                                                               h - R + Mv * g / kv, kv, 0.0, 0.0});
  car.initial = mbd::zero_state(car.model);
  mbd::set_body(car.initial, 0, mbd::Vec2(0.0, h), 0.0);
  mbd::set_body(car.initial, 1, mbd::Vec2(0.0, R), 0.0);
  mbd::set_body(car.initial, 2, mbd::Vec2(0.0, R), 0.0);
  car.speed_m_per_s = v;
  WheelSpec wheel;
  wheel.name = "wheel";
  wheel.body = 2;
  wheel.radius_m = R;
  wheel.law = LinearContact{k_contact};
  // The stiff contact stands in for continuous contact; damped critically for the 1 kg below
  // it, c = 2 √(k_c m), so its own 7e4 Hz mode does not ring (δ̇ ≈ 0 along the crossing).
  wheel.damping_N_s_per_m = 2.0 * std::sqrt(k_contact * 1.0);
  if (rigid_wheel) {
    wheel.law = RigidContact{};
    wheel.damping_N_s_per_m = 0.0;
  }
  car.wheels = {wheel};
  VehicleSimulationSpec spec = testing::vehicle_run(beam, {car}, t_end);
  spec.integrator.rtol = spec.integrator.atol = 1e-6;
  if (rigid_wheel) spec.integrator.linear = LinearSolverKind::DenseDifferenceQuotient;  // rigid contact: CVODE's own Jacobian
  spec.output_interval_s = t_end / samples;
  spec.probes = {testing::beam_probe("midspan", L / 2), testing::body_probe("mass", 0, MechanismQuantity::Y)};
  testing::Collect history;
  const RunSummary r = run_vehicle_simulation(spec, &history);
  ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
  ASSERT_EQ(history.rows.size(), w_ref.size());

  const double z0 = history.rows.front()[4];  // the mass's static position on the approach
  double w_peak = 0.0, z_peak = 0.0, dw = 0.0, dz = 0.0;
  for (std::size_t i = 0; i < w_ref.size(); ++i) {
    w_peak = std::max(w_peak, std::abs(w_ref[i]));
    z_peak = std::max(z_peak, std::abs(z_ref[i]));
    dw = std::max(dw, std::abs(history.rows[i][2] - w_ref[i]));
    dz = std::max(dz, std::abs(history.rows[i][4] - z0 - z_ref[i]));
  }
  EXPECT_FALSE(r.valid_until_s) << "the wheel would leave the beam at t = " << *r.valid_until_s;
  EXPECT_LT(dw, tolerance * w_peak);
  EXPECT_LT(dz, tolerance * z_peak);
  std::printf("[ measured ] Yang & Yau (%s wheel): mid-span peak %.6e m (reference), |dw| <= %.2e of it; mass peak %.6e m, "
              "|dz| <= %.2e of it; vbi %ld steps, %.3f s wall\n",
              rigid_wheel ? "rigid" : "stiff linear", w_peak, dw / w_peak, z_peak, dz / z_peak, r.stats.steps,
              r.wall_time_s);
}

// The shipped benchmark case, cases/yang_yau_1997.toml, as vbi run reads it (a modal beam with
// the static correction, the rigid wheel, the generalised-α method): the maxima while the mass is on the bridge
// (0 ≤ t ≤ L/v, sampled every 1 ms in both solutions) against the independent modal solution
// above with 40 modes at rtol 1e-11, whose maxima are converged to ~1/41⁴ = 4e-7 (deflection)
// and ~1e-6 (acceleration, from w_c). The bounds: mid-span within 2e-4 and the mass's
// acceleration within 2e-3 of the peak. What remains is the case's own truncation (its modes
// and tolerances), the FE beam, and the 1 kg of axle and wheel (2e-4 of M_v).
// The shipped case (or it with `overrides`) against the 40-mode modal solution: the peak
// mid-span deflection and the peak acceleration of the mass while it is on the bridge.
void shipped_case_against_the_reference(const std::vector<std::string>& overrides, const char* label) {
  constexpr int reference_modes = 40;
  using Reference = ModalSprungMassOf<reference_modes>;
  const double t_on = L / v, dt = 1e-3;
  Reference reference;
  IntegratorOptions tight;
  tight.rtol = tight.atol = 1e-11;
  Integrator integrator(reference, 0.0, Vector::Zero(reference.size()), tight);
  double w_ref = 0.0, a_ref = 0.0;
  const int samples = static_cast<int>(std::floor(t_on / dt));
  for (int i = 1; i <= samples; ++i) {
    integrator.advance(i * dt, t_on);
    w_ref = std::max(w_ref, std::abs(Reference::midspan(integrator.state())));
    a_ref = std::max(a_ref, std::abs(Reference::acceleration(i * dt, integrator.state())));
  }
  std::vector<std::string> sets{"output.interval=\"1 ms\""};
  sets.insert(sets.end(), overrides.begin(), overrides.end());
  const CaseSpec spec = load_case(std::string(VBI_SOURCE_DIR) + "/cases/yang_yau_1997.toml", sets);
  const auto beam = std::make_shared<const BeamModel>(BeamModel::build(spec.beam));
  const VehicleSimulationSpec sim = make_vehicle_simulation(spec, beam);
  testing::Collect history;
  const RunSummary r = run_vehicle_simulation(sim, &history);
  ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
  const std::size_t tc = history.column("t_s"), wc = history.column("midspan_m"), ac = history.column("acc_m_per_s2");
  ASSERT_LT(ac, history.columns.size());
  double w = 0.0, a = 0.0;
  for (const auto& row : history.rows) {
    if (row[tc] > t_on + 1e-9) break;
    w = std::max(w, std::abs(row[wc]));
    a = std::max(a, std::abs(row[ac]));
  }
  std::printf("[ measured ] yang_yau_1997.toml (%s): mid-span max %.7e m (reference %.7e, %.2e), acceleration max %.6e m/s^2 "
              "(reference %.6e, %.2e); %ld steps, %ld RHS, %.4f s wall\n",
              label, w, w_ref, std::abs(w - w_ref) / w_ref, a, a_ref, std::abs(a - a_ref) / a_ref, r.stats.steps,
              r.stats.rhs_evaluations, r.wall_time_s);
  EXPECT_NEAR(w, w_ref, 2e-4 * w_ref);
  EXPECT_NEAR(a, a_ref, 2e-3 * a_ref);
}

// As shipped: the generalised-α method (second order, its step set by accuracy) with the dense
// Jacobian its rigid wheel takes by default, at rtol = atol = 1e-5 (at 3e-5 the acceleration is
// 2.4e-3 off; at 1e-5 measured 1e-4, in about half the steps of Adams).
TEST(YangYauBenchmark, ShippedCaseMaximaOnTheBridgeConvergeToTheIndependentSolution) {
  shipped_case_against_the_reference({}, "shipped, alpha rtol 1e-5");
}

// The paper's Adams predictor-corrector, one --set away, at rtol = atol = 1e-7 (the case's
// settings before alpha): within the same bounds (measured 9e-5 and 8e-4).
TEST(YangYauBenchmark, AdamsMethodOnTheShippedCaseMeetsTheSameBounds) {
  shipped_case_against_the_reference({"integrator.method=\"adams\"", "integrator.rtol=1e-7", "integrator.atol=1e-7"},
                                     "Adams, rtol 1e-7");
}

// Where the wheel leaves the beam (x = L) the road's slope jumps from the beam end's rotation to
// the flat road's 0: the rigid wheel's vertical velocity must jump with it (the impact,
// rigid_impact), v θ_L ≈ 5e-4 m/s here. The located crossing's x rounds to either side of L;
// until 2026-12-25 the side decided whether the impact was taken (the Adams run at rtol 1e-7 and
// the one at 1e-9 differed by 1.2e-3 of the mass's acceleration peak after the exit). Now the
// event state belongs to the road after it. Checked: 1 ms after the exit the axle moves with the
// flat road, |v_y| below 1e-6 m/s (without the impact, the Baumgarte term leaves ~4e-4 m/s then),
// at both tolerances and with the shipped method.
TEST(YangYauBenchmark, RigidWheelLeavingTheBeamMovesWithTheFlatRoadAtEveryTolerance) {
  const std::string path = std::string(VBI_SOURCE_DIR) + "/cases/yang_yau_1997.toml";
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf() << "\n[[probes]]\nname = \"axle_vy\"\nquantity = \"vy\"\nbody = \"axle\"\n";
  const double t_exit = L / v;
  for (const std::vector<std::string>& sets :
       {std::vector<std::string>{"integrator.method=\"adams\"", "integrator.rtol=1e-7", "integrator.atol=1e-7"},
        std::vector<std::string>{"integrator.method=\"adams\"", "integrator.rtol=1e-9", "integrator.atol=1e-9"},
        std::vector<std::string>{}}) {
    std::vector<std::string> all{"output.interval=\"0.5 ms\""};
    all.insert(all.end(), sets.begin(), sets.end());
    SCOPED_TRACE(sets.empty() ? std::string("shipped") : sets[1]);
    const CaseSpec spec = load_case_from_string(text.str(), "yang_yau_axle.toml", all);
    const auto beam = std::make_shared<const BeamModel>(BeamModel::build(spec.beam));
    testing::Collect history;
    const RunSummary r = run_vehicle_simulation(make_vehicle_simulation(spec, beam), &history);
    ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
    const std::size_t tc = history.column("t_s"), vc = history.column("axle_vy_m_per_s");
    ASSERT_LT(vc, history.columns.size());
    double after = std::numeric_limits<double>::quiet_NaN();
    for (const auto& row : history.rows) {
      if (row[tc] >= t_exit + 1e-3) {
        after = row[vc];
        break;
      }
    }
    EXPECT_LT(std::abs(after), 1e-6) << "axle v_y 1 ms after the exit";
  }
}

}  // namespace
}  // namespace vbi
