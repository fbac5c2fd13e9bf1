// The Python module `vbi`: load a case, run it, sweep it, get its modes — the same library
// calls as the vbi command line (apps/vbi/commands.cpp), returning NumPy arrays and dicts.
//
//   import vbi
//   case = vbi.load_case("cases/moving_load_ss.toml", ["load.speed=50 km/h"])
//   result = vbi.run(case)                       # the GIL is released while it integrates
//   result["midspan_daf"], result.summary["probes"]["midspan"]["impact_factor"]
//   [s["probes"]["midspan"]["impact_factor"] for s in vbi.sweep(case, "load.speed", [10, 20, 40], jobs=2)]
//   vbi.modes(case)[0]                           # Hz
//
// The summary dict is summary.json itself (the same text parsed by json.loads), so a number
// read in Python is the number the CLI writes. Errors: vbi.CaseError (a ValueError) carries
// the case loader's message; vbi.RunError (a RuntimeError) a failed integration's, with the
// partial result in its `result` attribute. Reference: docs/python.md.

#include <pybind11/eval.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <atomic>
#include <csignal>
#include <exception>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "vbi/beam/beam_model.hpp"
#include "vbi/beam/modes.hpp"
#include "vbi/case/error_estimate_runs.hpp"
#include "vbi/case/rail_error_estimate.hpp"
#include "vbi/case/load_case.hpp"
#include "vbi/case/physics_check.hpp"
#include "vbi/interrupted.hpp"
#include "vbi/output/summary_json.hpp"
#include "vbi/simulate/exact_moving_load.hpp"
#include "vbi/simulate/run.hpp"
#include "vbi/simulate/vehicle_bridge_system.hpp"
#include "vbi/version.hpp"
#include "vbi/case/case_profile.hpp"
#include "vbi/case/rail_check.hpp"
#include "vbi/case/sweep_grid.hpp"
#include "vbi/output/drive_by_output.hpp"
#include "vbi/output/hdf5_history.hpp"
#include "vbi/output/sweep_table.hpp"
#include "vbi/profile/profile_spec.hpp"
#include "vbi/simulate/drive_by_scan.hpp"
#include "vbi/units/quantity.hpp"
#include "frames_py.hpp"
#include "sweep_table_py.hpp"

namespace py = pybind11;

namespace {

// ---- cases ----------------------------------------------------------------------------

/// A loaded case and where it came from, so that more overrides (a sweep) can reload it with
/// the same checks as the CLI's --set.
struct Case {
  std::string source;                ///< the path, or the name given to a TOML text
  std::optional<std::string> text;   ///< the TOML text when the case did not come from a file
  std::vector<std::string> overrides;
  vbi::CaseSpec spec;
};

Case load(const std::string& source, const std::optional<std::string>& text, std::vector<std::string> overrides) {
  Case c{source, text, std::move(overrides), {}};
  c.spec = text ? vbi::load_case_from_string(*text, source, c.overrides) : vbi::load_case(source, c.overrides);
  return c;
}

Case with_overrides(const Case& base, const std::vector<std::string>& more) {
  if (more.empty()) return base;
  std::vector<std::string> all = base.overrides;
  all.insert(all.end(), more.begin(), more.end());
  return load(base.source, base.text, std::move(all));
}

/// A bad model that is not a CaseError (BeamError, a [mechanism] case): raised as
/// vbi.CaseError too, named like the CLI names it ("path: what").
class BadInput : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::shared_ptr<const vbi::BeamModel> build_beam(const Case& c) {
  if (c.spec.mechanism) {
    throw BadInput(c.source + ": a [mechanism] case has no beam; the Python module runs beam cases only (use vbi run)");
  }
  try {
    return std::make_shared<const vbi::BeamModel>(vbi::BeamModel::build(c.spec.beam));
  } catch (const vbi::BeamError& e) {
    throw BadInput(c.source + ": " + e.what());
  }
}

/// The run a case describes, as the CLI prepares it: a moving load or mass ([load]) or
/// vehicles ([[vehicles]]); make_simulation throws CaseError when the case has neither.
struct PreparedRun {
  std::function<vbi::RunSummary(vbi::HistorySink*, const std::atomic<bool>*, const vbi::RunProgress&)> run;
  vbi::SummaryContext context;
  std::vector<vbi::PhysicsWarning> warnings;  ///< the sanity pass before the run
};

/// The run shares `beam` (built from c.spec.beam, never null).
PreparedRun prepare(const Case& c, const std::shared_ptr<const vbi::BeamModel>& beam) {
  if (c.spec.vehicles) {
    auto sim = std::make_shared<const vbi::VehicleSimulationSpec>(vbi::make_vehicle_simulation(c.spec, beam));
    return {[sim](vbi::HistorySink* h, const std::atomic<bool>* stop, const vbi::RunProgress& p) {
              return vbi::run_vehicle_simulation(*sim, h, stop, p);
            },
            vbi::SummaryContext{sim->t_end_s, vbi::representation_of(*sim), sim->integrator},
            vbi::physics_warnings_before(c.spec, *beam)};
  }
  auto sim = std::make_shared<const vbi::SimulationSpec>(vbi::make_simulation(c.spec, beam));
  return {[sim](vbi::HistorySink* h, const std::atomic<bool>* stop, const vbi::RunProgress& progress) {
            return vbi::run_simulation(*sim, h, stop, progress);
          },
          vbi::SummaryContext{sim->t_end_s, vbi::representation_of(*sim), sim->integrator},
          vbi::physics_warnings_before(c.spec, *beam)};
}

PreparedRun prepare(const Case& c) { return prepare(c, build_beam(c)); }

// [output] error_estimate: the refined runs, as vbi run does (vbi/case/error_estimate_runs.hpp).
void add_error_estimate(const vbi::CaseSpec& spec, vbi::RunSummary& s, const std::atomic<bool>* stop) {
  vbi::attach_error_estimate(spec, s, [stop](const vbi::CaseSpec& c) { return vbi::run_case(c, stop); });
}

// The summary's warnings: the sanity pass before the run, then over its results.
void add_warnings(vbi::RunSummary& summary, const PreparedRun& prepared, const Case& c) {
  for (const auto& w : prepared.warnings) summary.warnings.push_back(w.text());
  for (const auto& w : vbi::physics_warnings_after(c.spec, summary)) summary.warnings.push_back(w.text());
}

/// The `case` argument of run/sweep/modes: a Case, or a path (str or os.PathLike).
using CaseArg = std::variant<Case, std::filesystem::path>;

Case resolve(const CaseArg& arg, const std::vector<std::string>& overrides) {
  if (const auto* c = std::get_if<Case>(&arg)) return with_overrides(*c, overrides);
  return load(std::get<std::filesystem::path>(arg).string(), std::nullopt, overrides);
}

// ---- Ctrl-C while the GIL is released --------------------------------------------------

// Python's SIGINT handler only sets a flag that the interpreter checks between bytecodes,
// which never happens while a run holds the thread. For the run's duration a C handler sets
// the run's stop flag instead (only in the main thread and only when Python's default
// handler is in place); the previous handler is restored exactly afterwards.
std::atomic<bool> sigint_seen{false};
std::atomic<std::atomic<bool>*> sigint_target{nullptr};
extern "C" void on_sigint(int) {
  sigint_seen.store(true);
  if (std::atomic<bool>* target = sigint_target.load()) target->store(true);
}

class StopScope {
 public:
  StopScope() {
    const py::module_ threading = py::module_::import("threading");
    const py::module_ signal = py::module_::import("signal");
    const bool main_thread = threading.attr("current_thread")().is(threading.attr("main_thread")());
    if (!main_thread || !signal.attr("getsignal")(signal.attr("SIGINT")).is(signal.attr("default_int_handler"))) return;
    sigint_seen.store(false);
    sigint_target.store(&stop_);
    struct sigaction action {};
    action.sa_handler = on_sigint;
    sigemptyset(&action.sa_mask);
    installed_ = sigaction(SIGINT, &action, &previous_) == 0;
    if (!installed_) sigint_target.store(nullptr);
  }
  StopScope(const StopScope&) = delete;
  StopScope& operator=(const StopScope&) = delete;
  ~StopScope() {
    if (!installed_) return;
    sigaction(SIGINT, &previous_, nullptr);
    sigint_target.store(nullptr);
  }
  /// The flag to hand to the library: set by Ctrl-C or by request_stop().
  [[nodiscard]] const std::atomic<bool>* flag() const { return &stop_; }
  void request_stop() { stop_.store(true); }
  [[nodiscard]] bool interrupted() const { return installed_ && sigint_seen.load(); }

