// Numerical failure ends a run with status "failed", a message that says where and why with
// a hint, exit code 3, and the history up to the failure kept.
#include <gtest/gtest.h>

#include "cli_fixtures.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

namespace fs = std::filesystem;

using vbi::testing::cli::Json;
using vbi::testing::cli::read;
using vbi::testing::cli::read_json;

int vbi(const std::string& args) {
  const int status = std::system((std::string(VBI_CLI) + " " + args + " -q > /dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

fs::path fresh(const char* name) {
  const fs::path dir = fs::temp_directory_path() / ("vbi_failure_" + std::string(name));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// K_H = 1e30 N/m^1.5 with the Adams method: the mass micro-bounces (contacts of ~1e-11 s, about
// 1e6 events per simulated second, each restart at order 1), so the run would need ~1e5
// restarts; it must stop and say so.
TEST(NumericalFailure, ChatteringStiffContactFailsWithAHintAndKeepsTheHistory) {
  const fs::path dir = fresh("chatter");
  std::string text = read(std::string(VBI_SOURCE_DIR) + "/cases/moving_mass_ss.toml");
  const auto hertz = text.find("[load.hertz]");
  ASSERT_NE(hertz, std::string::npos);
  const auto next = text.find("[[probes]]", hertz);
  text.replace(hertz, next - hertz, "[load.hertz]\nstiffness = 1e30\n\n");
  std::ofstream(dir / "stiff.toml") << text;
  EXPECT_EQ(vbi("run " + (dir / "stiff.toml").string() + " -o " + (dir / "out").string()), 3);
  const Json summary = read_json(dir / "out" / "summary.json");
  EXPECT_EQ(summary.at("status"), "failed");
  const std::string message = summary.at("message").get<std::string>();
  EXPECT_NE(message.find("contact events chatter: "), std::string::npos) << message;
  EXPECT_NE(message.find("try integrator.method = \"bdf\""), std::string::npos) << message;
  // Chattering contact is cured by resolving it, never by loosening the tolerances.
  EXPECT_EQ(summary.dump().find("looser tolerances"), std::string::npos) << summary;
  EXPECT_TRUE(fs::exists(dir / "out" / "history.csv"));
}

TEST(NumericalFailure, StepBudgetEndsARunThatCannotFinish) {
  const fs::path dir = fresh("budget");
  EXPECT_EQ(vbi("run " + std::string(VBI_SOURCE_DIR) + "/cases/moving_load_ss.toml --set integrator.method=adams --set integrator.max_steps=1000 -o " +
                (dir / "out").string()),
            3);
  const std::string message = read_json(dir / "out" / "summary.json").at("message").get<std::string>();
  EXPECT_NE(message.find("the run needed more than 1000 integrator steps (integrator.max_steps)"), std::string::npos)
      << message;
}

}  // namespace
