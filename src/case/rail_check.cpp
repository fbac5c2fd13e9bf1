// The EN 1991-2 §6.4.6 check of a [rail] case, shared by vbi rail (apps/vbi/rail_command.cpp:
// records, --resume, the files) and vbi.rail (apps/python).
//
// Every train of [rail] crosses at every speed of the grid as moving axle forces, solved by
// the exact modal method on one modal basis: the beam (with the code's damping), the deck
// probes (acceleration with the EN 1990 cut-off, deflection with the static correction) and
// the reduction are the same for every run, so the basis is built once for the whole check.

#include "vbi/case/rail_check.hpp"
#include "vbi/case/rail_error_estimate.hpp"

#include "rail_interaction.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <system_error>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "vbi/beam/moment_influence_line.hpp"
#include "vbi/beam/mode_cutoff.hpp"
#include "vbi/beam/modes.hpp"
#include "vbi/beam/static_response.hpp"
#include "vbi/case/case_error.hpp"
#include "vbi/case/load_case.hpp"
#include "vbi/rail/damping.hpp"
#include "vbi/rail/dynamic_factors.hpp"
#include "vbi/rail/hslm.hpp"
#include "vbi/rail/lm71.hpp"
#include "vbi/rail/static_train.hpp"
#include "vbi/version.hpp"

namespace vbi {

namespace {
using Json = nlohmann::ordered_json;  // keys in the order they are set
}  // namespace

namespace {

std::string csv_num(double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : "nan"; }



/// The influence lines' samples: every 1/16 of the shortest element, from 0 to L.
int influence_samples(const BeamModel& beam) {
  double h = beam.length_m();
  for (const auto& e : beam.elements()) h = std::min(h, e.length_m);
  return static_cast<int>(std::ceil(beam.length_m() / (h / 16)));
}

/// α · LM71 at each deck point: the influence line of w(x_p) (Maxwell: w at s due to a unit
/// downward force at x_p), sampled at 1/16 of the shortest element, into lm71_extreme.
std::vector<double> lm71_deflections(const BeamModel& beam, const std::vector<double>& deck, double alpha) {
  const int samples = influence_samples(beam);
  const double step = beam.length_m() / samples;
  std::vector<double> out;
  for (double x : deck) {
    StaticLoadCase unit;
    unit.point_loads.push_back({x, 0.0, -1.0, 0.0});
    const StaticResponse r = solve_static(beam, unit);
    std::vector<double> eta;
    for (int i = 0; i <= samples; ++i) eta.push_back(beam.interpolate(std::min(i * step, beam.length_m()), r.active)(1));
    out.push_back(lm71_extreme(eta, step, alpha));
  }
  return out;
}

/// The speeds of the check: the grid, refined (unless the user gave a count) at v = f_k D / i
/// for every counted mode k, since a continuous deck's peak may come from its second or third
/// mode rather than the first.
std::vector<double> speed_grid(const RailCheckSpec& r, const std::vector<double>& counted_Hz,
                               std::vector<double>& resonances) {
  std::vector<double> v;
  const double max_step = 2.5 / 3.6;  // 2.5 km/h
  double from = r.speed_from_m_per_s.value_or(40.0);
  double to = r.speed_to_m_per_s.value_or(1.2 * r.max_line_speed_m_per_s);
  if (to < from) to = from;
  int count = r.speed_count;
  if (count == 0) {
    // The case reader refused a max_line_speed whose grid exceeds rail_max_speeds (read_rail).
    const double estimate = std::ceil((to - from) / max_step - 1e-9) + 1;
    count = static_cast<int>(std::clamp(estimate, 1.0, static_cast<double>(rail_max_speeds)));
  }
  for (int i = 0; i < count; ++i) v.push_back(count == 1 ? from : from + (to - from) * i / (count - 1));
  for (const Train& t : r.trains) {
    const auto& D = t.regular_spacing_m;  // HSLM-A: D; HSLM-B: d; a file's train: unknown
    if (!D) continue;
    for (double f : counted_Hz) {
      for (int i = 1; i <= 6; ++i) {
        const double vi = f * *D / i;
        if (vi >= from - 1e-9 && vi <= to + 1e-9) resonances.push_back(vi);
      }
    }
  }
  std::sort(resonances.begin(), resonances.end());
  resonances.erase(std::unique(resonances.begin(), resonances.end(), [](double a, double b) { return b - a < 1e-9 * b; }),
                   resonances.end());
  if (r.speed_count == 0) v.insert(v.end(), resonances.begin(), resonances.end());  // refined near resonance
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end(), [](double a, double b) { return std::abs(a - b) < 1e-9 * b; }), v.end());
  return v;
}
}  // namespace

