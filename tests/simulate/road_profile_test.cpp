// The road's profile r(x) (simulate/road.hpp), read by every wheel and by the moving mass: a
// smooth bump on rigid ground, where the answers are closed forms or a one-line oscillator.
//
// The bump: r(x) = h sin⁴(π ξ), ξ = (x − x₀)/ℓ on [x₀, x₀ + ℓ], zero elsewhere. r, r' and r''
// are continuous (r'' = 4 h k² (3 sin²cos² − sin⁴), k = π/ℓ), so a wheel rides onto it without
// an impact and a stiff contact is not set ringing. r'' ranges over [−4 h k², (9/4) h k²].
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "simulate_fixtures.hpp"
#include "vbi/case/case_spec.hpp"
#include "vbi/case/load_case.hpp"
#include "vbi/integrate/integrator.hpp"
#include "vbi/loads/road_profile.hpp"
#include "vbi/simulate/road.hpp"
#include "vbi/simulate/run.hpp"
#include "vbi/simulate/vehicle_bridge_system.hpp"
#include "vehicle_fixtures.hpp"

namespace vbi {
namespace {

constexpr double pi = 3.14159265358979323846;

class SineFourthBump final : public RoadProfile {
 public:
  SineFourthBump(double x0_m, double length_m, double height_m) : x0_(x0_m), l_(length_m), h_(height_m) {}
  [[nodiscard]] ProfilePoint at(double x) const override {
    const double xi = (x - x0_) / l_;
    if (!(xi > 0.0 && xi < 1.0)) return {};
    const double k = pi / l_, s = std::sin(pi * xi), c = std::cos(pi * xi);
    return {h_ * s * s * s * s, 4.0 * h_ * k * s * s * s * c, 4.0 * h_ * k * k * (3.0 * s * s * c * c - s * s * s * s)};
  }
  [[nodiscard]] double shortest_wavelength_m() const override { return l_ / 2; }  // sin⁴: up to 2 cycles
  [[nodiscard]] double least_curvature_per_m() const { return -4.0 * h_ * (pi / l_) * (pi / l_); }

