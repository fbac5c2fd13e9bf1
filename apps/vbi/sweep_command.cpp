// vbi sweep: a case over a grid of values (sweep.csv), a shard of that grid for one machine of
// a job array (--shard K/N: run records and DIR/shard.plan), and the merge of the shards' records
// into the sweep.csv that one machine would have written (vbi sweep merge, or --merge).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include <unistd.h>

#include <fmt/format.h>

#include "commands.hpp"
#include "interrupt.hpp"
#include "result_lock.hpp"
#include "run_support.hpp"
#include "sweep_plan.hpp"
#include "sweep_record.hpp"
#include "written_files.hpp"
#include "vbi/case/error_estimate_runs.hpp"
#include "vbi/case/load_case.hpp"
#include "vbi/case/sweep_grid.hpp"
#include "vbi/output/atomic_file.hpp"
#include "vbi/output/drive_by_output.hpp"
#include "vbi/simulate/drive_by_scan.hpp"
#include "vbi/output/sweep_stats.hpp"
#include "vbi/output/sweep_table.hpp"
#include "vbi/simulate/exact_moving_load.hpp"
#include "vbi/version.hpp"

namespace vbi::cli {
namespace {

namespace fs = std::filesystem;

std::optional<SweepGrid> parse_grid(const std::vector<std::string>& vary) {
  if (vary.empty()) {
    fmt::print(stderr, "error: give at least one --vary KEY=START:STOP:COUNT\n");
    return std::nullopt;
  }
  try {
    std::vector<SweepAxis> axes;
    for (const auto& v : vary) axes.push_back(parse_sweep_axis(v));
    return SweepGrid(std::move(axes));
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return std::nullopt;
  }
}

std::vector<std::string> point_overrides(const std::vector<std::string>& set, const SweepGrid& grid, std::size_t i) {
  std::vector<std::string> all = set;
  for (auto& o : grid.overrides(i)) all.push_back(std::move(o));
  return all;
}

std::vector<std::string> keys_of(const SweepGrid& grid) {
  std::vector<std::string> keys;
  for (const auto& a : grid.axes()) keys.push_back(a.key);
  return keys;
}

std::vector<std::vector<double>> labels_of(const SweepGrid& grid) {
  std::vector<std::vector<double>> labels(grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i) labels[i] = grid.numeric(i);
  return labels;
}

std::string table_of(const SweepGrid& grid, const std::vector<SweepOutcome>& outcomes) {
  return sweep_csv(keys_of(grid), labels_of(grid), outcomes);
}

// --stats: the axis the statistics go across, checked before any run (nullopt: bad key, said).
std::optional<std::size_t> stats_axis_of(const SweepOptions& sw, const SweepGrid& grid) {
  try {
    return stats_axis(keys_of(grid), sw.stats_over);
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return std::nullopt;
  }
}

// sweep.csv, and stats.csv with --stats (each written complete or not at all).
void write_tables(const fs::path& dir, const SweepOptions& sw, const SweepGrid& grid,
                  const std::vector<SweepOutcome>& outcomes, std::size_t stats_over) {
  write_file_atomically(dir / "sweep.csv", table_of(grid, outcomes));
  if (sw.stats) write_file_atomically(dir / "stats.csv", sweep_stats_csv(keys_of(grid), labels_of(grid), outcomes, stats_over));
  record_written(dir, {"sweep.csv", "stats.csv"});  // what --resume may replace
}

// The first grid point, loaded and built: a bad key fails before any work. True when it passed.
bool check_first_point(const CommonOptions& o, const SweepOptions& sw, const SweepGrid& grid, const std::string& text) {
  try {
    const CaseSpec spec = load_case_from_string(text, o.case_path, point_overrides(o.overrides, grid, 0));
    if (spec.mechanism) {
      fmt::print(stderr, "error: {}: a [mechanism] case has no beam to sweep over\n", o.case_path);
      return false;
    }
    const BeamModel beam = BeamModel::build(spec.beam);
    return !report_warnings(o, physics_warnings_before(spec, beam));
  } catch (const CaseError& e) {
    // Name the --vary option, not the override it became.
    const auto first = grid.overrides(0);
    for (std::size_t k = 0; k < first.size(); ++k) {
      if (e.where().file == "--set " + first[k]) {
        fmt::print(stderr, "error: --vary {}: {}{}\n", sw.vary[k], e.key_path(), e.message());
        return false;
      }
    }
    fmt::print(stderr, "error: {}\n", e.what());
  } catch (const BeamError& e) {
    fmt::print(stderr, "error: {}: {}\n", o.case_path, e.what());
  }
  return false;
}

// "vbi sweep CASE --vary ... --shard K/N -o DIR --resume": what reruns a shard's missing points.
std::string shard_command(const SweepPlan& plan, std::size_t k, const std::string& dir) {
  std::string cmd = "vbi sweep " + plan.case_path;
  for (const auto& v : plan.vary) cmd += " --vary '" + v + "'";
  for (const auto& s : plan.set) cmd += " --set '" + s + "'";
  return cmd + fmt::format(" --shard {}/{} -o {} --resume", k, plan.shards, dir);
}

// "3, 7, 11 … (40 points)".
std::string list_points(const std::vector<std::size_t>& points) {
  std::string s;
  for (std::size_t j = 0; j < points.size() && j < 12; ++j) s += fmt::format("{}{}", j == 0 ? "" : ", ", points[j]);
  if (points.size() > 12) s += fmt::format(" … ({} points)", points.size());
  return s;
}

}  // namespace

int sweep(const CommonOptions& o, const SweepOptions& sw) {
  if (!sw.merge.empty()) return merge_sweep(o, sw);
  const auto grid = parse_grid(sw.vary);
  if (!grid) return exit_bad_input;
  std::size_t stats_over = 0;
  if (sw.stats || !sw.stats_over.empty()) {
    const auto axis = stats_axis_of(sw, *grid);
    if (!axis) return exit_bad_input;
    stats_over = *axis;
  }
  std::optional<SweepShard> shard;
  if (!sw.shard.empty()) {
    try {
      shard = parse_sweep_shard(sw.shard);
    } catch (const std::invalid_argument& e) {
      fmt::print(stderr, "error: {}\n", e.what());
      return exit_bad_input;
    }
  }
  // The case is read once: every point is this text with its overrides (and its record's hash
  // says so), even if the file changes while the sweep runs.
  std::string text;
  try {
    text = read_case_text(o.case_path);
  } catch (const CaseError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return exit_bad_input;
  }
  if (!check_first_point(o, sw, *grid, text)) return exit_bad_input;
  const std::size_t total = grid->size();

  const fs::path dir = default_output_dir(o);
  const fs::path runs_dir = dir / "runs";
  int refused = 0;
  const auto dir_lock = claim_result_dir(dir, {}, o.force, refused);
  if (!dir_lock) return refused;
  const SweepPlan plan = shard ? make_sweep_plan(o.case_path, text, o.overrides, sw.vary, *shard) : SweepPlan{};
  if (sw.resume && shard) {
    // A shard resumes only its own sweep: the same grid, case and part.
    if (const auto previous = read_sweep_plan(dir / kSweepPlanFile); previous && !(*previous == plan)) {
      fmt::print(stderr, "error: {} holds shard {} of another sweep ({}); use another -o, or --force without --resume\n",
                 dir.string(), previous->shard_text(), plan.difference(*previous));
      return exit_bad_input;
    }
  }
  // --resume replaces the tables of the sweep it finishes, never a user's file of that name.
  if (sw.resume && refuse_foreign(dir, {"sweep.csv", "stats.csv"}, o.force)) return exit_bad_input;
  if (!sw.resume) {
    if (refuse_existing(dir, {"sweep.csv", "stats.csv", kSweepPlanFile}, o.force)) return exit_bad_input;
    if (!o.force && fs::exists(runs_dir) && !fs::is_empty(runs_dir)) {
      fmt::print(stderr, "error: {} holds the runs of an unfinished sweep; use --resume to finish it, --force to start over\n",
                 runs_dir.string());
      return exit_bad_input;
    }
  }
  try {
    if (!sw.resume) {
      remove_sweep_records(dir);  // only the records vbi wrote
      fs::remove(dir / kSweepPlanFile);
      fs::remove(dir / "sweep.csv");
      fs::remove(dir / "stats.csv");
    }
    make_dir(runs_dir);
    if (shard) write_sweep_plan(dir / kSweepPlanFile, plan);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return exit_output;
  }
  const PollingScope polling;  // the scheduler and every run poll the stop flag

  // The points this process runs: all of them, or the shard's.
  std::vector<std::size_t> mine;
  for (std::size_t i = 0; i < total; ++i) {
    if (!shard || shard->owns(i)) mine.push_back(i);
  }
  std::vector<SweepOutcome> outcomes(total);
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::atomic<std::size_t> reused{0};
  std::atomic<std::size_t> unsaved_records{0};
  std::mutex print_mutex;
  std::mutex written_mutex;
  std::vector<fs::path> written_records;  // flushed together at the end
  const bool progress = !o.quiet && ::isatty(STDERR_FILENO) != 0;
  const auto sweep_start = std::chrono::steady_clock::now();
  // The exact method's modal basis depends on the beam and probes only: a sweep over speeds or
  // forces builds it once (a new one when a point changes the beam). Built outside the lock.
  // The last few are kept: an error estimate's points alternate between 3 meshes.
  constexpr std::size_t kept = 4;
  std::mutex basis_mutex;
  std::vector<std::shared_ptr<const ExactModalBasis>> bases;
  auto basis_for = [&](const SimulationSpec& sim) {
    {
      const std::lock_guard lock(basis_mutex);
      for (const auto& b : bases) {
        if (b->fits(sim)) return b;
      }
    }
    auto fresh = std::make_shared<const ExactModalBasis>(sim);
    const std::lock_guard lock(basis_mutex);
    if (bases.size() == kept) bases.erase(bases.begin());
    bases.push_back(fresh);
    return fresh;
  };
  // Likewise the beam model, when a point leaves the beam's description unchanged.
  std::vector<std::shared_ptr<const BeamModel>> beam_models;
  auto beam_for = [&](const BeamDescription& d) {
    {
      const std::lock_guard lock(basis_mutex);
      for (const auto& b : beam_models) {
        if (b->description() == d) return b;
      }
    }
    auto fresh = std::make_shared<const BeamModel>(BeamModel::build(d));
    const std::lock_guard lock(basis_mutex);
    if (beam_models.size() == kept) beam_models.erase(beam_models.begin());
    beam_models.push_back(fresh);
    return fresh;
  };
  // One run of a point's case (or of its error estimate's refined cases), on the shared beam.
  auto run_one = [&](const CaseSpec& spec) -> RunSummary {
    const auto beam = beam_for(spec.beam);
    if (spec.load && spec.integrator.method == IntegrationMethod::Exact) {
      const SimulationSpec sim = make_simulation(spec, beam);
      return run_exact(sim, *basis_for(sim), nullptr, stop_flag());
    }
    return prepare_run(spec, beam).run(nullptr, stop_flag(), RunProgress{});
  };
  // Every point's run shares the beam beam_for gives it (not a copy).
  auto run_point = [&](const CaseSpec& spec) -> SweepOutcome {
    if (sw.scan) {
      if (spec.output.error_estimate) throw std::runtime_error("--scan: a scan point takes no error estimate");
      if (!spec.vehicles) throw std::runtime_error("--scan: the case has no [[vehicles]] to scan from");
      const auto beam = beam_for(spec.beam);
      DriveByOptions options;
      options.modes = spec.modes;
      const DriveByScan scan = run_drive_by_scan(make_vehicle_simulation(spec, beam), options, stop_flag());
      if (scan.run.status != RunStatus::Ok) return {to_string(scan.run.status), scan.run.message, {}};
      std::vector<SummaryScalar> scalars = summary_scalars(scan.run);
      for (SummaryScalar& x : drive_by_scalars(scan)) scalars.push_back(std::move(x));
      return {to_string(scan.run.status), scan.run.message, std::move(scalars)};
    }
    RunSummary s = run_one(spec);
    const bool ran = s.status == RunStatus::Ok;
    attach_error_estimate(spec, s, run_one);
    // A point whose estimate did not finish has no scalars (as a run that failed).
    if (ran && s.status != RunStatus::Ok) return {to_string(s.status), s.message, {}};
    return SweepOutcome{to_string(s.status), s.message, summary_scalars(s)};
  };
  auto worker = [&] {
    for (std::size_t j = next++; j < mine.size() && !stop_requested(); j = next++) {
      const std::size_t i = mine[j];
      const std::vector<std::string> overrides = point_overrides(o.overrides, *grid, i);
      // The point's inputs: its case text and overrides, and the bytes of the files it reads.
      std::optional<CaseSpec> spec;
      std::string load_error;
      try {
        spec = load_case_from_string(text, o.case_path, overrides);
      } catch (const std::exception& e) {
        load_error = e.what();
      }
      const std::string hash = spec ? spec->info.content_hash : case_content_hash(text, overrides);
      SweepOutcome out;
      const fs::path record_file = sweep_record_path(dir, i);
      // --resume: a finished run of this very case (same content hash) and vbi is not redone.
      // Numerical failures are finished too (they would fail again); interrupted runs have no
      // record, and points that did not load are redone (cheaply).
      const auto previous = sw.resume ? read_sweep_record(record_file) : std::nullopt;
      // A record of the other kind (a scan's scalars, or a run's) is not this point's result.
      const bool same_kind = previous && (previous->scalars.empty() ||
                                          std::any_of(previous->scalars.begin(), previous->scalars.end(),
                                                      [](const SummaryScalar& x) { return x.name.starts_with("scan."); }) == sw.scan);
      if (spec && previous && same_kind && previous->case_hash == hash && previous->vbi_version == version() &&
          (previous->status == "ok" || previous->status == "failed")) {
        out = {previous->status, previous->message, previous->scalars};
        ++reused;
      } else {
        try {
          if (!spec) throw std::runtime_error(load_error);
          out = run_point(*spec);
        } catch (const std::exception& e) {
          out = {"error", e.what(), {}};
        }
        if (out.status != to_string(RunStatus::Interrupted)) {
          try {
            write_sweep_record(record_file, {hash, version(), out.status, out.message, out.scalars,
                                             spec ? spec->info.inputs : std::vector<CaseInput>{}});
            const std::lock_guard lock(written_mutex);
            written_records.push_back(record_file);
          } catch (const std::exception& e) {
            // The run's result stands; only --resume and a merge lose it. Said now, and in the exit code.
            // The first said; the rest (a full disk fails them all alike) counted and said once at the end.
            if (++unsaved_records == 1) {
              const std::lock_guard lock(print_mutex);
              fmt::print(stderr, "error: the record of run {} was not saved ({}); --resume would redo it\n", i, e.what());
            }
          }
        }
      }
      outcomes[i] = std::move(out);
      const std::size_t finished = ++done;
      if (progress) {
        const std::lock_guard lock(print_mutex);
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - sweep_start).count();
        const double remaining = elapsed * static_cast<double>(mine.size() - finished) / static_cast<double>(finished);
        fmt::print(stderr, "\r\033[Ksweep{}: {}/{} runs, {:.1f} s elapsed{}", shard ? " shard " + shard->text() : "",
                   finished, mine.size(), elapsed, finished < mine.size() ? fmt::format(", ETA {:.1f} s", remaining) : "");
      }
    }
  };
  (void)run_workers(sw.jobs, mine.size(), worker);
  if (progress) fmt::print(stderr, "\n");

