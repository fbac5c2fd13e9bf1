// Hostile input and faults at the process level (issue 13): signals in every phase, files that
// are not case files, two writers in one result directory, results a command would overwrite.
// Each asserts the message, the exit code, a time bound and what is (not) left on disk.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <chrono>
#include <csignal>
#include <thread>
#include <vector>

#include "cli_fixtures.hpp"

extern char** environ;

namespace vbi::testing::cli {
namespace {

using Clock = std::chrono::steady_clock;

// vbi with `args`, stdout and stderr to `log`; returns the pid.
pid_t spawn_vbi(std::vector<std::string> args, const fs::path& log) {
  args.insert(args.begin(), VBI_CLI);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

int exit_status(pid_t pid) {
  int status = 0;
  if (::waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A long Adams run of the Table 1 case (64 elements, 200,000 samples: seconds, not ms).
std::vector<std::string> long_run(const fs::path& out) {
  return {"run",   case_path("moving_load_ss.toml"), "--set", "integrator.method=adams", "--set",
          "beam.elements_per_span=64", "--set", "output.samples=200000", "-q", "-o", out.string()};
}

void wait_for(const fs::path& file, std::chrono::seconds limit) {
  const auto deadline = Clock::now() + limit;
  while (!fs::exists(file) && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(5));
}

TEST(Signals, SigtermDuringARunEndsWith143AndACompleteInterruptedResult) {
  const fs::path dir = fresh("vbi_hostile_", "sigterm");
  const pid_t pid = spawn_vbi(long_run(dir), dir.string() + ".log");
  ASSERT_GT(pid, 0);
  wait_for(dir / ".history.csv.partial", std::chrono::seconds(60));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const auto sent = Clock::now();
  ::kill(pid, SIGTERM);
  const int code = exit_status(pid);
  // Time bound: one step and the writing of what was sampled; 10 s covers the sanitizer build.
  EXPECT_LT(Clock::now() - sent, std::chrono::seconds(10));
  if (code == 0) GTEST_SKIP() << "the run finished before the signal arrived";
  EXPECT_EQ(code, 143);
  EXPECT_EQ(read_json(dir / "summary.json").at("status"), "interrupted");
  EXPECT_TRUE(fs::exists(dir / "history.csv"));
  EXPECT_FALSE(fs::exists(dir / ".history.csv.partial"));
}

TEST(Signals, SigintDuringARunEndsWith130) {
  const fs::path dir = fresh("vbi_hostile_", "sigint");
  const pid_t pid = spawn_vbi(long_run(dir), dir.string() + ".log");
  ASSERT_GT(pid, 0);
  wait_for(dir / ".history.csv.partial", std::chrono::seconds(60));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ::kill(pid, SIGINT);
  const int code = exit_status(pid);
  if (code == 0) GTEST_SKIP() << "the run finished before the signal arrived";
  EXPECT_EQ(code, 130);
  EXPECT_EQ(read_json(dir / "summary.json").at("status"), "interrupted");
}

TEST(Signals, SigtermWhileBuildingAHugeModelEndsPromptlyAndWritesNothing) {
  // 100,000 elements: modes take minutes. Building the model does not poll, so a signal there
  // ends the process at once (128 + 15); the subspace iteration polls at every iteration, so a
  // signal there ends it at the next one. Either way nothing is written.
  const fs::path dir = fresh("vbi_hostile_", "setup");
  const pid_t pid = spawn_vbi({"modes", case_path("moving_load_ss.toml"), "--set", "beam.elements_per_span=100000",
                               "-q", "-o", dir.string()},
                              dir.string() + ".log");
  ASSERT_GT(pid, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const auto sent = Clock::now();
  ::kill(pid, SIGTERM);
  EXPECT_EQ(exit_status(pid), 143);
  // One subspace iteration on 300,000 DOFs at most: ~0.1 s here, seconds under the sanitizers.
  EXPECT_LT(Clock::now() - sent, std::chrono::seconds(20));
  EXPECT_FALSE(fs::exists(dir / "frequencies.csv"));
}

// True while a process whose command line holds `needle` is alive (a zombie has none).
bool process_with_argument(const std::string& needle) {
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string cmdline = read(e.path() / "cmdline");
    if (cmdline.find(needle) != std::string::npos && cmdline.find("vbi-plot") != std::string::npos) return true;
  }
  return false;
}

// Long set-ups answer a signal within a bound: a train of 10^5 axles under the exact method
// (its static extreme and every segment visited all 10^5 axles: 92 s before the first poll),
// and an Adams run on 4000 elements. Each gets SIGTERM a second into its set-up.
TEST(Signals, SigtermDuringALongSetUpEndsPromptly) {
  const fs::path dir = fresh("vbi_hostile_", "long_setup");
  fs::create_directories(dir);
  {
    std::ofstream axles(dir / "axles.csv");
    axles << "x_m,force_N\n";
    for (int i = 0; i < 100000; ++i) axles << 2 * i << ",100000\n";
    std::string text = read(case_path("moving_load_ss.toml"));
    const auto at = text.find("[load]");
    text.replace(at, text.find("\n[", at + 1) - at, "[load]\nkind = \"train\"\naxles = \"axles.csv\"\nspeed = \"100 m/s\"\n");
    std::ofstream(dir / "train.toml") << text;
  }
  const std::vector<std::vector<std::string>> runs{
      {"run", (dir / "train.toml").string(), "-q", "-o", (dir / "train").string()},
      {"run", case_path("moving_load_ss.toml"), "--set", "integrator.method=adams", "--set", "beam.elements_per_span=4000",
       "-q", "-o", (dir / "adams").string()}};
  for (const auto& args : runs) {
    const pid_t pid = spawn_vbi(args, dir / "log.txt");
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(std::chrono::seconds(1));
    const auto sent = Clock::now();
    ::kill(pid, SIGTERM);
    const int code = exit_status(pid);
    // Where the set-up polls, the next poll; where it does not, at once. 10 s covers the
    // sanitizer build (release: 0.02-0.3 s).
    EXPECT_LT(Clock::now() - sent, std::chrono::seconds(10)) << args[1];
    if (code == 0) continue;  // finished before the signal
    EXPECT_EQ(code, 143) << args[1] << "\n" << read(dir / "log.txt");
  }
}

// vbi plot runs matplotlib in a Python child. SIGTERM to vbi ended vbi at once and left the
// child writing figures 15 s later; the signal now reaches the child, vbi waits for it and
// ends with 143, and no figure is written (they are committed together at the end).
TEST(Signals, SigtermDuringPlotEndsItsPythonChildToo) {
  const fs::path dir = fresh("vbi_hostile_", "plot_signal");
  ASSERT_EQ(run_vbi("run " + case_path("moving_load_ss.toml") + " -q -o " + dir.string()).exit_code, 0);
  const pid_t pid = spawn_vbi({"plot", dir.string(), "-q"}, dir.string() + ".log");
  ASSERT_GT(pid, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the child is importing matplotlib
  ::kill(pid, SIGTERM);
  const int code = exit_status(pid);
  if (code == 0) GTEST_SKIP() << "the plot finished before the signal arrived";
  EXPECT_EQ(code, 143) << read(dir.string() + ".log");
  EXPECT_FALSE(process_with_argument(dir.string()));
  std::size_t figures = 0;
  for (const auto& e : fs::directory_iterator(dir)) figures += e.path().extension() == ".png" ? 1 : 0;
  EXPECT_EQ(figures, 0U);
}

// A case file of binary junk, a megabyte-long value and a profile CSV with one: the error is
// one bounded line, escaped (no control byte reaches the terminal), naming where.
TEST(Messages, BinaryJunkAndMegabyteLinesAreEchoedBoundedAndEscaped) {
  const fs::path dir = fresh("vbi_hostile_", "echo");
  fs::create_directories(dir);
  std::string junk(4096, '\0');
  for (std::size_t i = 0; i < junk.size(); ++i) junk[i] = static_cast<char>((i * 2654435761u) >> 11);
  std::ofstream(dir / "junk.toml", std::ios::binary) << junk;
  std::ofstream(dir / "long.toml") << "title = \"" << std::string(1 << 20, 'x') << "\"\n[beam]\nkind = \"" << std::string(1 << 20, 'k')
                                   << "\"\n";
  std::ofstream(dir / "long.csv") << "x_m,z_m\n0,0\n" << std::string(1 << 20, '7') << "e,0\n";
  const std::vector<std::string> commands{
      "check " + (dir / "junk.toml").string(), "check " + (dir / "long.toml").string(),
      "check " + case_path("yang_yau_1997.toml") + " --set 'profile.kind=\"file\"' --set 'profile.file=\"" +
          (dir / "long.csv").string() + "\"'"};
  for (const auto& c : commands) {
    const Result r = run_vbi(c);
    EXPECT_EQ(r.exit_code, 1) << c;
    EXPECT_LT(r.output.size(), 2000U) << c << "\n" << r.output.substr(0, 4000);
    for (const char ch : r.output) {
      const auto b = static_cast<unsigned char>(ch);
      EXPECT_FALSE((b < 0x20 && ch != '\n' && ch != '\t') || b == 0x7F) << c << ": byte " << int(b);
    }
    EXPECT_NE(r.output.find("error: "), std::string::npos) << r.output;
  }
}

// Sizes and shapes the library checks are refused in the case file's terms before the library
// sees them: the internal names that reached users (RandomProfileOptions, SampledProfile::
// from_points, welch_psd) do not, and each message names the key.
TEST(Messages, ProfileLimitsSpeakTheCaseFilesTerms) {
  const fs::path dir = fresh("vbi_hostile_", "profile_terms");
  fs::create_directories(dir);
  // 40 points 1e-6 m apart, then one 1e3 m on: 1e9 samples at the smallest spacing.
  {
    std::ofstream f(dir / "fine.csv");
    f << "x_m,z_m\n";
    for (int i = 0; i < 40; ++i) f << i * 1e-6 << ",0\n";
    f << "1000,0\n";
  }
  std::ofstream(dir / "four.csv") << "x_m,z_m\n-10,0\n0,0.001\n10,0\n60,0\n";
  const std::string yy = case_path("yang_yau_1997.toml");
  const std::vector<std::pair<std::string, std::string>> refused{
      {"check " + yy + " --set 'profile.kind=\"iso8608\"' --set 'profile.min_wavelength=\"1e-6 m\"'",
       "profile.min_wavelength"},
      {"check " + yy + " --set 'profile.kind=\"file\"' --set 'profile.file=\"" + (dir / "fine.csv").string() + "\"'",
       "profile.file"}};
  for (const auto& [command, key] : refused) {
    const Result r = run_vbi(command);
    EXPECT_EQ(r.exit_code, 1) << command << "\n" << r.output;
    EXPECT_NE(r.output.find(key), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("samples"), std::string::npos) << r.output;
    for (const char* internal : {"RandomProfileOptions", "SampledProfile", "from_points", "_m ="})
      EXPECT_EQ(r.output.find(internal), std::string::npos) << internal << " in: " << r.output;
  }
  // Four points are a profile but too few samples for a spectrum: profile.csv, and a word why
  // there is no psd.csv (it was welch_psd's error).
  const Result r = run_vbi("profile " + yy + " --set 'profile.kind=\"file\"' --set 'profile.file=\"" +
                           (dir / "four.csv").string() + "\"' -o " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("welch"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("too few for a spectrum"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir / "out" / "profile.csv"));
  EXPECT_FALSE(fs::exists(dir / "out" / "psd.csv"));
}

TEST(CaseFiles, ADeviceIsRefusedNotRead) {
  const auto start = Clock::now();
  const Result r = run_vbi("check /dev/zero");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.output, "error: /dev/zero: is not a regular file (a case file is a TOML text file)\n");
  EXPECT_LT(Clock::now() - start, std::chrono::seconds(5));
}

TEST(CaseFiles, AFifoIsRefusedWithoutBlocking) {
  const fs::path dir = fresh("vbi_hostile_", "fifo");
  fs::create_directories(dir);
  const fs::path fifo = dir / "case.toml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  const auto start = Clock::now();
  const Result r = run_vbi("run " + fifo.string() + " -o " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.output, "error: " + fifo.string() + ": is not a regular file (a case file is a TOML text file)\n");
  EXPECT_LT(Clock::now() - start, std::chrono::seconds(5));  // it never opened the FIFO
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(ResultFiles, ASecondWriterIntoTheSameDirectoryIsRefusedAndNamesTheFirst) {
  const fs::path dir = fresh("vbi_hostile_", "two_writers");
  const pid_t first = spawn_vbi(long_run(dir), dir.string() + ".log");
  ASSERT_GT(first, 0);
  wait_for(dir / ".history.csv.partial", std::chrono::seconds(60));
  const Result second = run_vbi("run " + case_path("moving_load_ss.toml") + " --force -o " + dir.string());
  ::kill(first, SIGINT);
  (void)exit_status(first);
  EXPECT_EQ(second.exit_code, 4);
  EXPECT_EQ(second.output, "error: " + dir.string() + " is in use by another vbi (pid " + std::to_string(first) +
                               "); wait for it to end, or use -o for another directory\n");
}

TEST(ResultFiles, AnExistingHistoryIsNotOverwrittenWithoutForce) {
  const fs::path dir = fresh("vbi_hostile_", "own_history");
  fs::create_directories(dir);
  std::ofstream(dir / "history.csv") << "my own data\n";
  const Result r = run_vbi("run " + case_path("moving_load_ss.toml") + " -o " + dir.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.output, "error: " + (dir / "history.csv").string() +
                          " exists; use --force to overwrite, or -o for another directory\n");
  EXPECT_EQ(read(dir / "history.csv"), "my own data\n");
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
}

TEST(ResultFiles, ModesDoNotOverwriteAnotherRunsFrequencies) {
  const fs::path dir = fresh("vbi_hostile_", "modes_twice");
  ASSERT_EQ(run_vbi("modes " + case_path("moving_load_ss.toml") + " -q -o " + dir.string()).exit_code, 0);
  const std::string before = read(dir / "frequencies.csv");
  const Result r = run_vbi("modes " + case_path("moving_load_ss.toml") + " --set beam.elements_per_span=2 -o " +
                           dir.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.output, "error: " + (dir / "frequencies.csv").string() +
                          " exists; use --force to overwrite, or -o for another directory\n");
  EXPECT_EQ(read(dir / "frequencies.csv"), before);
}

TEST(ResultFiles, AFileSizeLimitFailsTheRunLoudlyAndRenamesNothingIncomplete) {
  // Fault injection: ulimit -f 64 (64 KiB) stops the history part way, as a full disk would
  // (EFBIG here, ENOSPC there: the same write-error path). Without the fix SIGXFSZ killed vbi
  // silently, or a history cut mid-row was renamed into place.
  const fs::path dir = fresh("vbi_hostile_", "fsize");
  const Result r = run_vbi("--version >/dev/null; ulimit -f 64; " + std::string(VBI_CLI) + " run " +
                           case_path("moving_load_ss.toml") + " --set output.samples=100000 -q -o " + dir.string());
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_EQ(r.output, "error: cannot write " + (dir / "history.csv").string() + ": File too large\n");
  EXPECT_FALSE(fs::exists(dir / "history.csv"));
  EXPECT_FALSE(fs::exists(dir / ".history.csv.partial"));
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
}

TEST(Warnings, MeaninglessPhysicsWarnsOnStderrAndInTheSummaryAndStrictRefuses) {
  // EI = 0.1 N m^2: f1 = 0.18 Hz is still a structure, but the mid-span deflection reaches 0.56 m
  // on a 0.625 m span (w/L = 0.9, beyond span/20): warned after the run.
  const fs::path dir = fresh("vbi_hostile_", "warnings");
  const std::string args = "run " + case_path("moving_load_ss.toml") + " --set 'beam.section.EI=0.1 N m^2' -q -o ";
  const Result r = run_vbi(args + dir.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.rfind("warning: " + case_path("moving_load_ss.toml") + ": probes.midspan: a deflection of ", 0), 0U)
      << r.output;
  const Json warnings = read_json(dir / "summary.json").at("warnings");
  ASSERT_FALSE(warnings.empty());
  EXPECT_EQ(warnings[0].get<std::string>().rfind("probes.midspan: a deflection of ", 0), 0U) << warnings;
  // --strict: the same line as an error, exit 1 (the results are written: the warning is about them).
  const Result strict = run_vbi(args + dir.string() + " --force --strict");
  EXPECT_EQ(strict.exit_code, 1);
  EXPECT_EQ(strict.output.rfind("error: " + case_path("moving_load_ss.toml") + ": probes.midspan: ", 0), 0U)
      << strict.output;
  // A warning before the run stops a strict run before anything is written.
  const fs::path before = fresh("vbi_hostile_", "warnings_before");
  const Result early = run_vbi("run " + case_path("moving_load_ss.toml") + " --set 'beam.section.EI=1e-300 N m^2' " +
                               "--strict -o " + before.string());
  EXPECT_EQ(early.exit_code, 1);
  EXPECT_NE(early.output.find("beam.spans[0].EI: EI = 1e-300 N m^2"), std::string::npos) << early.output;
  EXPECT_FALSE(fs::exists(before));
}

TEST(Memory, AMechanismWithASubnormalIntervalIsPlannedNotAllocated) {
  const fs::path dir = fresh("vbi_hostile_", "pendulum");
  const Result r = run_vbi("run " + case_path("pendulum.toml") + " --set 'output.interval=1e-300 s' -o " + dir.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("output.interval: the history would have"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("out of memory"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
}

}  // namespace
}  // namespace vbi::testing::cli