RailSetup setup_rail(CaseSpec spec, const std::atomic<bool>* stop) {
  RailSetup s;
  const RailCheckSpec& r = *spec.rail;
  double longest = 0.0;
  for (const auto& span : spec.beam.spans) longest = std::max(longest, span.length_m);
  s.span_for_damping_m = longest;
  s.determinant_length_m = r.determinant_length_m.value_or(longest);
  // The undamped modes: f₁, f₃ and the cut-off, then the damping that the code assigns.
  {
    BeamDescription undamped = spec.beam;
    undamped.rayleigh.reset();
    undamped.modal_damping.reset();
    const BeamModel plain = BeamModel::build(undamped);
    ModeOptions mo;
    mo.count = std::min(plain.active_dof_count(), 40);
    const BeamModes modes = compute_beam_modes(plain, mo, stop);
    for (int i : modes.vertical()) s.frequencies_Hz.push_back(modes.frequencies_Hz()[static_cast<std::size_t>(i)]);
  }
  if (s.frequencies_Hz.size() < 3) {
    throw CaseError(SourceLocation{spec.info.source_file, 0, 0}, "beam.elements_per_span",
                    ": the rail check needs at least 3 vertical modes (f3 sets the acceleration cut-off); refine the mesh");
  }
  s.cutoff_Hz = en1990_deck_acceleration_cutoff_Hz(s.frequencies_Hz[0], s.frequencies_Hz[2]);
  int counted = 0;
  for (double f : s.frequencies_Hz) counted += mode_within_cutoff(f, s.cutoff_Hz) ? 1 : 0;
  s.modes_counted = counted;
  s.damping_ratio = std::numeric_limits<double>::quiet_NaN();
  // The vehicle runs of the interaction trains keep the case's reduction, not the exact method's.
  s.vehicle_reduction = spec.reduction;
  if (r.bridge_type) {
    s.zeta_without_dzeta = en1991_2_damping_ratio(*r.bridge_type, longest);
    s.delta_zeta = en1991_2_interaction_damping(longest);
    s.damping_ratio = s.zeta_without_dzeta + (r.interaction_damping ? s.delta_zeta : 0.0);
    // Rayleigh damping with ζ at mode 1 and at the highest mode counted: the modes between
    // get slightly less (the safe side), none that counts gets more.
    spec.beam.modal_damping = ModalDampingRatios{1, std::max(2, counted), s.damping_ratio, s.damping_ratio};
  }
  // The probes: acceleration (modes up to the cut-off) and deflection at each deck point.
  spec.probes.clear();
  for (double x : r.deck_x_m) {
    const std::string at = fmt::format("{:g}m", x);
    spec.probes.push_back({"acc_" + at, ProbeQuantity::Acceleration, x, s.cutoff_Hz});
    spec.probes.push_back({"defl_" + at, ProbeQuantity::Deflection, x, 0.0});
  }
  // The modes above the cut-off change the deflection only quasi-statically: the static
  // correction carries them; the acceleration does not count them.
  spec.reduction.enabled = true;
  spec.reduction.mode_count = 0;
  spec.reduction.cutoff_Hz = s.cutoff_Hz;
  spec.reduction.static_correction = true;
  spec.integrator.method = IntegrationMethod::Exact;
  s.after_exit_s = spec.output.after_exit_s.value_or(2.0 / s.frequencies_Hz[0]);
  s.beam = std::make_shared<const BeamModel>(BeamModel::build(spec.beam));
  const std::vector<double> counted_Hz(s.frequencies_Hz.begin(), s.frequencies_Hz.begin() + counted);
  s.speeds_m_per_s = speed_grid(r, counted_Hz, s.resonance_speeds_m_per_s);
  s.lm71_defl_m = lm71_deflections(*s.beam, r.deck_x_m, r.lm71_alpha);
  // The bending moment at the deck probes: its influence line, α · LM71 on it, and later
  // each train standing on it (y_stat of the moment).
  const int samples = influence_samples(*s.beam);
  s.il_step_m = s.beam->length_m() / samples;
  std::vector<double> at;
  for (int i = 0; i <= samples; ++i) at.push_back(std::min(i * s.il_step_m, s.beam->length_m()));
  try {
    for (double x : r.deck_x_m) {
      s.moment_il.push_back(bending_moment_influence_line(*s.beam, x, at));
      s.lm71_moment_Nm.push_back(lm71_extreme(s.moment_il.back(), s.il_step_m, r.lm71_alpha));
    }
  } catch (const BeamError& e) {
    s.moment_il.clear();
    s.lm71_moment_Nm.clear();
    s.moment_note = e.what();
  }
  // The moment in every run, where it has a line and is asked for (the beam does not change).
  if (r.dynamic_moment && !s.moment_il.empty()) {
    for (double x : r.deck_x_m) spec.probes.push_back({fmt::format("moment_{:g}m", x), ProbeQuantity::Moment, x, 0.0});
  }
  s.spec = std::move(spec);
  if (!s.spec.rail->interaction_trains.empty()) detail::setup_rail_interaction(s, counted);  // (spec was moved)
  return s;
}


SimulationSpec rail_point_simulation(const RailSetup& s, const Train& train, double speed) {
  CaseSpec c = s.spec;
  MovingLoadSpec load;
  load.kind = MovingSystemKind::Forces;
  load.path.speed_m_per_s = speed;
  load.forces = train.moving_forces();
  c.load = std::move(load);
  c.output.after_exit_s = s.after_exit_s;
  c.output.samples = 1;  // no history is written: the extremes come from the closed form
  return make_simulation(c, s.beam);  // every train and speed shares the check's beam
}

