#include "vbi/case/error_estimate_runs.hpp"

#include <algorithm>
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
  if (spec.reduction.enabled) {  // the modes left out are an error of their own, not the mesh's
    CaseSpec full = spec;
    full.reduction.enabled = false;
    full.output.error_estimate = false;
    plan.full_model = std::move(full);
  }
  return plan;
}

ErrorEstimate combine_error_estimate(const ErrorEstimatePlan& plan, const RunSummary& base,
                                     const std::vector<RunSummary>& refined, const RunSummary* tight,
                                     const RunSummary* full_model) {
  if (refined.size() != plan.refined.size() || refined.empty()) {
    throw std::invalid_argument("combine_error_estimate: one summary per refined mesh");
  }
  if (plan.tight.has_value() != (tight != nullptr)) {
    throw std::invalid_argument("combine_error_estimate: the tight run is missing or not planned");
  }
  if (plan.full_model.has_value() != (full_model != nullptr)) {
    throw std::invalid_argument("combine_error_estimate: the full FE run is missing or not planned");
  }
  ErrorEstimate e;
  e.elements_per_span = plan.elements_per_span;
  e.refined_runs = static_cast<int>(refined.size()) + (tight ? 1 : 0) + (full_model ? 1 : 0);
  e.covers_modes = full_model != nullptr;
  // Every quantity's values coarse to fine, at the tight tolerance and on the full FE model, and
  // where its error goes once the order (from all of them) is known.
  struct Pending {
    std::vector<double> v;
    double tight = 0.0;
    double full = 0.0;
    QuantityError* into = nullptr;
  };
  std::vector<Pending> pending;
  std::vector<MeshTriple> triples;
  e.probes.reserve(base.probes.size());  // `into` points into them
  for (const ProbeSummary& p : base.probes) {
    ProbeErrorEstimate& pe = e.probes.emplace_back();
    pe.probe = p.probe.name;
    auto take = [&](QuantityError& into, double scale, auto value_of) {
      Pending x{{value_of(p)}, 0.0, 0.0, &into};
      for (const RunSummary& r : refined) x.v.push_back(value_of(probe_named(r, p.probe.name, "refined")));
      x.tight = tight ? value_of(probe_named(*tight, p.probe.name, "tight")) : x.v.front();
      x.full = full_model ? value_of(probe_named(*full_model, p.probe.name, "full FE")) : x.v.front();
      if (x.v.size() == 3) triples.push_back({x.v[0], x.v[1], x.v[2], scale});
      pending.push_back(std::move(x));
    };
    const double am = abs_max_of(p);
    take(pe.max, am, [](const ProbeSummary& q) { return q.max.value; });
    take(pe.min, am, [](const ProbeSummary& q) { return q.min.value; });
    auto has_if = [&](const RunSummary* r, const char* which) {
      return r == nullptr || probe_named(*r, p.probe.name, which).impact_factor.has_value();
    };
    const bool all_if = p.impact_factor &&
                        std::all_of(refined.begin(), refined.end(),
                                    [&](const RunSummary& r) { return has_if(&r, "refined"); }) &&
                        has_if(tight, "tight") && has_if(full_model, "full FE");
    if (all_if) {
      take(pe.impact_factor.emplace(), std::abs(p.impact_factor->value),
           [](const ProbeSummary& q) { return q.impact_factor->value; });
    }
  }
  e.order = mesh_order(triples, refined.size() + 1);
  for (const Pending& x : pending) *x.into = quantity_error(x.v, e.order.order, x.tight, x.full);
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
  std::optional<RunSummary> full_model;
  if (plan.full_model) {
    full_model = one(*plan.full_model, "the full FE model");
    if (!full_model) return out;
  }
  ErrorEstimate e =
      combine_error_estimate(plan, base, refined, tight ? &*tight : nullptr, full_model ? &*full_model : nullptr);
  if (plan.tight) e.rtol = {spec.integrator.rtol, plan.tight->integrator.rtol};
  e.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.estimate = std::move(e);
  return out;
}

void attach_error_estimate(const CaseSpec& spec, RunSummary& summary, const CaseRunner& run,
                           const std::function<void(const std::string&)>& on_run) {
  if (!spec.output.error_estimate || summary.status != RunStatus::Ok) return;
  ErrorEstimateOutcome e = run_error_estimate(spec, summary, run, on_run);
  if (e.estimate) {
    summary.error_estimate = std::move(e.estimate);
    return;
  }
  summary.status = e.status == RunStatus::Ok ? RunStatus::Failed : e.status;
  summary.message = std::move(e.message);
}

}  // namespace vbi
