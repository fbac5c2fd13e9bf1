// vbi — vehicle–bridge interaction dynamics. The command line reads like the data flow:
// case file → validated spec → model → solution → result files.

#include <cstdio>
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <exception>
#include <new>

#include "commands.hpp"
#include "interrupt.hpp"
#include "vbi/version.hpp"

namespace {

void add_common(CLI::App& sub, vbi::cli::CommonOptions& o, bool writes, bool case_required = true) {
  auto* case_file = sub.add_option("case", o.case_path, "Case file (TOML)")->check(CLI::ExistingFile);
  if (case_required) case_file->required();
  sub.add_option("--set", o.overrides, "Override a case key: --set beam.elements_per_span=8 (repeatable)")
      ->take_all()
      ->allow_extra_args(false);
  if (writes) sub.add_option("-o,--output", o.output_dir, "Result directory (default: results/<case name>)");
  sub.add_flag("-q,--quiet", o.quiet, "Print nothing but errors and warnings");
  sub.add_flag("--strict", o.strict, "Physics warnings (meaningless values, results beyond the model) are errors");
  if (writes) sub.add_flag("--force", o.force, "Overwrite existing results in the output directory");
}

// The one top-level guard: whatever escapes a command becomes one line naming the command and
// the case, with a documented exit code, never std::terminate (rc 134).
template <class Command>
int guarded(const char* name, const std::string& subject, Command&& command) {
  try {
    return command();
  } catch (const std::bad_alloc&) {
    fmt::print(stderr,
               "error: vbi {} {}: out of memory (the model, grid or output asked for more than this machine has; "
               "vbi check shows the model's size)\n",
               name, subject);
    return vbi::cli::exit_bad_input;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: vbi {} {}: {}\n", name, subject, e.what());
    return vbi::cli::exit_bad_input;
  }
}

}  // namespace

