// `vbi run` on the shipped [mechanism] cases, through the binary as a user runs it: the physics in
// history.csv and the partition bookkeeping in summary.json.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "cli_fixtures.hpp"

namespace {

using namespace vbi::testing::cli;

fs::path fresh_dir(const char* name) { return fresh("vbi_mechanism_cli_test_", name); }

constexpr double g0 = 9.80665;

// Whether any element of a JSON array has `key` equal to `value`.
bool any_has(const Json& list, const std::string& key, const Json& value) {
  for (const Json& item : list) {
    if (item.at(key) == value) return true;
  }
  return false;
}

// Value at time t of a column sampled at `times` (exact match within rounding of the CSV).
double at_time(const std::map<std::string, std::vector<double>>& h, const std::string& column, double t) {
  const auto& times = h.at("t_s");
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (std::abs(times[i] - t) < 1e-9) return h.at(column)[i];
  }
  return std::nan("");
}

// Sign changes of a sampled function, located by linear interpolation between the samples.
std::vector<double> zero_crossings(const std::vector<double>& t, const std::vector<double>& f) {
  std::vector<double> out;
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    if ((f[i] > 0.0) != (f[i + 1] > 0.0)) out.push_back(t[i] - f[i] * (t[i + 1] - t[i]) / (f[i + 1] - f[i]));
  }
  return out;
}

double complete_elliptic_k(double k) {
  double a = 1.0, b = std::sqrt(1.0 - k * k);  // K(k) = pi / (2 AGM(1, sqrt(1 - k^2)))
  while (std::abs(a - b) > 1e-15 * a) {
    const double next = 0.5 * (a + b);
    b = std::sqrt(a * b);
    a = next;
  }
  return std::numbers::pi / (2.0 * a);
}