 private:
  bool installed_ = false;
  struct sigaction previous_ {};
  std::atomic<bool> stop_{false};
};

[[noreturn]] void raise_keyboard_interrupt() {
  PyErr_SetNone(PyExc_KeyboardInterrupt);
  throw py::error_already_set();
}

// ---- results --------------------------------------------------------------------------

/// Collects history.csv's rows in memory (row-major, as NumPy wants them).
class MemoryHistory final : public vbi::HistorySink {
 public:
  void begin(const std::vector<std::string>& columns) override { columns_ = columns; }
  void row(const std::vector<double>& values) override { values_.insert(values_.end(), values.begin(), values.end()); }
  [[nodiscard]] const std::vector<std::string>& columns() const { return columns_; }
  [[nodiscard]] std::vector<double> take() { return std::move(values_); }

 private:
  std::vector<std::string> columns_;
  std::vector<double> values_;
};

/// A rows × columns float64 array that owns `values` (no copy).
py::array_t<double> to_array(std::vector<double> values, std::size_t columns) {
  auto owned = std::make_unique<std::vector<double>>(std::move(values));
  const auto cols = static_cast<py::ssize_t>(columns);
  const auto rows = cols == 0 ? py::ssize_t{0} : static_cast<py::ssize_t>(owned->size()) / cols;
  double* data = owned->data();
  py::capsule owner(owned.get(), [](void* p) { delete static_cast<std::vector<double>*>(p); });
  (void)owned.release();
  return py::array_t<double>({rows, cols}, data, owner);
}

py::dict summary_dict(const vbi::RunSummary& summary, const vbi::SummaryContext& context, const vbi::CaseInfo& info) {
  return py::module_::import("json").attr("loads")(vbi::summary_json(summary, context, info));
}

struct Result {
  std::vector<std::string> columns;
  py::array_t<double> data;  ///< rows × columns, the rows of history.csv
  py::dict summary;          ///< summary.json
  std::vector<std::string> units;  ///< per column, as history.h5 gives them (units_of_history)

