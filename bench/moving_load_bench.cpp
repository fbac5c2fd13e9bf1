// Moving-load benchmarks (issue: "Moving load and moving mass"): one run of the Table 1
// case, and the 50-speed sweep (α = 0.05 … 2.0) at 32 elements, each reporting the impact
// factor error it reached against the exact series (vbi::analytic, 1487 modes).
//
//   build/release/bench/vbi_bench_moving_load                 # Google Benchmark timings
//   build/release/bench/vbi_bench_moving_load --check-sweep results/bench/sweep.csv
//                                                             # errors of a CLI sweep's rows
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "vbi/analytic/moving_force_series.hpp"
#include "vbi/case/load_case.hpp"
#include "vbi/simulate/exact_moving_load.hpp"
#include "vbi/simulate/run.hpp"

namespace {

const vbi::analytic::SimplySupportedBeam table1{0.625, 4.03e6, 50.47};
constexpr double P = 349 * 9.80665;

std::string case_path() { return std::string(VBI_SOURCE_DIR) + "/cases/moving_load_ss.toml"; }

double exact_if(double speed) {
  return vbi::analytic::MovingForceSeries(table1, P, speed, 1487).impact_factor_during_crossing(0.3125).value;
}

vbi::RunSummary run_case(const std::vector<std::string>& overrides) {
  const vbi::CaseSpec spec = vbi::load_case(case_path(), overrides);
  const auto beam = std::make_shared<const vbi::BeamModel>(vbi::BeamModel::build(spec.beam));
  return vbi::run_simulation(vbi::make_simulation(spec, beam), nullptr);
}

std::vector<double> sweep_speeds() {
  std::vector<double> v;
  for (int i = 0; i < 50; ++i) v.push_back(table1.speed_for_parameter(0.05 + (2.0 - 0.05) * i / 49.0));
  return v;
}

void TableOneCaseOneRun(benchmark::State& state) {
  double if_value = 0.0;
  for (auto _ : state) {
    const vbi::RunSummary s = run_case({});
    if (s.status != vbi::RunStatus::Ok) state.SkipWithError(s.message.c_str());
    if_value = s.probes.at(0).impact_factor.value_or(vbi::Extreme{}).value;
    benchmark::DoNotOptimize(if_value);
  }
  const double exact = exact_if(37.0 / 3.6);
  state.counters["IF_rel_error"] = std::abs(if_value / exact - 1.0);
}
BENCHMARK(TableOneCaseOneRun)->Unit(benchmark::kMillisecond);

void SweepFiftySpeeds32Elements(benchmark::State& state) {
  const auto speeds = sweep_speeds();
  std::vector<double> ifs(speeds.size());
  for (auto _ : state) {
    for (std::size_t i = 0; i < speeds.size(); ++i) {
      const vbi::RunSummary s =
          run_case({"beam.elements_per_span=32", "load.speed=" + std::to_string(speeds[i])});
      ifs[i] = s.probes.at(0).impact_factor->value;
    }
  }
  double worst = 0.0;
  for (std::size_t i = 0; i < speeds.size(); ++i) {
    if (table1.speed_parameter(speeds[i]) <= 1.0) worst = std::max(worst, std::abs(ifs[i] - exact_if(speeds[i])));
  }
  state.counters["max_IF_error_alpha_le_1"] = worst;
}
BENCHMARK(SweepFiftySpeeds32Elements)->Unit(benchmark::kMillisecond)->Iterations(3);

vbi::SimulationSpec case_simulation(const std::string& path, const std::vector<std::string>& overrides) {
  const vbi::CaseSpec spec = vbi::load_case(path, overrides);
  return vbi::make_simulation(spec, std::make_shared<const vbi::BeamModel>(vbi::BeamModel::build(spec.beam)));
}

// integrator.method = "exact" on the Table 1 case at 32 elements, α = 0.5: the run alone, its
// modal basis built once (as vbi sweep does for every point of the same beam)...
void ExactRun32ElementsPrebuiltBasis(benchmark::State& state) {
  const double v = table1.speed_for_parameter(0.5);
  const vbi::SimulationSpec sim =
      case_simulation(case_path(), {"beam.elements_per_span=32", "load.speed=" + std::to_string(v)});
  const vbi::ExactModalBasis basis(sim);
  double if_value = 0.0;
  for (auto _ : state) {
    const vbi::RunSummary s = vbi::run_exact(sim, basis, nullptr);
    benchmark::DoNotOptimize(s.probes.data());
    if_value = s.probes.at(0).impact_factor.value_or(vbi::Extreme{}).value;
  }
  state.counters["IF_abs_error"] = std::abs(if_value - exact_if(v));
}
BENCHMARK(ExactRun32ElementsPrebuiltBasis)->Unit(benchmark::kMicrosecond);

// ... and a one-off run that builds its basis (the modes of the 32-element beam) too.
void ExactRun32ElementsWithBasis(benchmark::State& state) {
  const double v = table1.speed_for_parameter(0.5);
  const vbi::SimulationSpec sim =
      case_simulation(case_path(), {"beam.elements_per_span=32", "load.speed=" + std::to_string(v)});
  for (auto _ : state) benchmark::DoNotOptimize(vbi::run_simulation(sim, nullptr).probes.size());
}
BENCHMARK(ExactRun32ElementsWithBasis)->Unit(benchmark::kMicrosecond);

// The same run by the Adams path (the paper's method) at the case's tolerances, for the ratio.
void AdamsRun32ElementsReducedTenModes(benchmark::State& state) {
  const double v = table1.speed_for_parameter(0.5);
  const vbi::SimulationSpec sim = case_simulation(
      case_path(), {"beam.elements_per_span=32", "load.speed=" + std::to_string(v), "integrator.method=adams",
                    "beam.reduction.enabled=true"});
  for (auto _ : state) benchmark::DoNotOptimize(vbi::run_simulation(sim, nullptr).probes.size());
}
BENCHMARK(AdamsRun32ElementsReducedTenModes)->Unit(benchmark::kMillisecond)->Iterations(3);

// A 50-axle train (HSLM-A1 coach length and bogies, 170 kN) on a 20 m bridge, 16 elements.
void ExactTrainFiftyAxles16Elements(benchmark::State& state) {
  const vbi::SimulationSpec sim =
      case_simulation(std::string(VBI_SOURCE_DIR) + "/bench/cases/hslm_a1_20m.toml", {});
  const vbi::ExactModalBasis basis(sim);
  for (auto _ : state) benchmark::DoNotOptimize(vbi::run_exact(sim, basis, nullptr).stats.steps);
}
BENCHMARK(ExactTrainFiftyAxles16Elements)->Unit(benchmark::kMillisecond);

// How a run's cost grows (docs/performance.md): a 20 m simply supported bridge, axles 2.5 m
// apart at 80 m/s, a mid-span deflection probe, 400 history rows; the basis built once.
int growth_table() {
  auto spec = [](int axles, int elements, double after_exit_crossings) {
    vbi::BeamDescription d;
    d.spans = {{20.0, {1.6211e10, 1e11, 1e4}}};
    d.elements_per_span = elements;
    d.supports = {{vbi::SupportKind::Pinned, {}}, {vbi::SupportKind::Roller, {}}};
    d.modal_damping = vbi::ModalDampingRatios{1, 2, 0.01, 0.01};
    vbi::SimulationSpec s;
    s.beam = std::make_shared<const vbi::BeamModel>(vbi::BeamModel::build(d));
    s.load.path = {0.0, 80.0, 0.0};
    for (int i = 0; i < axles; ++i) s.load.forces.push_back({-2.5 * i, 170e3});
    s.integrator.method = vbi::IntegrationMethod::Exact;
    s.probes = {{"midspan", vbi::ProbeQuantity::Deflection, 10.0}};
    const double crossing = (20.0 + 2.5 * (axles - 1)) / 80.0;
    s.t_end_s = crossing * (1.0 + after_exit_crossings);
    s.output_interval_s = s.t_end_s / 400;
    return s;
  };
  auto time_ms = [](const vbi::SimulationSpec& s, bool with_basis) {
    const auto best_of = [&](auto f) {
      double best = 1e300;
      for (int r = 0; r < 5; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        f();
        best = std::min(best, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      }
      return best;
    };
    if (with_basis) return best_of([&] { (void)vbi::run_simulation(s, nullptr); });
    const vbi::ExactModalBasis basis(s);
    return best_of([&] { (void)vbi::run_exact(s, basis, nullptr); });
  };
  std::printf("| axles | elements | simulated time (crossings) | segments | run, basis reused (ms) | run with its basis (ms) |\n");
  std::printf("|---:|---:|---:|---:|---:|---:|\n");
  auto row = [&](int axles, int elements, double after) {
    const vbi::SimulationSpec s = spec(axles, elements, after);
    const long segments = vbi::run_simulation(s, nullptr).stats.steps;
    std::printf("| %d | %d | %g | %ld | %.3f | %.3f |\n", axles, elements, 1.0 + after, segments, time_ms(s, false),
                time_ms(s, true));
  };
  for (const int axles : {1, 10, 50, 100}) row(axles, 16, 1.0);
  for (const int elements : {4, 16, 64, 256}) row(1, elements, 1.0);
  for (const double after : {1.0, 10.0, 100.0}) row(10, 16, after);
  return 0;
}

// Reads a sweep.csv over load.speed and prints each row's IF error against the series.
int check_sweep(const char* path) {
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "cannot read %s\n", path);
    return 1;
  }
  std::string header;
  std::getline(in, header);
  std::vector<std::string> names;
  std::stringstream hs(header);
  for (std::string c; std::getline(hs, c, ',');) names.push_back(c);
  std::size_t col = 0;
  while (col < names.size() && names[col] != "midspan_impact_factor") ++col;
  if (names.empty() || names[0] != "load.speed" || col == names.size()) {
    std::fprintf(stderr, "%s: expected columns load.speed ... midspan_impact_factor\n", path);
    return 1;
  }
  double worst = 0.0, worst_all = 0.0;
  int rows = 0;
  for (std::string line; std::getline(in, line); ++rows) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    const double v = std::stod(cells[0]);
    const double error = std::abs(std::stod(cells[col]) - exact_if(v));
    worst_all = std::max(worst_all, error);
    if (table1.speed_parameter(v) <= 1.0) worst = std::max(worst, error);
  }
  std::printf("%d rows: max |IF - IF_exact| = %.3g for alpha <= 1, %.3g over all rows\n", rows, worst, worst_all);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "--check-sweep") == 0) return check_sweep(argv[2]);
  if (argc == 2 && std::strcmp(argv[1], "--growth") == 0) return growth_table();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
