// Vehicle–bridge benchmarks (issue: "Vehicle on the flexible bridge"): the 50 km/h Table 3
// vehicle on the 3-span bridge and the full-lock braking case, as shipped (BDF, rtol = atol =
// 1e-6, the paper's FE beam with 4 elements per span), and a 30-speed sweep of the vehicle case
// (20-80 km/h), one core. Each reports the integrator statistics and how far its results are
// from the same case at rtol = atol = 1e-10 (the "converged" check).
//
//   OPENBLAS_NUM_THREADS=1 build/release/bench/vbi_bench_vehicle
//   OPENBLAS_NUM_THREADS=1 build/release/bench/vbi_bench_vehicle --benchmark_filter='Solver|Model'
//
// Counters: steps, rhs (CVODE's RHS evaluations), restarts, max_order, repartitions; mid2_rel_err
// and bounce_err_m against the reference; mid2_vs_shipped: what a model change does to the
// mid-span deflection of span 2.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include "vbi/case/load_case.hpp"
#include "vbi/simulate/vehicle_bridge_system.hpp"

namespace {

std::string case_path(const char* name) { return std::string(VBI_SOURCE_DIR) + "/cases/" + name; }

vbi::RunSummary run_case(const char* name, const std::vector<std::string>& overrides) {
  const vbi::CaseSpec spec = vbi::load_case(case_path(name), overrides);
  const auto beam = std::make_shared<const vbi::BeamModel>(vbi::BeamModel::build(spec.beam));
  return vbi::run_vehicle_simulation(vbi::make_vehicle_simulation(spec, beam), nullptr);
}

double probe_min(const vbi::RunSummary& s, const std::string& name) {
  for (const auto& p : s.probes) {
    if (p.probe.name == name) return p.min.value;
  }
  return std::nan("");
}

void report(benchmark::State& state, const vbi::RunSummary& s) {
  state.counters["steps"] = static_cast<double>(s.stats.steps);
  state.counters["rhs"] = static_cast<double>(s.stats.rhs_evaluations);
  state.counters["restarts"] = static_cast<double>(s.stats.restarts);
  state.counters["max_order"] = s.stats.max_order_used;
  state.counters["repartitions"] = static_cast<double>(s.repartitions);
}

std::vector<std::string> joined(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// The reference of each model: the same case and model overrides with BDF at rtol = atol =
// 1e-10, computed once.
const vbi::RunSummary& reference(const char* name, const std::vector<std::string>& model) {
  static std::vector<std::pair<std::vector<std::string>, vbi::RunSummary>> cache;
  const std::vector<std::string> key = joined({name}, model);
  for (const auto& [k, s] : cache) {
    if (k == key) return s;
  }
  cache.emplace_back(key, run_case(name, joined(model, {"integrator.method=bdf", "integrator.nonlinear=newton",
                                                        "integrator.rtol=1e-10", "integrator.atol=1e-10"})));
  return cache.back().second;
}

// `model` changes the physics (compared with its own reference), `solver` only how it is solved.
void run_and_compare(benchmark::State& state, const char* name, const std::vector<std::string>& model,
                     const std::vector<std::string>& solver = {}) {
  vbi::RunSummary s;
  for (auto _ : state) {
    s = run_case(name, joined(model, solver));
    if (s.status != vbi::RunStatus::Ok) state.SkipWithError(s.message.c_str());
  }
  report(state, s);
  const vbi::RunSummary& ref = reference(name, model);
  state.counters["mid2_rel_err"] = std::abs(probe_min(s, "mid2") / probe_min(ref, "mid2") - 1.0);
  state.counters["bounce_err_m"] = std::abs(probe_min(s, "bounce") - probe_min(ref, "bounce"));
  if (s.stop_time_s && ref.stop_time_s) state.counters["stop_time_err_s"] = std::abs(*s.stop_time_s - *ref.stop_time_s);
  if (s.stop_time_s) state.counters["stop_time_s"] = *s.stop_time_s;
  // The model's own effect, against the shipped case's reference.
  if (!model.empty()) {
    const vbi::RunSummary& base = reference(name, {});
    state.counters["mid2_vs_shipped"] = probe_min(s, "mid2") / probe_min(base, "mid2") - 1.0;
  }
}

void VehicleCase50kmh(benchmark::State& state) { run_and_compare(state, "bridge_3span_vehicle.toml", {}); }
BENCHMARK(VehicleCase50kmh)->Unit(benchmark::kMillisecond)->Iterations(3);

void BrakingCase(benchmark::State& state) { run_and_compare(state, "bridge_3span_braking.toml", {}); }
BENCHMARK(BrakingCase)->Unit(benchmark::kMillisecond)->Iterations(3);

void BrakingCaseRigidBridge(benchmark::State& state) {
  run_and_compare(state, "bridge_3span_braking.toml", {"bridge.rigid=true"});
}
BENCHMARK(BrakingCaseRigidBridge)->Unit(benchmark::kMillisecond)->Iterations(3);

// 30 speeds from 20 to 80 km/h, one after the other.
void VehicleSweep30Speeds(benchmark::State& state) {
  long steps = 0;
  for (auto _ : state) {
    steps = 0;
    for (int i = 0; i < 30; ++i) {
      const double v = (20.0 + 60.0 * i / 29.0) / 3.6;
      const vbi::RunSummary s = run_case("bridge_3span_vehicle.toml", {"vehicles[0].speed=" + std::to_string(v)});
      if (s.status != vbi::RunStatus::Ok) state.SkipWithError(s.message.c_str());
      steps += s.stats.steps;
    }
  }
  state.counters["steps"] = static_cast<double>(steps);
}
BENCHMARK(VehicleSweep30Speeds)->Unit(benchmark::kMillisecond)->Iterations(1);

// The vehicle case with other solver settings: what they cost and what they change.
using Overrides = std::vector<std::string>;
void Solver(benchmark::State& state, Overrides solver) { run_and_compare(state, "bridge_3span_vehicle.toml", {}, solver); }
void Model(benchmark::State& state, Overrides model) { run_and_compare(state, "bridge_3span_vehicle.toml", model); }
BENCHMARK_CAPTURE(Solver, bdf_rtol1e4, Overrides{"integrator.rtol=1e-4", "integrator.atol=1e-4"})
    ->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK_CAPTURE(Solver, bdf_rtol1e8, Overrides{"integrator.rtol=1e-8", "integrator.atol=1e-8"})
    ->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK_CAPTURE(Solver, bdf_dense_jacobian, Overrides{"integrator.linear=dense"})
    ->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK_CAPTURE(Solver, adams_fixed_point, Overrides{"integrator.method=adams", "integrator.nonlinear=fixed_point"})
    ->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(Model, modal_below_300Hz, Overrides{"beam.reduction.cutoff=300", "beam.reduction.longitudinal=true"})
    ->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK_CAPTURE(Model, suspension_c2e3, Overrides{"vehicles[0].forces[0].c=2e3", "vehicles[0].forces[1].c=2e3"})
    ->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK_CAPTURE(Model, rayleigh_2pct, Overrides{"beam.damping.ratios=0.02"})
    ->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