  [[nodiscard]] py::ssize_t index_of(const std::string& column) const {
    for (std::size_t j = 0; j < columns.size(); ++j) {
      if (columns[j] == column) return static_cast<py::ssize_t>(j);
    }
    std::string known;
    for (const auto& c : columns) known += (known.empty() ? "" : ", ") + c;
    throw py::key_error(column + " is not a history column (columns: " + known + ")");
  }
  [[nodiscard]] py::object column(const std::string& name) const {
    const py::object d = data;
    return d[py::make_tuple(py::slice(py::none(), py::none(), py::none()), index_of(name))];
  }
};

// ---- the operations --------------------------------------------------------------------

Result run(const CaseArg& arg, const std::vector<std::string>& overrides, bool check, const py::object& progress) {
  const Case c = resolve(arg, overrides);
  MemoryHistory history;
  PreparedRun prepared;
  vbi::RunSummary summary;
  {
    StopScope stop;
    // progress(t_s, t_end_s), with the GIL, at most every 0.1 s; if it raises, the run stops
    // and the exception is re-raised here.
    std::exception_ptr progress_error;
    vbi::RunProgress reporting;
    if (!progress.is_none()) {
      reporting.callback = [&](double t, double t_end) {
        const py::gil_scoped_acquire gil;
        if (progress_error) return;
        try {
          progress(t, t_end);
        } catch (...) {
          progress_error = std::current_exception();
          stop.request_stop();
        }
      };
    }
    {
      const py::gil_scoped_release release;
      prepared = prepare(c);
      summary = prepared.run(&history, stop.flag(), reporting);
      add_error_estimate(c.spec, summary, stop.flag());
      add_warnings(summary, prepared, c);
    }
    if (progress_error) std::rethrow_exception(progress_error);
    if (stop.interrupted()) raise_keyboard_interrupt();
  }
  Result r{history.columns(), to_array(history.take(), history.columns().size()),
           summary_dict(summary, prepared.context, c.spec.info), vbi::units_of_history(history.columns(), summary)};
  if (check && summary.status != vbi::RunStatus::Ok) {
    const py::object run_error = py::module_::import("vbi").attr("RunError");
    const py::object error = run_error(summary.message);
    error.attr("result") = py::cast(std::move(r));
    PyErr_SetObject(run_error.ptr(), error.ptr());
    throw py::error_already_set();
  }
  return r;
}

/// A Python value as the VALUE of KEY=VALUE: numbers as TOML numbers, strings as they are
/// (a quantity such as "50 km/h" is not TOML and is taken as a string, as with --set).
std::string override_value(const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(value)) return py::str(value).cast<std::string>();
  if (py::isinstance<py::float_>(value)) return py::repr(value).cast<std::string>();  // 0.1, 1e-05, inf
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  const auto object = py::reinterpret_borrow<py::object>(value);
  if (py::hasattr(value, "__index__")) return py::str(py::int_(object)).cast<std::string>();  // numpy.int64
  if (py::hasattr(value, "__float__")) return py::repr(py::float_(object)).cast<std::string>();
  throw py::type_error("sweep values must be numbers or strings, not " +
                       py::str(py::type::of(value).attr("__name__")).cast<std::string>());
}

// One grid point's run, as vbi sweep runs it.
struct PointRun {
  vbi::SummaryContext context;
  vbi::RunSummary summary;
  std::exception_ptr error;  ///< it did not start (a bad model, ...)
};

/// Runs every case, `jobs` at a time; the beam is built once for the points that leave its
/// description unchanged, and the exact method's modal basis once for the points that leave the
/// beam and probes unchanged (as in vbi sweep). Call without the GIL;
/// `done(i)` is called (from any thread) after point i.
std::vector<PointRun> run_points(const std::vector<Case>& cases, int jobs, const std::atomic<bool>* stop,
                                 const std::function<void(std::size_t)>& done = {}) {
  const std::size_t total = cases.size();
  std::vector<PointRun> points(total);
  std::atomic<std::size_t> next{0};
  std::mutex basis_mutex;
  std::shared_ptr<const vbi::ExactModalBasis> basis;
  auto basis_for = [&](const vbi::SimulationSpec& sim) {
    {
      const std::lock_guard lock(basis_mutex);
      if (basis && basis->fits(sim)) return basis;
    }
    auto fresh = std::make_shared<const vbi::ExactModalBasis>(sim);
    const std::lock_guard lock(basis_mutex);
    basis = fresh;
    return fresh;
  };
  // Likewise the beam, which the points' runs share. Built outside the lock.
  std::shared_ptr<const vbi::BeamModel> beam_model;
  auto beam_for = [&](const Case& c) {
    if (!c.spec.mechanism) {
      const std::lock_guard lock(basis_mutex);
      if (beam_model && beam_model->description() == c.spec.beam) return beam_model;
    }
    auto fresh = build_beam(c);  // BadInput for a [mechanism] case or a bad beam
    const std::lock_guard lock(basis_mutex);
    beam_model = fresh;
    return fresh;
  };
  auto worker = [&] {
    for (std::size_t i = next++; i < total && !stop->load(); i = next++) {
      const Case& c = cases[i];
      PointRun& p = points[i];
      try {
        if (c.spec.load && c.spec.integrator.method == vbi::IntegrationMethod::Exact) {
          const auto beam = beam_for(c);
          const vbi::SimulationSpec sim = vbi::make_simulation(c.spec, beam);
          p.context = vbi::SummaryContext{sim.t_end_s, vbi::representation_of(sim), sim.integrator};
          p.summary = vbi::run_exact(sim, *basis_for(sim), nullptr, stop);
          add_error_estimate(c.spec, p.summary, stop);
          for (const auto& w : vbi::physics_warnings_before(c.spec, *beam)) p.summary.warnings.push_back(w.text());
          for (const auto& w : vbi::physics_warnings_after(c.spec, p.summary)) p.summary.warnings.push_back(w.text());
        } else {
          const PreparedRun prepared = prepare(c, beam_for(c));
          p.context = prepared.context;
          p.summary = prepared.run(nullptr, stop, vbi::RunProgress{});
          add_error_estimate(c.spec, p.summary, stop);
          add_warnings(p.summary, prepared, c);
        }
      } catch (...) {
        p.error = std::current_exception();
      }
      if (done) done(i);
    }
  };
  std::vector<std::thread> threads;
  const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(jobs), std::max<std::size_t>(total, 1));
  for (std::size_t j = 1; j < n; ++j) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  return points;
}

