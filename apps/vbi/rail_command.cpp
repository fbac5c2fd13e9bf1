// vbi rail: the EN 1991-2 §6.4.6 dynamic check of a railway bridge, and vbi trains. The
// check itself (set-up, runs, results, the files' texts) is the library's
// (vbi/case/rail_check.hpp, shared with vbi.rail); this file adds the result directory, the
// run records that --resume reuses, progress, and the figures.

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <mutex>

#include <fmt/format.h>

#include "commands.hpp"
#include "interrupt.hpp"
#include "result_lock.hpp"
#include "run_support.hpp"
#include "sweep_record.hpp"
#include "written_files.hpp"
#include "vbi/case/case_error.hpp"
#include "vbi/case/load_case.hpp"
#include "vbi/case/rail_error_estimate.hpp"
#include "vbi/case/physics_check.hpp"
#include "vbi/case/rail_check.hpp"
#include "vbi/output/atomic_file.hpp"
#include "vbi/rail/dynamic_factors.hpp"
#include "vbi/rail/hslm.hpp"
#include "vbi/version.hpp"

namespace vbi::cli {

namespace fs = std::filesystem;

int trains(bool quiet) {
  (void)quiet;
  fmt::print("{:<9} {:>3} {:>6} {:>5} {:>7} {:>5} {:>9} {:>10}\n", "train", "N", "D_m", "d_m", "P_kN", "axles", "length_m",
             "total_kN");
  for (const HslmA& row : hslm_a_table()) {
    const Train t = hslm_a_train(row.number);
    fmt::print("{:<9} {:>3} {:>6.1f} {:>5.1f} {:>7.0f} {:>5} {:>9.2f} {:>10.0f}\n", t.name, row.intermediate_coaches,
               row.coach_length_m, row.bogie_axle_spacing_m, row.axle_force_N / 1e3, t.axles.size(), t.length_m(),
               t.total_force_N() / 1e3);
  }
  fmt::print("{:<9} {:>3} {:>6} {:>5} {:>7.0f}   N forces at spacing d: give hslm_b = {{ N = 10..20, d = \"2.5 m\"..\"3.5 m\" }}\n",
             "HSLM-B", "N", "-", "d", hslm_b_axle_force_N / 1e3);
  fmt::print("EN 1991-2 Table 6.3 and Figure 6.12 (HSLM-A); Figure 6.13 gives HSLM-B's N and d against the span (vbi does "
             "not hold its values).\nUse: [load] kind = \"train\", train = \"HSLM-A1\"; or axles = \"file.csv\" (x_m,force_N) "
             "for a real train.\n");
  return exit_ok;
}

int rail(const CommonOptions& o, int jobs, bool resume, RailPlot figure_mode) {
  const bool plot_after = figure_mode == RailPlot::Always;
  std::optional<RailSetup> setup;
  std::optional<CaseSpec> as_loaded;  // the error estimate refines the case, not its set-up
  std::string text;
  try {
    text = read_case_text(o.case_path);
    CaseSpec spec = load_case_from_string(text, o.case_path, o.overrides);
    if (!spec.rail) {
      fmt::print(stderr, "error: {}: no [rail] table: vbi rail runs the EN 1991-2 check it describes (see docs/rail.md)\n",
                 o.case_path);
      return exit_bad_input;
    }
    // The sanity pass of vbi run (and its --strict) on the bridge the check runs.
    if (report_warnings(o, physics_warnings_before(spec, BeamModel::build(spec.beam)))) return exit_bad_input;
    if (spec.output.error_estimate) as_loaded = spec;
    setup = setup_rail(std::move(spec), stop_flag());
  } catch (const CaseError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return exit_bad_input;
  } catch (const BeamError& e) {
    fmt::print(stderr, "error: {}: {}\n", o.case_path, e.what());
    return exit_bad_input;
  }
  const RailSetup& s = *setup;
  const fs::path dir = default_output_dir(o);
  int refused = 0;
  const auto lock = claim_result_dir(dir, {}, o.force, refused);
  if (!lock) return refused;
  const fs::path runs_dir = dir / "runs";
  // The files the check writes (interaction.csv with interaction trains only).
  std::vector<std::string> outputs{"envelope.csv", "summary.json", "report.md"};
  if (!s.interaction.empty()) outputs.emplace_back("interaction.csv");
  // --resume replaces the report of the check it finishes, never a user's file of that name.
  if (resume && refuse_foreign(dir, outputs, o.force)) return exit_bad_input;
  if (!resume) {
    // No summary.json (written last) but run records: a check that stopped part-way.
    if (!o.force && !fs::exists(dir / "summary.json") && fs::exists(runs_dir) && !fs::is_empty(runs_dir)) {
      fmt::print(stderr, "error: {} holds the runs of an unfinished check; use --resume to finish it, --force to start over\n",
                 runs_dir.string());
      return exit_bad_input;
    }
    if (refuse_existing(dir, outputs, o.force)) return exit_bad_input;
  }
  try {
    if (!resume) {
      remove_sweep_records(dir);  // only the records vbi wrote
      for (const std::string& f : outputs) fs::remove(dir / f);
    }
    make_dir(runs_dir);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return exit_output;
  }
  const auto& trains = s.spec.rail->trains;
  const std::size_t hslm_total = s.speeds_m_per_s.size() * trains.size();
  const std::size_t total = rail_point_count(s);
  const auto start = std::chrono::steady_clock::now();
  const PollingScope polling;
  std::mutex print_mutex;
  const bool progress = !o.quiet && ::isatty(STDERR_FILENO) != 0;
  std::atomic<std::size_t> reused{0}, unsaved{0};
  std::mutex written_mutex;
  std::vector<fs::path> written_records;  // flushed together at the end
  // A record holds the acceleration, the deflection, each deck probe's deflection and static
  // deflection, and the moment at each moment probe.
  const std::size_t deck = s.spec.rail->deck_x_m.size();
  const auto moment_probes = static_cast<std::size_t>(std::count_if(
      s.spec.probes.begin(), s.spec.probes.end(), [](const Probe& p) { return p.quantity == ProbeQuantity::Moment; }));
  const auto point_hash = [&](std::size_t k) {
    // Each run's record: the case text and overrides, the train's axles and the speed name it.
    const std::size_t n = s.speeds_m_per_s.size();
    return rail_point_hash(s.spec.info, trains[k / n], s.speeds_m_per_s[k % n]);
  };
  RailRunHooks hooks;
  if (resume) {
    hooks.reuse = [&](std::size_t k) -> std::optional<RailPoint> {
      const auto previous = read_sweep_record(sweep_record_path(dir, k));
      if (!previous || previous->case_hash != point_hash(k) || previous->vbi_version != version() ||
          (previous->status != "ok" && previous->status != "failed") ||
          previous->scalars.size() != 2 + 2 * deck + moment_probes) {
        return std::nullopt;
      }
      const auto& v = previous->scalars;
      RailPoint p{previous->status, previous->message, v[0].value, v[1].value, {}, {}, {}};
      for (std::size_t i = 0; i < deck; ++i) {
        p.defl_at.push_back(v[2 + 2 * i].value);
        p.static_at.push_back(v[3 + 2 * i].value);
      }
      for (std::size_t i = 2 + 2 * deck; i < v.size(); ++i) p.moment.push_back(v[i].value);
      ++reused;
      return p;
    };
  }
  // A real train's record: its vehicle run's peaks and the moving forces' (RailInteractionPoint),
  // at index trains x speeds + m.
  const auto interaction_hash = [&](std::size_t m) {
    const std::size_t n = s.speeds_m_per_s.size();
    return rail_interaction_hash(s.spec.info, s.interaction[m / n], s.speeds_m_per_s[m % n]);
  };
  constexpr std::size_t interaction_scalars = 8;
  if (resume) {
    hooks.interaction_reuse = [&](std::size_t m) -> std::optional<RailInteractionPoint> {
      const auto previous = read_sweep_record(sweep_record_path(dir, hslm_total + m));
      if (!previous || previous->case_hash != interaction_hash(m) || previous->vbi_version != version() ||
          (previous->status != "ok" && previous->status != "failed") || previous->scalars.size() != interaction_scalars) {
        return std::nullopt;
      }
      const auto& v = previous->scalars;
      RailInteractionPoint p;
      p.status = previous->status;
      p.message = previous->message;
      p.acc = v[0].value, p.defl = v[1].value, p.body_acc = v[2].value;
      p.body_car = std::isfinite(v[3].value) ? static_cast<int>(v[3].value) : 0;
      p.forces_acc = v[4].value, p.forces_defl = v[5].value, p.dzeta_acc = v[6].value, p.dzeta_defl = v[7].value;
      ++reused;
      return p;
    };
  }
  hooks.interaction_finished = [&](std::size_t m, const RailInteractionPoint& p) {
    if (p.status == to_string(RunStatus::Interrupted)) return;
    const fs::path record_file = sweep_record_path(dir, hslm_total + m);
    try {
      const std::vector<SummaryScalar> values{{"acc_m_per_s2", p.acc},
                                              {"defl_m", p.defl},
                                              {"body_acc_m_per_s2", p.body_acc},
                                              {"body_acc_car", p.body_car > 0 ? static_cast<double>(p.body_car) : std::nan("")},
                                              {"forces_acc_m_per_s2", p.forces_acc},
                                              {"forces_defl_m", p.forces_defl},
                                              {"forces_dzeta_acc_m_per_s2", p.dzeta_acc},
                                              {"forces_dzeta_defl_m", p.dzeta_defl}};
      write_sweep_record(record_file, {interaction_hash(m), version(), p.status, p.message, values, s.spec.info.inputs});
      const std::lock_guard guard(written_mutex);
      written_records.push_back(record_file);
    } catch (const std::exception& e) {
      if (++unsaved == 1) {
        const std::lock_guard guard(print_mutex);
        fmt::print(stderr, "error: the record of run {} was not saved ({}); --resume would redo it\n", hslm_total + m, e.what());
      }
    }
  };
  hooks.finished = [&](std::size_t k, const RailPoint& p) {
    if (p.status == to_string(RunStatus::Interrupted)) return;
    const fs::path record_file = sweep_record_path(dir, k);
    try {
      std::vector<SummaryScalar> values{{"acc_m_per_s2", p.acc}, {"defl_m", p.defl}};
      for (std::size_t i = 0; i < deck; ++i) {
        const double w = i < p.defl_at.size() ? p.defl_at[i] : NAN, w0 = i < p.static_at.size() ? p.static_at[i] : NAN;
        values.push_back({fmt::format("defl_{}_m", i), w});
        values.push_back({fmt::format("static_defl_{}_m", i), w0});
      }
      for (std::size_t i = 0; i < p.moment.size(); ++i) values.push_back({fmt::format("moment_{}_Nm", i), p.moment[i]});
      write_sweep_record(record_file, {point_hash(k), version(), p.status, p.message, values, s.spec.info.inputs});
      const std::lock_guard guard(written_mutex);
      written_records.push_back(record_file);
    } catch (const std::exception& e) {
      // The first said; the rest (a full disk fails them all alike) counted and said once at the end.
      if (++unsaved == 1) {
        const std::lock_guard guard(print_mutex);
        fmt::print(stderr, "error: the record of run {} was not saved ({}); --resume would redo it\n", k, e.what());
      }
    }
  };
  if (progress) {
    hooks.progress = [&](std::size_t finished, std::size_t all, std::size_t k) {
      // Every real train's run (seconds each), every 20th moving-force run (milliseconds).
      if (finished % 20 != 0 && finished != all && k < hslm_total) return;
      const std::lock_guard guard(print_mutex);
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      fmt::print(stderr, "\r\033[Krail: {}/{} runs ({}{}), {:.1f} s", finished, all, rail_point_train(s, k),
                 k < hslm_total ? "" : ", vehicles", elapsed);
    };
  }
  const RailCheckRuns check = run_rail_check(s, jobs, stop_flag(), hooks);
  if (progress) fmt::print(stderr, "\n");
  // The error bar: the check again on refined meshes, once the check itself is complete.
  std::optional<RailErrorEstimateOutcome> estimate;
  bool check_ok = !check.interrupted;
  for (const auto& x : check.trains) check_ok = check_ok && x.failed == 0;
  if (as_loaded && check_ok) {
    estimate = estimate_rail_errors(*as_loaded, check.trains, jobs, stop_flag(), [&](const std::string& label) {
      if (!o.quiet) fmt::print(stderr, "error estimate: the check on {}\n", label);
    });
  }
  const RailErrorEstimate* bars = estimate && estimate->estimate ? &*estimate->estimate : nullptr;
  const bool interrupted = check.interrupted || (estimate && estimate->interrupted);
  const auto& points = check.points;
  const auto& results = check.trains;
  const std::size_t n_speeds = s.speeds_m_per_s.size();
  // The check's own time (the estimate's is its wall_time_s).
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() -
                      (bars != nullptr ? bars->wall_time_s : 0.0);
  // The report links the figures when they will be drawn: --plot, or matplotlib at hand
  // (drawn below); otherwise it says how to make them.
  const bool figures =
      !interrupted && (plot_after || (figure_mode == RailPlot::IfMatplotlib && plot_available()));
  try {
    flush_files(written_records);
    write_file_atomically(dir / "envelope.csv", rail_envelope_csv(s, points));
    if (!s.interaction.empty()) write_file_atomically(dir / "interaction.csv", rail_interaction_csv(s, check.interaction_points));
    write_file_atomically(dir / "report.md", rail_report_md(s, results,
                                                            figures ? vbi::RailFigures::Linked : vbi::RailFigures::HowToMake,
                                                            check.interaction, bars));
    // summary.json last: its presence says the check finished writing.
    write_file_atomically(dir / "summary.json", rail_summary_json(s, results, wall, interrupted, check.interaction, bars));
    record_written(dir, outputs);  // what --resume may replace
    flush_files({dir / kWrittenFilesName});
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return exit_output;
  }
  int not_ok = 0;
  for (const auto& x : results) not_ok += x.failed;
  for (const auto& x : check.interaction) not_ok += x.failed;
  if (!o.quiet) {
    double worst = 0.0;
    std::string who;
    for (std::size_t t = 0; t < results.size(); ++t) {
      if (results[t].max_acc > worst) worst = results[t].max_acc, who = trains[t].name;
    }
    const double limit = en1990_deck_acceleration_limit_m_per_s2(s.spec.rail->ballasted);
    if (resume) fmt::print("{} of {} runs reused from {}\n", reused.load(), total, runs_dir.string());
    fmt::print("{} trains x {} speeds = {} runs in {:.2f} s; peak deck acceleration {:.3f}{} m/s^2 ({}) vs {:.1f}: {}; "
               "wrote {}\n",
               trains.size(), n_speeds, total, wall, worst,
               bars ? fmt::format(" ± {:.2g}", bars->max_acc.error) : std::string(), who, limit,
               not_ok || interrupted ? "incomplete" : worst <= limit ? "pass" : "FAIL", dir.string());
    if (bars) {
      fmt::print("  error estimate: {} elements a span, order {:.3g}{}; {} more runs, {:.2f} s; the verdict {} within it\n",
                 fmt::join(bars->elements_per_span, ", "), bars->order.order, bars->order.order_observed ? " (observed)" : "",
                 bars->refined_runs, bars->wall_time_s, std::abs(limit - worst) > bars->max_acc.error ? "holds" : "does not hold");
    }
    for (std::size_t i = 0; i < s.interaction.size(); ++i) {
      const RailInteractionResult& x = check.interaction[i];
      fmt::print("{} as vehicles x {} speeds: peak deck acceleration {:.3f} m/s^2 (moving forces {:.3f}{}), car body "
                 "{:.3f} m/s^2{}\n",
                 s.interaction[i].name, n_speeds, x.acc.value, x.forces_acc.value,
                 s.beam_with_dzeta ? fmt::format(", with delta zeta {:.3f}", x.dzeta_acc.value) : std::string(),
                 x.body_acc.value, x.failed ? fmt::format("; {} runs not ok", x.failed) : std::string());
    }
    for (const auto& row : points) {
      for (const auto& p : row) {
        if (p.status != "ok" && p.status != "not_run") {
          fmt::print(stderr, "warning: a run failed: {}\n", p.message);
          break;
        }
      }
    }
    for (const auto& row : check.interaction_points) {
      for (const auto& p : row) {
        if (p.status != "ok" && p.status != "not_run") {
          fmt::print(stderr, "warning: a vehicle run failed: {}\n", p.message);
          break;
        }
      }
    }
  }
  if (interrupted) return interrupted_exit_code();
  if (estimate && !estimate->estimate) {
    fmt::print(stderr, "error: {}\n", estimate->message);
    return exit_numerical;
  }
  // output.error_tolerance (relative) on the governing peak's estimate, as vbi run's warnings.
  if (bars && as_loaded->output.error_tolerance) {
    double worst = 0.0;
    for (const auto& x : results) worst = std::max(worst, x.max_acc);
    const double tol = *as_loaded->output.error_tolerance;
    if (exceeds_tolerance(bars->max_acc.error, worst, tol)) {
      const PhysicsWarning w{"output.error_tolerance",
                             fmt::format("the peak deck acceleration {:.6g} m/s^2 has an estimated error of {:.3g} m/s^2, "
                                         "{:.3g} %: above the tolerance of {:g} % (refine beam.elements_per_span)",
                                         worst, bars->max_acc.error, 100.0 * bars->max_acc.error / worst, 100.0 * tol)};
      if (report_warnings(o, {w})) return exit_bad_input;
    }
  }
  if (figures && !plot_after) {
    std::fflush(stdout);  // the check's lines before the plot script's
    if (plot({dir.string(), "", true, o.force}) != 0) {
      // Not drawn after all: the report says how, instead of linking missing files.
      fmt::print(stderr, "warning: the figures of {} were not drawn; report.md says how to make them\n", dir.string());
      try {
        write_file_atomically(dir / "report.md", rail_report_md(s, results, vbi::RailFigures::HowToMake, check.interaction));
        record_written(dir, {"report.md"});
      } catch (const std::exception& e) {
        fmt::print(stderr, "error: {}\n", e.what());
        return exit_output;
      }
    }
  }
  if (unsaved.load() > 1) fmt::print(stderr, "error: {} run records in all were not saved; --resume would redo them\n", unsaved.load());
  if (unsaved.load() > 0) return exit_output;
  return not_ok == 0 ? exit_ok : exit_numerical;
}

}  // namespace vbi::cli