/// A run's record hash: the case as loaded (its text, overrides and the bytes of the files it
/// reads: CaseInfo::content_hash), the train's axles and the speed.
std::string rail_point_hash(const CaseInfo& info, const Train& train, double speed) {
  std::string axles = fmt::format("rail point: {} at {:.17g} m/s:", train.name, speed);
  for (const auto& a : train.axles) axles += fmt::format(" {:.17g}/{:.17g}", a.behind_first_m, a.force_N);
  return case_content_hash(info.content_hash, {axles});
}

RailPoint run_rail_point(const RailSetup& s, const ExactModalBasis& basis, const Train& train, double speed,
                         const std::atomic<bool>* stop) {
  RailPoint p;
  try {
    const RunSummary r = run_exact(rail_point_simulation(s, train, speed), basis, nullptr, stop);
    p.status = to_string(r.status);
    p.message = r.message;
    double acc = 0.0, defl = 0.0;
    for (const auto& probe : r.probes) {
      const double peak = std::max(std::abs(probe.max.value), std::abs(probe.min.value));
      if (probe.probe.quantity == ProbeQuantity::Acceleration) acc = std::max(acc, peak);
      if (probe.probe.quantity == ProbeQuantity::Moment) p.moment.push_back(peak);
      if (probe.probe.quantity == ProbeQuantity::Deflection) {
        defl = std::max(defl, peak);
        p.defl_at.push_back(peak);
        p.static_at.push_back(probe.static_extreme ? std::abs(*probe.static_extreme) : 0.0);
      }
    }
    p.acc = acc;
    p.defl = defl;
  } catch (const std::exception& e) {
    p.status = "error";
    p.message = e.what();
  }
  return p;
}

std::string rail_envelope_csv(const RailSetup& s, const std::vector<std::vector<RailPoint>>& points) {
  std::string csv = "speed_m_per_s";
  for (const Train& t : s.spec.rail->trains) csv += fmt::format(",{}_acc_m_per_s2,{}_defl_m", t.name, t.name);
  csv += '\n';
  for (std::size_t j = 0; j < s.speeds_m_per_s.size(); ++j) {
    csv += csv_num(s.speeds_m_per_s[j]);
    for (std::size_t t = 0; t < points.size(); ++t) csv += "," + csv_num(points[t][j].acc) + "," + csv_num(points[t][j].defl);
    csv += '\n';
  }
  return csv;
}


RailTrainResult rail_train_result(const RailSetup& s, const Train& train, const std::vector<RailPoint>& runs) {
  RailTrainResult r;
  for (const auto& eta : s.moment_il) r.static_moment_Nm.push_back(static_train_extreme(eta, s.il_step_m, train));
  // φ'dyn per deck probe (its largest dynamic deflection over the speeds over its own static
  // one: the static extreme does not depend on the speed), then the largest over the probes.
  const std::size_t deck = s.spec.rail->deck_x_m.size();
  std::vector<double> max_at(deck, 0.0), static_at(deck, 0.0);
  for (std::size_t j = 0; j < runs.size(); ++j) {
    const RailPoint& p = runs[j];
    if (p.status != "ok") {
      ++r.failed;
      continue;
    }
    if (p.acc > r.max_acc) r.max_acc = p.acc, r.speed_at_max_acc = s.speeds_m_per_s[j];
    if (p.defl > r.max_defl) r.max_defl = p.defl, r.speed_at_max_defl = s.speeds_m_per_s[j];
    for (std::size_t i = 0; i < std::min({deck, p.defl_at.size(), p.static_at.size()}); ++i) {
      max_at[i] = std::max(max_at[i], p.defl_at[i]);
      static_at[i] = std::max(static_at[i], p.static_at[i]);
    }
  }
  double best_ratio = 0.0;
  for (std::size_t i = 0; i < deck; ++i) {
    if (static_at[i] > 0.0 && max_at[i] / static_at[i] > best_ratio) {
      best_ratio = max_at[i] / static_at[i];
      r.static_defl = static_at[i];
    }
  }
  r.phi_dyn = best_ratio > 0.0 ? best_ratio - 1.0 : std::numeric_limits<double>::quiet_NaN();
  if (!s.spec.rail->dynamic_moment) {  // no moment in the runs: the deflection's φ'dyn, as the report says
    r.phi_dyn_moment = r.phi_dyn;
    return r;
  }
  r.max_moment_Nm.assign(r.static_moment_Nm.size(), 0.0);
  for (const RailPoint& p : runs) {
    if (p.status != "ok" || p.moment.size() != r.max_moment_Nm.size()) continue;
    for (std::size_t i = 0; i < p.moment.size(); ++i) r.max_moment_Nm[i] = std::max(r.max_moment_Nm[i], p.moment[i]);
  }
  double moment_ratio = 0.0;
  for (std::size_t i = 0; i < r.max_moment_Nm.size(); ++i) {
    if (std::abs(r.static_moment_Nm[i]) > 0.0) moment_ratio = std::max(moment_ratio, r.max_moment_Nm[i] / std::abs(r.static_moment_Nm[i]));
  }
  if (moment_ratio > 0.0) r.phi_dyn_moment = moment_ratio - 1.0;
  return r;
}

