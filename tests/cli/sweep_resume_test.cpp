// vbi sweep keeps each finished run in DIR/runs as it completes; --resume finishes an
// interrupted sweep without redoing those runs, and the result is bit-identical to a sweep that
// was never interrupted.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <csignal>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "cli_fixtures.hpp"

extern char** environ;

namespace vbi::testing::cli {
namespace {

// Six crossings of the Table 1 beam at 30…60 m/s (α ≤ 0.04; ~0.1 s each on one core with the
// Adams method: the case's exact method would finish before the signal).
const std::string kSweepArgs =
    "sweep " + case_path("moving_load_ss.toml") + " --vary load.speed=30:60:6 --set integrator.method=adams";

std::size_t records_in(const fs::path& runs) {
  if (!fs::exists(runs)) return 0;
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(runs)) n += e.path().extension() == ".run" ? 1 : 0;
  return n;
}

TEST(SweepResume, InterruptedSweepResumedMatchesAnUninterruptedOneBitForBit) {
  const fs::path whole = fresh("vbi_resume_", "whole"), parted = fresh("vbi_resume_", "parted");
  ASSERT_EQ(run_vbi(kSweepArgs + " -q -o " + whole.string()).exit_code, 0);

  // Start the same sweep, interrupt it (SIGINT, as Ctrl-C) once two runs are recorded.
  const std::string out = parted.string();
  std::vector<std::string> args = {VBI_CLI, "sweep", case_path("moving_load_ss.toml"), "--vary", "load.speed=30:60:6",
                                   "--set", "integrator.method=adams", "-q", "-o", out};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (records_in(parted / "runs") < 2 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  const std::size_t kept = records_in(parted / "runs");
  if (WEXITSTATUS(status) == 0) GTEST_SKIP() << "the sweep finished before the signal arrived";
  EXPECT_EQ(WEXITSTATUS(status), 130);
  ASSERT_GE(kept, 2U);
  ASSERT_LT(kept, 6U);
  const std::string interrupted = read(parted / "sweep.csv");
  EXPECT_TRUE(interrupted.find(",interrupted,") != std::string::npos ||
              interrupted.find(",not_run,") != std::string::npos)
      << interrupted;

  // Without --resume the unfinished sweep is not overwritten.
  const Result refused = run_vbi(kSweepArgs + " -o " + out);
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.output.find("exists; use --force"), std::string::npos) << refused.output;

  const Result resumed = run_vbi(kSweepArgs + " --resume -o " + out);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find(std::to_string(kept) + " reused"), std::string::npos) << resumed.output;
  EXPECT_EQ(read(parted / "sweep.csv"), read(whole / "sweep.csv"));
}

TEST(SweepResume, RecordsOfAnotherVersionOfTheCaseAreNotReused) {
  const fs::path dir = fresh("vbi_resume_", "changed");
  const std::string args = "sweep " + case_path("moving_load_ss.toml") + " --vary load.speed=200:400:2 -o " + dir.string();
  ASSERT_EQ(run_vbi(args + " -q").exit_code, 0);
  const std::string before = read(dir / "sweep.csv");
  // Same grid, another beam: every run is redone and the results change.
  const Result r = run_vbi(args + " --resume --set beam.elements_per_span=2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("0 reused"), std::string::npos) << r.output;
  EXPECT_NE(read(dir / "sweep.csv"), before);
  // And back: the records now hold the 2-element runs, so the 4-element ones are redone again
  // and reproduce the first sweep exactly.
  const Result back = run_vbi(args + " --resume");
  EXPECT_NE(back.output.find("0 reused"), std::string::npos) << back.output;
  EXPECT_EQ(read(dir / "sweep.csv"), before);
}

TEST(SweepResume, ACorruptRecordIsRedoneNotTrusted) {
  const fs::path dir = fresh("vbi_resume_", "corrupt");
  const std::string args = "sweep " + case_path("moving_load_ss.toml") + " --vary load.speed=200:400:2 -o " + dir.string();
  ASSERT_EQ(run_vbi(args + " -q").exit_code, 0);
  const std::string before = read(dir / "sweep.csv");
  const fs::path record = dir / "runs" / "000001.run";
  std::string text = read(record);
  text.resize(text.size() / 2);  // a truncated file: no "end" line
  { std::ofstream(record, std::ios::trunc) << text; }
  const Result r = run_vbi(args + " --resume");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("1 reused"), std::string::npos) << r.output;
  EXPECT_EQ(read(dir / "sweep.csv"), before);
}

TEST(SweepResume, AnEditedButWellFormedRecordFailsItsChecksumAndIsRedone) {
  const fs::path dir = fresh("vbi_resume_", "edited");
  const std::string args = "sweep " + case_path("moving_load_ss.toml") + " --vary load.speed=200:400:2 -o " + dir.string();
  ASSERT_EQ(run_vbi(args + " -q").exit_code, 0);
  const std::string before = read(dir / "sweep.csv");
  const fs::path record = dir / "runs" / "000000.run";
  std::string text = read(record);
  // Change the first digit of the first scalar's value: still a number, still a record.
  const auto at = text.find("scalar ");
  ASSERT_NE(at, std::string::npos) << text;
  const auto value = text.find(' ', at + 7) + 1;
  const auto digit = text.find_first_of("123456789", value);
  text[digit] = text[digit] == '9' ? '8' : static_cast<char>(text[digit] + 1);
  { std::ofstream(record, std::ios::trunc) << text; }
  const Result r = run_vbi(args + " --resume");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("1 reused"), std::string::npos) << r.output;  // the other record only
  EXPECT_EQ(read(dir / "sweep.csv"), before);
}

TEST(SweepResume, ARecordThatCannotBeSavedIsReportedWithTheOutputExitCode) {
  const fs::path dir = fresh("vbi_resume_", "unsaved");
  fs::create_directories(dir / "runs");
  // The record's name taken by a directory: the rename into place fails.
  fs::create_directories(dir / "runs" / "000001.run" / "x");
  const Result r = run_vbi("sweep " + case_path("moving_load_ss.toml") + " --vary load.speed=200:400:2 --resume -o " +
                           dir.string());
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("error: the record of run 1 was not saved ("), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir / "sweep.csv"));  // the results themselves are kept
}

// A full disk fails every record alike: the first failure is said, the rest counted once at
// the end (a sweep of 4,746 points printed 4,746 lines).
TEST(SweepResume, RecordsThatCannotBeSavedAreReportedOnceAndCounted) {
  const fs::path dir = fresh("vbi_resume_", "unsaved_many");
  for (int i = 0; i < 12; ++i) fs::create_directories(dir / "runs" / fmt::format("{:06d}.run", i) / "x");
  const Result r = run_vbi("sweep " + case_path("moving_load_ss.toml") + " --vary load.speed=200:400:12 --resume -q -o " +
                           dir.string());
  EXPECT_EQ(r.exit_code, 4) << r.output;
  std::size_t lines = 0;
  for (std::size_t at = r.output.find("was not saved"); at != std::string::npos; at = r.output.find("was not saved", at + 1))
    ++lines;
  EXPECT_EQ(lines, 1U) << r.output;
  EXPECT_NE(r.output.find("12 run records in all were not saved"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace vbi::testing::cli
