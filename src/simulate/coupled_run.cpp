#include "vbi/simulate/coupled_run.hpp"

#include "coupled_run_impl.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace vbi::detail {
namespace {

std::string hint_for(const IntegratorOptions& options) {
  if (options.method == IntegrationMethod::Adams) {
    return "the problem may be stiff for the Adams method: try integrator.method = \"bdf\", a coarser mesh, "
           "or [beam.reduction]";
  }
  if (options.method == IntegrationMethod::GeneralizedAlpha) {
    return "try a smaller integrator.max_step, another rtol, or integrator.method = \"bdf\"";
  }
  return "try a smaller integrator.max_step or looser tolerances";
}

std::chrono::steady_clock::duration seconds(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(s));
}

const RunControl& checked(const RunControl& control) {
  if (!(control.t_end_s > 0.0)) throw std::invalid_argument("run: t_end must be > 0");
  if (!(control.output_interval_s > 0.0)) throw std::invalid_argument("run: the output interval must be > 0");
  return control;
}

}  // namespace

void ChatterGuard::record(double t, double h) {
  recent_.push_back(t);
  if (recent_.size() > windows_.back().events) recent_.pop_front();
  for (const Window& w : windows_) {
    if (recent_.size() < w.events) continue;
    const double span = t - recent_[recent_.size() - w.events];
    if (span >= w.fraction_of_t_end * t_end_) continue;
    throw RunGuardError(fmt::format(
        "contact events chatter: {} events within {:.3g} s up to t = {:.9g} s (step h = {:.3g} s): the contact "
        "is too stiff for this integrator or not resolved by its tolerances — try integrator.method = \"bdf\", "
        "tighter tolerances (atol times the deflection scale must be well below the contact overlap, "
        "~1e-5 m for a steel wheel), contact damping, or a smaller Hertz stiffness",
        w.events, span, t, h));
  }
}

std::vector<RunSummary::ErrorDriver> error_drivers(const CoupledSystem& system, const Vector& error_energy) {
  std::vector<RunSummary::ErrorDriver> out;
  const double total = error_energy.sum();
  if (!(total > 0.0)) return out;
  std::vector<Eigen::Index> order(static_cast<std::size_t>(error_energy.size()));
  for (Eigen::Index i = 0; i < error_energy.size(); ++i) order[static_cast<std::size_t>(i)] = i;
  const std::size_t top = std::min<std::size_t>(5, order.size());
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(top), order.end(),
                    [&](Eigen::Index a, Eigen::Index b) { return error_energy(a) > error_energy(b); });
  for (std::size_t k = 0; k < top; ++k) out.push_back({system.state_name(order[k]), error_energy(order[k]) / total});
  return out;
}

CoupledRunImpl::CoupledRunImpl(CoupledSystem& system, const RunControl& control, HistorySink* history,
                               const std::atomic<bool>* stop, const RunProgress& progress)
    : system_(system),
      control_(checked(control)),
      history_(history),
      stop_(stop),
      progress_(progress),
      wall_start_(std::chrono::steady_clock::now()),
      next_report_(wall_start_ + seconds(progress.interval_s)),
      t_end_(control.t_end_s),
      infos_(system.probe_infos()),
      np_(infos_.size()),
      trackers_(np_),
      statics_(control.static_extremes),
      validity_(system.reports_validity()),
      integrator_(system, 0.0, system.initial_state(), control.integrator),
      chatter_(control.t_end_s) {
  summary_.beam_coordinates = system_.beam_coordinates();
  summary_.modal_frequencies_Hz = system_.modal_frequencies_Hz();
  statics_.resize(np_);
  std::vector<std::string> columns{"t_s", "position_m"};
  for (std::size_t i = 0; i < np_; ++i) {
    columns.push_back(fmt::format("{}_{}", infos_[i].probe.name, infos_[i].unit));
    if (statics_[i]) columns.push_back(infos_[i].probe.name + "_daf");
  }
  if (validity_) columns.emplace_back("contact_valid");
  if (history_ != nullptr) history_->begin(columns);

  const Vector y = integrator_.state();
  breaks_ = system_.break_times(t_end_);
  breaks_.push_back(t_end_);
  {
    Vector rate(system_.size());
    system_.rhs(0.0, y, rate);
    emit(0.0, y, rate);
    track(0.0, y, rate);
    const Vector second = Vector::Zero(system_.size());
    for (std::size_t i = 0; i < np_; ++i) {
      trackers_[i].has_rate = system_.probe_rate(i, 0.0, y, rate, second, trackers_[i].last_rate);
    }
    output_index_ = 1;
  }
  y_prev_ = y;
  second_now_ = Vector::Zero(system_.size());
  ddm_ = Vector::Zero(system_.size());
  for (const auto& p : infos_) any_second_ |= p.needs_second_derivative;
  error_energy_ = Vector::Zero(system_.size());
}

