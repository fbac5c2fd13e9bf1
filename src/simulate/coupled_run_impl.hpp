#pragma once
// The insides of vbi::CoupledRun (vbi/simulate/coupled_run.hpp): the run loop's state and the
// pieces of one step. Private to simulate.

#include <array>
#include <atomic>
#include <chrono>
#include <deque>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "extreme_tracker.hpp"
#include "vbi/integrate/integrator.hpp"
#include "vbi/simulate/coupled_system.hpp"
#include "vbi/simulate/coupled_run.hpp"
#include "vbi/simulate/run.hpp"

namespace vbi::detail {

/// A run that cannot go on for a reason with its own advice (the message says what to try).
class RunGuardError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Event chattering (contact opening and closing ever faster, each restart at order 1): 200
/// events within a millionth of the run.
class ChatterGuard {
 public:
  explicit ChatterGuard(double t_end_s) : t_end_(t_end_s) {}
  /// Records an event at t; throws RunGuardError when they chatter (`h`: the last step, for the
  /// message): 200 events within 1e-6 of t_end (ever closer: the run stalls), or 1000 within
  /// 1e-2 of it (micro-bounces: the run would need ~1e5 restarts). A wheel that hops on a rough
  /// road or leaves the bridge makes a few events per 1e-2 of a run.
  void record(double t, double h);

 private:
  struct Window {
    std::size_t events;
    double fraction_of_t_end;
  };
  static constexpr std::array<Window, 2> windows_{{{200, 1e-6}, {1000, 1e-2}}};
  double t_end_;
  std::deque<double> recent_;
};

/// What the integrator's error test spent most on: the five states with the largest share of
/// Σ (weighted local error)² over the accepted steps.
[[nodiscard]] std::vector<RunSummary::ErrorDriver> error_drivers(const CoupledSystem& system, const Vector& error_energy);

class CoupledRunImpl {
 public:
  CoupledRunImpl(CoupledSystem& system, const RunControl& control, HistorySink* history, const std::atomic<bool>* stop,
             const RunProgress& progress);
  bool step();
  [[nodiscard]] RunSummary finish();
  [[nodiscard]] double time() const { return t_prev_; }
  [[nodiscard]] const Vector& state() const { return y_prev_; }
  [[nodiscard]] const RunSummary& summary() const { return summary_; }
  [[nodiscard]] const Integrator& integrator() const { return integrator_; }

 private:
  // The body of step(); integration failures and guards throw.
  void advance();
  void emit(double t, const Vector& state, const Vector& rate);
  void track(double t, const Vector& state, const Vector& rate);
  void sample_history(double t_now, bool ends_at_event);
  void refine_extremes(double t_now);
  // The restart protocol after the step; returns whether the integrator must re-initialise.
  /// After a step: the restart it needs (events, stops, a repacked state), if any.
  std::optional<Discontinuity> restart_after(AdvanceResult result, double t_now);
  void report_progress(double t_now);

  CoupledSystem& system_;
  RunControl control_;    // (copies: a caller may pass temporaries)
  HistorySink* history_;
  const std::atomic<bool>* stop_;
  RunProgress progress_;
  std::chrono::steady_clock::time_point wall_start_, next_report_;
  double t_end_;
  RunSummary summary_;
  const std::vector<ProbeInfo>& infos_;
  std::size_t np_;
  struct Tracker : ExtremeTracker {
    double last_rate = 0.0;
    bool has_rate = false;
  };
  std::vector<Tracker> trackers_;
  std::vector<std::optional<double>> statics_;
  bool validity_;
  Integrator integrator_;
  std::vector<double> breaks_;
  std::size_t next_break_ = 0;
  long output_index_ = 0;
  double t_prev_ = 0.0;
  Vector y_prev_;
  bool retrying_ = false;
  bool ended_ = false;
  bool any_second_ = false;
  // Guards against runs that can never finish: a total step budget (integrator.max_steps;
  // CVODE's own per-call limit never triggers in one-step mode) and event chattering.
  long steps_taken_ = 0;
  ChatterGuard chatter_;
  // Σ over accepted steps of each state's (weighted local error)²: which states set h.
  Vector error_energy_, step_errors_;
  // Work vectors reused every step.
  Vector y_sample_, rate_sample_, rate_now_, second_now_, ym_, dm_, ddm_, ys_, ds_, y_next_;
};

}  // namespace vbi::detail
