// vbi run --vtk: a ParaView animation whose frames carry the same state as history.csv.
#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>
#include <vector>

#include "cli_fixtures.hpp"

namespace vbi::testing::cli {
namespace {

// The numbers of the DataArray named `name` in a .vtu text.
std::vector<double> data_array(const std::string& vtu, const std::string& name) {
  const std::string tag = name == "Points" ? "<Points>" : "Name=\"" + name + "\"";
  auto at = vtu.find(tag);
  if (at == std::string::npos) return {};
  at = vtu.find('>', name == "Points" ? vtu.find("<DataArray", at) : at) + 1;
  std::istringstream in(vtu.substr(at, vtu.find("</DataArray>", at) - at));
  std::vector<double> v;
  for (double x = 0; in >> x;) v.push_back(x);
  return v;
}

std::string fmt_frame(const char* what, std::size_t k) {
  char name[64];
  std::snprintf(name, sizeof name, "%s_%06zu.vtu", what, k);
  return name;
}

TEST(VtkOutput, BeamFramesCarryTheDeflectionOfTheHistoryAtEachTime) {
  const fs::path dir = fresh("vbi_vtk_", "beam");
  // The full FE beam (4 elements, nodes at 0, L/4, L/2, ...): the frame's nodal w at L/2 is the
  // history's mid-span deflection, computed from the same shape functions.
  const Result r = run_vbi("run -q --vtk " + case_path("moving_load_ss.toml") +
                           " --set beam.reduction.enabled=false --set output.samples=40 -o " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string pvd = read(dir / "animation.pvd");
  std::size_t frames = 0;
  for (auto at = pvd.find("<DataSet"); at != std::string::npos; at = pvd.find("<DataSet", at + 1)) ++frames;
  EXPECT_EQ(frames, 2U * 41U);  // per history row: the beam and the moving force
  const auto history = read_history(dir / "history.csv");
  const std::vector<double>& mid = history.at("midspan_m");
  for (const std::size_t k : {0, 10, 20, 33}) {
    const std::string vtu = read(dir / "vtk" / fmt_frame("beam", k));
    const std::vector<double> points = data_array(vtu, "Points"), w = data_array(vtu, "deflection");
    ASSERT_EQ(points.size(), 15U) << vtu;  // 5 nodes × (x, y, z)
    ASSERT_EQ(w.size(), 5U);
    EXPECT_DOUBLE_EQ(points[6], 0.3125);
    const double expected = mid.at(k);
    // history.csv keeps 12 significant digits; the static deflection is 4.32e-6 m.
    EXPECT_NEAR(w[2], expected, 1e-12 * std::abs(expected) + 1e-17) << "frame " << k;
  }
}

TEST(VtkOutput, VehicleFramesPlaceTheSprungBodyAtTheBounceOfTheHistory) {
  const fs::path dir = fresh("vbi_vtk_", "vehicle");
  const Result r = run_vbi("run -q --vtk " + case_path("bridge_3span_vehicle.toml") + " --set output.samples=20 -o " +
                           dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<double> bounce = read_history(dir / "history.csv").at("bounce_m");
  for (const std::size_t k : {0, 7, 15}) {
    const std::string vtu = read(dir / "vtk" / fmt_frame("bodies", k));
    const std::vector<double> points = data_array(vtu, "Points"), radius = data_array(vtu, "radius");
    // 3 bodies (sprung, front, rear) as vertices, then 2 springs and 2 links as lines.
    ASSERT_EQ(points.size(), 3U * (3 + 2 * 4)) << vtu;
    EXPECT_NEAR(points[1], bounce.at(k), 1e-11);  // history rounds to 12 digits
    EXPECT_EQ(radius[0], 0.0);
    EXPECT_EQ(radius[1], 0.1);
    EXPECT_EQ(radius[2], 0.1);
  }
}

TEST(VtkOutput, MechanismCasesRefuseTheFlag) {
  const Result r = run_vbi("run --vtk " + case_path("pendulum.toml") + " -o " + fresh("vbi_vtk_", "mech").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--vtk"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace vbi::testing::cli