// cases/pendulum.toml: a uniform rod (L = 1 m, m = 1 kg) pinned at one end, released from rest
// at theta0 = 90 degrees. theta'' = -omega0^2 sin(theta), omega0^2 = m g (L/2) / (m L^2 / 3) = 3g/(2L),
// period T = 4 K(sin(theta0/2)) / omega0.
TEST(MechanismCli, PendulumPeriodFromHistoryZeroCrossingsMatchesCompleteEllipticIntegral) {
  const fs::path dir = fresh_dir("pendulum");
  const Result r = run_vbi("run " + case_path("pendulum.toml") + " -o " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto h = read_history(dir / "history.csv");
  ASSERT_TRUE(h.count("theta_rad")) << "columns are named <probe>_<unit>";
  const double L = 1.0, omega0_sq = 3.0 * g0 / (2.0 * L);
  const double exact = 4.0 * complete_elliptic_k(std::sin(std::numbers::pi / 4.0)) / std::sqrt(omega0_sq);

  const std::vector<double> c = zero_crossings(h.at("t_s"), h.at("theta_rad"));
  ASSERT_GE(c.size(), 10U);  // theta = 0 at T/4 + k T/2: ten times in 10 s
  const double half_periods = static_cast<double>(c.size() - 1);
  const double period = 2.0 * (c.back() - c.front()) / half_periods;
  // Linear interpolation misplaces a root by at most (h^2/8) max|theta''| / |theta'| over the
  // sample interval h around it; there |theta''| = omega0^2 |sin theta| <= omega0^2 |theta'| h,
  // so each crossing is off by at most omega0^2 h^3 / 8 (1.8e-6 s at h = 0.01 s). The period
  // uses two crossings half_periods/2 periods apart; add 1e-8 T for the integration (rtol 1e-10
  // over 5 periods, Newton tolerance 1e-12).
  const double h_s = h.at("t_s")[1] - h.at("t_s")[0];
  const double tolerance = 2.0 * omega0_sq * std::pow(h_s, 3) / 8.0 / (half_periods / 2.0) + 1e-8 * exact;
  EXPECT_NEAR(period, exact, tolerance) << "T = 4 K(1/sqrt 2) sqrt(2L/3g) = " << exact << " s";
  EXPECT_NEAR(exact, 1.933665, 1e-6);  // the number stated in the case file

  // The pivot's vertical force on the rod: F_y = m g (2.5 cos^2 theta + 0.25 sin^2 theta), so
  // m g / 4 at release (no integration yet: to rounding) and 2.5 m g at the bottom. The largest
  // sample lies within h/2 of the bottom, where theta <= omega_max h / 2 and F_y falls short by
  // at most 2.25 m g theta^2.
  EXPECT_NEAR(h.at("pivot_fy_N").front(), g0 / 4.0, 1e-12);
  double fy_max = 0.0;
  for (double f : h.at("pivot_fy_N")) fy_max = std::max(fy_max, f);
  const double theta_off = std::sqrt(3.0 * g0 / L) * h_s / 2.0;
  EXPECT_LE(fy_max, 2.5 * g0 * (1.0 + 1e-9));
  EXPECT_GE(fy_max, 2.5 * g0 - 2.25 * g0 * theta_off * theta_off);

  // The free end is at (L sin theta, -L cos theta): its position, and its acceleration from
  // theta, omega and alpha = -omega0^2 sin theta, at every sample. Each column is printed to 12
  // significant digits, so they agree to ~1e-11 of the largest term (|alpha| L <= 14.7 m/s^2).
  for (std::size_t i = 0; i < h.at("t_s").size(); ++i) {
    const double th = h.at("theta_rad")[i], w = h.at("omega_rad_per_s")[i], a = h.at("alpha_rad_per_s2")[i];
    ASSERT_NEAR(h.at("tip_x_m")[i], L * std::sin(th), 1e-11);
    ASSERT_NEAR(h.at("tip_y_m")[i], -L * std::cos(th), 1e-11);
    ASSERT_NEAR(a, -omega0_sq * std::sin(th), 1e-9);
    ASSERT_NEAR(h.at("tip_ax_m_per_s2")[i], L * (std::cos(th) * a - std::sin(th) * w * w), 1e-9);
    ASSERT_NEAR(h.at("tip_ay_m_per_s2")[i], L * (std::sin(th) * a + std::cos(th) * w * w), 1e-9);
  }

  const Json summary = read_json(dir / "summary.json");
  EXPECT_EQ(summary.at("status"), "ok") << summary;
  // phi independent, x and y dependent: their block of Phi_q is the identity, never singular.
  EXPECT_EQ(summary.at("partition").at("initial_independent"), Json::array({"rod.phi"})) << summary;
  EXPECT_EQ(number_at(summary, "/partition/repartitions"), 0.0);
  EXPECT_LE(number_at(summary, "/constraints/max_position_residual"), number_at(summary, "/constraints/newton_tolerance"));
  EXPECT_GT(number_at(summary, "/integrator/steps"), 0.0);
}

// cases/slider_crank.toml: the SUNDIALS idaSlCrank_dns example in Cartesian bodies, started with
// the slider position independent, which is singular at the outer dead centre (q = 0).
TEST(MechanismCli, SliderCrankMatchesIdaReferenceAndRepartitionsBeforeTheDeadCentre) {
  const fs::path dir = fresh_dir("slider_crank");
  const Result r = run_vbi("run " + case_path("slider_crank.toml") + " -o " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto h = read_history(dir / "history.csv");
  // idaSlCrank_dns.out: (t, q, x, p), printed to 5 significant digits from a run at rtol = atol =
  // 1e-6. Rounding contributes up to 5e-5 for the 1.xxxx values and IDA's global error over 10 s
  // is of order 1e-5, so 1e-4 (ours is converged to ~1e-9, see the GGL cross-check below).
  const std::array<std::array<double, 4>, 3> reference{{{2.5, 7.2238e-02, 1.4980e+00, -3.6096e-02},
                                                        {5.0, -1.4300e+00, 9.3903e-01, 5.1790e-01},
                                                        {10.0, 1.2757e+00, 1.0236e+00, -4.9881e-01}}};
  for (const auto& [t, q, x, p] : reference) {
    EXPECT_NEAR(at_time(h, "crank_angle_rad", t), q, 1e-4) << "t = " << t;
    EXPECT_NEAR(at_time(h, "slider_x_m", t), x, 1e-4) << "t = " << t;
    EXPECT_NEAR(at_time(h, "rod_angle_rad", t), p, 1e-4) << "t = " << t;
  }

  const Json summary = read_json(dir / "summary.json");
  EXPECT_EQ(summary.at("status"), "ok") << summary;
  // Every output sample solves Phi = 0 to the Newton tolerance of the dependent-coordinate solve.
  const double newton_tolerance = number_at(summary, "/constraints/newton_tolerance");
  EXPECT_DOUBLE_EQ(newton_tolerance, 1e-12);
  EXPECT_LE(number_at(summary, "/constraints/max_position_residual"), newton_tolerance);
  // x is stationary in q at the dead centre, so the run must leave it before the crank gets there.
  const Json& partition = summary.at("partition");
  EXPECT_EQ(partition.at("initial_independent"), Json::array({"rod.x"})) << summary;
  EXPECT_GE(number_at(summary, "/partition/repartitions"), 1.0);
  const double first_repartition = number_at(summary, "/partition/events/0/t_s");
  const double dead_centre = zero_crossings(h.at("t_s"), h.at("crank_angle_rad")).front();
  EXPECT_NEAR(dead_centre, 2.57, 0.01);  // between IDA's outputs at 2.5 s (q = 0.072) and 2.75 s
  EXPECT_GT(first_repartition, 0.0);
  EXPECT_LT(first_repartition, dead_centre);
  EXPECT_TRUE(any_has(partition.at("events"), "reason", "ill_conditioned")) << summary;
  EXPECT_TRUE(any_has(partition.at("events"), "to_independent", Json::array({"crank.phi"}))) << summary;
  // The pin's reaction moment about the pin itself is zero.
  for (double m : h.at("pin_moment_N_m")) ASSERT_LE(std::abs(m), 1e-12);
}

TEST(MechanismCli, SliderCrankGglCrossCheckInIdaAgreesWithCoordinatePartitioning) {
  const fs::path dir = fresh_dir("slider_crank_ggl");
  const fs::path reference_dir = fresh_dir("slider_crank_reference");
  ASSERT_EQ(run_vbi("run " + case_path("slider_crank.toml") + " -q -o " + reference_dir.string()).exit_code, 0);
  const Result r = run_vbi("run " + case_path("slider_crank.toml") + " -q -o " + dir.string() +
                       " --set mechanism.solver.method=ggl --set mechanism.solver.independent=[]");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, "");  // --quiet
  const auto a = read_history(reference_dir / "history.csv");
  const auto b = read_history(dir / "history.csv");
  ASSERT_EQ(a.at("t_s").size(), b.at("t_s").size());
  // Two independent formulations at rtol 1e-10: global errors of order 1e-9 in q over 10 s.
  for (const char* column : {"crank_angle_rad", "slider_x_m", "rod_angle_rad"}) {
    for (std::size_t i = 0; i < a.at(column).size(); ++i) {
      ASSERT_NEAR(a.at(column)[i], b.at(column)[i], 1e-7) << column << " at t = " << a.at("t_s")[i];
    }
  }
  const Json summary = read_json(dir / "summary.json");
  EXPECT_EQ(summary.at("method"), "ggl") << summary;
  EXPECT_TRUE(summary.at("partition").is_null()) << summary;
}

TEST(MechanismCli, BadMechanismInputExitsOneAndWritesNothing) {
  const fs::path dir = fresh_dir("bad");
  const Result r = run_vbi("run " + case_path("pendulum.toml") + " --set mechanism.bodies[0].mass=0 -o " + dir.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.output, "error: --set mechanism.bodies[0].mass=0: mechanism.bodies[0].mass = 0: must be > 0 (in kg)\n");
  EXPECT_FALSE(fs::exists(dir));
}

// One Newton iteration cannot bring |Phi| below 1e-14 once the Adams steps grow (rtol 1e-6): the
// dependent-coordinate solve fails, the step is retried after re-partitioning, fails again, and
// the run stops. That is a numerical failure (exit 3) with a summary saying why, and the history
// up to the failure is kept.
TEST(MechanismCli, NewtonFailureExitsThreeAndTheSummarySaysWhy) {
  const fs::path dir = fresh_dir("newton_failure");
  const Result r = run_vbi("run " + case_path("slider_crank.toml") + " -q -o " + dir.string() +
                       " --set output.t_end=1 --set mechanism.solver.rtol=1e-6"
                       " --set mechanism.solver.newton_tolerance=1e-14 --set mechanism.solver.newton_max_iterations=1");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("Newton on Phi = 0 did not converge in 1 iterations"), std::string::npos) << r.output;
  const Json summary = read_json(dir / "summary.json");
  EXPECT_EQ(summary.at("status"), "failed") << summary;
  EXPECT_NE(summary.at("message").get<std::string>().find("did not converge"), std::string::npos) << summary;
  const auto h = read_history(dir / "history.csv");
  ASSERT_GE(h.at("t_s").size(), 2U);
  EXPECT_LT(h.at("t_s").back(), 1.0);
}

