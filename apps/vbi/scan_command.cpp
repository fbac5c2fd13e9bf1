// vbi scan: drive-by bridge scanning of a vehicle case (vbi/simulate/drive_by_scan.hpp): the
// vehicles' on-deck responses, their spectra and peaks. DIR/spectrum.csv, DIR/welch.csv,
// DIR/signals.csv, DIR/summary.json (vbi/output/drive_by_output.hpp).
#include <filesystem>
#include <memory>

#include <fmt/format.h>

#include "commands.hpp"
#include "interrupt.hpp"
#include "progress.hpp"
#include "result_lock.hpp"
#include "run_support.hpp"
#include "vbi/case/load_case.hpp"
#include "vbi/interrupted.hpp"
#include "vbi/output/atomic_file.hpp"
#include "vbi/output/drive_by_output.hpp"

namespace vbi::cli {

namespace fs = std::filesystem;

int scan(const CommonOptions& o, const ScanOptions& so) {
  const auto loaded = load_case_and_beam(o);
  if (!loaded) return exit_bad_input;
  const CaseSpec& spec = loaded->spec;
  if (spec.output.error_estimate) {
    fmt::print(stderr, "error: {}: output.error_estimate: a scan takes no error estimate (vbi run does)\n", o.case_path);
    return exit_bad_input;
  }
  if (!spec.vehicles) {
    fmt::print(stderr, "error: {}: vbi scan needs [[vehicles]] (a moving load has no vehicle to measure on)\n",
               o.case_path);
    return exit_bad_input;
  }
  VehicleSimulationSpec sim;
  try {
    sim = make_vehicle_simulation(spec, loaded->beam);
  } catch (const CaseError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return exit_bad_input;
  }
  const std::vector<PhysicsWarning> before = physics_warnings_before(spec, *loaded->beam);
  if (report_warnings(o, before)) return exit_bad_input;
  DriveByOptions options;
  options.peaks = static_cast<std::size_t>(so.peaks);
  options.pad = static_cast<std::size_t>(so.pad);
  options.f_min_Hz = so.f_min_Hz;
  options.f_max_Hz = so.f_max_Hz;
  options.modes = spec.modes;
  const fs::path dir = default_output_dir(o);
  const std::vector<std::string> files{"summary.json", "spectrum.csv", "welch.csv", "signals.csv"};
  int refused = 0;
  const auto dir_lock = claim_result_dir(dir, files, o.force, refused);
  if (!dir_lock) return refused;
  DriveByScan result;
  try {
    TerminalProgress progress(o.quiet);
    {
      const PollingScope polling;
      result = run_drive_by_scan(sim, options, stop_flag(), progress.options());
    }
    progress.finish();
  } catch (const DriveByError& e) {
    fmt::print(stderr, "error: {}: {}\n", o.case_path, e.what());
    return exit_bad_input;
  } catch (const Interrupted&) {
    fmt::print(stderr, "error: scan of {}: interrupted; nothing written\n", o.case_path);
    return interrupted_exit_code();
  }
  if (result.run.status != RunStatus::Ok) {
    // No spectra of a run that did not finish: nothing is written that could pass for a result.
    fmt::print(stderr, "error: {}: the run {}: {}; nothing written\n", o.case_path, to_string(result.run.status),
               result.run.message);
    return exit_code_of(result.run.status);
  }
  const std::vector<PhysicsWarning> after = physics_warnings_after(spec, result.run);
  const bool strict_failure = report_warnings(o, after);
  for (const auto* list : {&before, &after}) {
    for (const PhysicsWarning& w : *list) result.run.warnings.push_back(w.text());
  }
  try {
    make_dir(dir);
    // Written with the summary last: a directory with summary.json has all of its files.
    write_file_atomically(dir / "spectrum.csv", drive_by_spectrum_csv(result));
    const std::string welch = drive_by_welch_csv(result);
    if (!welch.empty()) {
      write_file_atomically(dir / "welch.csv", welch);
    } else {
      fs::remove(dir / "welch.csv");
    }
    write_file_atomically(dir / "signals.csv", drive_by_signals_csv(result));
    write_file_atomically(dir / "summary.json", drive_by_summary_json(result, options, spec.info));
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return exit_output;
  }
  if (!o.quiet) {
    fmt::print("{}: drive-by scan, {} signals at {:.6g} s ({} steps, {:.3f} s wall)\n", o.case_path,
               result.signals.size(), result.dt_s, result.run.stats.steps, result.run.wall_time_s);
    if (!result.bridge_frequencies_Hz.empty()) {
      fmt::print("  bridge (vertical modes):");
      for (double f : result.bridge_frequencies_Hz) fmt::print(" {:.4g}", f);
      fmt::print(" Hz\n");
    }
    for (const auto& v : result.vehicles) {
      fmt::print("  {}: {:.4g} m/s on the deck from {:.4g} s to {:.4g} s; own frequencies", v.name, v.speed_m_per_s,
                 v.on_deck_from_s, v.on_deck_to_s);
      for (double f : v.natural_frequencies_Hz) fmt::print(" {:.4g}", f);
      fmt::print(" Hz\n");
    }
    for (const auto& s : result.signals) {
      fmt::print("  {:<28} peaks", s.name);
      for (const auto& p : s.peaks) fmt::print(" {:.4g}", p.f_Hz);
      fmt::print(" Hz\n");
    }
    fmt::print("wrote {} (spectrum.csv, {}signals.csv, summary.json)\n", dir.string(),
               result.welch_f_Hz.empty() ? "" : "welch.csv, ");
  }
  return strict_failure ? exit_bad_input : exit_ok;
}

}  // namespace vbi::cli
