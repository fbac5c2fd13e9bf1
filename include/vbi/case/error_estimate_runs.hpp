#pragma once
// The runs of an error estimate (vbi run --error-estimate, [output] error_estimate = true) and
// how their results combine (the arithmetic: vbi/simulate/error_estimate.hpp):
//   - the case again on 2N elements a span, and on 4N with three meshes (the default for the
//     exact method, whose runs cost milliseconds; output.error_estimate_meshes = 3 otherwise);
//   - a step-integrated case again on its own mesh at rtol / 10 and atol / 10.
// Each refined run is the case with only that changed, without history.

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "vbi/case/case_spec.hpp"
#include "vbi/simulate/error_estimate.hpp"
#include "vbi/simulate/run.hpp"

namespace vbi {

struct ErrorEstimatePlan {
  std::vector<int> elements_per_span;  ///< N, 2N (, 4N)
  std::vector<CaseSpec> refined;       ///< 2N (, 4N), the case's tolerances
  std::optional<CaseSpec> tight;       ///< N at rtol / 10 and atol / 10 (not for the exact method)
  std::optional<CaseSpec> full_model;  ///< a modal beam ([beam.reduction]): N on the full FE model
};

/// Throws CaseError (key output.error_estimate) for a case without a beam ([mechanism]) or on a
/// rigid bridge: there is no mesh to refine.
[[nodiscard]] ErrorEstimatePlan plan_error_estimate(const CaseSpec& spec);

/// The estimate from the case's own run and the plan's: `refined` in the plan's order, `tight`
/// and `full_model` when the plan has them. Probes are matched by name. Throws
/// std::invalid_argument when a run is missing or lacks a probe of the base run.
[[nodiscard]] ErrorEstimate combine_error_estimate(const ErrorEstimatePlan& plan, const RunSummary& base,
                                                   const std::vector<RunSummary>& refined, const RunSummary* tight,
                                                   const RunSummary* full_model = nullptr);

/// Runs one case without history (the CLI's sweep passes its own, which shares beams and bases).
using CaseRunner = std::function<RunSummary(const CaseSpec&)>;
/// The case as vbi run would run it, without history.
[[nodiscard]] RunSummary run_case(const CaseSpec& spec, const std::atomic<bool>* stop = nullptr);

/// Runs the plan with `run` and combines. `on_run(label)` is told before each run ("8 elements a
/// span", "rtol 1e-05"). A refined run that does not end Ok gives no estimate: the outcome says
/// which run and why (status Interrupted when it was stopped).
struct ErrorEstimateOutcome {
  std::optional<ErrorEstimate> estimate;
  RunStatus status = RunStatus::Ok;
  std::string message;
};
[[nodiscard]] ErrorEstimateOutcome run_error_estimate(const CaseSpec& spec, const RunSummary& base, const CaseRunner& run,
                                                      const std::function<void(const std::string&)>& on_run = {});

/// What vbi run, vbi sweep and Python do with output.error_estimate: nothing unless the key is
/// set and `summary` is Ok; then the estimate goes into summary.error_estimate, or, when a
/// refined run did not finish, the summary becomes failed (interrupted) with that run's message.
void attach_error_estimate(const CaseSpec& spec, RunSummary& summary, const CaseRunner& run,
                           const std::function<void(const std::string&)>& on_run = {});

}  // namespace vbi