/// A point's row of sweep.csv, as the CLI makes it: a run that did not start is "error" with
/// the reason.
vbi::SweepOutcome outcome_of(const PointRun& p) {
  if (p.error) {
    try {
      std::rethrow_exception(p.error);
    } catch (const std::exception& e) {
      return {"error", e.what(), {}};
    } catch (...) {
      return {"error", "unknown error", {}};
    }
  }
  return {vbi::to_string(p.summary.status), p.summary.message, vbi::summary_scalars(p.summary)};
}

py::tuple outcome_tuple(const vbi::SweepOutcome& o) {
  std::vector<std::string> names;
  std::vector<double> values;
  for (const auto& s : o.scalars) {
    names.push_back(s.name);
    values.push_back(s.value);
  }
  return py::make_tuple(o.status, o.message, names, values);
}

vbi::SweepOutcome outcome_from(const py::handle& t) {
  const auto tuple = py::reinterpret_borrow<py::tuple>(t);
  vbi::SweepOutcome o{tuple[0].cast<std::string>(), tuple[1].cast<std::string>(), {}};
  const auto names = tuple[2].cast<std::vector<std::string>>();
  const auto values = tuple[3].cast<std::vector<double>>();
  for (std::size_t j = 0; j < names.size() && j < values.size(); ++j) o.scalars.push_back({names[j], values[j]});
  return o;
}

/// A batch of points of a distributed sweep, on a worker: the case's text, its overrides and
/// each point's (vbi._dask_sweep sends the text once per worker). The points share the exact
/// method's modal basis, as in one process. Never raises for a point's own failure: that is
/// its row.
py::list run_point_batch(const std::string& source, const std::string& text, const std::vector<std::string>& overrides,
                         const std::vector<std::vector<std::string>>& points) {
  std::vector<vbi::SweepOutcome> outcomes(points.size());
  {
    const py::gil_scoped_release release;
    const std::atomic<bool> never{false};
    std::vector<Case> cases;
    std::vector<std::size_t> loaded;  // which points loaded, in order
    for (std::size_t i = 0; i < points.size(); ++i) {
      std::vector<std::string> all = overrides;
      all.insert(all.end(), points[i].begin(), points[i].end());
      try {
        cases.push_back(load(source, text, all));
        loaded.push_back(i);
      } catch (const std::exception& e) {
        outcomes[i] = {"error", e.what(), {}};
      }
    }
    const std::vector<PointRun> runs = run_points(cases, 1, &never);
    for (std::size_t j = 0; j < runs.size(); ++j) outcomes[loaded[j]] = outcome_of(runs[j]);
  }
  py::list rows;
  for (const auto& o : outcomes) rows.append(outcome_tuple(o));
  return rows;
}

py::list sweep_summaries(const Case& base, const std::string& key, const py::iterable& values, int jobs) {
  std::vector<std::string> texts;
  for (const py::handle v : values) texts.push_back(key + "=" + override_value(v));
  std::vector<Case> cases(texts.size());
  std::vector<PointRun> points;
  {
    StopScope stop;
    {
      const py::gil_scoped_release release;
      // Every value is checked before any run starts: a bad value raises at once.
      for (std::size_t i = 0; i < texts.size(); ++i) cases[i] = with_overrides(base, {texts[i]});
      points = run_points(cases, jobs, stop.flag());
      for (const PointRun& p : points) {
        if (p.error) std::rethrow_exception(p.error);
      }
    }
    if (stop.interrupted()) raise_keyboard_interrupt();
  }
  py::list out;
  for (std::size_t i = 0; i < points.size(); ++i) out.append(summary_dict(points[i].summary, points[i].context, cases[i].spec.info));
  return out;
}

/// vary={"key": values, ...} as a grid, first key slowest; the values as with `values=`, and
/// their SI numbers for the table's first columns.
vbi::SweepGrid grid_of(const py::dict& vary) {
  std::vector<vbi::SweepAxis> axes;
  for (const auto& [key, values] : vary) {
    vbi::SweepAxis axis;
    axis.key = py::str(key).cast<std::string>();
    for (const py::handle v : py::reinterpret_borrow<py::iterable>(values)) {
      const std::string text = override_value(v);
      axis.values.push_back(text);
      if (py::isinstance<py::str>(v)) {
        try {
          axis.numeric.push_back(vbi::units::parse_quantity(text).value_si);
        } catch (const vbi::units::UnitError& e) {
          throw py::value_error("sweep: vary[" + axis.key + "]: " + e.what() + " (the table labels points by number)");
        }
      } else if (py::isinstance<py::bool_>(v)) {
        axis.numeric.push_back(v.cast<bool>() ? 1.0 : 0.0);
      } else {
        axis.numeric.push_back(py::float_(py::reinterpret_borrow<py::object>(v)).cast<double>());
      }
    }
    axes.push_back(std::move(axis));
  }
  try {
    return vbi::SweepGrid(std::move(axes));
  } catch (const std::invalid_argument& e) {
    throw py::value_error(std::string("sweep: ") + e.what());
  }
}

