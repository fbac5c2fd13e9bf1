#pragma once
// The rail check's error bar (vbi rail --error-estimate, [output] error_estimate = true): the
// check again on 2N and 4N elements a span (three meshes, the observed order; with
// output.error_estimate_meshes = 2 on 2N only, at the element's known order), and each train's
// peak deck acceleration, peak deflection and φ'dyn with an error, the governing peak's too.
// The check's runs are the exact method's, so there is no tolerance part. The moving forces
// only: the interaction trains' vehicle runs are not repeated, and their peaks carry no bar.

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "vbi/case/case_spec.hpp"
#include "vbi/case/rail_check.hpp"
#include "vbi/simulate/error_estimate.hpp"

namespace vbi {

struct RailTrainError {
  QuantityError max_acc, max_defl, phi_dyn;
};

struct RailErrorEstimate {
  std::vector<int> elements_per_span;  ///< N, 2N (, 4N)
  MeshOrder order;
  std::vector<RailTrainError> trains;  ///< in the order of the case's trains
  QuantityError max_acc;               ///< of the governing peak (the largest over the trains)
  long refined_runs = 0;               ///< moving-force runs of the refined checks
  double wall_time_s = 0.0;
};

struct RailErrorEstimateOutcome {
  std::optional<RailErrorEstimate> estimate;
  bool interrupted = false;
  std::string message;  ///< why there is no estimate
};

/// `spec`: the case as loaded (before setup_rail); `base`: its check's train results. Runs the
/// refined checks `jobs` at a time; a refined check that is refused (CaseError, BeamError), has
/// runs that are not ok, or is stopped gives no estimate, and the outcome says why.
[[nodiscard]] RailErrorEstimateOutcome estimate_rail_errors(const CaseSpec& spec, const std::vector<RailTrainResult>& base,
                                                            int jobs, const std::atomic<bool>* stop = nullptr,
                                                            const std::function<void(const std::string&)>& on_run = {});

}  // namespace vbi