void CoupledRunImpl::emit(double t, const Vector& state, const Vector& rate) {
  if (history_ == nullptr) return;
  std::vector<double> row{t, system_.position_m(t, state)};
  for (std::size_t i = 0; i < np_; ++i) {
    const double v = system_.probe(i, t, state, rate);
    row.push_back(v);
    if (statics_[i]) row.push_back(v / *statics_[i]);
  }
  if (validity_) row.push_back(summary_.valid_until_s ? 0.0 : 1.0);
  history_->row(row);
  if (history_->wants_snapshots()) {
    Snapshot shot;
    shot.t_s = t;
    if (system_.snapshot(t, state, shot)) history_->snapshot(shot);
  }
}

void CoupledRunImpl::track(double t, const Vector& state, const Vector& rate) {
  if (summary_.valid_until_s) return;
  const bool in_window = system_.loaded(t, state);
  for (std::size_t i = 0; i < np_; ++i) trackers_[i].offer(t, system_.probe(i, t, state, rate), in_window);
  if (const auto f = system_.watched_contact_force(t, state)) {
    summary_.min_contact_force_N = std::min(summary_.min_contact_force_N.value_or(*f), *f);
  }
}

bool CoupledRunImpl::step() {
  if (ended_) return false;
  if (!(t_prev_ < t_end_)) {
    ended_ = true;
    return false;
  }
  try {
    advance();
  } catch (const IntegrationError& e) {
    summary_.status = RunStatus::Failed;
    summary_.message = fmt::format("{}; {}", e.what(), hint_for(control_.integrator));
  } catch (const RunGuardError& e) {
    summary_.status = RunStatus::Failed;
    summary_.message = fmt::format("{} (last completed step at t = {:.9g} s)", e.what(), t_prev_);
  } catch (const std::runtime_error& e) {
    summary_.status = RunStatus::Failed;
    summary_.message =
        fmt::format("{} (last completed step at t = {:.9g} s); {}", e.what(), t_prev_, hint_for(control_.integrator));
  }
  if (summary_.status != RunStatus::Ok) ended_ = true;
  return !ended_;
}

void CoupledRunImpl::advance() {
  if (stop_ != nullptr && stop_->load()) {
    summary_.status = RunStatus::Interrupted;
    summary_.message = fmt::format("interrupted at t = {:.9g} s", t_prev_);
    return;
  }
  while (next_break_ + 1 < breaks_.size() && breaks_[next_break_] <= t_prev_) ++next_break_;
  const double t_stop = breaks_[next_break_];
  AdvanceResult result = AdvanceResult::ReachedOutput;
  try {
    result = integrator_.advance(t_end_, t_stop, true);
  } catch (const IntegrationError&) {
    throw;
  } catch (const std::runtime_error&) {
    // A nested solve failed inside the step: the system may adjust at the last accepted
    // state (e.g. re-partition) and the step is retried once from there.
    if (retrying_ || !system_.recover(t_prev_, y_prev_, summary_)) throw;
    retrying_ = true;
    integrator_.reinit(t_prev_, y_prev_);
    return;
  }
  retrying_ = false;
  const double t_now = integrator_.time();
  if (++steps_taken_ > control_.integrator.max_steps) {
    throw std::runtime_error(fmt::format("the run needed more than {} integrator steps (integrator.max_steps) "
                                         "by t = {:.9g} s, step h = {:.3g} s",
                                         control_.integrator.max_steps, t_now, integrator_.stats().last_step));
  }
  integrator_.weighted_local_errors(step_errors_);
  if (step_errors_.allFinite()) error_energy_ += step_errors_.cwiseAbs2();
  sample_history(t_now, result != AdvanceResult::ReachedOutput);
  refine_extremes(t_now);
  const std::optional<Discontinuity> restart = restart_after(result, t_now);
  if (restart && t_now < t_end_) integrator_.reinit(t_now, y_next_, *restart);
  t_prev_ = t_now;
  y_prev_ = y_next_;
  report_progress(t_now);
}

void CoupledRunImpl::sample_history(double t_now, bool ends_at_event) {
  // History samples inside this step, from the integrator's interpolant. A step cut at an event
  // or a stop time also takes the samples within 1e-6 of an output interval after it: a wheel on
  // a node at a sampled instant, its crossing located 1e-10 s early, would otherwise be sampled
  // in the restart's first step, a tiny one whose interpolant's derivative carries the step's
  // Newton error times 1/h (and f at the restart state the interpolated state's error in the
  // stiff modes): 5 % of the peak deck acceleration on a 40-element deck. Nothing moves
  // measurably in 1e-6 of an interval.
  auto output_time = [&](long k) { return std::min(t_end_, static_cast<double>(k) * control_.output_interval_s); };
  const double reach = ends_at_event ? std::max(t_now * (1 + 1e-15), t_now + 1e-6 * control_.output_interval_s)
                                     : t_now * (1 + 1e-15);
  while (output_index_ >= 0 && output_time(output_index_) <= reach &&
         output_time(output_index_) > t_prev_) {
    const double to = output_time(output_index_);
    // Past the step's end (within the reach) the interpolant is read at the end: the integrator
    // may not extrapolate (CVODE at a stop time).
    const double at = to <= t_now * (1 + 1e-15) ? to : t_now;
    integrator_.dense_output(at, 0, y_sample_);
    integrator_.dense_output(at, 1, rate_sample_);
    emit(to, y_sample_, rate_sample_);
    if (to >= t_end_) {
      output_index_ = -1;
      break;
    }
    ++output_index_;
  }
}