 private:
  double x0_, l_, h_;
};

std::string case_path(const char* name) { return std::string(VBI_SOURCE_DIR) + "/cases/" + name; }

// The moving-mass case (cases/moving_mass_ss.toml) started 5 m before the beam with `overrides`,
// run until 0.45 s (still on the approach) over `bump`, by Adams at rtol = atol = 1e-8 (the
// bounds below are that integration's; the case itself ships the alpha method).
struct BumpRun {
  SimulationSpec sim;
  RunSummary summary;
  testing::Collect history;
};
void run_mass_over(const std::shared_ptr<const RoadProfile>& bump, std::vector<std::string> overrides, BumpRun& out) {
  overrides.insert(overrides.end(), {"load.start=\"-5 m\"", "output.t_end=\"0.45 s\"", "integrator.method=\"adams\"",
                                     "integrator.rtol=1e-8", "integrator.atol=1e-8"});
  const CaseSpec spec = load_case(case_path("moving_mass_ss.toml"), overrides);
  const auto beam = std::make_shared<const BeamModel>(BeamModel::build(spec.beam));
  out.sim = make_simulation(spec, beam);
  out.sim.road_profile = bump;
  out.summary = run_simulation(out.sim, &out.history);
}

// The bump's r'' as the derivative of its r' (central differences, step 1e-5 ℓ: error ~1e-10
// of r''), so that the profile the other tests rely on is itself right.
TEST(RoadProfile, BumpSlopeAndCurvatureAreTheDerivativesOfItsHeight) {
  const SineFourthBump bump(2.0, 3.0, 0.01);
  const double step = 3e-5;
  for (double x = 2.1; x < 4.95; x += 0.137) {
    const ProfilePoint p = bump.at(x), lo = bump.at(x - step), hi = bump.at(x + step);
    EXPECT_NEAR(p.slope, (hi.height_m - lo.height_m) / (2 * step), 1e-9) << "x = " << x;
    EXPECT_NEAR(p.curvature_per_m, (hi.slope - lo.slope) / (2 * step), 1e-8) << "x = " << x;
  }
}

// A mass in continuous contact on rigid ground is carried along the road's path z = r(x(t)):
// its contact force is m (g + ẋ² r'' + ẍ r'), here on the approach of the moving-mass case
// before it reaches the beam (constant speed: ẍ = 0). The mass is a one-wheel vehicle on a rigid
// wheel: its height is integrated and held on the road by the constraint with Baumgarte terms.
TEST(RoadProfile, ContinuousMassOverABumpPressesWithGravityPlusCentripetalAcceleration) {
  const auto bump = std::make_shared<SineFourthBump>(-4.5, 4.0, 0.01);
  BumpRun run;
  run_mass_over(bump, {"load.contact=\"continuous\"", "output.interval=\"1 ms\""}, run);
  ASSERT_EQ(run.summary.status, RunStatus::Ok) << run.summary.message;
  const SimulationSpec& sim = run.sim;
  const testing::Collect& history = run.history;
  const std::size_t tc = history.column("t_s"), fc = history.column("contact_N"), zc = history.column("mass_m");
  const double m = sim.load.mass_kg, g = sim.load.gravity_m_per_s2, v = sim.load.path.speed_m_per_s;
  double worst_force = 0.0, worst_height = 0.0, least_force = INFINITY;
  for (const auto& row : history.rows) {
    const double x = sim.load.path.position_m(row[tc]);
    if (x >= 0.0) break;
    const ProfilePoint p = bump->at(x);
    worst_force = std::max(worst_force, std::abs(row[fc] - m * (g + v * v * p.curvature_per_m)));
    worst_height = std::max(worst_height, std::abs(row[zc] - p.height_m));
    least_force = std::min(least_force, row[fc]);
  }
  // The height is integrated at rtol 1e-8 of |y| ≈ R + h = 11 mm: ~1e-10 m a step (measured
  // 4.8e-10 m; bound 1e-9 m). The Baumgarte terms m (2a ė + a² e), a = 100/s, turn that drift
  // into force: 349 kg × 1e4/s² × 1e-9 m = 3.5e-3 N, 1e-6 of the weight (measured 2.6e-7).
  EXPECT_LT(worst_height, 1e-9);
  EXPECT_LT(worst_force, 1e-6 * m * g);
  // The crest's r'' = −4 h k² (1 − 5 φ² near it, φ = k Δx) is sampled within Δx = v · 0.5 ms =
  // 5.1 mm: the least force is within 5 (k Δx)² = 8e-5 of the bump's part m v² 4 h k² of it.
  const double dynamic = m * v * v * std::abs(bump->least_curvature_per_m());
  EXPECT_NEAR(least_force, m * g - dynamic, 2e-4 * dynamic);
}

// A Hertz mass (the same case, 4.8e10 N/m^1.5: its bounce is 146 Hz on the static overlap) rides
// the bump quasi-statically: the bump's contact force has frequencies up to ~2 v/ℓ = 5 Hz, so
// the mass's inertia on the contact spring adds (5/146)² ≈ 1.2e-3 of the bump's part of the
// force. The least contact force follows m (g + v² r''_min) to 1 % of m v² |r''_min|.
TEST(RoadProfile, HertzMassOverABumpFollowsItsGeometry) {
  const auto bump = std::make_shared<SineFourthBump>(-4.5, 4.0, 0.01);
  BumpRun run;
  run_mass_over(bump, {"output.interval=\"0.2 ms\""}, run);
  ASSERT_EQ(run.summary.status, RunStatus::Ok) << run.summary.message;
  const SimulationSpec& sim = run.sim;
  const testing::Collect& history = run.history;
  const std::size_t tc = history.column("t_s"), fc = history.column("contact_N"), zc = history.column("mass_m");
  const double m = sim.load.mass_kg, g = sim.load.gravity_m_per_s2, v = sim.load.path.speed_m_per_s;
  const double delta0 = std::pow(m * g / sim.load.hertz_N_per_m1_5, 2.0 / 3.0);
  double least_force = INFINITY, worst_height = 0.0;
  for (const auto& row : history.rows) {
    const double x = sim.load.path.position_m(row[tc]);
    if (x >= 0.0) break;
    least_force = std::min(least_force, row[fc]);
    // The mass sits on its static overlap below the road, give or take the bump's force part:
    // |Δδ| ≤ (2/3) δ₀ |ΔF| / (m g) ≈ (2/3) δ₀ · 0.34.
    worst_height = std::max(worst_height, std::abs(row[zc] - (bump->at(x).height_m - delta0)));
  }
  const double dynamic = m * v * v * std::abs(bump->least_curvature_per_m());
  std::printf("[ measured ] Hertz mass over a 10 mm bump: least contact force %.6f N, quasi-static %.6f N (%.2e of "
              "the bump's part); mass height within %.2e m of r - delta0 (delta0 %.2e m)\n",
              least_force, m * g - dynamic, std::abs(least_force - (m * g - dynamic)) / dynamic, worst_height, delta0);
  EXPECT_NEAR(least_force, m * g - dynamic, 1e-2 * dynamic);
  EXPECT_LT(worst_height, 0.3 * delta0);
  EXPECT_TRUE(run.summary.events.empty()) << "the mass left the road";
}

// The Yang & Yau vehicle (cases/yang_yau_1997.toml) on a rigid bridge over a bump: the rigid
// wheel is held on the road, so the axle moves as z_a = r(v t) and the sprung mass is the
// base-excited oscillator M z̈ = −k (z − r(v t)) exactly (the axle's and wheel's 0.1 kg ride the
// road and load only it). Reference: that oscillator, integrated at rtol 1e-11. What differs is
// the run's own error (the case run with Adams at rtol 1e-7 over ~800 steps: measured 1.8e-7 and 2.8e-7 of the
// peaks), asserted at 1e-5; the wheel is held on the road by the Baumgarte-stabilised
// constraint (measured 5e-9 m off), asserted at 1e-6 of the bump's height.
TEST(RoadProfile, SprungMassOnARigidWheelOverABumpIsTheBaseExcitedOscillator) {
  const CaseSpec spec = load_case(case_path("yang_yau_1997.toml"), {"output.interval=\"1 ms\"", "integrator.method=\"adams\"",
                                                                    "integrator.rtol=1e-7", "integrator.atol=1e-7"});
  const auto beam = std::make_shared<const BeamModel>(BeamModel::build(spec.beam));
  VehicleSimulationSpec sim = make_vehicle_simulation(spec, beam);
  sim.rigid_bridge = true;
  const auto bump = std::make_shared<SineFourthBump>(5.0, 5.0, 0.02);
  sim.road_profile = bump;
  sim.probes.push_back(testing::body_probe("mass_y", 0, MechanismQuantity::Y));
  sim.probes.push_back(testing::body_probe("wheel_y", 2, MechanismQuantity::Y));
  testing::Collect history;
  const RunSummary r = run_vehicle_simulation(sim, &history);
  ASSERT_EQ(r.status, RunStatus::Ok) << r.message;

  constexpr double Mv = 5750.0, kv = 1595e3, R = 0.5;
  const double v = 100.0 / 3.6;
  class BaseExcited final : public OdeSystem {
   public:
    BaseExcited(const SineFourthBump& b, double speed) : bump_(b), v_(speed) {}
    [[nodiscard]] Eigen::Index size() const override { return 2; }
    void rhs(double t, const ConstVectorRef& y, VectorRef ydot) override {
      ydot(0) = y(1);
      ydot(1) = -kv / Mv * (y(0) - bump_.at(v_ * t).height_m);
    }
    [[nodiscard]] Vector tolerance_scales() const override { return Vector::Constant(2, 1e-2); }

   private:
    const SineFourthBump& bump_;
    double v_;
  };
  BaseExcited oscillator(*bump, v);
  IntegratorOptions tight;
  tight.rtol = tight.atol = 1e-11;
  Integrator integrator(oscillator, 0.0, Vector::Zero(2), tight);
  const std::size_t tc = history.column("t_s"), zc = history.column("mass_y_m"), wc = history.column("wheel_y_m"),
                    ac = history.column("acc_m_per_s2");
  const double z0 = history.rows.front()[zc];
  double dz = 0.0, da = 0.0, z_peak = 0.0, a_peak = 0.0, wheel_off = 0.0, vbi_peak = 0.0;
  for (const auto& row : history.rows) {
    const double t = row[tc];
    if (t > 0.0) integrator.advance(t, t);
    const Vector& y = integrator.state();
    const double a_ref = -kv / Mv * (y(0) - bump->at(v * t).height_m);
    z_peak = std::max(z_peak, std::abs(y(0)));
    a_peak = std::max(a_peak, std::abs(a_ref));
    dz = std::max(dz, std::abs(row[zc] - z0 - y(0)));
    vbi_peak = std::max(vbi_peak, std::abs(row[zc] - z0));
    da = std::max(da, std::abs(row[ac] - a_ref));
    wheel_off = std::max(wheel_off, std::abs(row[wc] - R - bump->at(v * t).height_m));
  }
  std::printf("[ measured ] sprung mass over a 20 mm bump on a rigid wheel: displacement peak %.4e m, |dz| %.2e of it; "
              "acceleration peak %.4e m/s^2, |da| %.2e of it; wheel off the road by <= %.2e m; %ld steps\n",
              z_peak, dz / z_peak, a_peak, da / a_peak, wheel_off, r.stats.steps);
  EXPECT_GT(vbi_peak, 0.5 * bump->at(7.5).height_m);  // vbi's mass felt the bump (a sanity bound)
  EXPECT_LT(dz, 1e-5 * z_peak);
  EXPECT_LT(da, 1e-5 * a_peak);
  EXPECT_LT(wheel_off, 1e-6 * 0.02);
}

// A contact point at an end of the deck, within rounding of it (a located crossing), is on the
// side it moves to; a hair beyond the 1e-10 band, or at rest, the plain rule x in [0, L] holds.
TEST(RoadDeckEnds, AContactPointAtAnEndWithinRoundingIsOnTheSideItMovesTo) {
  const double length = 25.0;
  const Road road(nullptr, length);
  for (const double x : {length, length * (1 + 1e-15), length * (1 - 1e-15)}) {
    EXPECT_FALSE(road.on_deck(x, 27.8)) << x;  // leaving forwards
    EXPECT_TRUE(road.on_deck(x, -27.8)) << x;  // coming back onto it
  }
  for (const double x : {0.0, 1e-15, -1e-15}) {
    EXPECT_TRUE(road.on_deck(x, 27.8)) << x;   // entering
    EXPECT_FALSE(road.on_deck(x, -27.8)) << x; // leaving backwards
  }
  EXPECT_TRUE(road.on_deck(length, 0.0));
  EXPECT_TRUE(road.on_deck(0.0, 0.0));
  EXPECT_FALSE(road.on_deck(-1e-15, 0.0));
  // Outside the band (1e-10 L = 2.5e-9 m) the direction does not matter.
  EXPECT_FALSE(road.on_deck(length + 1e-8, -27.8));
  EXPECT_TRUE(road.on_deck(length - 1e-8, 27.8));
  EXPECT_TRUE(road.on_deck(1e-8, -27.8));
  EXPECT_FALSE(road.on_deck(-1e-8, 27.8));
}

}  // namespace
}  // namespace vbi
