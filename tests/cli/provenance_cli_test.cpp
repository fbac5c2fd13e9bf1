// Provenance: a result stands for every input its run read, not only the case text. An axle
// CSV edited after a sweep makes --resume redo the points and sweep merge refuse shards made
// before and after the edit; summary.json and the run records list the files and their hashes;
// the same key varied twice is refused.
#include <gtest/gtest.h>

#include <fstream>

#include "cli_fixtures.hpp"

namespace vbi::testing::cli {
namespace {

// A 20 m deck under a two-axle train read from a CSV next to the case (exact method: ~1 ms a run).
fs::path train_case(const std::string& name, double second_axle_N) {
  const fs::path dir = fresh("vbi_provenance_", name);
  fs::create_directories(dir);
  std::ofstream(dir / "axles.csv") << "x_m,force_N\n0,150000\n3," << second_axle_N << "\n";
  std::ofstream(dir / "deck.toml") << R"([beam]
elements_per_span = 8
supports = ["pinned", "roller"]
[beam.section]
EI = "8.0e10 N m^2"
E = "35 GPa"
A = "8 m^2"
mass_per_length = "25000 kg/m"
[beam.damping]
ratios = [0.01, 0.01]
modes = [1, 3]
[[beam.spans]]
length = "20 m"
[load]
kind = "train"
axles = "axles.csv"
speed = "60 m/s"
[integrator]
method = "exact"
[[probes]]
name = "mid"
x = "10 m"
)";
  return dir;
}

void edit_axles(const fs::path& dir, double second_axle_N) {
  std::ofstream(dir / "axles.csv") << "x_m,force_N\n0,150000\n3," << second_axle_N << "\n";
}

TEST(Provenance, SummaryListsTheAxleFileAndItsBytesChangeTheHash) {
  const fs::path dir = train_case("summary", 150000);
  const fs::path a = fresh("vbi_provenance_", "summary_a"), b = fresh("vbi_provenance_", "summary_b");
  ASSERT_EQ(run_vbi("run " + (dir / "deck.toml").string() + " -q -o " + a.string()).exit_code, 0);
  edit_axles(dir, 160000);  // same name, other bytes
  ASSERT_EQ(run_vbi("run " + (dir / "deck.toml").string() + " -q -o " + b.string()).exit_code, 0);
  const Json sa = read_json(a / "summary.json"), sb = read_json(b / "summary.json");
  ASSERT_EQ(sa.at("case").at("inputs").size(), 1u);
  EXPECT_EQ(sa.at("case").at("inputs")[0].at("key"), "load.axles");
  EXPECT_NE(sa.at("case").at("inputs")[0].at("path").get<std::string>().find("axles.csv"), std::string::npos);
  EXPECT_NE(sa.at("case").at("inputs")[0].at("hash"), sb.at("case").at("inputs")[0].at("hash"));
  EXPECT_NE(sa.at("case").at("hash"), sb.at("case").at("hash")) << "the case text is the same; the axle file is not";
}

TEST(Provenance, ResumeRedoesThePointsWhoseAxleFileChanged) {
  const fs::path dir = train_case("resume", 150000);
  const fs::path out = fresh("vbi_provenance_", "resume_out");
  const std::string sweep = "sweep " + (dir / "deck.toml").string() + " --vary load.speed=50:70:3 -o " + out.string();
  ASSERT_EQ(run_vbi(sweep + " -q").exit_code, 0);
  const std::string before = read(out / "sweep.csv");
  // Unchanged inputs: every record is reused.
  const Result same = run_vbi(sweep + " --resume");
  ASSERT_EQ(same.exit_code, 0) << same.output;
  EXPECT_NE(same.output.find("3 reused"), std::string::npos) << same.output;
  // The record names the file and its hash.
  const std::string record = read(out / "runs" / "000000.run");
  EXPECT_NE(record.find("input load.axles "), std::string::npos) << record;
  edit_axles(dir, 300000);
  const Result changed = run_vbi(sweep + " --resume");
  ASSERT_EQ(changed.exit_code, 0) << changed.output;
  EXPECT_NE(changed.output.find("0 reused"), std::string::npos) << changed.output;
  EXPECT_NE(read(out / "sweep.csv"), before) << "the heavier second axle must show in the results";
}

TEST(Provenance, MergeRefusesShardsMadeBeforeAndAfterAnAxleFileEdit) {
  const fs::path dir = train_case("merge", 150000);
  const std::string sweep = "sweep " + (dir / "deck.toml").string() + " --vary load.speed=50:70:4 -q";
  const fs::path s1 = fresh("vbi_provenance_", "merge_1"), s2 = fresh("vbi_provenance_", "merge_2");
  ASSERT_EQ(run_vbi(sweep + " --shard 1/2 -o " + s1.string()).exit_code, 0);
  edit_axles(dir, 200000);
  ASSERT_EQ(run_vbi(sweep + " --shard 2/2 -o " + s2.string()).exit_code, 0);
  const fs::path merged = fresh("vbi_provenance_", "merge_out");
  const Result m = run_vbi("sweep merge -o " + merged.string() + " " + s1.string() + " " + s2.string());
  EXPECT_NE(m.exit_code, 0) << m.output;
  EXPECT_FALSE(fs::exists(merged / "sweep.csv"));
  // Both shards of the same inputs merge.
  const fs::path s1b = fresh("vbi_provenance_", "merge_1b");
  ASSERT_EQ(run_vbi(sweep + " --shard 1/2 -o " + s1b.string()).exit_code, 0);
  const fs::path merged2 = fresh("vbi_provenance_", "merge_out2");
  const Result ok = run_vbi("sweep merge -q -o " + merged2.string() + " " + s1b.string() + " " + s2.string());
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
}

TEST(Provenance, TheSameKeyVariedTwiceIsRefused) {
  const fs::path out = fresh("vbi_provenance_", "twice");
  const Result r = run_vbi("sweep " + case_path("moving_load_ss.toml") +
                           " --vary load.speed=10:20:2 --vary load.speed=30:40:2 -q -o " + out.string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("load.speed is given twice"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "sweep.csv"));
}

}  // namespace
}  // namespace vbi::testing::cli
