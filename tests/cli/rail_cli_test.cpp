// vbi rail and vbi trains: the EN 1991-2 check on the shipped cases, one run of the check
// against vbi run of the same train and speed, the resonance speeds, and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "cli_fixtures.hpp"

namespace vbi::testing::cli {
namespace {

std::vector<std::vector<double>> csv_rows(const fs::path& file, std::vector<std::string>* header = nullptr) {
  std::istringstream in(read(file));
  std::string line;
  std::getline(in, line);
  if (header) {
    std::istringstream h(line);
    std::string c;
    while (std::getline(h, c, ',')) header->push_back(c);
  }
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream cells(line);
    std::string c;
    while (std::getline(cells, c, ',')) row.push_back(std::stod(c));
    rows.push_back(row);
  }
  return rows;
}

TEST(RailCli, TrainsListsTheTenHslmATrainsWithTheirAxleCounts) {
  const Result r = run_vbi("trains");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("HSLM-A1 "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("HSLM-A10"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" 50 "), std::string::npos) << "A1 has 2 N + 14 = 50 axles:\n" << r.output;
}

// One point of the check is the run that vbi run makes of the same train and speed with the
// check's damping, cut-off, reduction and end time: equal to the printed precision (10 digits).
// One run of the check (case, train, speed) against vbi run of the same bridge with the check's
// damping ζ at modes 1 and 3, cut-off, reduction and end time; `load` is the [load] train lines.
void expect_check_run_equals_vbi_run(const char* case_name, const std::string& rail_set, const std::string& column,
                                     const std::string& load, double x_m, double zeta) {
  const fs::path dir = fresh("vbi_rail_", std::string("one_") + column);
  const Result r = run_vbi("rail --no-plot " + case_path(case_name) + " -q -o " + dir.string() + rail_set +
                           " --set 'rail.speeds=\"70 m/s:70 m/s:1\"' --set rail.dynamic_moment=true");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::vector<std::string> header;
  const auto rows = csv_rows(dir / "envelope.csv", &header);
  ASSERT_EQ(rows.size(), 1u);
  ASSERT_EQ(header, (std::vector<std::string>{"speed_m_per_s", column + "_acc_m_per_s2", column + "_defl_m"}));
  const Json summary = read_json(dir / "summary.json");
  const double cutoff = number_at(summary, "/acceleration_cutoff_Hz");
  const double f1 = number_at(summary, "/frequencies_Hz/0");
  EXPECT_NEAR(number_at(summary, "/damping_ratio"), zeta, 1e-15);  // Table 6.6
  // The same bridge as a vbi run case.
  std::string text = read(case_path(case_name));
  text = text.substr(0, text.find("[rail]"));
  text += fmt::format(R"(
[beam.damping]
ratios = [{zeta:.17g}, {zeta:.17g}]
modes = [1, 3]
[beam.reduction]
enabled = true
cutoff = {cutoff:.17g}
[load]
kind = "train"
{load}
speed = 70
[integrator]
method = "exact"
[output]
after_exit = {after:.17g}
[[probes]]
name = "acc"
quantity = "acceleration"
x = {x:.17g}
cutoff = {cutoff:.17g}
[[probes]]
name = "defl"
x = {x:.17g}
[[probes]]
name = "moment"
quantity = "moment"
x = {x:.17g}
)",
                      fmt::arg("cutoff", cutoff), fmt::arg("after", 2.0 / f1), fmt::arg("zeta", zeta), fmt::arg("load", load),
                      fmt::arg("x", x_m));
  const fs::path case_file = fresh("vbi_rail_", "one_case_" + column + ".toml");
  std::ofstream(case_file) << text;
  const fs::path run_dir = fresh("vbi_rail_", "one_run_" + column);
  const Result run = run_vbi("run " + case_file.string() + " -q -o " + run_dir.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const Json s = read_json(run_dir / "summary.json");
  const double acc = number_at(s, "/probes/acc/abs_max");
  const double defl = number_at(s, "/probes/defl/abs_max");
  EXPECT_NEAR(rows[0][1], acc, 1e-9 * acc) << column;
  EXPECT_NEAR(rows[0][2], defl, 1e-9 * defl) << column;
  // The bending moment at the deck probe: the check's max |M| is the run's, to the 17 digits
  // of summary.json (the same closed form).
  const double moment = number_at(s, "/probes/moment/abs_max");
  EXPECT_NEAR(number_at(summary, "/trains/" + column + "/max_moment_Nm/0"), moment, 1e-12 * moment) << column;
}

TEST(RailCli, OneRunOfTheCheckEqualsVbiRunOfTheSameTrainAndSpeed) {
  // HSLM-A3 on the 20 m deck (prestressed, L = 20 m: 1 %) and HSLM-B on the 5 m slab
  // (reinforced, L = 5 m: 1.5 + 0.07 · 15 = 2.55 %), each through [load] train = ...
  expect_check_run_equals_vbi_run("rail_ss_20m.toml", " --set 'rail.trains=[\"HSLM-A3\"]'", "HSLM-A3",
                                  "train = \"HSLM-A3\"", 10.0, 0.01);
  expect_check_run_equals_vbi_run("rail_ss_5m_hslm_b.toml", "", "HSLM-B",
                                  "train = \"HSLM-B\"\nhslm_b = { N = 15, d = \"3.0 m\" }", 2.5, 0.0255);
}

// The peaks of HSLM-A1's response lie at its resonance speeds v_i = f₁ D / i (D = 18 m): over
// 55–75 m/s in 0.25 m/s steps the largest deck acceleration is within 1 m/s (1.6 %) of
// f₁ D / 2 = 63.6 m/s. (The damped peak of a train of finite length sits a fraction ζ-order
// from the undamped resonance; the grid adds 0.125 m/s.)
TEST(RailCli, AccelerationPeaksAtTheResonanceSpeedF1DOverI) {
  const fs::path dir = fresh("vbi_rail_", "resonance");
  const Result r = run_vbi("rail --no-plot " + case_path("rail_ss_20m.toml") + " -q -o " + dir.string() +
                           " --set 'rail.trains=[\"HSLM-A1\"]' --set 'rail.speeds=\"55 m/s:75 m/s:81\"'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rows = csv_rows(dir / "envelope.csv");
  ASSERT_EQ(rows.size(), 81u);
  double best = 0.0, at = 0.0;
  for (const auto& row : rows) {
    if (row[1] > best) best = row[1], at = row[0];
  }
  const double f1 = number_at(read_json(dir / "summary.json"), "/frequencies_Hz/0");
  EXPECT_NEAR(at, f1 * 18.0 / 2, 1.0) << "peak " << best << " m/s^2 at " << at << " m/s";
  // and well above the level between resonances (at 75 m/s)
  EXPECT_GT(best, 2.0 * rows.back()[1]);
}

TEST(RailCli, ShippedCasesRunAndWriteEnvelopeSummaryAndReport) {
  Json summary_3span;
  for (const char* name : {"rail_ss_20m.toml", "rail_3span_continuous.toml"}) {
    const fs::path dir = fresh("vbi_rail_", name);
    const Result r = run_vbi(std::string("rail --no-plot ") + case_path(name) + " -q -o " + dir.string());
    ASSERT_EQ(r.exit_code, 0) << name << "\n" << r.output;
    std::vector<std::string> header;
    const auto rows = csv_rows(dir / "envelope.csv", &header);
    EXPECT_EQ(header.size(), 21u) << name;  // speed + 10 trains x (acc, defl)
    EXPECT_GT(rows.size(), 100u) << name << ": steps of at most 2.5 km/h";
    const Json summary = read_json(dir / "summary.json");
    EXPECT_TRUE(summary.contains("verdict")) << name;
    EXPECT_TRUE(summary.at("trains").contains("HSLM-A10")) << name;
    // The static side's bending moment: α · LM71 at every deck probe, each train's static
    // moment there and its ratio; on the 20 m span the hand value 6075.2 kN m (see
    // Lm71.MidspanMomentOfASimplySupportedSpanIsTheHandValue).
    EXPECT_EQ(summary.at("static").at("lm71_moment_Nm").size(), summary.at("deck_x_m").size()) << name;
    EXPECT_EQ(summary.at("trains").at("HSLM-A1").at("static_moment_Nm").size(), summary.at("deck_x_m").size()) << name;
    EXPECT_GT(number_at(summary, "/trains/HSLM-A1/moment_ratio_Phi2"), 0.0) << name;
    if (std::string(name) == "rail_ss_20m.toml") {
      EXPECT_NEAR(number_at(summary, "/static/lm71_moment_Nm/0"), 6075.2e3, 1e-3);
    }
    const std::string report = read(dir / "report.md");
    EXPECT_NE(report.find("## Verdict"), std::string::npos);
    // --no-plot: no figure drawn, none linked, and the report says how to draw them.
    EXPECT_EQ(report.find("]("), std::string::npos) << "a link to a figure that was not drawn";
    EXPECT_NE(report.find("run `vbi plot`"), std::string::npos);
    EXPECT_FALSE(fs::exists(dir / "rail_acceleration.png"));
    summary_3span = summary;
  }
  // The 3-span case: Table 6.6 steel/composite at L = 20 m (0.5 %) plus Δζ(20 m) =
  // 0.118 / 0.398 % (the Fig. 6.15 formula), and the direct-fastening limit.
  EXPECT_NEAR(number_at(summary_3span, "/damping_ratio"), 0.005 + 0.118 / 0.398 / 100, 1e-9);
  EXPECT_EQ(number_at(summary_3span, "/acceleration_limit_m_per_s2"), 5.0);
}

bool have_matplotlib() { return std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") == 0; }

// Without --plot, the report of a finished check is whole: with matplotlib vbi rail draws the
// two figures it links; without it (a matplotlib that cannot be imported first on the path)
// it links none and says how to make them.
TEST(RailCli, ReportLinksItsFiguresOnlyWhenTheyWereDrawn) {
  const std::string one_speed = " --set 'rail.speeds=\"70 m/s:70 m/s:1\"'";
  const fs::path fake = fresh("vbi_rail_", "fake_matplotlib");
  fs::create_directories(fake / "matplotlib");
  std::ofstream(fake / "matplotlib" / "__init__.py") << "raise ImportError('no matplotlib here')\n";
  const fs::path without = fresh("vbi_rail_", "report_without_matplotlib");
  const Result r = run_vbi("rail " + case_path("rail_ss_5m_hslm_b.toml") + " -q -o " + without.string() + one_speed,
                           "PYTHONPATH=" + fake.string() + " ");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string report = read(without / "report.md");
  EXPECT_EQ(report.find("]("), std::string::npos) << report;
  EXPECT_NE(report.find("matplotlib was not found"), std::string::npos) << report;
  EXPECT_NE(report.find("`apt-get install python3-matplotlib`"), std::string::npos) << report;
  EXPECT_FALSE(fs::exists(without / "rail_acceleration.png"));

  if (!have_matplotlib()) GTEST_SKIP() << "no matplotlib for /usr/bin/python3";
  const fs::path with = fresh("vbi_rail_", "report_with_matplotlib");
  const Result drawn = run_vbi("rail " + case_path("rail_ss_5m_hslm_b.toml") + " -q -o " + with.string() + one_speed);
  ASSERT_EQ(drawn.exit_code, 0) << drawn.output;
  const std::string linked = read(with / "report.md");
  for (const char* figure : {"rail_acceleration.png", "rail_envelope.png"}) {
    EXPECT_NE(linked.find(std::string("](") + figure + ")"), std::string::npos) << figure;
    EXPECT_TRUE(fs::exists(with / figure)) << figure << " is linked but was not drawn";
  }
  EXPECT_EQ(linked.find("matplotlib was not found"), std::string::npos);
}

TEST(RailCli, BadRailInputNamesTheKey) {
  const fs::path dir = fresh("vbi_rail_", "bad");
  const Result unknown = run_vbi("rail --no-plot " + case_path("rail_ss_20m.toml") + " -q -o " + dir.string() +
                                 " --set 'rail.trains=[\"HSLM-A11\"]'");
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_NE(unknown.output.find("rail.trains"), std::string::npos) << unknown.output;
  EXPECT_NE(unknown.output.find("HSLM-A1"), std::string::npos) << unknown.output;  // the suggestion
  const Result speeds = run_vbi("rail --no-plot " + case_path("rail_ss_20m.toml") + " -q -o " + dir.string() +
                                " --set 'rail.speeds=\"80 m/s:40 m/s:5\"'");
  EXPECT_EQ(speeds.exit_code, 1);
  EXPECT_NE(speeds.output.find("rail.speeds"), std::string::npos) << speeds.output;
  const Result no_rail = run_vbi("rail --no-plot " + case_path("moving_load_ss.toml") + " -q -o " + dir.string());
  EXPECT_EQ(no_rail.exit_code, 1);
  EXPECT_NE(no_rail.output.find("[rail]"), std::string::npos) << no_rail.output;
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
}

// HSLM-B on the shipped 5 m span (Table 6.4: a simple span under 7 m): N forces at spacing d
// resonate at v = f1 d / i. Over 50–75 m/s in 0.25 m/s steps the largest deck acceleration
// lies within 1 m/s of f1 d (the damped peak of a finite train sits a fraction of ζ-order
// off it; the grid adds 0.125 m/s), and more than twice the level at 75 m/s.
TEST(RailCli, HslmBOnAShortSpanPeaksAtF1DOverI) {
  const fs::path dir = fresh("vbi_rail_", "hslm_b");
  const Result r = run_vbi("rail --no-plot " + case_path("rail_ss_5m_hslm_b.toml") + " -q -o " + dir.string() +
                           " --set 'rail.speeds=\"50 m/s:75 m/s:101\"'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::vector<std::string> header;
  const auto rows = csv_rows(dir / "envelope.csv", &header);
  ASSERT_EQ(header, (std::vector<std::string>{"speed_m_per_s", "HSLM-B_acc_m_per_s2", "HSLM-B_defl_m"}));
  double best = 0.0, at = 0.0;
  for (const auto& row : rows) {
    if (row[1] > best) best = row[1], at = row[0];
  }
  const Json summary = read_json(dir / "summary.json");
  const double f1 = number_at(summary, "/frequencies_Hz/0");
  EXPECT_NEAR(at, f1 * 3.0, 1.0) << "peak " << best << " m/s^2 at " << at << " m/s";
  EXPECT_GT(best, 2.0 * rows.back()[1]);
  EXPECT_EQ(number_at(summary, "/trains/HSLM-B/point_forces"), 15.0);
  EXPECT_EQ(number_at(summary, "/trains/HSLM-B/spacing_m"), 3.0);
  EXPECT_NE(read(dir / "report.md").find("Figure 6.13"), std::string::npos);
}

// dynamic_moment = false (the default) leaves the moment out of the runs: the moment side then
// takes the deflection's φ'dyn; the static moments are the same either way.
TEST(RailCli, WithoutDynamicMomentTheMomentSideTakesTheDeflectionsPhiDyn) {
  const std::string args = " --set 'rail.trains=[\"HSLM-A1\"]' --set 'rail.speeds=\"60 m/s:70 m/s:5\"'";
  const fs::path on = fresh("vbi_rail_", "moment_on"), off = fresh("vbi_rail_", "moment_off");
  ASSERT_EQ(run_vbi("rail --no-plot " + case_path("rail_ss_20m.toml") + " -q -o " + on.string() + args +
                    " --set rail.dynamic_moment=true")
                .exit_code,
            0);
  ASSERT_EQ(run_vbi("rail --no-plot " + case_path("rail_ss_20m.toml") + " -q -o " + off.string() + args).exit_code, 0);
  const Json a = read_json(on / "summary.json"), b = read_json(off / "summary.json");
  EXPECT_EQ(number_at(b, "/trains/HSLM-A1/phi_dyn_moment"), number_at(b, "/trains/HSLM-A1/phi_dyn"));
  EXPECT_TRUE(b.at("trains").at("HSLM-A1").at("max_moment_Nm").empty());  // none computed
  EXPECT_NE(read(off / "report.md").find("the deflection's"), std::string::npos);
  EXPECT_EQ(number_at(a, "/trains/HSLM-A1/static_moment_Nm/0"), number_at(b, "/trains/HSLM-A1/static_moment_Nm/0"));
  EXPECT_GT(number_at(a, "/trains/HSLM-A1/max_moment_Nm/0"), number_at(a, "/trains/HSLM-A1/static_moment_Nm/0"));
  EXPECT_EQ(read(on / "envelope.csv"), read(off / "envelope.csv"));  // acceleration and deflection unchanged
}

// HSLM-B without its N and d says where they come from; out of the figure's range, which key.
TEST(RailCli, HslmBNeedsNAndDFromTheFigure) {
  const fs::path dir = fresh("vbi_rail_", "hslm_b_bad");
  const std::string ss = read(case_path("rail_ss_5m_hslm_b.toml"));
  const fs::path no_b = fresh("vbi_rail_", "no_hslm_b.toml");
  std::ofstream(no_b) << ss.substr(0, ss.find("hslm_b = {")) << ss.substr(ss.find("max_line_speed"));
  const Result missing = run_vbi("rail --no-plot " + no_b.string() + " -q -o " + dir.string());
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.output.find("Table 6.4"), std::string::npos) << missing.output;
  EXPECT_NE(missing.output.find("Figure 6.13"), std::string::npos) << missing.output;
  const Result n = run_vbi("rail --no-plot " + case_path("rail_ss_5m_hslm_b.toml") + " -q -o " + dir.string() +
                           " --set rail.hslm_b.N=25");
  EXPECT_EQ(n.exit_code, 1);
  EXPECT_NE(n.output.find("rail.hslm_b.N"), std::string::npos) << n.output;
  const Result d = run_vbi("rail --no-plot " + case_path("rail_ss_5m_hslm_b.toml") + " -q -o " + dir.string() +
                           " --set 'rail.hslm_b.d=\"4 m\"'");
  EXPECT_EQ(d.exit_code, 1);
  EXPECT_NE(d.output.find("rail.hslm_b.d"), std::string::npos) << d.output;
  // A long span lists HSLM-B explicitly, with its N and d, beside HSLM-A1.
  const Result both = run_vbi("rail --no-plot " + case_path("rail_ss_20m.toml") + " -q -o " + dir.string() +
                              " --set 'rail.trains=[\"HSLM-A1\", \"HSLM-B\"]' --set 'rail.speeds=\"60 m/s:70 m/s:3\"'");
  EXPECT_EQ(both.exit_code, 1);  // no hslm_b
  EXPECT_NE(both.output.find("hslm_b"), std::string::npos) << both.output;
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
}

// A check that stopped part-way (here: two run records and the summary deleted, as a kill
// would leave them) refuses to start over silently, and --resume redoes only the missing runs:
// the envelope is byte-identical to the uninterrupted check's. A record of another case (a
// changed damping) is not reused.
TEST(RailCli, InterruptedCheckResumesToTheSameEnvelope) {
  const fs::path dir = fresh("vbi_rail_", "resume");
  const std::string args = "rail --no-plot " + case_path("rail_ss_20m.toml") + " -o " + dir.string() +
                           " --set 'rail.trains=[\"HSLM-A1\", \"HSLM-A4\"]' --set 'rail.speeds=\"60 m/s:70 m/s:6\"'";
  ASSERT_EQ(run_vbi(args).exit_code, 0);
  const std::string envelope = read(dir / "envelope.csv");
  ASSERT_TRUE(fs::exists(dir / "runs" / "000011.run"));  // 2 trains x 6 speeds
  fs::remove(dir / "summary.json");
  fs::remove(dir / "runs" / "000003.run");
  fs::remove(dir / "runs" / "000008.run");
  const Result again = run_vbi(args);
  EXPECT_EQ(again.exit_code, 1) << again.output;
  EXPECT_NE(again.output.find("--resume"), std::string::npos) << again.output;
  const Result resumed = run_vbi(args + " --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("10 of 12 runs reused"), std::string::npos) << resumed.output;
  EXPECT_EQ(read(dir / "envelope.csv"), envelope);
  const Result changed = run_vbi(args + " --resume --set 'rail.bridge_type=\"steel\"'");
  ASSERT_EQ(changed.exit_code, 0) << changed.output;
  EXPECT_NE(changed.output.find("0 of 12 runs reused"), std::string::npos) << changed.output;
  EXPECT_NE(read(dir / "envelope.csv"), envelope);
}

// The shipped case with a real train (cases/rail_ss_20m_interaction.toml: the ICE 3 as its cars)
// on a few speeds: interaction.csv, summary.json's interaction and the report's section, and an
// interrupted check resumes to the same files, reusing the real train's records too.
TEST(RailCli, ShippedInteractionCaseWritesTheRealTrainsColumnsAndResumes) {
  const fs::path dir = fresh("vbi_rail_", "interaction");
  const std::string args = "rail --no-plot " + case_path("rail_ss_20m_interaction.toml") + " -o " + dir.string() +
                           " --set 'rail.trains=[\"HSLM-A1\"]' --set 'rail.speeds=\"58.4 m/s:87.6 m/s:3\"'";
  const Result first = run_vbi(args);
  ASSERT_EQ(first.exit_code, 0) << first.output;
  EXPECT_NE(first.output.find("ice3 as vehicles x 3 speeds"), std::string::npos) << first.output;
  std::vector<std::string> header;
  const auto rows = csv_rows(dir / "interaction.csv", &header);
  ASSERT_EQ(header.size(), 9u);  // speed + 8 columns of one real train
  EXPECT_EQ(header[1], "ice3_acc_m_per_s2");
  ASSERT_EQ(rows.size(), 3u);
  for (const auto& row : rows) {
    for (double v : row) EXPECT_TRUE(std::isfinite(v) && v > 0.0);  // every run finished, every peak > 0
    EXPECT_LE(row[7], row[5]);  // Δζ: no more acceleration than ζ alone
  }
  const Json summary = read_json(dir / "summary.json");
  EXPECT_EQ(summary.at("interaction").at("ice3").at("cars"), 8);
  EXPECT_EQ(summary.at("interaction").at("ice3").at("model"), "modal");
  EXPECT_EQ(summary.at("interaction_runs"), 3);
  EXPECT_NE(read(dir / "report.md").find("## Real trains: the interaction model"), std::string::npos);
  // Interrupted: the last record (the real train's third speed, point 3 + 2) and the summary gone.
  const std::string csv = read(dir / "interaction.csv");
  fs::remove(dir / "summary.json");
  fs::remove(dir / "runs" / "000005.run");
  const Result resumed = run_vbi(args + " --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("5 of 6 runs reused"), std::string::npos) << resumed.output;
  EXPECT_EQ(read(dir / "interaction.csv"), csv);
}

// A real train from a CSV file: two axles 3 m apart equal two [[load.forces]] 3 m apart.
TEST(RailCli, AxleFileTrainEqualsTheSameForcesGivenInTheCase) {
  const fs::path csv = fresh("vbi_rail_", "axles.csv");
  std::ofstream(csv) << "x_m,force_N\n0,1000\n3,2000\n";
  const std::string ss = read(case_path("moving_load_ss.toml"));
  const std::string base = ss.substr(0, ss.find("\n[load]") + 1), tail = ss.substr(ss.find("\n[integrator]") + 1);
  const fs::path a = fresh("vbi_rail_", "train.toml"), b = fresh("vbi_rail_", "forces.toml");
  std::ofstream(a) << base << "[load]\nkind = \"train\"\naxles = \"" << csv.string() << "\"\nspeed = 10\n" << tail;
  std::ofstream(b) << base << "[load]\nspeed = 10\n[[load.forces]]\nforce = 1000\n[[load.forces]]\noffset = -3\nforce = 2000\n"
                   << tail;
  const fs::path ra = fresh("vbi_rail_", "train_run"), rb = fresh("vbi_rail_", "forces_run");
  ASSERT_EQ(run_vbi("run " + a.string() + " -q -o " + ra.string()).exit_code, 0);
  ASSERT_EQ(run_vbi("run " + b.string() + " -q -o " + rb.string()).exit_code, 0);
  EXPECT_EQ(read(ra / "history.csv"), read(rb / "history.csv"));
  // A bad row is located in the CSV.
  std::ofstream(csv) << "x_m,force_N\n0,1000\n3,-5\n";
  const Result bad = run_vbi("run " + a.string() + " -q -o " + fresh("vbi_rail_", "bad_run").string());
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.output.find("axles.csv:3:"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("force_N"), std::string::npos) << bad.output;
}

}  // namespace
}  // namespace vbi::testing::cli
