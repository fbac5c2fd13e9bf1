#include "json_text.hpp"
#include "vbi/output/summary_json.hpp"

#include <cmath>

#include "vbi/simulate/vehicle_spec.hpp"
#include "vbi/version.hpp"

namespace vbi {
namespace {

using detail::Json;

const Extreme& abs_max(const ProbeSummary& p) { return std::abs(p.max.value) >= std::abs(p.min.value) ? p.max : p.min; }

Json probe_json(const ProbeSummary& p) {
  const Extreme& am = abs_max(p);
  // x only where the probe reads the beam at a position (not a moving mass's or a body's state).
  const bool at_x = p.quantity == "deflection" || p.quantity == "velocity" || p.quantity == "acceleration" ||
                    p.quantity == "longitudinal" || p.quantity == "rotation";
  Json j;
  j["quantity"] = p.quantity;
  j["unit"] = p.unit;
  if (at_x) j["x_m"] = p.probe.x_m;
  if (p.cutoff_Hz) {
    j["cutoff_Hz"] = *p.cutoff_Hz;
    j["modes_counted"] = p.modes_counted;
  }
  j["max"] = p.max.value;
  j["t_max_s"] = p.max.t_s;
  j["min"] = p.min.value;
  j["t_min_s"] = p.min.t_s;
  j["abs_max"] = std::abs(am.value);
  j["t_abs_max_s"] = am.t_s;
  if (p.static_extreme) j["static_max"] = *p.static_extreme;
  if (p.impact_factor) {
    j["impact_factor"] = p.impact_factor->value;
    j["t_impact_factor_s"] = p.impact_factor->t_s;
  }
  if (p.impact_factor_total) {
    j["impact_factor_total"] = p.impact_factor_total->value;
    j["t_impact_factor_total_s"] = p.impact_factor_total->t_s;
  }
  return j;
}

Json contact_json(const RunSummary& s) {
  Json events = Json::array();
  for (const ContactEvent& e : s.events) {
    Json event;
    event["kind"] = to_string(e.kind);
    event["t_s"] = e.t_s;
    event["x_m"] = e.x_m;
    if (!e.wheel.empty()) event["wheel"] = e.wheel;
    events.push_back(std::move(event));
  }
  Json j;
  j["events"] = std::move(events);
  if (s.valid_until_s) j["valid_until_s"] = *s.valid_until_s;
  if (s.min_contact_force_N) j["min_force_N"] = *s.min_contact_force_N;
  if (s.stop_time_s) j["stop_time_s"] = *s.stop_time_s;
  return j;
}

Json integrator_json(const RunSummary& s, const IntegratorOptions& options) {
  const IntegratorStats& st = s.stats;
  Json j;
  j["method"] = to_string(options.method);
  j["rtol"] = options.rtol;
  j["atol"] = options.atol;
  j["steps"] = st.steps;
  j["rhs_evaluations"] = st.rhs_evaluations;
  j["nonlinear_iterations"] = st.nonlinear_iterations;
  j["nonlinear_failures"] = st.nonlinear_failures;
  j["error_test_failures"] = st.error_test_failures;
  j["restarts"] = st.restarts;
  j["repartitions"] = s.repartitions;
  j["max_order"] = st.max_order_used;
  j["last_order"] = st.last_order;
  j["last_step_s"] = st.last_step;
  j["error_drivers"] = Json::array();
  for (const auto& d : s.error_drivers) j["error_drivers"].push_back(Json{{"state", d.state}, {"share", d.share}});
  return j;
}

// A probe's error bar (vbi/simulate/error_estimate.hpp): the absolute errors, the meshes'
// extrapolated values, and the three parts of each error (mesh, tolerance, modes).
void add_error_estimate(const ProbeErrorEstimate& e, Json& j) {
  Json error, extrapolated, mesh, tolerance, modes;
  auto put = [&](const char* name, const QuantityError& q) {
    error[name] = q.error;
    extrapolated[name] = q.extrapolated;
    mesh[name] = q.mesh_error;
    tolerance[name] = q.tolerance_error;
    modes[name] = q.modes_error;
  };
  if (e.impact_factor) put("impact_factor", *e.impact_factor);
  put("min", e.min);
  put("max", e.max);
  j["error_estimate"] = std::move(error);
  j["extrapolated"] = std::move(extrapolated);
  j["error_parts"] = Json{{"mesh", std::move(mesh)}, {"tolerance", std::move(tolerance)}, {"modes", std::move(modes)}};
}

Json error_estimate_json(const ErrorEstimate& e) {
  Json j;
  j["elements_per_span"] = e.elements_per_span;
  j["observed_order"] = e.order.observed ? Json(*e.order.observed) : Json(nullptr);
  j["order"] = e.order.order;
  j["order_source"] = order_source(e.order, e.elements_per_span.size());
  j["rtol"] = e.rtol;
  j["covers_modes"] = e.covers_modes;
  j["refined_runs"] = e.refined_runs;
  j["wall_time_s"] = e.wall_time_s;
  return j;
}

}  // namespace

const char* to_string(BeamRepresentation representation) {
  return name_of(beam_representation_names, representation).data();
}

BeamRepresentation representation_of(const SimulationSpec& spec) {
  const bool modal = spec.reduction.enabled || spec.integrator.method == IntegrationMethod::Exact;
  return modal ? BeamRepresentation::Modal : BeamRepresentation::FiniteElements;
}

BeamRepresentation representation_of(const VehicleSimulationSpec& spec) {
  if (spec.rigid_bridge) return BeamRepresentation::Rigid;
  return spec.reduction.enabled ? BeamRepresentation::Modal : BeamRepresentation::FiniteElements;
}

std::string summary_json(const RunSummary& s, const SimulationSpec& spec, const CaseInfo& info) {
  return summary_json(s, SummaryContext{spec.t_end_s, representation_of(spec), spec.integrator}, info);
}

std::string summary_json(const RunSummary& s, const SummaryContext& spec, const CaseInfo& info) {
  Json j;
  j["vbi_version"] = version();
  j["status"] = to_string(s.status);
  j["message"] = s.message;
  j["case"] = detail::case_json(info);
  j["t_end_s"] = spec.t_end_s;
  j["t_reached_s"] = s.t_reached_s;
  j["crossing"]["start_s"] = s.crossing_start_s;
  j["crossing"]["end_s"] = s.crossing_end_s;
  j["beam"]["representation"] = to_string(spec.beam);
  j["beam"]["coordinates"] = s.beam_coordinates;
  j["beam"]["modal_frequencies_Hz"] = s.modal_frequencies_Hz;
  j["probes"] = Json::object();
  for (const ProbeSummary& p : s.probes) j["probes"][p.probe.name] = probe_json(p);
  if (s.error_estimate) {
    for (const ProbeErrorEstimate& e : s.error_estimate->probes) {
      if (j["probes"].contains(e.probe)) add_error_estimate(e, j["probes"][e.probe]);
    }
    j["error_estimate"] = error_estimate_json(*s.error_estimate);
  }
  j["contact"] = contact_json(s);
  j["integrator"] = integrator_json(s, spec.integrator);
  j["warnings"] = s.warnings;
  j["wall_time_s"] = s.wall_time_s;
  return detail::json_text(j);
}

std::vector<SummaryScalar> summary_scalars(const RunSummary& s) {
  const double nan = std::nan("");
  std::vector<SummaryScalar> out;
  for (const ProbeSummary& p : s.probes) {
    const Extreme& am = abs_max(p);
    const std::string& n = p.probe.name;
    out.push_back({n + "_max", p.max.value});
    out.push_back({n + "_min", p.min.value});
    out.push_back({n + "_abs_max", std::abs(am.value)});
    out.push_back({n + "_t_abs_max_s", am.t_s});
    out.push_back({n + "_static_max", p.static_extreme.value_or(nan)});
    out.push_back({n + "_impact_factor", p.impact_factor ? p.impact_factor->value : nan});
    out.push_back({n + "_impact_factor_total", p.impact_factor_total ? p.impact_factor_total->value : nan});
  }
  // With an error estimate: each probe's errors after its own columns above (sweep.csv).
  if (s.error_estimate) {
    for (const ProbeErrorEstimate& e : s.error_estimate->probes) {
      out.push_back({e.probe + "_impact_factor_error", e.impact_factor ? e.impact_factor->error : nan});
      out.push_back({e.probe + "_impact_factor_extrapolated", e.impact_factor ? e.impact_factor->extrapolated : nan});
      out.push_back({e.probe + "_max_error", e.max.error});
      out.push_back({e.probe + "_min_error", e.min.error});
    }
  }
  out.push_back({"valid_until_s", s.valid_until_s.value_or(nan)});
  out.push_back({"min_contact_force_N", s.min_contact_force_N.value_or(nan)});
  out.push_back({"contact_events", static_cast<double>(s.events.size())});
  out.push_back({"stop_time_s", s.stop_time_s.value_or(nan)});
  out.push_back({"steps", static_cast<double>(s.stats.steps)});
  out.push_back({"rhs_evaluations", static_cast<double>(s.stats.rhs_evaluations)});
  out.push_back({"max_order", static_cast<double>(s.stats.max_order_used)});
  out.push_back({"restarts", static_cast<double>(s.stats.restarts)});
  return out;
}

}  // namespace vbi