void CoupledRunImpl::refine_extremes(double t_now) {
  // Extremes: sign changes of each probe's rate inside the step are refined by root finding.
  const Vector& y_now = integrator_.state();
  integrator_.dense_output(t_now, 1, rate_now_);
  const bool have_second = any_second_ && integrator_.last_order() >= 2;
  if (have_second) integrator_.dense_output(t_now, 2, second_now_);
  for (std::size_t i = 0; i < np_ && !summary_.valid_until_s; ++i) {
    Tracker& tr = trackers_[i];
    double r_now = 0.0;
    const bool has = system_.probe_rate(i, t_now, y_now, rate_now_, second_now_, r_now);
    const bool needs_second = infos_[i].needs_second_derivative;
    if (has && tr.has_rate && (!needs_second || have_second) && (tr.last_rate > 0.0) != (r_now > 0.0)) {
      // The root of the rate in the step, by the Illinois variant of regula falsi (the
      // rate is smooth on the interpolant: superlinear, ~6 evaluations instead of ~50
      // bisections), to 1e-15 relative in t.
      const double ts = illinois_root(
          [&](double m) {
            integrator_.dense_output(m, 0, ym_);
            integrator_.dense_output(m, 1, dm_);
            if (needs_second) integrator_.dense_output(m, 2, ddm_);
            double fm = 0.0;
            (void)system_.probe_rate(i, m, ym_, dm_, ddm_, fm);
            return fm;
          },
          t_prev_, t_now, tr.last_rate, r_now);
      integrator_.dense_output(ts, 0, ys_);
      integrator_.dense_output(ts, 1, ds_);
      const double v = system_.probe(i, ts, ys_, ds_);
      tr.offer(ts, v, tr.beats_window(v) && system_.loaded(ts, ys_));
    }
    tr.last_rate = r_now;
    tr.has_rate = has && (!needs_second || have_second);
  }
  track(t_now, y_now, rate_now_);
}

std::optional<Discontinuity> CoupledRunImpl::restart_after(AdvanceResult result, double t_now) {
  y_next_ = integrator_.state();
  std::optional<Discontinuity> restart;
  if (result == AdvanceResult::Event) {
    const std::vector<int> found = integrator_.events_found();
    restart = system_.event_discontinuity(found);
    system_.on_event(t_now, y_next_, found, summary_);
    chatter_.record(t_now, integrator_.stats().last_step);
  } else if (result == AdvanceResult::ReachedStop && t_now < t_end_) {
    restart = Discontinuity::Jump;
  }
  if (system_.after_step(t_now, y_next_, summary_)) restart = Discontinuity::Jump;
  return restart;
}

void CoupledRunImpl::report_progress(double t_now) {
  if (progress_.callback && std::chrono::steady_clock::now() >= next_report_) {
    progress_.callback(t_now, t_end_);
    next_report_ = std::chrono::steady_clock::now() + seconds(progress_.interval_s);
  }
}

RunSummary CoupledRunImpl::finish() {
  summary_.t_reached_s = t_prev_;
  summary_.stats = integrator_.stats();
  summary_.error_drivers = error_drivers(system_, error_energy_);
  std::tie(summary_.crossing_start_s, summary_.crossing_end_s) = system_.crossing_window(t_end_);
  for (std::size_t i = 0; i < np_; ++i) {
    ProbeSummary p;
    p.probe = infos_[i].probe;
    p.quantity = infos_[i].quantity;
    p.unit = infos_[i].unit;
    trackers_[i].summarize(p, statics_[i]);
    if (p.probe.cutoff_Hz > 0.0) {
      p.cutoff_Hz = p.probe.cutoff_Hz;
      p.modes_counted = infos_[i].modes_counted;
    }
    summary_.probes.push_back(p);
  }
  summary_.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  return summary_;
}

}  // namespace vbi::detail

namespace vbi {

CoupledRun::CoupledRun(CoupledSystem& system, const RunControl& control, HistorySink* history,
                       const std::atomic<bool>* stop, const RunProgress& progress)
    : impl_(std::make_unique<detail::CoupledRunImpl>(system, control, history, stop, progress)) {}
CoupledRun::~CoupledRun() = default;
bool CoupledRun::step() { return impl_->step(); }
RunSummary CoupledRun::finish() { return impl_->finish(); }
double CoupledRun::time() const { return impl_->time(); }
const Vector& CoupledRun::state() const { return impl_->state(); }
const RunSummary& CoupledRun::summary() const { return impl_->summary(); }
IntegratorStats CoupledRun::stats() const { return impl_->integrator().stats(); }

}  // namespace vbi