TEST(MechanismCli, ExistingResultsAreKeptWithoutForce) {
  const fs::path dir = fresh_dir("again");
  ASSERT_EQ(run_vbi("run " + case_path("pendulum.toml") + " -q -o " + dir.string()).exit_code, 0);
  const Result again = run_vbi("run " + case_path("pendulum.toml") + " -q -o " + dir.string());
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.output.find("use --force"), std::string::npos) << again.output;
  EXPECT_EQ(run_vbi("run " + case_path("pendulum.toml") + " -q --force -o " + dir.string()).exit_code, 0);
}

TEST(MechanismCli, CheckSummarisesTheMechanismAndBeamCommandsRefuseIt) {
  const Result check = run_vbi("check " + case_path("slider_crank.toml"));
  EXPECT_EQ(check.exit_code, 0) << check.output;
  EXPECT_NE(check.output.find("2 bodies, 3 joints (5 equations), 2 force elements, 1 degree of freedom"),
            std::string::npos)
      << check.output;
  const Result modes = run_vbi("modes " + case_path("pendulum.toml") + " -o " + fresh_dir("modes").string());
  EXPECT_EQ(modes.exit_code, 1);
  EXPECT_NE(modes.output.find("a [mechanism] case has no beam"), std::string::npos) << modes.output;
}

}  // namespace