namespace {

/// The largest |α · LM71| static deflection over the deck probes.
double lm71_max(const RailSetup& s) {
  double m = 0.0;
  for (double d : s.lm71_defl_m) m = std::max(m, std::abs(d));
  return m;
}

/// (1 + φ'dyn + φ''/2) × the train's static moment against Φ₂ × α · LM71's, the largest
/// over the deck probes and where (φ'dyn: the moment's, or the deflection's without
/// dynamic_moment). NaN without moment lines.
std::pair<double, std::size_t> moment_ratio(const RailSetup& s, const RailTrainResult& x) {
  const double L = s.determinant_length_m;
  const double factor =
      1 + x.phi_dyn_moment + en1991_2_phi_irregularity(L, s.frequencies_Hz[0], s.spec.rail->max_line_speed_m_per_s) / 2;
  double best = std::numeric_limits<double>::quiet_NaN();
  std::size_t at = 0;
  for (std::size_t p = 0; p < x.static_moment_Nm.size(); ++p) {
    const double lm71 = en1991_2_phi2(L) * std::abs(s.lm71_moment_Nm[p]);
    if (!(lm71 > 0.0)) continue;
    const double ratio = factor * std::abs(x.static_moment_Nm[p]) / lm71;
    if (!(ratio <= best)) best = ratio, at = p;
  }
  return {best, at};
}

/// Per train: its peaks, the speeds they are at, its static deflection and moments, φ'dyn and
/// its failed runs.
Json trains_json(const RailSetup& s, const std::vector<RailTrainResult>& results) {
  const RailCheckSpec& r = *s.spec.rail;
  Json trains = Json::object();
  for (std::size_t t = 0; t < results.size(); ++t) {
    const RailTrainResult& x = results[t];
    Json& j = trains[r.trains[t].name];
    j["max_acc_m_per_s2"] = x.max_acc;
    j["speed_at_max_acc_m_per_s"] = x.speed_at_max_acc;
    j["max_defl_m"] = x.max_defl;
    j["speed_at_max_defl_m_per_s"] = x.speed_at_max_defl;
    j["static_defl_m"] = x.static_defl;
    j["phi_dyn"] = x.phi_dyn;
    j["static_moment_Nm"] = x.static_moment_Nm;  // per deck probe; [] with a continuous foundation
    j["max_moment_Nm"] = x.max_moment_Nm;
    j["phi_dyn_moment"] = x.phi_dyn_moment;
    j["moment_ratio_Phi2"] = moment_ratio(s, x).first;
    j["runs_not_ok"] = x.failed;
    if (is_hslm_b(r.trains[t].name)) {  // its N and d were the user's reading of Figure 6.13
      j["point_forces"] = r.trains[t].axles.size();
      j["spacing_m"] = *r.trains[t].regular_spacing_m;
    }
  }
  return trains;
}

/// The static side: Φ₂, Φ₃, φ'' and α · LM71's deflection with them.
Json static_json(const RailSetup& s) {
  const RailCheckSpec& r = *s.spec.rail;
  const double L = s.determinant_length_m;
  Json j;
  j["determinant_length_m"] = L;
  j["Phi2"] = en1991_2_phi2(L);
  j["Phi3"] = en1991_2_phi3(L);
  j["phi_irregularity"] = en1991_2_phi_irregularity(L, s.frequencies_Hz[0], r.max_line_speed_m_per_s);
  j["phi_irregularity_speed_m_per_s"] = r.max_line_speed_m_per_s;
  j["lm71_alpha"] = r.lm71_alpha;
  j["lm71_defl_m"] = lm71_max(s);
  j["phi2_lm71_defl_m"] = en1991_2_phi2(L) * lm71_max(s);
  j["phi3_lm71_defl_m"] = en1991_2_phi3(L) * lm71_max(s);
  j["lm71_moment_Nm"] = s.lm71_moment_Nm;  // per deck probe, sagging +
  if (!s.moment_note.empty()) j["moment_note"] = s.moment_note;
  return j;
}
}  // namespace

