#include "vbi/case/error_estimate_runs.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

#include "vbi/beam/beam_model.hpp"
#include "vbi/case/case_error.hpp"
#include "vbi/interrupted.hpp"
#include "vbi/simulate/vehicle_bridge_system.hpp"

namespace vbi {
namespace {

constexpr double tight_factor = 0.1;  // the tight run's rtol and atol against the case's

const ProbeSummary& probe_named(const RunSummary& run, const std::string& name, const char* which) {
  for (const ProbeSummary& p : run.probes) {
    if (p.probe.name == name) return p;
  }
  throw std::invalid_argument(fmt::format("combine_error_estimate: the {} run has no probe '{}'", which, name));
}

double abs_max_of(const ProbeSummary& p) { return std::max(std::abs(p.max.value), std::abs(p.min.value)); }

}  // namespace

ErrorEstimatePlan plan_error_estimate(const CaseSpec& spec) {
  const SourceLocation where{spec.info.source_file, 0, 0};
  if (spec.mechanism || spec.beam.spans.empty()) {
    throw CaseError(where, "output.error_estimate", ": a case without a beam has no mesh to refine");
  }
  if (spec.vehicles && spec.vehicles->rigid_bridge) {
    throw CaseError(where, "output.error_estimate", ": a rigid bridge has no mesh to refine");
  }
  const bool exact = spec.integrator.method == IntegrationMethod::Exact;
  const int meshes = spec.output.error_estimate_meshes > 0 ? spec.output.error_estimate_meshes : (exact ? 3 : 2);
  ErrorEstimatePlan plan;
  const int n = spec.beam.elements_per_span;
  plan.elements_per_span.push_back(n);
  for (int k = 1; k < meshes; ++k) {
    CaseSpec refined = spec;
    refined.beam.elements_per_span = n << k;
    refined.output.error_estimate = false;
    plan.elements_per_span.push_back(refined.beam.elements_per_span);
    plan.refined.push_back(std::move(refined));
  }
  if (!exact) {
    CaseSpec tight = spec;
    tight.integrator.rtol *= tight_factor;
    tight.integrator.atol *= tight_factor;
    tight.output.error_estimate = false;
    plan.tight = std::move(tight);
  }
  return plan;
}

ErrorEstimate combine_error_estimate(const ErrorEstimatePlan& plan, const RunSummary& base,
                                     const std::vector<RunSummary>& refined, const RunSummary* tight) {
  if (refined.size() != plan.refined.size() || refined.empty()) {
    throw std::invalid_argument("combine_error_estimate: one summary per refined mesh");
  }
  if (plan.tight.has_value() != (tight != nullptr)) {
    throw std::invalid_argument("combine_error_estimate: the tight run is missing or not planned");
  }
  ErrorEstimate e;
  e.elements_per_span = plan.elements_per_span;
  e.refined_runs = static_cast<int>(refined.size()) + (tight ? 1 : 0);
  // Per probe: (base, 2N, 4N) of max, min and IF, and their scales.
  struct Values {
    std::vector<double> v;
    double scale = 1.0;
    double tight = 0.0;
  };
  std::vector<std::array<std::optional<Values>, 3>> table;
  std::vector<MeshTriple> triples;
  for (const ProbeSummary& p : base.probes) {
    std::array<std::optional<Values>, 3> row;
    const double am = abs_max_of(p);
    auto take = [&](int which, auto value_of) {
      Values x;
      x.v.push_back(value_of(p));
      for (const RunSummary& r : refined) x.v.push_back(value_of(probe_named(r, p.probe.name, "refined")));
      x.scale = which == 2 ? std::abs(x.v.front()) : am;
      x.tight = tight ? value_of(probe_named(*tight, p.probe.name, "tight")) : x.v.front();
      if (x.v.size() == 3) triples.push_back({x.v[0], x.v[1], x.v[2], x.scale});
      row[static_cast<std::size_t>(which)] = std::move(x);
    };
    take(0, [](const ProbeSummary& q) { return q.max.value; });
    take(1, [](const ProbeSummary& q) { return q.min.value; });
    const bool all_if = p.impact_factor && std::all_of(refined.begin(), refined.end(), [&](const RunSummary& r) {
                          return probe_named(r, p.probe.name, "refined").impact_factor.has_value();
                        }) && (!tight || probe_named(*tight, p.probe.name, "tight").impact_factor.has_value());
    if (all_if) take(2, [](const ProbeSummary& q) { return q.impact_factor->value; });
    table.push_back(std::move(row));
  }
  const MeshOrder order = mesh_order(triples, refined.size() + 1);
  e.observed_order = order.observed;
  e.order_observed = order.order_observed;
  e.order = order.order;
  for (std::size_t i = 0; i < base.probes.size(); ++i) {
    ProbeErrorEstimate pe;
    pe.probe = base.probes[i].probe.name;
    for (int which = 0; which < 3; ++which) {
      const auto& x = table[i][static_cast<std::size_t>(which)];
      if (!x) continue;
      const QuantityError q = quantity_error(x->v, e.order, x->tight);
      if (which == 0) pe.max = q;
      if (which == 1) pe.min = q;
      if (which == 2) pe.impact_factor = q;
    }
    e.probes.push_back(std::move(pe));
  }
  return e;
}

RunSummary run_case(const CaseSpec& spec, const std::atomic<bool>* stop) {
  const auto beam = std::make_shared<const BeamModel>(BeamModel::build(spec.beam));
  if (spec.vehicles) return run_vehicle_simulation(make_vehicle_simulation(spec, beam), nullptr, stop);
  return run_simulation(make_simulation(spec, beam), nullptr, stop);
}

ErrorEstimateOutcome run_error_estimate(const CaseSpec& spec, const RunSummary& base, const CaseRunner& run,
                                        const std::function<void(const std::string&)>& on_run) {
  const ErrorEstimatePlan plan = plan_error_estimate(spec);
  const auto start = std::chrono::steady_clock::now();
  ErrorEstimateOutcome out;
  auto one = [&](const CaseSpec& c, const std::string& label) -> std::optional<RunSummary> {
    if (on_run) on_run(label);
    RunSummary r;
    try {
      r = run(c);
    } catch (const Interrupted& e) {  // stopped while its modes were computed
      r.status = RunStatus::Interrupted;
      r.message = e.what();
    } catch (const std::exception& e) {  // a refined case its plan refuses (a limit), or a beam it cannot build
      r.status = RunStatus::Failed;
      r.message = e.what();
    }
    if (r.status != RunStatus::Ok) {
      out.status = r.status;
      out.message = fmt::format("the error estimate's run on {}: {}", label, r.message);
      return std::nullopt;
    }
    return r;
  };
  std::vector<RunSummary> refined;
  for (const CaseSpec& c : plan.refined) {
    auto r = one(c, fmt::format("{} elements a span", c.beam.elements_per_span));
    if (!r) return out;
    refined.push_back(std::move(*r));
  }
  std::optional<RunSummary> tight;
  if (plan.tight) {
    tight = one(*plan.tight, fmt::format("rtol {:g}, atol {:g}", plan.tight->integrator.rtol, plan.tight->integrator.atol));
    if (!tight) return out;
  }
  ErrorEstimate e = combine_error_estimate(plan, base, refined, tight ? &*tight : nullptr);
  if (plan.tight) e.rtol = {spec.integrator.rtol, plan.tight->integrator.rtol};
  e.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.estimate = std::move(e);
  return out;
}

}  // namespace vbi