py::object sweep_table(const Case& base, const py::dict& vary, int jobs, const py::object& client,
                       const py::object& progress) {
  const vbi::SweepGrid grid = grid_of(vary);
  const std::size_t total = grid.size();
  std::vector<vbi::SweepOutcome> outcomes(total);
  std::vector<Case> cases(total);
  {
    const py::gil_scoped_release release;
    // Every point is checked before any run starts: a bad value raises at once.
    for (std::size_t i = 0; i < total; ++i) cases[i] = with_overrides(base, grid.overrides(i));
  }
  const py::module_ vbi_module = py::module_::import("vbi");
  if (client.is_none()) {
    StopScope stop;
    std::exception_ptr progress_error;
    std::atomic<std::size_t> finished{0};
    std::function<void(std::size_t)> done;
    if (!progress.is_none()) {
      done = [&](std::size_t) {
        const std::size_t n = ++finished;
        const py::gil_scoped_acquire gil;
        if (progress_error) return;
        try {
          progress(n, total);
        } catch (...) {
          progress_error = std::current_exception();
          stop.request_stop();
        }
      };
    }
    std::vector<PointRun> points;
    {
      const py::gil_scoped_release release;
      points = run_points(cases, jobs, stop.flag(), done);
    }
    if (progress_error) std::rethrow_exception(progress_error);
    if (stop.interrupted()) raise_keyboard_interrupt();
    for (std::size_t i = 0; i < total; ++i) outcomes[i] = outcome_of(points[i]);
  } else {
    // The case's text goes to each worker once (vbi._dask_sweep scatters it); a task carries
    // only its point's overrides.
    const std::string text = base.text ? *base.text : vbi::read_case_text(base.source);
    py::list point_overrides;
    for (std::size_t i = 0; i < total; ++i) point_overrides.append(grid.overrides(i));
    const py::list rows = vbi_module.attr("_dask_sweep")(client, py::make_tuple(base.source, text, base.overrides),
                                                         point_overrides, progress);
    for (std::size_t i = 0; i < total; ++i) outcomes[i] = outcome_from(rows[i]);
  }
  std::vector<std::string> keys;
  for (const auto& a : grid.axes()) keys.push_back(a.key);
  std::vector<std::vector<double>> labels(total);
  for (std::size_t i = 0; i < total; ++i) labels[i] = grid.numeric(i);
  return vbi_module.attr("SweepTable")(vbi::sweep_csv(keys, labels, outcomes));
}

py::object sweep(const CaseArg& arg, const std::optional<std::string>& key, const std::optional<py::iterable>& values,
                 const std::vector<std::string>& overrides, int jobs, const std::optional<py::dict>& vary,
                 const py::object& client, const py::object& progress) {
  if (jobs < 1) throw py::value_error("sweep: jobs must be >= 1 (got " + std::to_string(jobs) + ")");
  if (vary) {
    if (key || values) throw py::type_error("sweep: give either key and values, or vary={key: values, ...}");
    return sweep_table(resolve(arg, overrides), *vary, jobs, client, progress);
  }
  if (!key || !values) throw py::type_error("sweep: give key and values, or vary={key: values, ...}");
  if (!client.is_none() || !progress.is_none()) {
    throw py::type_error("sweep: client= and progress= go with vary= (which returns the sweep.csv table)");
  }
  return sweep_summaries(resolve(arg, overrides), *key, *values, jobs);
}

py::array_t<double> modes(const CaseArg& arg, const std::vector<std::string>& overrides, std::optional<int> count) {
  Case c = resolve(arg, overrides);
  if (count) {
    if (*count < 1) throw py::value_error("modes: count must be >= 1 (got " + std::to_string(*count) + ")");
    c.spec.modes.count = *count;
  }
  std::vector<double> f;
  {
    StopScope stop;  // Ctrl-C reaches the subspace iteration, which polls the flag
    try {
      const py::gil_scoped_release release;
      f = vbi::compute_beam_modes(*build_beam(c), c.spec.modes, stop.flag()).frequencies_Hz();
    } catch (const vbi::Interrupted&) {
      raise_keyboard_interrupt();
    }
  }
  py::array_t<double> a(static_cast<py::ssize_t>(f.size()));
  std::copy(f.begin(), f.end(), a.mutable_data());
  return a;
}

// ---- the railway check and the road profile -----------------------------------------

/// vbi.rail's result: envelope.csv as columns and rows, summary.json as a dict, the files' texts.
struct RailResult {
  std::vector<std::string> columns;
  py::array_t<double> data;  ///< one row per speed
  py::dict summary;
  std::string envelope_csv, summary_json, report_md;
  std::string interaction_csv;  ///< empty without interaction_trains
};

