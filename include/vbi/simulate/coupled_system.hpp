#pragma once
// What the transient run loop (run.hpp) needs from a system that rides on the beam: an
// OdeSystem plus its probes, where its forcing is not smooth (breaks, events) and a hook after
// every accepted step. MovingLoadSystem (moving forces and masses) and VehicleBridgeSystem
// (multibody vehicles) implement it; run_coupled() steps either one the same way:
//
//   one internal step at a time → history samples from the interpolant → extremes at roots
//   of each probe's rate → events (restart) → precomputed breaks (restart) → after_step()
//   (e.g. the vehicle's re-partition check, which may restart with a repacked state).

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vbi/integrate/integrator.hpp"
#include "vbi/simulate/simulation_spec.hpp"
#include "vbi/simulate/snapshot.hpp"

namespace vbi {

struct RunSummary;

/// How the run loop sees one probe.
struct ProbeInfo {
  Probe probe;           ///< name, and for beam quantities the quantity and x
  std::string quantity;  ///< "deflection", "y", "contact_force", ... (summary.json)
  std::string unit;      ///< history column suffix: "m", "m_per_s", "N", ...
  bool needs_second_derivative = false;  ///< its rate reads ÿ (acceleration probes)
  bool deflection = false;               ///< a beam deflection: gets a DAF column and impact factors
  int modes_counted = 0;                 ///< an acceleration with a cut-off: the modes it counts
};

class CoupledSystem : public OdeSystem {
 public:
  [[nodiscard]] virtual Vector initial_state() = 0;

  [[nodiscard]] virtual const std::vector<ProbeInfo>& probe_infos() const = 0;
  /// Probe value from the state and its time derivative at t.
  [[nodiscard]] virtual double probe(std::size_t index, double t, const Vector& y, const Vector& ydot) const = 0;
  /// d/dt of the probe; false when it is not available cheaply (extremes then come from the
  /// accepted steps only).
  [[nodiscard]] virtual bool probe_rate(std::size_t index, double t, const Vector& y, const Vector& ydot,
                                        const Vector& yddot, double& rate) const = 0;

  /// The reference position of what moves (history column position_m).
  [[nodiscard]] virtual double position_m(double t, const Vector& y) const = 0;
  /// True while anything rests on the beam: the window of the impact factor.
  [[nodiscard]] virtual bool loaded(double t, const Vector& y) const = 0;
  /// The smallest contact force now (N, compression +), when there is contact to watch.
  [[nodiscard]] virtual std::optional<double> watched_contact_force(double t, const Vector& y) const = 0;
  /// Adds a "contact_valid" history column (0 after RunSummary::valid_until_s).
  [[nodiscard]] virtual bool reports_validity() const { return false; }

  /// Times in (0, t_end) where the forcing is known in advance to be non-smooth.
  [[nodiscard]] virtual std::vector<double> break_times(double t_end_s) const = 0;
  /// An event function crossed zero at (t, y) (`found` as Integrator::events_found): record
  /// what happened in `summary`. The run loop restarts the integrator afterwards from y,
  /// which the system may change (e.g. a new partition after a contact change).
  virtual void on_event(double t, Vector& y, const std::vector<int>& found, RunSummary& summary) = 0;
  /// What the events in `found` do to f (integrator.hpp): Kink when f stays continuous there
  /// and on_event will not change y (then a one-step method keeps its step and Newton matrix).
  [[nodiscard]] virtual Discontinuity event_discontinuity(const std::vector<int>& /*found*/) const {
    return Discontinuity::Jump;
  }
  /// After every accepted step. True when y was changed (a new layout: re-partition) and the
  /// integrator must restart from it.
  virtual bool after_step(double /*t*/, Vector& /*y*/, RunSummary& /*summary*/) { return false; }
  /// A step failed inside a nested solve (a constraint Newton): adjust at the last accepted
  /// (t, y) and return true to retry from there, or false to give up.
  virtual bool recover(double /*t*/, Vector& /*y*/, RunSummary& /*summary*/) { return false; }
  /// The first and last time anything was on the beam (known in advance or recorded).
  [[nodiscard]] virtual std::pair<double, double> crossing_window(double t_end_s) const = 0;
  [[nodiscard]] virtual int beam_coordinates() const = 0;
  /// A readable name of state component i ("beam w at x = 4 m", "car.front.y rate"): names the
  /// states that limit the step size in the run summary.
  [[nodiscard]] virtual std::string state_name(Eigen::Index i) const { return "y[" + std::to_string(i) + "]"; }
  /// The deformed beam and the moving bodies at (t, y), for animation output; false when the
  /// system has none to give.
  [[nodiscard]] virtual bool snapshot(double /*t*/, const Vector& /*y*/, Snapshot& /*out*/) const { return false; }
  [[nodiscard]] virtual std::vector<double> modal_frequencies_Hz() const = 0;
};

}  // namespace vbi
