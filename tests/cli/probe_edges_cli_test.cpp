// A probe on a support from the command line: the exact method (every moving-load case's
// default) and the paper's Adams path both run and report zero motion there, with no impact
// factor (its static deflection is 0). It once ended in a segmentation fault.
#include <gtest/gtest.h>

#include "cli_fixtures.hpp"

namespace vbi::testing::cli {
namespace {

TEST(ProbeEdgesCli, ProbeOnTheSupportRunsWithEveryMethodAndReportsZero) {
  for (const char* method : {"exact", "adams"}) {
    for (const char* x : {"0", "0.625"}) {
      if (std::string(method) == "adams" && std::string(x) != "0") continue;  // 2 s a run; x = 0 is the crash
      const fs::path dir = fresh("vbi_probe_edges_", std::string(method) + "_" + x);
      const Result r = run_vbi("run " + case_path("moving_load_ss.toml") + " -q -o " + dir.string() +
                               " --set probes[0].x=" + x + " --set integrator.method=" + method);
      ASSERT_EQ(r.exit_code, 0) << method << " x = " << x << "\n" << r.output;
      const Json s = read_json(dir / "summary.json");
      EXPECT_EQ(number_at(s, "/probes/midspan/abs_max"), 0.0) << method << " x = " << x;
      EXPECT_FALSE(s.at("probes").at("midspan").contains("impact_factor")) << method;
    }
  }
}

}  // namespace
}  // namespace vbi::testing::cli