RailResult rail(const CaseArg& arg, const std::vector<std::string>& overrides, int jobs) {
  if (jobs < 1) throw py::value_error("rail: jobs must be >= 1 (got " + std::to_string(jobs) + ")");
  const Case c = resolve(arg, overrides);
  if (!c.spec.rail) {
    throw BadInput(c.source + ": no [rail] table: vbi.rail runs the EN 1991-2 check it describes (see docs/rail.md)");
  }
  std::vector<std::string> trains;  // envelope.csv's order
  for (const auto& t : c.spec.rail->trains) trains.push_back(t.name);
  RailResult out;
  std::optional<vbi::RailSetup> setup;
  vbi::RailCheckRuns runs;
  std::optional<vbi::RailErrorEstimateOutcome> estimate;
  {
    StopScope stop;  // Ctrl-C reaches the modes and every run
    try {
      const py::gil_scoped_release release;
      try {
        setup = vbi::setup_rail(c.spec, stop.flag());
      } catch (const vbi::BeamError& e) {
        throw BadInput(c.source + ": " + e.what());
      }
      runs = vbi::run_rail_check(*setup, jobs, stop.flag());
      bool complete = !runs.interrupted;
      for (const auto& t : runs.trains) complete = complete && t.failed == 0;
      if (c.spec.output.error_estimate && complete) {  // as vbi rail --error-estimate
        estimate = vbi::estimate_rail_errors(c.spec, runs.trains, jobs, stop.flag());
      }
    } catch (const vbi::Interrupted&) {
      raise_keyboard_interrupt();
    }
    if (stop.interrupted()) raise_keyboard_interrupt();
  }
  if (estimate && estimate->interrupted) raise_keyboard_interrupt();
  if (estimate && !estimate->estimate) {  // a refined check failed: vbi.RunError, as a failed run
    const py::object run_error = py::module_::import("vbi").attr("RunError");
    PyErr_SetObject(run_error.ptr(), py::str(estimate->message).ptr());
    throw py::error_already_set();
  }
  const vbi::RailErrorEstimate* bars = estimate ? &*estimate->estimate : nullptr;
  const vbi::RailSetup& s = *setup;
  out.envelope_csv = vbi::rail_envelope_csv(s, runs.points);
  out.summary_json = vbi::rail_summary_json(s, runs.trains, runs.wall_s, runs.interrupted, runs.interaction, bars);
  out.report_md = vbi::rail_report_md(s, runs.trains, vbi::RailFigures::NoDirectory, runs.interaction, bars);
  if (!s.interaction.empty()) out.interaction_csv = vbi::rail_interaction_csv(s, runs.interaction_points);
  out.columns.emplace_back("speed_m_per_s");
  for (const auto& name : trains) {
    out.columns.push_back(name + "_acc_m_per_s2");
    out.columns.push_back(name + "_defl_m");
  }
  std::vector<double> values;
  for (std::size_t j = 0; j < s.speeds_m_per_s.size(); ++j) {
    values.push_back(s.speeds_m_per_s[j]);
    for (const auto& row : runs.points) {
      values.push_back(row[j].acc);
      values.push_back(row[j].defl);
    }
  }
  out.data = to_array(std::move(values), out.columns.size());
  out.summary = py::module_::import("json").attr("loads")(out.summary_json);
  return out;
}

/// vbi.profile: the road profile of a case as vbi profile writes it (profile.csv, psd.csv).
py::dict profile(const CaseArg& arg, const std::vector<std::string>& overrides) {
  const Case c = resolve(arg, overrides);
  if (!c.spec.profile) throw BadInput(c.source + ": no [profile] table (docs/case-format.md, \"[profile]\")");
  std::optional<vbi::CaseProfile> p;
  vbi::ProfileSamples samples;
  std::optional<vbi::ProfilePsd> psd;
  {
    const py::gil_scoped_release release;
    p = vbi::case_profile(c.spec, build_beam(c));
    if (p) {
      samples = vbi::sample_case_profile(*p, c.source);
      psd = vbi::case_profile_psd(*p);
    }
  }
  if (!p) throw BadInput(c.source + ": no [profile] table");
  const auto array = [](const std::vector<double>& v) {
    py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
    std::copy(v.begin(), v.end(), a.mutable_data());
    return a;
  };
  py::dict d;
  d["kind"] = std::string(vbi::name_of(vbi::profile::profile_kind_names, p->spec.kind));
  d["from_m"] = p->from_m;
  d["to_m"] = p->to_m;
  d["x_m"] = array(samples.x_m);
  d["z_m"] = array(samples.z_m);
  if (psd) {
    py::dict e;
    e["n_cycles_per_m"] = array(psd->n_cycles_per_m);
    e["wavelength_m"] = array(psd->wavelength_m);
    e["psd_m3"] = array(psd->psd_m3);
    e["target_psd_m3"] = array(psd->target_psd_m3);
    d["psd"] = e;
    d["rms_m"] = psd->rms_m;
    d["target_rms_m"] = psd->target_rms_m;
  } else {
    d["psd"] = py::none();
  }
  return d;
}

/// vbi.scan: the drive-by scan of a vehicle case, as vbi scan writes it.
py::dict scan(const CaseArg& arg, const std::vector<std::string>& overrides, int peaks, int pad, double f_min_Hz,
              double f_max_Hz) {
  if (peaks < 1 || pad < 1) throw py::value_error("scan: peaks and pad must be >= 1");
  const Case c = resolve(arg, overrides);
  if (!c.spec.vehicles) throw BadInput(c.source + ": vbi.scan needs [[vehicles]] (a moving load has no vehicle to measure on)");
  vbi::DriveByOptions options;
  options.peaks = static_cast<std::size_t>(peaks);
  options.pad = static_cast<std::size_t>(pad);
  options.f_min_Hz = f_min_Hz;
  options.f_max_Hz = f_max_Hz;
  options.modes = c.spec.modes;
  vbi::DriveByScan result;
  {
    StopScope stop;
    try {
      const py::gil_scoped_release release;
      const auto beam = build_beam(c);
      try {
        result = vbi::run_drive_by_scan(vbi::make_vehicle_simulation(c.spec, beam), options, stop.flag());
      } catch (const vbi::DriveByError& e) {
        throw BadInput(c.source + ": " + e.what());
      }
    } catch (const vbi::Interrupted&) {
      raise_keyboard_interrupt();
    }
    if (stop.interrupted() || result.run.status == vbi::RunStatus::Interrupted) raise_keyboard_interrupt();
  }
  if (result.run.status != vbi::RunStatus::Ok) throw std::runtime_error(c.source + ": the run failed: " + result.run.message);
  const auto array = [](const std::vector<double>& v) {
    py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
    std::copy(v.begin(), v.end(), a.mutable_data());
    return a;
  };
  py::dict d, amplitude, psd, signals;
  for (const auto& sig : result.signals) {
    amplitude[py::str(sig.name)] = array(sig.amplitude);
    if (!sig.psd.empty()) psd[py::str(sig.name)] = array(sig.psd);
    std::vector<double> t(sig.value.size());
    for (std::size_t j = 0; j < t.size(); ++j) t[j] = sig.t0_s + static_cast<double>(j) * result.dt_s;
    py::dict one;
    one["t_s"] = array(t);
    one["value"] = array(sig.value);
    signals[py::str(sig.name)] = one;
  }
  d["f_Hz"] = array(result.f_Hz);
  d["amplitude"] = amplitude;
  d["welch_f_Hz"] = array(result.welch_f_Hz);
  d["psd"] = psd;
  d["signals"] = signals;
  d["summary"] = py::module_::import("json").attr("loads")(vbi::drive_by_summary_json(result, options, c.spec.info));
  return d;
}

}  // namespace

