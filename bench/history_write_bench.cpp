// What writing the history costs in each format: the rows of cases/bridge_3span_rough.toml at
// 20,000 samples (its probes: 30-odd columns), run once, then written again and again through
// CsvHistoryWriter (history.csv) and Hdf5HistoryWriter (history.h5), each ending with its
// fsync and rename. The file sizes are counters. Reading them back (pandas, xarray): the
// script bench/history-formats.
//
//   OPENBLAS_NUM_THREADS=1 build/release/bench/vbi_bench_history_write
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include "vbi/case/load_case.hpp"
#include "vbi/output/csv_history.hpp"
#include "vbi/output/hdf5_history.hpp"
#include "vbi/simulate/vehicle_bridge_system.hpp"

namespace {

namespace fs = std::filesystem;

struct Rows final : vbi::HistorySink {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  void begin(const std::vector<std::string>& c) override { columns = c; }
  void row(const std::vector<double>& v) override { rows.push_back(v); }
};

const Rows& rough_rows() {
  static Rows rows;  // a sink is not copyable: filled in place, once
  static const bool filled = [] {
    const vbi::CaseSpec spec =
        vbi::load_case(std::string(VBI_SOURCE_DIR) + "/cases/bridge_3span_rough.toml", {"output.samples=20000"});
    const auto beam = std::make_shared<const vbi::BeamModel>(vbi::BeamModel::build(spec.beam));
    (void)vbi::run_vehicle_simulation(vbi::make_vehicle_simulation(spec, beam), &rows);
    return true;
  }();
  (void)filled;
  return rows;
}

fs::path scratch() {
  const fs::path dir = fs::temp_directory_path() / ("vbi_bench_history_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

void BM_HistoryCsv(benchmark::State& state) {
  const Rows& r = rough_rows();
  const fs::path file = scratch() / "history.csv";
  for (auto _ : state) {
    vbi::CsvHistoryWriter w(file);
    w.begin(r.columns);
    for (const auto& row : r.rows) w.row(row);
    w.finish();
  }
  state.counters["rows"] = static_cast<double>(r.rows.size());
  state.counters["columns"] = static_cast<double>(r.columns.size());
  state.counters["bytes"] = static_cast<double>(fs::file_size(file));
}

void BM_HistoryHdf5(benchmark::State& state) {
  const Rows& r = rough_rows();
  const fs::path file = scratch() / "history.h5";
  const vbi::HistoryAttributes attributes{std::vector<std::string>(r.columns.size(), "m"), {{"status", "ok"}}};
  for (auto _ : state) {
    vbi::Hdf5HistoryWriter w(file);
    w.begin(r.columns);
    for (const auto& row : r.rows) w.row(row);
    w.finish(attributes);
  }
  state.counters["rows"] = static_cast<double>(r.rows.size());
  state.counters["columns"] = static_cast<double>(r.columns.size());
  state.counters["bytes"] = static_cast<double>(fs::file_size(file));
}

BENCHMARK(BM_HistoryCsv)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HistoryHdf5)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