std::string rail_summary_json(const RailSetup& s, const std::vector<RailTrainResult>& results, double wall_s,
                              bool interrupted, const std::vector<RailInteractionResult>& interaction,
                              const RailErrorEstimate* estimate) {
  const RailCheckSpec& r = *s.spec.rail;
  const double limit = en1990_deck_acceleration_limit_m_per_s2(r.ballasted);
  double worst = 0.0;
  std::string worst_train;
  int failed = 0;
  for (std::size_t t = 0; t < results.size(); ++t) {
    failed += results[t].failed;
    if (results[t].max_acc > worst) worst = results[t].max_acc, worst_train = r.trains[t].name;
  }
  const bool complete = failed == 0 && !interrupted;
  Json j;
  j["vbi_version"] = version();
  j["status"] = interrupted ? "interrupted" : failed ? "failed" : "ok";
  j["case"]["file"] = s.spec.info.source_file;
  j["case"]["title"] = s.spec.info.title;
  j["case"]["hash"] = s.spec.info.content_hash;  // with the bytes of the files it reads
  j["case"]["inputs"] = Json::array();
  for (const CaseInput& in : s.spec.info.inputs) {
    j["case"]["inputs"].push_back({{"key", in.key}, {"path", in.path}, {"hash", in.content_hash}});
  }
  const std::size_t listed = std::min<std::size_t>(s.frequencies_Hz.size(), 10);
  j["frequencies_Hz"] = std::vector<double>(s.frequencies_Hz.begin(), s.frequencies_Hz.begin() + listed);
  j["acceleration_cutoff_Hz"] = s.cutoff_Hz;
  j["acceleration_modes_counted"] = s.modes_counted;
  j["acceleration_modes_Hz"] = std::vector<double>(s.frequencies_Hz.begin(), s.frequencies_Hz.begin() + s.modes_counted);
  j["damping_ratio"] = s.damping_ratio;
  j["damping_source"] = r.bridge_type ? fmt::format("EN 1991-2 Table 6.6, {}, L = {:g} m{}", to_string(*r.bridge_type),
                                                    s.span_for_damping_m, r.interaction_damping ? ", plus delta zeta" : "")
                                      : std::string("[beam.damping]");
  j["track"] = r.ballasted ? "ballasted" : "direct";
  j["acceleration_limit_m_per_s2"] = limit;
  j["max_acc_m_per_s2"] = worst;
  j["governing_train"] = worst_train;
  j["verdict"] = !complete ? "incomplete" : worst <= limit ? "pass" : "fail";
  j["margin_m_per_s2"] = limit - worst;
  j["utilisation"] = worst / limit;
  j["speeds"]["count"] = s.speeds_m_per_s.size();
  j["speeds"]["from_m_per_s"] = s.speeds_m_per_s.front();
  j["speeds"]["to_m_per_s"] = s.speeds_m_per_s.back();
  j["resonance_speeds_m_per_s"] = s.resonance_speeds_m_per_s;
  j["deck_x_m"] = r.deck_x_m;
  j["static"] = static_json(s);
  j["trains"] = trains_json(s, results);
  if (estimate != nullptr) {
    for (std::size_t t = 0; t < results.size() && t < estimate->trains.size(); ++t) {
      const RailTrainError& e = estimate->trains[t];
      Json& train = j["trains"][r.trains[t].name];
      train["error_estimate"] = {{"max_acc_m_per_s2", e.max_acc.error}, {"max_defl_m", e.max_defl.error},
                                 {"phi_dyn", e.phi_dyn.error}};
      train["extrapolated"] = {{"max_acc_m_per_s2", e.max_acc.extrapolated}, {"max_defl_m", e.max_defl.extrapolated},
                               {"phi_dyn", e.phi_dyn.extrapolated}};
    }
    Json& e = j["error_estimate"];
    e["elements_per_span"] = estimate->elements_per_span;
    e["observed_order"] = estimate->order.observed ? Json(*estimate->order.observed) : Json(nullptr);
    e["order"] = estimate->order.order;
    e["order_source"] = order_source(estimate->order, estimate->elements_per_span.size());
    e["max_acc_m_per_s2"] = estimate->max_acc.error;
    e["max_acc_extrapolated_m_per_s2"] = estimate->max_acc.extrapolated;
    // The verdict stands when the margin to the limit is larger than the peak's error.
    e["verdict_holds_within_error"] = std::abs(limit - worst) > estimate->max_acc.error;
    e["covers"] = "the moving-force trains; interaction trains are not rerun";
    e["refined_runs"] = estimate->refined_runs;
    e["wall_time_s"] = estimate->wall_time_s;
  }
  j["runs"] = s.speeds_m_per_s.size() * results.size();
  if (!s.interaction.empty()) {  // the real trains as vehicles (docs/rail.md, "The interaction model")
    j["interaction"] = detail::rail_interaction_json(s, interaction);
    j["interaction_runs"] = s.speeds_m_per_s.size() * s.interaction.size();
  }
  j["wall_time_s"] = wall_s;
  // Non-finite numbers come out as null; bytes that are not UTF-8 (a file name) as U+FFFD.
  return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

namespace {

/// The report's bending-moment table: α · LM71 and each train's static moment at the deck
/// probes from their influence lines, with the moment's φ'dyn (or the deflection's).
std::string moment_section(const RailSetup& s, const std::vector<RailTrainResult>& results) {
  const RailCheckSpec& r = *s.spec.rail;
  std::string m = "\n### Bending moment\n\n";
  if (s.moment_il.empty()) return m + fmt::format("Not computed: {}.\n", s.moment_note);
  const double phi_irr = en1991_2_phi_irregularity(s.determinant_length_m, s.frequencies_Hz[0], r.max_line_speed_m_per_s);
  m += "At each deck probe, from its influence line (sagging +): α · LM71 (α = " + fmt::format("{:g}", r.lm71_alpha) + ") ";
  for (std::size_t p = 0; p < r.deck_x_m.size(); ++p) {
    m += fmt::format("{}{:.1f} kN m at x = {:g} m", p ? ", " : "", s.lm71_moment_Nm[p] / 1e3, r.deck_x_m[p]);
  }
  if (r.dynamic_moment) {
    m += ". Each train's largest dynamic moment over the speeds, its static moment (the train standing on the line), "
         "φ'dyn of the moment (max |M_dyn / M_stat| − 1 over the probes, §6.4.6.5), and (1 + φ'dyn + φ''/2) × the static "
         "moment against Φ₂ × LM71 at the probe where the ratio is largest:\n\n";
  } else {
    m += ". With dynamic_moment = false the runs give no moment: φ'dyn below is the deflection's, applied to each "
         "train's static moment, against Φ₂ × LM71 at the probe where the ratio is largest:\n\n";
  }
  m += "| train | max dynamic (kN m) | static (kN m) | φ'dyn | at x (m) | × (1 + φ'dyn + φ''/2) (kN m) | / (Φ₂ × LM71) |\n"
       "|---|---:|---:|---:|---:|---:|---:|\n";
  for (std::size_t t = 0; t < results.size(); ++t) {
    const RailTrainResult& x = results[t];
    const auto [ratio, p] = moment_ratio(s, x);
    const double factor = 1 + x.phi_dyn_moment + phi_irr / 2;
    const std::string dynamic = p < x.max_moment_Nm.size() ? fmt::format("{:.1f}", x.max_moment_Nm[p] / 1e3) : "—";
    m += fmt::format("| {} | {} | {:.1f} | {:.3f} | {:g} | {:.1f} | {:.3f} |\n", r.trains[t].name, dynamic,
                     x.static_moment_Nm[p] / 1e3, x.phi_dyn_moment, r.deck_x_m[p], factor * x.static_moment_Nm[p] / 1e3,
                     ratio);
  }
  return m;
}
}  // namespace

std::string rail_report_md(const RailSetup& s, const std::vector<RailTrainResult>& results, RailFigures figures,
                           const std::vector<RailInteractionResult>& interaction, const RailErrorEstimate* estimate) {
  const RailCheckSpec& r = *s.spec.rail;
  const double limit = en1990_deck_acceleration_limit_m_per_s2(r.ballasted);
  const double L = s.determinant_length_m;
  const double f1 = s.frequencies_Hz[0];
  double worst = 0.0;
  std::size_t worst_t = 0;
  for (std::size_t t = 0; t < results.size(); ++t) {
    if (results[t].max_acc > worst) worst = results[t].max_acc, worst_t = t;
  }
  std::string m;
  m += fmt::format("# Dynamic check to EN 1991-2 §6.4.6: {}\n\n", s.spec.info.title);
  m += fmt::format("Case `{}` (hash {}), vbi {}.\n\n", s.spec.info.source_file, s.spec.info.content_hash, version());
  m += "## Verdict\n\n";
  m += fmt::format("The peak deck acceleration is **{:.3f} m/s²** ({} at {:.1f} km/h) against the limit of {:.1f} m/s² "
                   "for {} track (EN 1990 A2.4.4.2.1): **{}**, utilisation {:.0f} %.\n\n",
                   worst, r.trains[worst_t].name, results[worst_t].speed_at_max_acc * 3.6, limit,
                   r.ballasted ? "ballasted" : "direct-fastening", worst <= limit ? "passes" : "fails", 100 * worst / limit);
  if (estimate != nullptr) {
    const QuantityError& e = estimate->max_acc;
    m += fmt::format("Its estimated discretisation error (the check again on {} elements a span, order {:.3g}{}) is "
                     "±{:.2g} m/s² (extrapolated peak {:.4f} m/s²): the verdict {} within it.\n\n",
                     fmt::join(std::vector<int>(estimate->elements_per_span.begin() + 1, estimate->elements_per_span.end()), " and "),
                     estimate->order.order, estimate->order.order_observed ? ", observed" : "", e.error, e.extrapolated,
                     std::abs(limit - worst) > e.error ? "holds" : "does not hold");
  }
  m += "## Bridge and method\n\n";
  m += "| quantity | value |\n|---|---|\n";
  m += fmt::format("| spans | {} |\n", [&] {
    std::string spans;
    for (const auto& span : s.spec.beam.spans) spans += (spans.empty() ? "" : " + ") + fmt::format("{:g} m", span.length_m);
    return spans;
  }());
  m += fmt::format("| f₁, f₂, f₃ | {:.3f}, {:.3f}, {:.3f} Hz |\n", s.frequencies_Hz[0], s.frequencies_Hz[1], s.frequencies_Hz[2]);
  m += fmt::format("| acceleration cut-off max(30 Hz, 1.5 f₁, f₃) | {:.2f} Hz |\n", s.cutoff_Hz);
  m += fmt::format("| modes counted in the acceleration (f ≤ cut-off, relative tolerance {:g}) | {}: {} Hz |\n",
                   cutoff_relative_tolerance, s.modes_counted, [&] {
                     std::string list;
                     for (int k = 0; k < s.modes_counted; ++k) {
                       list += fmt::format("{}{:.3f}", k ? ", " : "", s.frequencies_Hz[static_cast<std::size_t>(k)]);
                     }
                     return list;
                   }());
  if (std::isfinite(s.damping_ratio)) {
    m += fmt::format("| damping ζ (Table 6.6, {}, L = {:g} m{}) | {:.3f} % |\n", to_string(*r.bridge_type),
                     s.span_for_damping_m, r.interaction_damping ? ", plus Δζ" : "", 100 * s.damping_ratio);
  } else {
    m += "| damping | as given in [beam.damping] |\n";
  }
  m += fmt::format("| speeds | {} from {:.1f} to {:.1f} km/h |\n", s.speeds_m_per_s.size(), s.speeds_m_per_s.front() * 3.6,
                   s.speeds_m_per_s.back() * 3.6);
  m += fmt::format("| runs | {} (moving axle forces, exact modal solution of the FE beam) |\n\n",
                   s.speeds_m_per_s.size() * results.size());
  m += "## Trains\n\n";
  m += "| train | axles | max acc (m/s²) | at (km/h) | max deflection (mm) | static (mm) | φ'dyn |\n|---|---:|---:|---:|---:|---:|---:|\n";
  for (std::size_t t = 0; t < results.size(); ++t) {
    const RailTrainResult& x = results[t];
    m += fmt::format("| {} | {} | {:.3f} | {:.1f} | {:.3f} | {:.3f} | {:.3f} |\n", r.trains[t].name, r.trains[t].axles.size(),
                     x.max_acc, x.speed_at_max_acc * 3.6, 1e3 * x.max_defl, 1e3 * x.static_defl, x.phi_dyn);
  }
  for (const Train& t : r.trains) {
    if (!is_hslm_b(t.name)) continue;
    m += fmt::format("\nHSLM-B: {} point forces of 170 kN at d = {:.3f} m, as the case gives them (`hslm_b`), read from "
                     "EN 1991-2 Figure 6.13 for the span.\n",
                     t.axles.size(), *t.regular_spacing_m);
  }
  if (figures == RailFigures::Linked) {
    m += "\n![Deck acceleration against speed](rail_acceleration.png)\n\n";
    m += "![Envelope of the trains](rail_envelope.png)\n\n";
  } else if (figures == RailFigures::HowToMake) {
    // No links to files that are not there: how to draw them instead.
    m += "\nFigures (deck acceleration against speed, the trains' envelope) were not drawn: matplotlib was not found. "
         "Install it (`apt-get install python3-matplotlib`) and run `vbi plot` on this directory; it writes "
         "`rail_acceleration.png` and `rail_envelope.png`, which this report would show.\n\n";
  } else {
    m += "\nFigures: `vbi rail CASE -o DIR` draws them (matplotlib), or `vbi plot DIR` on its directory.\n\n";
  }
  if (!s.resonance_speeds_m_per_s.empty()) {
    m += "Resonance speeds v = f_k D / i of the counted modes k (HSLM-B: f_k d / i), i = 1 … 6, inside the speed range "
         "(added to the grid, marked in the figures): ";
    for (std::size_t i = 0; i < s.resonance_speeds_m_per_s.size(); ++i) {
      m += fmt::format("{}{:.1f}", i ? ", " : "", s.resonance_speeds_m_per_s[i] * 3.6);
    }
    m += " km/h.\n\n";
  }
  m += "## Static side (§6.4.5.2, Annex C)\n\n";
  const double phi2 = en1991_2_phi2(L), phi3 = en1991_2_phi3(L);
  const double phi_irr = en1991_2_phi_irregularity(L, f1, r.max_line_speed_m_per_s);
  m += fmt::format("With LΦ = {:g} m: Φ₂ = {:.3f} (carefully maintained track), Φ₃ = {:.3f}; φ'' = {:.4f} (Annex C, "
                   "n₀ = f₁, v = {:.1f} km/h). The code compares (1 + φ'dyn + φ''/2) × HSLM with Φ × LM71:\n\n",
                   L, phi2, phi3, phi_irr, r.max_line_speed_m_per_s * 3.6);
  const double lm71 = lm71_max(s);
  m += "### Deflection\n\n";
  m += fmt::format("α · LM71 (α = {:g}) deflects the deck by {:.3f} mm statically (its influence line, the distributed "
                   "part only where unfavourable): Φ₂ × LM71 = {:.3f} mm, Φ₃ × LM71 = {:.3f} mm.\n\n",
                   r.lm71_alpha, 1e3 * lm71, 1e3 * phi2 * lm71, 1e3 * phi3 * lm71);
  m += "| train | 1 + φ'dyn + φ''/2 | × HSLM static (mm) | / (Φ₂ × LM71) |\n|---|---:|---:|---:|\n";
  for (std::size_t t = 0; t < results.size(); ++t) {
    const double factor = 1 + results[t].phi_dyn + phi_irr / 2;
    const double hslm = factor * results[t].static_defl;
    m += fmt::format("| {} | {:.3f} | {:.3f} | {:.3f} |\n", r.trains[t].name, factor, 1e3 * hslm, hslm / (phi2 * lm71));
  }
  m += "\nA ratio above 1 means the HSLM dynamic effect governs over Φ₂ × LM71 for the deflection (§6.4.6.5(3)).\n";
  m += moment_section(s, results);
  if (!s.interaction.empty()) m += detail::rail_interaction_report(s, interaction);
  m += "\nFiles: `envelope.csv` (speed, then each train's peak acceleration and deflection), `summary.json`.\n";
  return m;
}

std::size_t rail_point_count(const RailSetup& s) {
  return s.speeds_m_per_s.size() * (s.spec.rail->trains.size() + s.interaction.size());
}

const std::string& rail_point_train(const RailSetup& s, std::size_t k) {
  const std::size_t n = s.speeds_m_per_s.size(), hslm = n * s.spec.rail->trains.size();
  return k < hslm ? s.spec.rail->trains.at(k / n).name : s.interaction.at((k - hslm) / n).name;
}

RailCheckRuns run_rail_check(const RailSetup& s, int jobs, const std::atomic<bool>* stop, const RailRunHooks& hooks) {
  const auto& trains = s.spec.rail->trains;
  const std::size_t n_speeds = s.speeds_m_per_s.size();
  const std::size_t hslm_total = n_speeds * trains.size();
  const std::size_t real_total = n_speeds * s.interaction.size();
  const std::size_t total = hslm_total + real_total;
  const auto start = std::chrono::steady_clock::now();
  // One basis for every run: the beam, probes and reduction do not change with train or speed.
  const ExactModalBasis basis(rail_point_simulation(s, trains.front(), s.speeds_m_per_s.front()));
  const RailInteractionBases bases = rail_interaction_bases(s);
  RailCheckRuns out;
  out.points.assign(trains.size(), std::vector<RailPoint>(n_speeds));
  out.interaction_points.assign(s.interaction.size(), std::vector<RailInteractionPoint>(n_speeds));
  const auto stopped = [stop] { return stop != nullptr && stop->load(); };
  std::atomic<std::size_t> next{0}, done{0};
  auto worker = [&] {
    // The vehicle runs (seconds each) are taken first, the moving-force runs (milliseconds)
    // fill in behind them: no thread is left alone with a long run at the end.
    for (std::size_t q = next++; q < total && !stopped(); q = next++) {
      const std::size_t k = q < real_total ? hslm_total + q : q - real_total;
      if (k >= hslm_total) {
        const std::size_t m = k - hslm_total, i = m / n_speeds, j = m % n_speeds;
        std::optional<RailInteractionPoint> reused = hooks.interaction_reuse ? hooks.interaction_reuse(m) : std::nullopt;
        if (reused) {
          out.interaction_points[i][j] = std::move(*reused);
        } else {
          out.interaction_points[i][j] = run_rail_interaction_point(s, bases, i, s.speeds_m_per_s[j], stop);
          if (hooks.interaction_finished) hooks.interaction_finished(m, out.interaction_points[i][j]);
        }
      } else {
        const std::size_t t = k / n_speeds, j = k % n_speeds;
        std::optional<RailPoint> reused = hooks.reuse ? hooks.reuse(k) : std::nullopt;
        if (reused) {
          out.points[t][j] = std::move(*reused);
        } else {
          out.points[t][j] = run_rail_point(s, basis, trains[t], s.speeds_m_per_s[j], stop);
          if (hooks.finished) hooks.finished(k, out.points[t][j]);
        }
      }
      const std::size_t finished = ++done;
      if (hooks.progress) hooks.progress(finished, total, k);
    }
  };
  // At most the hardware's threads (the runs are CPU-bound) and no more than the system starts.
  const auto hardware = static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  const int wanted = std::max(1, std::min({jobs, hardware, static_cast<int>(std::min<std::size_t>(total, 1U << 20))}));
  std::vector<std::thread> threads;
  for (int i = 0; i < wanted; ++i) {
    try {
      threads.emplace_back(worker);
    } catch (const std::system_error&) {
      break;  // the ones running share the work
    }
  }
  if (threads.empty()) worker();
  for (auto& th : threads) th.join();
  out.threads = std::max<int>(1, static_cast<int>(threads.size()));
  out.interrupted = stopped();
  for (auto& row : out.points) {
    for (auto& p : row) {
      if (p.status.empty()) p = {"not_run", "interrupted before this run", NAN, NAN, {}, {}, {}};
    }
  }
  for (auto& row : out.interaction_points) {
    for (auto& p : row) {
      if (p.status.empty()) p.status = "not_run", p.message = "interrupted before this run";
    }
  }
  for (std::size_t t = 0; t < trains.size(); ++t) out.trains.push_back(rail_train_result(s, trains[t], out.points[t]));
  for (const auto& row : out.interaction_points) out.interaction.push_back(rail_interaction_result(s, row));
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace vbi