PYBIND11_MODULE(vbi, m) {
  m.doc() = "vbi: vehicle-bridge interaction dynamics (moving loads, masses and vehicles on flexible beams).\n\n"
            "load_case / case_from_toml -> Case; run -> Result (history arrays, summary dict);\n"
            "sweep -> list of summaries; modes -> natural frequencies in Hz. See docs/python.md.";
  m.attr("version") = vbi::version();
  m.attr("__version__") = vbi::version();

  static py::exception<vbi::CaseError> case_error(m, "CaseError", PyExc_ValueError);
  case_error.attr("__doc__") = "A bad case file or override; the message names the file, line, column, key and value.";
  // pybind11 takes a plain function pointer void(*)(std::exception_ptr): the parameter is by value.
  py::register_exception_translator([](std::exception_ptr p) {  // NOLINT(performance-unnecessary-value-param)
    try {
      if (p) std::rethrow_exception(p);
    } catch (const vbi::CaseError& e) {
      case_error(e.what());
    } catch (const BadInput& e) {
      case_error(e.what());
    }
  });
  const py::object run_error = py::reinterpret_borrow<py::object>(PyExc_RuntimeError);
  m.attr("RunError") = py::reinterpret_steal<py::object>(
      PyErr_NewExceptionWithDoc("vbi.RunError",
                                "The integration failed (message: why, with t, h and a hint); the partial run "
                                "is in the `result` attribute.",
                                run_error.ptr(), nullptr));

  py::class_<Case>(m, "Case", "A validated case: from load_case(path, overrides) or case_from_toml(text, ...).")
      .def_property_readonly("title", [](const Case& c) { return c.spec.info.title; })
      .def_property_readonly("description", [](const Case& c) { return c.spec.info.description; })
      .def_property_readonly("source", [](const Case& c) { return c.source; }, "The file path, or the name given")
      .def_property_readonly("overrides", [](const Case& c) { return c.overrides; }, "KEY=VALUE texts, in order")
      .def_property_readonly("hash", [](const Case& c) { return c.spec.info.content_hash; })
      .def_property_readonly("probes", [](const Case& c) {
        std::vector<std::string> names;
        names.reserve(c.spec.probes.size());
        for (const auto& p : c.spec.probes) names.push_back(p.name);
        return names;
      })
      .def("with_overrides", &with_overrides, py::arg("overrides"),
           "The same case with more KEY=VALUE overrides (checked as --set is)")
      .def("__repr__", [](const Case& c) {
        return "<vbi.Case " + py::repr(py::str(c.source)).cast<std::string>() + " \"" + c.spec.info.title + "\">";
      });

  py::class_<Result>(m, "Result", "A run: history (columns, data) and summary (the fields of summary.json).")
      .def_readonly("columns", &Result::columns, "history.csv's column names: t_s, position_m, <probe>_<unit>, ...")
      .def_readonly("data", &Result::data, "float64 array, one row per output time, one column per name")
      .def_readonly("summary", &Result::summary, "summary.json as a dict")
      .def_readonly("units", &Result::units, "per column its unit (\"m\", \"m/s^2\", \"1\", ...; \"\" if none), as in history.h5")
      .def_property_readonly("status", [](const Result& r) -> py::object { return r.summary["status"]; })
      .def_property_readonly("history", [](const Result& r) {
        py::dict d;
        for (const auto& c : r.columns) d[py::str(c)] = r.column(c);
        return d;
      }, "dict column name -> 1-D array (views of data)")
      .def("__getitem__", &Result::column, py::arg("column"))
      .def("__contains__", [](const Result& r, const std::string& c) {
        return std::find(r.columns.begin(), r.columns.end(), c) != r.columns.end();
      })
      .def("keys", [](const Result& r) { return r.columns; })
      .def("__repr__", [](const Result& r) {
        return "<vbi.Result " + py::str(r.summary["status"]).cast<std::string>() + ", " +
               std::to_string(r.data.shape(0)) + " rows x " + std::to_string(r.columns.size()) + " columns>";
      });

  py::class_<RailResult>(m, "RailResult", "The EN 1991-2 check: envelope (columns, data) and summary (summary.json).")
      .def_readonly("columns", &RailResult::columns, "envelope.csv's columns: speed_m_per_s, <train>_acc_m_per_s2, <train>_defl_m")
      .def_readonly("data", &RailResult::data, "float64 array, one row per speed")
      .def_readonly("summary", &RailResult::summary, "summary.json of vbi rail as a dict (verdict, margin, trains, ...)")
      .def_property_readonly("verdict", [](const RailResult& r) -> py::object { return r.summary["verdict"]; })
      .def("envelope_csv", [](const RailResult& r) { return r.envelope_csv; }, "the text of vbi rail's envelope.csv")
      .def("summary_json", [](const RailResult& r) { return r.summary_json; }, "the text of vbi rail's summary.json")
      .def("interaction_csv", [](const RailResult& r) { return r.interaction_csv; },
           "the text of vbi rail's interaction.csv (real trains as vehicles; '' without rail.interaction_trains)")
      .def("report_md", [](const RailResult& r) { return r.report_md; },
           "the text of vbi rail's report.md (without figures: vbi plot draws them from a result directory)")
      .def("__getitem__", [](const RailResult& r, const std::string& name) -> py::object {
        for (std::size_t j = 0; j < r.columns.size(); ++j) {
          if (r.columns[j] == name) {
            const py::object d = r.data;
            return d[py::make_tuple(py::slice(py::none(), py::none(), py::none()), static_cast<py::ssize_t>(j))];
          }
        }
        throw py::key_error(name + " is not an envelope column");
      }, py::arg("column"))
      .def("keys", [](const RailResult& r) { return r.columns; })
      .def("__repr__", [](const RailResult& r) {
        return "<vbi.RailResult " + py::str(r.summary["verdict"]).cast<std::string>() + ", " +
               std::to_string(r.data.shape(0)) + " speeds>";
      });

  m.def("load_case",
        [](const std::filesystem::path& path, const std::vector<std::string>& overrides) {
          return load(path.string(), std::nullopt, overrides);
        },
        py::arg("path"), py::arg("overrides") = std::vector<std::string>{},
        "Load and validate a case file; overrides are --set texts such as \"load.speed=50 km/h\".\n"
        "Raises vbi.CaseError with the loader's message.");
  m.def("case_from_toml",
        [](const std::string& text, const std::vector<std::string>& overrides, const std::string& name) {
          return load(name, text, overrides);
        },
        py::arg("text"), py::arg("overrides") = std::vector<std::string>{}, py::arg("name") = "<string>",
        "A case from TOML text (name is used in messages as the file name).");
  m.def("run", &run, py::arg("case"), py::arg("overrides") = std::vector<std::string>{}, py::kw_only(),
        py::arg("check") = true, py::arg("progress") = py::none(),
        "Run a case (a Case or a path): returns a Result. The GIL is released while it runs; Ctrl-C\n"
        "interrupts it (KeyboardInterrupt). A failed integration raises vbi.RunError unless check=False\n"
        "(then result.status is \"failed\" and the history ends where it failed). progress(t_s, t_end_s),\n"
        "if given, is called about every 0.1 s of wall time; an exception from it stops the run and is raised.");
  m.def("sweep", &sweep, py::arg("case"), py::arg("key") = py::none(), py::arg("values") = py::none(),
        py::arg("overrides") = std::vector<std::string>{}, py::arg("jobs") = 1, py::kw_only(),
        py::arg("vary") = py::none(), py::arg("client") = py::none(), py::arg("progress") = py::none(),
        "sweep(case, key, values): run the case for each value of key (numbers, or strings with units\n"
        "such as \"50 km/h\"), jobs at a time; returns one summary dict per value, in order.\n"
        "sweep(case, vary={key: values, ...}): the grid of those values (first key slowest); returns a\n"
        "vbi.SweepTable, the CLI's sweep.csv for the same grid (table.to_csv() is that text). With\n"
        "client=a dask.distributed Client the points run as Dask tasks; progress(done, total) is called\n"
        "as points finish. Every point is checked first (a bad one raises vbi.CaseError before anything\n"
        "runs); failed runs keep their row (or summary) with their status and reason.");
  m.def("_run_point_batch", &run_point_batch, py::arg("source"), py::arg("text"), py::arg("overrides"),
        py::arg("points"),
        "Points of a distributed sweep (vbi._dask_sweep's task): one (status, message, names, values) each.");
  m.def("rail", &rail, py::arg("case"), py::arg("overrides") = std::vector<std::string>{}, py::arg("jobs") = 1,
        "The EN 1991-2 6.4.6 check of a [rail] case, as vbi rail runs it (the same library calls, without\n"
        "its run records): every train at every speed, jobs at a time. Returns a RailResult: the envelope\n"
        "(result.to_pandas()) and summary.json as a dict. The GIL is released; Ctrl-C interrupts it.");
  m.def("profile", &profile, py::arg("case"), py::arg("overrides") = std::vector<std::string>{},
        "The case's road profile as its run builds it, as vbi profile writes it: a dict with x_m, z_m\n"
        "(profile.csv), psd (psd.csv's columns, or None for fewer than 16 samples), rms_m, target_rms_m,\n"
        "kind, from_m, to_m.");
  m.def("scan", &scan, py::arg("case"), py::arg("overrides") = std::vector<std::string>{}, py::kw_only(),
        py::arg("peaks") = 5, py::arg("pad") = 8, py::arg("f_min_Hz") = 0.0, py::arg("f_max_Hz") = 0.0,
        "The drive-by scan of a vehicle case, as vbi scan makes it (docs/drive-by.md): a dict with f_Hz and\n"
        "amplitude (spectrum.csv: one array per signal), welch_f_Hz and psd (welch.csv), signals (each\n"
        "signal's t_s and value over its on-deck record) and summary (summary.json as a dict: peaks_Hz per\n"
        "signal, bridge_frequencies_Hz, vehicles, expected_peaks). The GIL is released; Ctrl-C interrupts it.");
  // vbi.SweepTable and vbi._dask_sweep: Python, embedded from apps/python/sweep_table.py;
  // Result.to_pandas / to_xarray and RailResult.to_pandas from frames.py.
  py::exec(vbi_python::sweep_table_source, m.attr("__dict__"));
  py::exec(vbi_python::frames_source, m.attr("__dict__"));
  m.def("modes", &modes, py::arg("case"), py::arg("overrides") = std::vector<std::string>{},
        py::arg("count") = std::nullopt,
        "Natural frequencies in Hz (ascending; vertical and longitudinal together), [modes] count of them\n"
        "unless count is given.");
}
