#include "commands.hpp"
#include "interrupt.hpp"
#include "progress.hpp"
#include "result_lock.hpp"
#include "run_support.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include <unistd.h>

#include <fmt/format.h>

#include "vbi/beam/beam_model.hpp"
#include "vbi/case/case_profile.hpp"
#include "vbi/beam/modes.hpp"
#include "vbi/beam/static_response.hpp"
#include "vbi/case/error_estimate_runs.hpp"
#include "vbi/case/load_case.hpp"
#include "vbi/case/physics_check.hpp"
#include "vbi/interrupted.hpp"
#include "vbi/output/atomic_file.hpp"
#include "vbi/output/csv_history.hpp"
#include "vbi/output/hdf5_history.hpp"
#include "vbi/output/summary_json.hpp"
#include "vbi/output/vtk_series.hpp"
#include "vbi/simulate/exact_moving_load.hpp"
#include "vbi/simulate/run.hpp"
#include "vbi/simulate/vehicle_bridge_system.hpp"
#include "vbi/units/quantity.hpp"
#include "vbi/version.hpp"

namespace vbi::cli {
namespace {

namespace fs = std::filesystem;

}  // namespace

int check(const CommonOptions& o) {
  if (is_mechanism_case(o)) return check_mechanism(o);
  const auto loaded = load_case_and_beam(o);
  if (!loaded) return exit_bad_input;
  if (report_warnings(o, physics_warnings_before(loaded->spec, *loaded->beam))) return exit_bad_input;
  // The profile as the run builds it (its extent follows from the run's contact points): a
  // size the library would refuse is refused here, not first by vbi run.
  try {
    (void)case_profile(loaded->spec, loaded->beam);
  } catch (const CaseError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return exit_bad_input;
  }
  const BeamModel& b = *loaded->beam;
  if (!o.quiet) {
    fmt::print("{}: ok — \"{}\"\n", o.case_path, loaded->spec.info.title);
    fmt::print("  beam: {} spans, {:.6g} m, {} nodes, {} elements, {} active DOFs, {:.6g} kg\n",
               loaded->spec.beam.spans.size(), b.length_m(), b.node_count(), b.elements().size(),
               b.active_dof_count(), b.total_mass_kg());
    if (const auto& v = loaded->spec.vehicles) {
      fmt::print("  {} vehicle{} on a{} bridge:\n", v->vehicles.size(), v->vehicles.size() == 1 ? "" : "s",
                 v->rigid_bridge ? " rigid" : "n elastic");
      for (const VehicleSpec& car : v->vehicles) {
        double mass = 0.0;
        for (const auto& body : car.model.bodies) mass += body.mass_kg;
        fmt::print("    {}: {} bodies, {:.6g} kg, {} joints, {} wheels, {:.6g} m/s\n", car.name, car.model.bodies.size(),
                   mass, car.model.constraints.size(), car.wheels.size(), car.speed_m_per_s);
      }
    }
  }
  return exit_ok;
}

int modes(const CommonOptions& o) {
  const auto loaded = load_case_and_beam(o);
  if (!loaded) return exit_bad_input;
  // Every file it will get is checked before any work (and again once the directory is taken).
  if (refuse_existing(default_output_dir(o), {"frequencies.csv", "mode_shapes.csv"}, o.force)) return exit_bad_input;
  const BeamModel& beam = *loaded->beam;
  BeamModes result;
  try {
    const PollingScope polling;  // the subspace iteration polls the stop flag
    result = compute_beam_modes(beam, loaded->spec.modes, stop_flag());
  } catch (const Interrupted&) {
    fmt::print(stderr, "error: modes of {}: interrupted; nothing written\n", o.case_path);
    return interrupted_exit_code();
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: modes of {}: {}\n", o.case_path, e.what());
    return exit_numerical;
  }
  const auto f = result.frequencies_Hz();
  if (!o.quiet) {
    fmt::print("{} natural frequencies of \"{}\" ({} solver):\n", f.size(), loaded->spec.info.title,
               result.basis.method_used == ModeMethod::Dense ? "dense" : "subspace iteration");
    fmt::print("  mode   f [Hz]          kind\n");
    for (std::size_t i = 0; i < f.size(); ++i) {
      fmt::print("  {:>4}   {:<14.8g}  {}\n", i + 1, f[i], to_string(result.kind[i]));
    }
  }
  // Shapes at the nodes, each scaled so that its largest |component| of its kind is 1.
  std::string freq = "mode,frequency_Hz,omega_rad_per_s,kind\n";
  for (std::size_t i = 0; i < f.size(); ++i) {
    freq += fmt::format("{},{:.12g},{:.12g},{}\n", i + 1, f[i], result.basis.omega_rad_per_s[i], to_string(result.kind[i]));
  }
  std::string shapes = "x_m";
  for (std::size_t i = 0; i < f.size(); ++i) shapes += fmt::format(",mode{0}_u,mode{0}_w,mode{0}_theta", i + 1);
  shapes += "\n";
  std::vector<Eigen::VectorXd> full;
  for (Eigen::Index j = 0; j < result.basis.shapes.cols(); ++j) {
    Eigen::VectorXd v = beam.expand(result.basis.shapes.col(j));
    double peak = 0.0;
    const int offset = result.kind[static_cast<std::size_t>(j)] == BeamModeKind::Vertical ? 1 : 0;
    for (int n = 0; n < beam.node_count(); ++n) {
      if (std::abs(v(3 * n + offset)) > std::abs(peak)) peak = v(3 * n + offset);
    }
    full.push_back(peak != 0.0 ? Eigen::VectorXd(v / peak) : v);
  }
  for (int n = 0; n < beam.node_count(); ++n) {
    shapes += fmt::format("{:.12g}", beam.node_x()[static_cast<std::size_t>(n)]);
    for (const auto& v : full) shapes += fmt::format(",{:.12g},{:.12g},{:.12g}", v(3 * n), v(3 * n + 1), v(3 * n + 2));
    shapes += "\n";
  }
  try {
    const fs::path dir = default_output_dir(o);
    int refused = 0;
    const auto dir_lock = claim_result_dir(dir, {"frequencies.csv", "mode_shapes.csv"}, o.force, refused);  // creates the directory
    if (!dir_lock) return refused;
    write_file_atomically(dir / "frequencies.csv", freq);
    write_file_atomically(dir / "mode_shapes.csv", shapes);
    if (!o.quiet) fmt::print("wrote {} and {}\n", (dir / "frequencies.csv").string(), (dir / "mode_shapes.csv").string());
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return exit_output;
  }
  return exit_ok;
}

int statics(const CommonOptions& o) {
  const auto loaded = load_case_and_beam(o);
  if (!loaded) return exit_bad_input;
  if (!loaded->spec.static_loads) {
    fmt::print(stderr, "error: {}: no [static] table: nothing to solve (add [[static.loads]] or self_weight = true)\n",
               o.case_path);
    return exit_bad_input;
  }
  // Every file it will get is checked before any work (and again once the directory is taken).
  if (refuse_existing(default_output_dir(o), {"static.csv", "reactions.csv"}, o.force)) return exit_bad_input;
  const BeamModel& beam = *loaded->beam;
  StaticResponse r;
  try {
    r = solve_static(beam, *loaded->spec.static_loads);
  } catch (const BeamError& e) {
    fmt::print(stderr, "error: {}: {}\n", o.case_path, e.what());
    return exit_bad_input;
  }
  std::string nodes = "x_m,u_m,w_m,theta_rad\n";
  int peak = 0;
  for (int n = 0; n < beam.node_count(); ++n) {
    nodes += fmt::format("{:.12g},{:.12g},{:.12g},{:.12g}\n", beam.node_x()[static_cast<std::size_t>(n)], r.full(3 * n),
                         r.full(3 * n + 1), r.full(3 * n + 2));
    if (std::abs(r.full(3 * n + 1)) > std::abs(r.full(3 * peak + 1))) peak = n;
  }
  std::string reactions = "x_m,fx_N,fy_N,moment_Nm\n";
  for (const auto& s : r.reactions) reactions += fmt::format("{:.12g},{:.12g},{:.12g},{:.12g}\n", s.x_m, s.fx_N, s.fy_N, s.moment_Nm);
  if (!o.quiet) {
    fmt::print("static response of \"{}\" (w up +):\n", loaded->spec.info.title);
    fmt::print("  largest |w| at a node: w = {:.6e} m at x = {:.6g} m\n", r.full(3 * peak + 1),
               beam.node_x()[static_cast<std::size_t>(peak)]);
    for (const auto& p : loaded->spec.static_loads->point_loads) {
      fmt::print("  under the load at x = {:.6g} m: w = {:.6e} m\n", p.x_m, beam.interpolate(p.x_m, r.active)(1));
    }
    fmt::print("  support reactions (fy up +):\n");
    for (const auto& s : r.reactions) fmt::print("    x = {:<8.6g} fx = {:<+14.6e} fy = {:<+14.6e} M = {:+.6e}\n", s.x_m, s.fx_N, s.fy_N, s.moment_Nm);
  }
  try {
    const fs::path dir = default_output_dir(o);
    int refused = 0;
    const auto dir_lock = claim_result_dir(dir, {"static.csv", "reactions.csv"}, o.force, refused);  // creates the directory
    if (!dir_lock) return refused;
    write_file_atomically(dir / "static.csv", nodes);
    write_file_atomically(dir / "reactions.csv", reactions);
    if (!o.quiet) fmt::print("wrote {} and {}\n", (dir / "static.csv").string(), (dir / "reactions.csv").string());
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return exit_output;
  }
  return exit_ok;
}

// ---- run and sweep -------------------------------------------------------------------

namespace {

/// "1.2030 ± 0.0110": the error to three significant digits, the value to the same decimal.
std::string with_error(double value, double error) {
  if (!(error > 0.0) || !std::isfinite(error)) return fmt::format("{:.6f} ± 0", value);
  const int decimals = std::clamp(2 - static_cast<int>(std::floor(std::log10(error))), 0, 12);
  return fmt::format("{:.{}f} ± {:.{}f}", value, decimals, error, decimals);
}

const ProbeErrorEstimate* estimate_of(const RunSummary& s, const std::string& probe) {
  if (!s.error_estimate) return nullptr;
  for (const auto& e : s.error_estimate->probes) {
    if (e.probe == probe) return &e;
  }
  return nullptr;
}

void print_error_estimate(const ErrorEstimate& e) {
  fmt::print("  error estimate: {} elements a span, order {:.3g} ({}){}{}; {} more runs, {:.3f} s\n",
             fmt::join(e.elements_per_span, ", "), e.order.order, order_source(e.order, e.elements_per_span.size()),
             e.rtol.size() == 2 ? fmt::format(", rtol {:g} against {:g}", e.rtol[0], e.rtol[1]) : "",
             e.covers_modes ? ", the modal beam against full FE" : "", e.refined_runs, e.wall_time_s);
}

void print_summary(const RunSummary& s) {
  for (const auto& p : s.probes) {
    const ProbeErrorEstimate* e = estimate_of(s, p.probe.name);
    if (e != nullptr) {
      fmt::print("  {:<14} max {:+.6e} ± {:.2g}  min {:+.6e} ± {:.2g} {}", p.probe.name, p.max.value, e->max.error,
                 p.min.value, e->min.error, p.unit);
    } else {
      fmt::print("  {:<14} max {:+.6e}  min {:+.6e} {}", p.probe.name, p.max.value, p.min.value, p.unit);
    }
    if (p.impact_factor && e != nullptr && e->impact_factor) {
      fmt::print("   IF {} (t = {:.6g} s)", with_error(p.impact_factor->value, e->impact_factor->error), p.impact_factor->t_s);
    } else if (p.impact_factor) {
      fmt::print("   IF {:.6f} (t = {:.6g} s)", p.impact_factor->value, p.impact_factor->t_s);
    }
    if (p.impact_factor_total) fmt::print("   IF total {:.6f}", p.impact_factor_total->value);
    if (p.cutoff_Hz) fmt::print("   ({} modes up to {:.6g} Hz)", p.modes_counted, *p.cutoff_Hz);
    fmt::print("\n");
  }
  // The first dozen events; a rough road has hundreds, all of them in summary.json.
  constexpr std::size_t shown = 12;
  for (std::size_t i = 0; i < s.events.size() && i < shown; ++i) {
    const auto& e = s.events[i];
    fmt::print("  contact: {}{}{} at t = {:.6g} s, x = {:.6g} m\n", e.wheel, e.wheel.empty() ? "" : " ", to_string(e.kind), e.t_s,
               e.x_m);
  }
  if (s.events.size() > shown) {
    fmt::print("  contact: ... and {} more events (summary.json lists them all)\n", s.events.size() - shown);
  }
  if (s.stop_time_s) fmt::print("  stopped (locked wheel at rest) at t = {:.6g} s\n", *s.stop_time_s);
  if (s.min_contact_force_N) fmt::print("  minimum contact force {:.6g} N\n", *s.min_contact_force_N);
  if (s.valid_until_s) {
    fmt::print("  note: continuous contact would need a tensile force after t = {:.6g} s; results after it are "
               "outside the model and are not used in the extremes\n",
               *s.valid_until_s);
  }
  if (s.error_estimate) print_error_estimate(*s.error_estimate);
  if (s.closed_form) {
    fmt::print("  exact modal solution: {} modes, {} closed-form segments, {:.3f} s wall\n", s.beam_coordinates,
               s.stats.steps, s.wall_time_s);
    return;
  }
  fmt::print("  integrator: {} steps, {} RHS evaluations, max order {}, {} restarts{}, {:.3f} s wall\n", s.stats.steps,
             s.stats.rhs_evaluations, s.stats.max_order_used, s.stats.restarts,
             s.repartitions > 0 ? fmt::format(", {} re-partitions", s.repartitions) : "", s.wall_time_s);
}

/// history.h5's attributes: each column's unit, and what the file is (summary.json says the
/// same; the file says it too, so that it reads alone).
HistoryAttributes history_attributes(const std::vector<std::string>& columns, const RunSummary& summary,
                                     const CaseInfo& info) {
  HistoryAttributes a;
  a.units = units_of_history(columns, summary);
  a.file = {{"vbi_version", version()},         {"case_file", info.source_file}, {"case_title", info.title},
            {"case_hash", info.content_hash},  {"status", to_string(summary.status)},
            {"significant_digits", fmt::format("{} (the values of history.csv)", history_significant_digits)}};
  return a;
}

}  // namespace

int run(const CommonOptions& o) {
  if (is_mechanism_case(o)) return run_mechanism(o);
  const auto loaded = load_case_and_beam(o);
  if (!loaded) return exit_bad_input;
  PreparedRun prepared;
  try {
    prepared = prepare_run(loaded->spec, loaded->beam);
  } catch (const CaseError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return exit_bad_input;
  }
  if (loaded->spec.output.error_estimate) {
    try {
      (void)plan_error_estimate(loaded->spec);  // a case it cannot refine is refused before any work
    } catch (const CaseError& e) {
      fmt::print(stderr, "error: {}\n", e.what());
      return exit_bad_input;
    }
  }
  const std::vector<PhysicsWarning> before = physics_warnings_before(loaded->spec, *loaded->beam);
  if (report_warnings(o, before)) return exit_bad_input;
  const fs::path dir = default_output_dir(o);
  // Every file this run writes is checked before any is written; the history of the other
  // format too, so that no earlier run's history stays beside this run's summary.
  const bool hdf5 = loaded->spec.output.format == HistoryFormat::Hdf5;
  const std::string history_name = hdf5 ? "history.h5" : "history.csv";
  const std::string other_history = hdf5 ? "history.csv" : "history.h5";
  std::vector<std::string> outputs{"summary.json", history_name, other_history};
  if (o.vtk) outputs.emplace_back("animation.pvd");
  int refused = 0;
  const auto dir_lock = claim_result_dir(dir, outputs, o.force, refused);
  if (!dir_lock) return refused;
  try {
    make_dir(dir);
    fs::remove(dir / other_history);  // only with --force can it be there
    std::optional<CsvHistoryWriter> csv;
    std::optional<Hdf5HistoryWriter> h5;
    HistorySink* history = nullptr;
    if (hdf5) {
      history = &h5.emplace(dir / history_name);
    } else {
      history = &csv.emplace(dir / history_name);
    }
    std::optional<VtkSeriesWriter> animation;
    if (o.vtk) animation.emplace(dir, history);
    HistorySink* sink = animation ? static_cast<HistorySink*>(&*animation) : history;
    TerminalProgress progress(o.quiet);  // on stderr, only when it is a terminal
    RunSummary summary = [&] {
      const PollingScope polling;  // the run polls the stop flag at every step
      return prepared.run(sink, stop_flag(), progress.options());
    }();
    progress.finish();
    const long rows = csv ? csv->rows() : h5->rows();
    if (csv) csv->finish();
    if (h5) h5->finish(history_attributes(h5->columns(), summary, loaded->spec.info));
    if (animation) animation->finish();
    // The error bar: the refined runs, after the case's own (its history is complete).
    const CaseRunner runner = [&](const CaseSpec& c) {
      const auto beam = c.beam == loaded->spec.beam ? loaded->beam : std::make_shared<const BeamModel>(BeamModel::build(c.beam));
      const PollingScope polling;
      return prepare_run(c, beam).run(nullptr, stop_flag(), RunProgress{});
    };
    attach_error_estimate(loaded->spec, summary, runner, [&](const std::string& label) {
      if (!o.quiet) fmt::print(stderr, "error estimate: running {}\n", label);
    });
    const std::vector<PhysicsWarning> after = physics_warnings_after(loaded->spec, summary);
    for (const auto* list : {&before, &after}) {
      for (const PhysicsWarning& w : *list) summary.warnings.push_back(w.text());
    }
    write_file_atomically(dir / "summary.json", summary_json(summary, prepared.context, loaded->spec.info));
    const bool strict_failure = report_warnings(o, after);
    if (!o.quiet) {
      fmt::print("{}: {} ({} output rows, t = {:.6g} s of {:.6g} s)\n", o.case_path, to_string(summary.status),
                 rows, summary.t_reached_s, prepared.context.t_end_s);
      print_summary(summary);
      if (o.verbose) {
        const IntegratorStats& st = summary.stats;
        fmt::print("  integrator details: {} nonlinear iterations, {} nonlinear convergence failures, {} error-test "
                   "failures, {} linear setups, last order {}, last step {:.6g} s\n",
                   st.nonlinear_iterations, st.nonlinear_failures, st.error_test_failures, st.linear_setups,
                   st.last_order, st.last_step);
        if (!summary.error_drivers.empty()) {
          fmt::print("  states that set the step size (share of the summed squared local error):");
          for (const auto& d : summary.error_drivers) fmt::print(" {} {:.0f} %;", d.state, 100.0 * d.share);
          fmt::print("\n");
        }
      }
      fmt::print("wrote {} and {}\n", (dir / history_name).string(), (dir / "summary.json").string());
      if (animation) {
        fmt::print("wrote {} ({} frames in {})\n", (dir / "animation.pvd").string(), animation->frames(),
                   (dir / "vtk").string());
      }
    }
    if (summary.status != RunStatus::Ok) {
      fmt::print(stderr, "error: {}{}\n", summary.message,
                 before.empty() ? "" : " (the warnings above are the likelier cause)");
    }
    if (strict_failure && summary.status == RunStatus::Ok) return exit_bad_input;
    return exit_code_of(summary.status);
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "error: {}: {}\n", o.case_path, e.what());
    return exit_bad_input;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return exit_output;
  }
}

}  // namespace vbi::cli