  int failures = 0;
  for (const std::size_t i : mine) failures += outcomes[i].status == "ok" ? 0 : 1;
  try {
    flush_files(written_records);  // the run records, written without a flush each
    // A shard writes no sweep.csv: its rows are a part, and the merge writes the whole.
    if (!shard) write_tables(dir, sw, *grid, outcomes, stats_over);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return exit_output;
  }
  if (!o.quiet) {
    const std::string resumed = sw.resume ? fmt::format(", {} reused from {}", reused.load(), runs_dir.string()) : "";
    if (shard) {
      fmt::print("shard {}: {} of {} runs, {} not ok{}; records in {}\nmerge the shards with: vbi sweep merge -o OUT "
                 "DIR_1 ... DIR_{}\n",
                 shard->text(), mine.size(), total, failures, resumed, runs_dir.string(), shard->n);
    } else {
      fmt::print("{} runs, {} not ok{}; wrote {}{}\n", total, failures, resumed, (dir / "sweep.csv").string(),
                 sw.stats ? " and stats.csv" : "");
    }
  }
  if (stop_requested()) return interrupted_exit_code();
  if (unsaved_records.load() > 1)
    fmt::print(stderr, "error: {} run records in all were not saved; --resume would redo them\n", unsaved_records.load());
  if (unsaved_records.load() > 0) return exit_output;
  return failures == 0 ? exit_ok : exit_numerical;
}

