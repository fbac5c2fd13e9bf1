#include "json_text.hpp"
#include "vbi/output/mechanism_output.hpp"

#include <cmath>

#include <fmt/format.h>

#include "vbi/mbd/dynamics.hpp"
#include "vbi/mbd/partition.hpp"
#include "vbi/version.hpp"

namespace vbi {
namespace {

using mbd::Vec2;
using Q = MechanismQuantity;

using detail::Json;

Json coordinate_list(const mbd::Model& model, const std::vector<Eigen::Index>& indices) {
  Json out = Json::array();
  for (const Eigen::Index k : indices) out.push_back(mbd::coordinate_name(model, k));
  return out;
}

const Extreme& abs_max(const MechanismProbeSummary& p) {
  return std::abs(p.max.value) >= std::abs(p.min.value) ? p.max : p.min;
}

bool uses_body(Q q) { return q != Q::ConstraintResidual; }
bool uses_joint(Q q) { return q == Q::ReactionX || q == Q::ReactionY || q == Q::ReactionMoment; }

Json probe_json(const MechanismProbeSummary& p, const mbd::Model& model, bool sampled) {
  const Extreme& am = abs_max(p);
  const Q q = p.probe.quantity;
  Json j;
  j["quantity"] = to_string(q);
  j["unit"] = unit_of(q);
  j["body"] = uses_body(q) ? Json(model.bodies[static_cast<std::size_t>(p.probe.body)].name) : Json(nullptr);
  j["joint"] = uses_joint(q) ? Json(mbd::name_of(model.constraints[p.probe.joint])) : Json(nullptr);
  // No samples: no extremes (null, not the zeros they start from).
  const auto value = [sampled](double v) { return sampled ? Json(v) : Json(nullptr); };
  j["max"] = value(p.max.value);
  j["t_max_s"] = value(p.max.t_s);
  j["min"] = value(p.min.value);
  j["t_min_s"] = value(p.min.t_s);
  j["abs_max"] = value(std::abs(am.value));
  j["t_abs_max_s"] = value(am.t_s);
  return j;
}

Json partition_json(const MechanismRunSummary& s, const mbd::Model& model) {
  Json j;
  j["initial_independent"] = coordinate_list(model, s.initial_partition->independent);
  j["initial_dependent"] = coordinate_list(model, s.initial_partition->dependent);
  j["repartitions"] = s.repartitions.size();
  j["repartition_times_s"] = Json::array();
  j["events"] = Json::array();
  for (const mbd::RepartitionEvent& e : s.repartitions) {
    j["repartition_times_s"].push_back(e.t);
    Json event;
    event["t_s"] = e.t;
    event["reason"] = json_name(e.reason);
    event["relative_pivot_ratio"] = e.relative_pivot_ratio;
    event["newton_iterations"] = e.newton_iterations;
    event["from_independent"] = coordinate_list(model, e.from.independent);
    event["to_independent"] = coordinate_list(model, e.to.independent);
    j["events"].push_back(std::move(event));
  }
  return j;
}

Json integrator_json(const MechanismRunSummary& s, const MultibodyCase& mechanism) {
  const bool partitioned = s.method == MechanismMethod::Partitioned;
  Json j;
  j["method"] = partitioned ? "cvode_adams" : "ida_bdf";
  j["rtol"] = partitioned ? mechanism.solver.partitioned.integrator.rtol : mechanism.solver.ggl.integrator.rtol;
  j["atol"] = partitioned ? mechanism.solver.partitioned.integrator.atol : mechanism.solver.ggl.integrator.atol;
  // simulate_ggl reports no statistics: their keys are there all the same, with null values.
  const IntegratorStats st = s.stats.value_or(IntegratorStats{});
  Json stats;
  stats["steps"] = st.steps;
  stats["rhs_evaluations"] = st.rhs_evaluations;
  stats["nonlinear_iterations"] = st.nonlinear_iterations;
  stats["nonlinear_failures"] = st.nonlinear_failures;
  stats["error_test_failures"] = st.error_test_failures;
  stats["restarts"] = st.restarts;
  stats["max_order"] = st.max_order_used;
  stats["last_order"] = st.last_order;
  stats["last_step_s"] = st.last_step;
  for (const auto& item : stats.items()) j[item.key()] = s.stats ? item.value() : Json(nullptr);
  return j;
}

}  // namespace

const char* json_name(mbd::RepartitionReason reason) {
  switch (reason) {
    case mbd::RepartitionReason::IllConditioned: return "ill_conditioned";
    case mbd::RepartitionReason::SlowNewton: return "slow_newton";
    case mbd::RepartitionReason::NewtonFailed: return "newton_failed";
  }
  return "?";
}

std::vector<std::string> mechanism_history_columns(const std::vector<MechanismProbe>& probes) {
  std::vector<std::string> columns{"t_s"};
  for (const auto& p : probes) columns.push_back(fmt::format("{}_{}", p.name, unit_of(p.quantity)));
  return columns;
}

void record_mechanism_samples(const MultibodyCase& mechanism, const std::vector<mbd::Sample>& samples,
                              HistorySink* history, MechanismRunSummary& summary) {
  if (summary.probes.size() != mechanism.probes.size()) {
    summary.probes.clear();
    for (const auto& p : mechanism.probes) summary.probes.push_back({p, {}, {}});
  }
  std::vector<double> row;
  for (const mbd::Sample& s : samples) {
    const std::vector<double> values = mechanism_probe_values(mechanism.model, mechanism.probes, s);
    const bool first = summary.samples == 0;
    for (std::size_t i = 0; i < values.size(); ++i) {
      MechanismProbeSummary& p = summary.probes[i];
      if (first || values[i] > p.max.value) p.max = {values[i], s.t};
      if (first || values[i] < p.min.value) p.min = {values[i], s.t};
    }
    if (history != nullptr) {
      row.assign(1, s.t);
      row.insert(row.end(), values.begin(), values.end());
      history->row(row);
    }
    summary.max_position_residual = std::max(summary.max_position_residual, s.position_residual);
    summary.max_velocity_residual = std::max(summary.max_velocity_residual, s.velocity_residual);
    summary.t_reached_s = s.t;
    ++summary.samples;
  }
}

std::string mechanism_summary_json(const MechanismRunSummary& s, const MultibodyCase& mechanism, const CaseInfo& info) {
  const mbd::Model& model = mechanism.model;
  const bool partitioned = s.method == MechanismMethod::Partitioned;
  Json j;
  j["vbi_version"] = version();
  j["kind"] = "mechanism";
  j["status"] = to_string(s.status);
  j["message"] = s.message;
  j["case"] = detail::case_json(info);
  j["method"] = name_of(mechanism_method_names, s.method);
  j["t_end_s"] = s.t_end_s;
  j["t_reached_s"] = s.t_reached_s;
  j["output_interval_s"] = s.output_interval_s;
  j["samples"] = s.samples;
  const Eigen::Index n = mbd::coordinate_count(model);
  const Eigen::Index m = mbd::constraint_count(model);
  j["model"]["bodies"] = Json::array();
  for (const auto& body : model.bodies) j["model"]["bodies"].push_back(body.name);
  j["model"]["coordinates"] = n;
  j["model"]["constraint_equations"] = m;
  j["model"]["degrees_of_freedom"] = n - m;
  j["probes"] = Json::object();
  for (const MechanismProbeSummary& p : s.probes) j["probes"][p.probe.name] = probe_json(p, model, s.samples > 0);
  const mbd::ProjectionReport& pr = s.initial_projection;
  j["projection"]["position_correction_norm"] = pr.position_correction_norm;
  j["projection"]["velocity_correction_norm"] = pr.velocity_correction_norm;
  j["projection"]["newton_iterations"] = pr.newton.iterations;
  j["partition"] = partitioned && s.initial_partition ? partition_json(s, model) : Json(nullptr);
  // The dependent positions are solved to the Newton tolerance only by the partitioned method.
  j["constraints"]["max_position_residual"] = s.max_position_residual;
  j["constraints"]["max_velocity_residual"] = s.max_velocity_residual;
  j["constraints"]["newton_tolerance"] =
      partitioned ? Json(mechanism.solver.partitioned.newton.tolerance) : Json(nullptr);
  j["integrator"] = integrator_json(s, mechanism);
  j["wall_time_s"] = s.wall_time_s;
  return detail::json_text(j);
}

}  // namespace vbi
