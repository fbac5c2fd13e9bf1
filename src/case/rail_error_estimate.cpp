#include "vbi/case/rail_error_estimate.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "vbi/beam/beam_model.hpp"
#include "vbi/case/case_error.hpp"
#include "vbi/interrupted.hpp"

namespace vbi {

RailErrorEstimateOutcome estimate_rail_errors(const CaseSpec& spec, const std::vector<RailTrainResult>& base, int jobs,
                                              const std::atomic<bool>* stop,
                                              const std::function<void(const std::string&)>& on_run) {
  if (!spec.rail) throw std::invalid_argument("estimate_rail_errors: the case has no [rail]");
  const auto start = std::chrono::steady_clock::now();
  const int meshes = spec.output.error_estimate_meshes > 0 ? spec.output.error_estimate_meshes : 3;
  RailErrorEstimateOutcome out;
  RailErrorEstimate e;
  e.elements_per_span.push_back(spec.beam.elements_per_span);
  std::vector<std::vector<RailTrainResult>> levels{base};
  for (int k = 1; k < meshes; ++k) {
    CaseSpec c = spec;
    c.beam.elements_per_span = spec.beam.elements_per_span << k;
    c.output.error_estimate = false;
    c.rail->interaction_trains.clear();
    const std::string label = fmt::format("{} elements a span", c.beam.elements_per_span);
    if (on_run) on_run(label);
    try {
      const RailSetup s = setup_rail(std::move(c), stop);
      RailCheckRuns runs = run_rail_check(s, jobs, stop);
      if (runs.interrupted) {
        out.interrupted = true;
        out.message = fmt::format("the error estimate's check on {} was interrupted", label);
        return out;
      }
      int failed = 0;
      for (const RailTrainResult& t : runs.trains) failed += t.failed;
      if (failed > 0) {
        out.message = fmt::format("the error estimate's check on {}: {} runs not ok", label, failed);
        return out;
      }
      e.refined_runs += static_cast<long>(s.speeds_m_per_s.size() * runs.trains.size());
      e.elements_per_span.push_back(s.spec.beam.elements_per_span);
      levels.push_back(std::move(runs.trains));
    } catch (const Interrupted&) {
      out.interrupted = true;
      out.message = fmt::format("the error estimate's check on {} was interrupted", label);
      return out;
    } catch (const std::exception& x) {  // CaseError, BeamError: the refined mesh is refused
      out.message = fmt::format("the error estimate's check on {}: {}", label, x.what());
      return out;
    }
  }
  // Per train: (peak acceleration, peak deflection, φ'dyn) on every mesh, coarse to fine; φ'dyn's
  // scale is the dynamic ratio 1 + φ'dyn it comes from.
  std::vector<std::array<std::vector<double>, 3>> values(base.size());
  std::vector<MeshTriple> triples;
  for (std::size_t t = 0; t < base.size(); ++t) {
    for (const auto& level : levels) {
      values[t][0].push_back(level.at(t).max_acc);
      values[t][1].push_back(level.at(t).max_defl);
      values[t][2].push_back(level.at(t).phi_dyn);
    }
    for (int q = 0; q < 3 && levels.size() == 3; ++q) {
      const std::vector<double>& v = values[t][static_cast<std::size_t>(q)];
      triples.push_back({v[0], v[1], v[2], q == 2 ? 1.0 + std::abs(v[0]) : std::abs(v[0])});
    }
  }
  e.order = mesh_order(triples, levels.size());
  for (const auto& v : values) {
    auto error_of = [&](std::size_t q) { return quantity_error(v[q], e.order.order, v[q].front(), v[q].front()); };
    e.trains.push_back({error_of(0), error_of(1), error_of(2)});
  }
  std::vector<double> governing;
  for (const auto& level : levels) {
    double worst = 0.0;
    for (const RailTrainResult& r : level) worst = std::max(worst, r.max_acc);
    governing.push_back(worst);
  }
  e.max_acc = quantity_error(governing, e.order.order, governing.front(), governing.front());
  e.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.estimate = std::move(e);
  return out;
}

}  // namespace vbi