int merge_sweep(const CommonOptions& o, const SweepOptions& sw) {
  // The shards' plans: one sweep (grid, case, overrides, part count) and one vbi version.
  std::vector<SweepPlan> plans;
  for (const auto& d : sw.merge) {
    const auto plan = read_sweep_plan(fs::path(d) / kSweepPlanFile);
    if (!plan) {
      fmt::print(stderr, "error: {} is not a shard of a sweep: it has no readable {} (vbi sweep --shard K/N writes it)\n",
                 d, kSweepPlanFile);
      return exit_bad_input;
    }
    plans.push_back(*plan);
  }
  SweepPlan reference = plans.front();
  if (!o.case_path.empty()) {
    // "vbi sweep CASE --vary ... --merge DIRS": the command line says what the sweep is.
    try {
      reference = make_sweep_plan(o.case_path, read_case_text(o.case_path), o.overrides, sw.vary,
                                  SweepShard{1, plans.front().shards});
    } catch (const CaseError& e) {
      fmt::print(stderr, "error: {}\n", e.what());
      return exit_bad_input;
    }
  }
  for (std::size_t d = 0; d < plans.size(); ++d) {
    if (plans[d].vbi_version != version()) {
      fmt::print(stderr, "error: {} was run by vbi {}, this is vbi {}: its records are refused (rerun it: {})\n",
                 sw.merge[d], plans[d].vbi_version, version(), shard_command(reference, plans[d].shard, sw.merge[d]));
      return exit_bad_input;
    }
    if (!plans[d].same_sweep(reference)) {
      fmt::print(stderr, "error: {} is a shard of another sweep than {}: {}\n", sw.merge[d],
                 o.case_path.empty() ? sw.merge.front() : "the command line's", plans[d].difference(reference));
      return exit_bad_input;
    }
  }
  // The case as it is now: a record whose hash differs was made from another version of it.
  std::string text;
  try {
    text = read_case_text(reference.case_path);
  } catch (const CaseError& e) {
    fmt::print(stderr, "error: {} (the case the shards ran; give it: vbi sweep CASE --vary ... --merge DIRS)\n", e.what());
    return exit_bad_input;
  }
  // The case and the files it reads (axles, profile) as they are now.
  if (const std::string now = case_input_hash(text, reference.case_path, reference.set); now != reference.case_hash) {
    fmt::print(stderr, "error: {} has changed since the shards ran (the hash of its text, its --set overrides and the "
                       "files it reads was {}, it is {}); rerun the shards with --resume, which redoes only the changed "
                       "points\n",
               reference.case_path, reference.case_hash, now);
    return exit_bad_input;
  }
  const auto grid = parse_grid(reference.vary);
  if (!grid) return exit_bad_input;
  std::size_t stats_over = 0;
  if (sw.stats || !sw.stats_over.empty()) {
    const auto axis = stats_axis_of(sw, *grid);
    if (!axis) return exit_bad_input;
    stats_over = *axis;
  }
  const std::size_t total = grid->size();
  if (total != reference.points) {
    fmt::print(stderr, "error: the shards' plan says {} points, the grid has {}\n", reference.points, total);
    return exit_bad_input;
  }

  std::vector<SweepOutcome> outcomes(total);
  std::vector<std::vector<std::size_t>> missing(reference.shards + 1);  // by shard number
  std::vector<std::string> refused_records;
  for (std::size_t i = 0; i < total; ++i) {
    const std::size_t k = i % reference.shards + 1;
    const std::string hash = case_input_hash(text, reference.case_path, point_overrides(reference.set, *grid, i));
    bool found = false;
    for (std::size_t d = 0; d < plans.size() && !found; ++d) {
      if (plans[d].shard != k) continue;
      const fs::path file = sweep_record_path(sw.merge[d], i);
      const auto record = read_sweep_record(file);
      if (!record) continue;
      if (record->case_hash != hash || record->vbi_version != version()) {
        refused_records.push_back(fmt::format("{} ({})", file.string(),
                                              record->vbi_version != version()
                                                  ? "made by vbi " + record->vbi_version
                                                  : "made from another version of the case"));
        continue;
      }
      outcomes[i] = {record->status, record->message, record->scalars};
      found = true;
    }
    if (!found) missing[k].push_back(i);
  }
  for (const auto& r : refused_records) fmt::print(stderr, "error: refused {}\n", r);
  std::size_t missing_count = 0;
  for (std::size_t k = 1; k <= reference.shards; ++k) {
    if (missing[k].empty()) continue;
    missing_count += missing[k].size();
    std::string dir_k = fmt::format("DIR_{}", k);
    for (std::size_t d = 0; d < plans.size(); ++d) {
      if (plans[d].shard == k) dir_k = sw.merge[d];
    }
    fmt::print(stderr, "error: shard {}/{} lacks point{} {}; rerun them: {}\n", k, reference.shards,
               missing[k].size() == 1 ? "" : "s", list_points(missing[k]), shard_command(reference, k, dir_k));
  }
  if (missing_count > 0) {
    fmt::print(stderr, "error: {} of {} points are missing; no sweep.csv was written\n", missing_count, total);
    return exit_bad_input;
  }
  const fs::path out = default_output_dir(o);
  int refused = 0;
  const auto out_lock = claim_result_dir(out, {"sweep.csv", "stats.csv"}, o.force, refused);
  if (!out_lock) return refused;
  try {
    write_tables(out, sw, *grid, outcomes, stats_over);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return exit_output;
  }
  int failures = 0;
  for (const auto& r : outcomes) failures += r.status == "ok" ? 0 : 1;
  if (!o.quiet) {
    fmt::print("merged {} shard directories: {} runs, {} not ok; wrote {}\n", plans.size(), total, failures,
               (out / "sweep.csv").string());
  }
  return failures == 0 ? exit_ok : exit_numerical;
}

}  // namespace vbi::cli