int main(int argc, char** argv) {
  vbi::cli::install_stop_handlers();
  CLI::App app{"vbi: vehicle-bridge interaction dynamics (planar multibody vehicles on flexible multi-span beams)"};
  app.set_version_flag("--version", std::string("vbi ") + vbi::version());
  app.require_subcommand(1);
  app.footer("Examples:\n"
             "  vbi init   moving-load -o my_case.toml\n"
             "  vbi check  cases/bridge_3span.toml\n"
             "  vbi modes  cases/moving_load_ss.toml --set beam.elements_per_span=16\n"
             "  vbi static cases/moving_load_ss.toml -o results/static_ss\n"
             "  vbi run    cases/moving_load_ss.toml --plot\n");

  vbi::cli::CommonOptions options;
  auto* check = app.add_subcommand("check", "Validate a case file and summarise the model");
  add_common(*check, options, false);
  check->footer("Example: vbi check cases/bridge_3span.toml");
  auto* profile = app.add_subcommand("profile", "The case's road profile: DIR/profile.csv and its spectrum DIR/psd.csv");
  add_common(*profile, options, true);
  profile->footer("Example: vbi profile cases/bridge_3span_rough.toml -o results/rough_profile --plot");
  auto* modes = app.add_subcommand("modes", "Natural frequencies (Hz) and mode shapes (CSV) of the beam");
  add_common(*modes, options, true);
  modes->footer("Example: vbi modes cases/moving_load_ss.toml --set beam.elements_per_span=16");
  auto* statics = app.add_subcommand("static", "Static response to the case's [static] loads");
  add_common(*statics, options, true);
  statics->footer("Example: vbi static cases/bridge_3span.toml -o results/bridge_static");

  auto* run = app.add_subcommand("run", "Transient run: history.csv and summary.json");
  add_common(*run, options, true);
  run->add_flag("-v,--verbose", options.verbose, "Print the integrator's statistics in full");
  run->add_flag("--vtk", options.vtk,
                "Also write a ParaView animation: DIR/animation.pvd indexing DIR/vtk/*.vtu (deformed beam, vehicle bodies)");
  bool error_estimate = false;
  const char* error_estimate_help =
      "Run the case again on 2N (and 4N) elements a span and at rtol / 10: every probe's extremes and impact factor "
      "get an error bar in summary.json (the same as --set output.error_estimate=true)";
  run->add_flag("--error-estimate", error_estimate, error_estimate_help);
  run->footer("Example: vbi run cases/moving_load_ss.toml --set load.speed=\"100 km/h\" -o results/fast");
  vbi::cli::SweepOptions sweep_options;
  auto* sweep = app.add_subcommand("sweep", "Run a case over a grid of values; writes sweep.csv");
  add_common(*sweep, options, true, false);  // not with "vbi sweep merge"
  sweep->add_option("--vary", sweep_options.vary, "KEY=START:STOP:COUNT or KEY=v1,v2,... (repeat for a grid)")
      ->take_all()
      ->allow_extra_args(false);
  sweep->add_option("-j,--jobs", sweep_options.jobs, "Parallel runs")->check(CLI::Range(1, 1024));
  sweep->add_flag("--resume", sweep_options.resume,
                  "Finish an interrupted or failed sweep in the same directory: runs recorded in DIR/runs are not redone");
  sweep->add_option("--shard", sweep_options.shard,
                    "K/N: run part K of N of the grid (points i with i mod N = K - 1), for one machine of a job "
                    "array; writes DIR/runs and DIR/shard.plan, merged by vbi sweep merge");
  sweep->add_option("--merge", sweep_options.merge,
                    "Merge these shard directories (--merge A B C, after the case) into DIR/sweep.csv instead of running")
      ->allow_extra_args(true)
      ->check(CLI::ExistingDirectory);
  sweep->add_flag("--error-estimate", error_estimate, error_estimate_help);
  sweep->add_flag("--scan", sweep_options.scan,
                  "Each point is a drive-by scan (vbi scan): sweep.csv adds each signal's strongest line "
                  "(scan.<signal>.peak_Hz, its error against the bridge's f1, .peak_error) for identification statistics");
  sweep->footer("Examples:\n"
                "  vbi sweep cases/moving_load_ss.toml --vary load.speed=5:100:20 -j 2 -o results/speeds\n"
                "  vbi sweep cases/moving_load_ss.toml --vary load.speed=5:100:20 --shard 2/4 -o results/part2\n"
                "  vbi sweep merge -o results/speeds results/part1 results/part2 results/part3 results/part4");
  vbi::cli::CommonOptions merge_options;
  vbi::cli::SweepOptions merge_sweep_options;
  auto* merge = sweep->add_subcommand("merge", "Merge the run records of a sweep's shards into OUT/sweep.csv");
  merge->add_option("-o,--output", merge_options.output_dir, "Result directory of the whole sweep")->required();
  merge->add_option("shards", merge_sweep_options.merge, "Shard directories (written by vbi sweep --shard K/N)")
      ->required()
      ->check(CLI::ExistingDirectory);
  merge->add_flag("-q,--quiet", merge_options.quiet, "Print nothing but errors");
  merge->add_flag("--force", merge_options.force, "Overwrite an existing OUT/sweep.csv");
  merge->footer("Example: vbi sweep merge -o results/speeds results/part1 results/part2");
  for (auto* sub : {sweep, merge}) {
    auto& so = sub == sweep ? sweep_options : merge_sweep_options;
    sub->add_flag("--stats", so.stats,
                  "Also write DIR/stats.csv: count, mean, std, min, 5/50/95 % points and max of every scalar "
                  "across one varied key, grouped by the others");
    sub->add_option("--stats-over", so.stats_over,
                    "The varied key --stats goes across (default: profile.seed if varied, else the only key)");
  }
  int rail_jobs = 1;
  auto* rail = app.add_subcommand("rail", "EN 1991-2 dynamic check of a railway bridge ([rail]): envelope, summary, report");
  add_common(*rail, options, true);
  rail->add_option("-j,--jobs", rail_jobs, "Parallel runs")->check(CLI::Range(1, 1024));
  bool rail_resume = false;
  rail->add_flag("--resume", rail_resume, "Finish an interrupted check in the same directory: runs recorded in DIR/runs are not redone");
  rail->add_flag("--error-estimate", error_estimate,
                 "Run the check again on 2N and 4N elements a span: each train's peaks and the governing one get an error "
                 "bar in summary.json and report.md (the same as --set output.error_estimate=true)");
  rail->footer("Example: vbi rail cases/rail_ss_20m.toml -o results/rail_ss_20m --plot");
  vbi::cli::ScanOptions scan_options;
  auto* scan = app.add_subcommand("scan", "Drive-by scan of a vehicle case: the vehicles' on-deck spectra and peaks");
  add_common(*scan, options, true);
  scan->add_option("--peaks", scan_options.peaks, "Strongest peaks listed per signal")->check(CLI::Range(1, 100));
  scan->add_option("--pad", scan_options.pad, "Zero padding: records padded to >= PAD x the longest")->check(CLI::Range(1, 64));
  scan->add_option("--f-min", scan_options.f_min_Hz, "Peaks searched from this frequency (Hz)")->check(CLI::NonNegativeNumber);
  scan->add_option("--f-max", scan_options.f_max_Hz, "Peaks searched up to this frequency (Hz; default: Nyquist)")
      ->check(CLI::NonNegativeNumber);
  scan->footer("Example: vbi scan cases/driveby_yang_2004.toml --set vehicles.speed=\"2.5 m/s\" -o results/driveby --plot");
  auto* trains = app.add_subcommand("trains", "List the built-in trains (EN 1991-2 HSLM-A1 ... A10)");
  bool plot_after = false;
  std::vector<CLI::Option*> plot_flags;
  for (auto* sub : {run, sweep, rail, profile, scan}) {
    plot_flags.push_back(sub->add_flag("--plot", plot_after, "Then draw the results' figures (as vbi plot does)"));
  }
  // vbi rail draws its report's figures when matplotlib is there; --no-plot writes the report
  // without them (saying how to make them), as when it is not.
  bool rail_no_plot = false;
  rail->add_flag("--no-plot", rail_no_plot, "Draw no figures (by default they are drawn when matplotlib is there)")
      ->excludes(plot_flags[2]);

  vbi::cli::InitOptions init_options;
  auto* init = app.add_subcommand("init", "Write a commented starting case (moving-load, moving-mass, vehicle)");
  init->add_option("template", init_options.kind, "Template name; none: list the templates");
  init->add_option("-o,--output", init_options.output, "File to write (default: <template>.toml here)");
  init->add_flag("--force", init_options.force, "Overwrite an existing file");
  init->add_flag("-q,--quiet", init_options.quiet, "Print nothing but errors");
  init->footer("Example: vbi init vehicle -o cases/my_bridge.toml && vbi run cases/my_bridge.toml");

  vbi::cli::PlotOptions plot_options;
  auto* plot = app.add_subcommand("plot", "PNG and SVG figures of a run or sweep result directory (matplotlib)");
  plot->add_option("result_dir", plot_options.result_dir, "Directory written by vbi run or vbi sweep")
      ->required()
      ->check(CLI::ExistingDirectory);
  plot->add_option("-o,--output", plot_options.output_dir, "Where to write the figures (default: the result directory)");
  plot->add_flag("-q,--quiet", plot_options.quiet, "Print nothing but errors");
  plot->add_flag("--force", plot_options.force, "Replace figures that vbi did not write, or that were changed since");
  plot->footer("Example: vbi plot results/moving_load_ss -o results/moving_load_ss/figures");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  // As the key: a sweep's records then know that they carry the estimate (--resume).
  if (error_estimate) options.overrides.emplace_back("output.error_estimate=true");
  const std::string& subject = options.case_path;
  if (check->parsed()) return guarded("check", subject, [&] { return vbi::cli::check(options); });
  if (modes->parsed()) return guarded("modes", subject, [&] { return vbi::cli::modes(options); });
  if (statics->parsed()) return guarded("static", subject, [&] { return vbi::cli::statics(options); });
  if (plot->parsed()) return guarded("plot", plot_options.result_dir, [&] { return vbi::cli::plot(plot_options); });
  if (init->parsed()) return guarded("init", init_options.kind, [&] { return vbi::cli::init(init_options); });
  auto then_plot = [&](int code) {
    if (code != 0 || !plot_after) return code;
    std::fflush(stdout);  // the command's lines before the plot script's (a pipe buffers them)
    return vbi::cli::plot({vbi::cli::default_output_dir(options), "", options.quiet, options.force});
  };
  if (run->parsed()) return guarded("run", subject, [&] { return then_plot(vbi::cli::run(options)); });
  if (profile->parsed()) return guarded("profile", subject, [&] { return then_plot(vbi::cli::profile(options)); });
  if (rail->parsed()) return guarded("rail", subject, [&] { return then_plot(vbi::cli::rail(options, rail_jobs, rail_resume,
                                                 plot_after     ? vbi::cli::RailPlot::Always
                                                 : rail_no_plot ? vbi::cli::RailPlot::Never
                                                                : vbi::cli::RailPlot::IfMatplotlib)); });
  if (scan->parsed()) return guarded("scan", subject, [&] { return then_plot(vbi::cli::scan(options, scan_options)); });
  if (trains->parsed()) return guarded("trains", "", [&] { return vbi::cli::trains(false); });
  if (merge->parsed()) {
    return guarded("sweep merge", merge_options.output_dir,
                   [&] { return vbi::cli::merge_sweep(merge_options, merge_sweep_options); });
  }
  if (sweep->parsed()) {
    if (options.case_path.empty()) {
      fmt::print(stderr, "error: vbi sweep: the case file is required (or: vbi sweep merge -o OUT SHARD_DIRS...)\n");
      return vbi::cli::exit_usage;
    }
    if (!sweep_options.merge.empty() && !sweep_options.shard.empty()) {
      fmt::print(stderr, "error: vbi sweep: --merge and --shard exclude each other\n");
      return vbi::cli::exit_usage;
    }
    return guarded("sweep", subject, [&] { return then_plot(vbi::cli::sweep(options, sweep_options)); });
  }
  return 2;
}
