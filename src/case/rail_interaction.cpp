// The interaction model of a [rail] check (interaction_trains; docs/rail.md, "The interaction
// model"): each real train of the case crosses at every speed of the check's grid as its cars
// coupled to the deck (the modal model, vbi/simulate/modal_train.hpp, or the multibody vehicles
// of vbi run), and the same train crosses as its static axle loads (moving forces, exact method)
// without and with Δζ, so that the report sets what the interaction gives beside what the code's
// additional damping assumes.

#include "rail_interaction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "vbi/case/case_error.hpp"
#include "vbi/case/load_case.hpp"
#include "vbi/mbd/geometry.hpp"
#include "vbi/rail/dynamic_factors.hpp"
#include "vbi/simulate/vehicle_bridge_system.hpp"

namespace vbi {

namespace {

constexpr double nan_value = std::numeric_limits<double>::quiet_NaN();
// A resonance's speed window (RailInteractionResult::largest_reduction), relative.
constexpr double resonance_window = 0.05;

std::string csv_num(double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : "nan"; }

/// The x of every wheel centre of `cars` at t = 0.
std::vector<double> wheel_x(const std::vector<VehicleSpec>& cars) {
  std::vector<double> x;
  for (const VehicleSpec& v : cars) {
    for (const WheelSpec& w : v.wheels) x.push_back(v.initial.q[mbd::coordinate_index(w.body, mbd::Coordinate::X)]);
  }
  return x;
}

/// interaction_model = "multibody": the case of a vehicle run of train `i` at `speed` on the check's bridge.
CaseSpec interaction_case(const RailSetup& s, std::size_t i, double speed) {
  const RailInteractionSetup& train = s.interaction.at(i);
  CaseSpec c;
  c.info = s.spec.info;
  c.beam = s.spec.beam;
  c.reduction = s.vehicle_reduction;
  c.integrator = s.vehicle_integrator;
  c.restart_at_nodes = s.spec.restart_at_nodes;
  VehicleCase v;
  v.vehicles = train.cars;
  for (VehicleSpec& car : v.vehicles) car.speed_m_per_s = speed;
  for (std::size_t k = 0; k < v.vehicles.size(); ++k) {
    v.table.push_back(0);
    v.built.push_back(true);
  }
  for (double x : s.spec.rail->deck_x_m) {
    const std::string at = fmt::format("{:g}m", x);
    VehicleProbe acc;
    acc.beam = {"acc_" + at, ProbeQuantity::Acceleration, x, s.cutoff_Hz};  // the EN cut-off
    v.probes.push_back(acc);
    VehicleProbe defl;
    defl.beam = {"defl_" + at, ProbeQuantity::Deflection, x, 0.0};
    v.probes.push_back(defl);
  }
  for (std::size_t k = 0; k < train.cars.size(); ++k) {
    VehicleProbe body;
    body.kind = VehicleProbeKind::Body;
    body.vehicle = k;
    body.body.name = fmt::format("car{}_body_ay", k + 1);
    body.body.quantity = MechanismQuantity::Ay;
    body.body.body = train.car_body[k];
    body.beam.name = body.body.name;
    body.beam.x_m = std::nan("");
    v.probes.push_back(body);
  }
  c.vehicles = std::move(v);
  // From the start (the leading wheel before the deck) until the last wheel has left, plus
  // the check's after_exit.
  c.output.t_end_s = (s.beam->length_m() + rail_interaction_lead_in_m + train.length_m) / speed + s.after_exit_s;
  c.output.samples = 400;
  return c;
}

/// The modal interaction model of real train `t`: its cars' parameters and wheels on the beam
/// without Δζ, the deck points, the check's cut-off and after_exit.
ModalTrainSpec modal_train_spec(const RailSetup& s, const RailInteractionTrain& t) {
  // (read_rail refused rigid wheels and braked or driven trains for this model.)
  ModalTrainSpec m;
  m.beam = s.beam_without_dzeta;
  m.cars = t.railcars;
  m.contact = t.wheel.law;
  m.contact_damping_N_s_per_m = t.wheel.damping_N_s_per_m;
  m.gravity_m_per_s2 = t.gravity_m_per_s2;
  m.deck_x_m = s.spec.rail->deck_x_m;
  m.acceleration_cutoff_Hz = s.cutoff_Hz;
  m.lead_in_m = rail_interaction_lead_in_m;
  m.after_exit_s = s.after_exit_s;
  return m;
}

}  // namespace

namespace detail {

void setup_rail_interaction(RailSetup& s, int counted) {
  const RailCheckSpec& r = *s.spec.rail;
  // The beams: the interaction runs and the moving loads "without Δζ" on Table 6.6's ζ (or
  // [beam.damping]'s), the moving loads "with Δζ" on ζ + Δζ.
  if (r.bridge_type) {
    BeamDescription d = s.spec.beam;
    const int b = std::max(2, counted);
    d.modal_damping = ModalDampingRatios{1, b, s.zeta_without_dzeta, s.zeta_without_dzeta};
    s.beam_without_dzeta = r.interaction_damping ? std::make_shared<const BeamModel>(BeamModel::build(d)) : s.beam;
    const double with = s.zeta_without_dzeta + s.delta_zeta;
    d.modal_damping = ModalDampingRatios{1, b, with, with};
    s.beam_with_dzeta = r.interaction_damping ? s.beam : std::make_shared<const BeamModel>(BeamModel::build(d));
  } else {
    s.beam_without_dzeta = s.beam;
  }
  IntegratorOptions& o = s.vehicle_integrator;
  o = IntegratorOptions{};
  o.method = IntegrationMethod::GeneralizedAlpha;
  o.nonlinear = NonlinearSolverKind::Newton;
  o.linear = LinearSolverKind::SystemProvided;
  // 1e-5, not the train files' 1e-3: the deck acceleration below the cut-off is a small part of
  // what the error test sees (the wheels' and the deck's high modes), and at 1e-3 it was off by up
  // to 10 % for the ICE 3 (4 % at 1e-4, 0.1-4 % at 1e-5, against 1e-6).
  o.rtol = 1e-5;
  o.atol = 1e-5;
  for (const RailInteractionTrain& t : r.interaction_trains) {
    RailInteractionSetup train;
    train.name = t.name;
    train.cars = t.cars;
    // The leading wheel rail_interaction_lead_in_m before the deck: every body moves along x.
    const std::vector<double> x = wheel_x(train.cars);
    if (x.empty()) throw CaseError(SourceLocation{t.source_file, 0, 0}, "vehicles", ": the train has no wheels");
    const double lead = *std::max_element(x.begin(), x.end());
    train.length_m = lead - *std::min_element(x.begin(), x.end());
    const double shift = -rail_interaction_lead_in_m - lead;
    for (VehicleSpec& car : train.cars) {
      for (std::size_t b = 0; b < car.model.bodies.size(); ++b) {
        car.initial.q[mbd::coordinate_index(static_cast<mbd::BodyIndex>(b), mbd::Coordinate::X)] += shift;
      }
      const auto it = std::find_if(car.model.bodies.begin(), car.model.bodies.end(),
                                   [](const mbd::Body& body) { return body.name == "body"; });
      if (it == car.model.bodies.end()) {
        throw CaseError(SourceLocation{t.source_file, 0, 0}, "vehicles", fmt::format(": car {} has no body named \"body\"", car.name));
      }
      train.car_body.push_back(static_cast<int>(it - car.model.bodies.begin()));
      const auto dot = car.name.rfind('.');
      train.car_names.push_back(dot == std::string::npos ? car.name : car.name.substr(dot + 1));
    }
    s.interaction.push_back(std::move(train));
    RailInteractionSetup& added = s.interaction.back();
    added.axle_loads.name = t.name;
    if (r.interaction_model == RailInteractionModel::Modal) {
      try {
        added.modal = std::make_shared<const ModalTrainModel>(modal_train_spec(s, t));
      } catch (const std::invalid_argument& e) {
        throw CaseError(SourceLocation{t.source_file, 0, 0}, t.key, fmt::format(": {}", e.what()));
      }
      added.axle_loads.axles = added.modal->static_axle_loads();
      continue;
    }
    // The static wheel loads at rest on the approach: the moving-load model of the same train.
    const VehicleBridgeSystem system(rail_interaction_simulation(s, s.interaction.size() - 1, s.speeds_m_per_s.front()));
    const std::vector<MovingForce> loads = system.static_axle_loads();
    double front = -std::numeric_limits<double>::infinity();
    for (const MovingForce& f : loads) front = std::max(front, f.offset_m);
    for (const MovingForce& f : loads) added.axle_loads.axles.push_back({front - f.offset_m, f.downward_N});
    std::sort(added.axle_loads.axles.begin(), added.axle_loads.axles.end(),
              [](const TrainAxle& a, const TrainAxle& b) { return a.behind_first_m < b.behind_first_m; });
  }
}

}  // namespace detail

VehicleSimulationSpec rail_interaction_simulation(const RailSetup& s, std::size_t i, double speed) {
  return make_vehicle_simulation(interaction_case(s, i, speed), s.beam_without_dzeta);  // shared by every speed
}

SimulationSpec rail_interaction_forces_simulation(const RailSetup& s, const std::shared_ptr<const BeamModel>& beam,
                                                  std::size_t i, double speed) {
  CaseSpec c = s.spec;
  c.rail.reset();
  MovingLoadSpec load;
  load.kind = MovingSystemKind::Forces;
  load.path.speed_m_per_s = speed;
  load.forces = s.interaction.at(i).axle_loads.moving_forces();
  c.load = std::move(load);
  c.output.after_exit_s = s.after_exit_s;
  c.output.samples = 1;  // no history: the extremes come from the closed form
  return make_simulation(c, beam);
}

std::string rail_interaction_hash(const CaseInfo& info, const RailInteractionSetup& train, double speed) {
  // The train file's bytes are in the case's hash (CaseInfo::inputs); the name and speed say which run.
  return case_content_hash(info.content_hash, {fmt::format("rail interaction: {} at {:.17g} m/s", train.name, speed)});
}

RailInteractionBases rail_interaction_bases(const RailSetup& s) {
  RailInteractionBases b;
  if (s.interaction.empty()) return b;
  const double v = s.speeds_m_per_s.front();
  b.without_dzeta = std::make_unique<ExactModalBasis>(rail_interaction_forces_simulation(s, s.beam_without_dzeta, 0, v));
  if (s.beam_with_dzeta) {
    b.with_dzeta = std::make_unique<ExactModalBasis>(rail_interaction_forces_simulation(s, s.beam_with_dzeta, 0, v));
  }
  return b;
}

namespace {

/// The peaks over the deck probes of an exact run: (acceleration, deflection).
std::pair<double, double> force_peaks(const RunSummary& r) {
  double acc = 0.0, defl = 0.0;
  for (const auto& probe : r.probes) {
    const double peak = std::max(std::abs(probe.max.value), std::abs(probe.min.value));
    if (probe.probe.quantity == ProbeQuantity::Acceleration) acc = std::max(acc, peak);
    if (probe.probe.quantity == ProbeQuantity::Deflection) defl = std::max(defl, peak);
  }
  if (r.status != RunStatus::Ok) return {nan_value, nan_value};
  return {acc, defl};
}

}  // namespace

RailInteractionPoint run_rail_interaction_point(const RailSetup& s, const RailInteractionBases& bases, std::size_t i,
                                                double speed, const std::atomic<bool>* stop) {
  RailInteractionPoint p;
  try {
    std::tie(p.forces_acc, p.forces_defl) =
        force_peaks(run_exact(rail_interaction_forces_simulation(s, s.beam_without_dzeta, i, speed), *bases.without_dzeta,
                              nullptr, stop));
    if (bases.with_dzeta) {
      std::tie(p.dzeta_acc, p.dzeta_defl) =
          force_peaks(run_exact(rail_interaction_forces_simulation(s, s.beam_with_dzeta, i, speed), *bases.with_dzeta,
                                nullptr, stop));
    }
    if (const auto& modal = s.interaction.at(i).modal) {
      const ModalTrainResult r = modal->run(speed, stop);
      p.status = to_string(r.status);
      p.message = r.message;
      p.acc = *std::max_element(r.acceleration_m_per_s2.begin(), r.acceleration_m_per_s2.end());
      p.defl = *std::max_element(r.deflection_m.begin(), r.deflection_m.end());
      const auto body = std::max_element(r.body_acceleration_m_per_s2.begin(), r.body_acceleration_m_per_s2.end());
      p.body_acc = *body;
      p.body_car = static_cast<int>(body - r.body_acceleration_m_per_s2.begin()) + 1;
      return p;
    }
    const RunSummary r = run_vehicle_simulation(rail_interaction_simulation(s, i, speed), nullptr, stop);
    p.status = to_string(r.status);
    p.message = r.message;
    double acc = 0.0, defl = 0.0, body = 0.0;
    int car = 0;
    const std::size_t deck_probes = 2 * s.spec.rail->deck_x_m.size();
    for (std::size_t k = 0; k < r.probes.size(); ++k) {
      const ProbeSummary& probe = r.probes[k];
      const double peak = std::max(std::abs(probe.max.value), std::abs(probe.min.value));
      if (k >= deck_probes) {  // the car bodies', in car order
        if (peak > body || car == 0) body = peak, car = static_cast<int>(k - deck_probes) + 1;
      } else if (probe.probe.quantity == ProbeQuantity::Acceleration) {
        acc = std::max(acc, peak);
      } else if (probe.probe.quantity == ProbeQuantity::Deflection) {
        defl = std::max(defl, peak);
      }
    }
    p.acc = acc;
    p.defl = defl;
    p.body_acc = body;
    p.body_car = car;
  } catch (const std::exception& e) {
    p.status = "error";
    p.message = e.what();
  }
  return p;
}

RailInteractionResult rail_interaction_result(const RailSetup& s, const std::vector<RailInteractionPoint>& runs) {
  RailInteractionResult r;
  const auto offer = [](RailInteractionResult::Peak& peak, double value, double speed, int car = 0) {
    if (std::isfinite(value) && (!std::isfinite(peak.speed) || value > peak.value)) peak = {value, speed, car};
  };
  for (std::size_t j = 0; j < runs.size(); ++j) {
    const RailInteractionPoint& p = runs[j];
    const double v = s.speeds_m_per_s[j];
    // The moving forces are the exact method's: kept whatever the vehicle run did.
    offer(r.forces_acc, p.forces_acc, v);
    offer(r.forces_defl, p.forces_defl, v);
    offer(r.dzeta_acc, p.dzeta_acc, v);
    offer(r.dzeta_defl, p.dzeta_defl, v);
    if (p.status != "ok") {
      ++r.failed;
      continue;
    }
    offer(r.acc, p.acc, v);
    offer(r.defl, p.defl, v);
    offer(r.body_acc, p.body_acc, v, p.body_car);
  }
  // The resonances: each local peak of the moving forces' acceleration (half their envelope's peak
  // or more) against the interaction's and Δζ's peaks within ±5 % of its speed (the cars' mass
  // lowers the deck's frequencies, so the interaction's resonance comes at a slightly lower
  // speed: by up to half their mass ratio to the deck, 5 % for the ICE 3's 10 %). The one the
  // interaction lowers most is kept.
  double best = -std::numeric_limits<double>::infinity();
  const auto& v = s.speeds_m_per_s;
  for (std::size_t j = 0; j < runs.size(); ++j) {
    const double f = runs[j].forces_acc;
    if (!std::isfinite(r.forces_acc.speed) || !(f >= 0.5 * r.forces_acc.value)) continue;
    if ((j > 0 && runs[j - 1].forces_acc > f) || (j + 1 < runs.size() && runs[j + 1].forces_acc > f)) continue;
    double acc = -1.0, dzeta = nan_value;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      if (std::abs(v[i] / v[j] - 1.0) > resonance_window) continue;
      if (runs[i].status == "ok") acc = std::max(acc, runs[i].acc);
      if (std::isfinite(runs[i].dzeta_acc)) dzeta = std::isfinite(dzeta) ? std::max(dzeta, runs[i].dzeta_acc) : runs[i].dzeta_acc;
    }
    if (acc < 0.0) continue;
    const double reduction = 1.0 - acc / f;
    if (reduction > best) {
      best = reduction;
      r.largest_reduction = {v[j], acc, f, dzeta};
    }
  }
  return r;
}

std::string rail_interaction_csv(const RailSetup& s, const std::vector<std::vector<RailInteractionPoint>>& points) {
  std::string csv = "speed_m_per_s";
  for (const RailInteractionSetup& t : s.interaction) {
    const std::string& n = t.name;
    csv += fmt::format(",{0}_acc_m_per_s2,{0}_defl_m,{0}_body_acc_m_per_s2,{0}_body_acc_car,{0}_forces_acc_m_per_s2,"
                       "{0}_forces_defl_m,{0}_forces_dzeta_acc_m_per_s2,{0}_forces_dzeta_defl_m",
                       n);
  }
  csv += '\n';
  for (std::size_t j = 0; j < s.speeds_m_per_s.size(); ++j) {
    csv += csv_num(s.speeds_m_per_s[j]);
    for (std::size_t t = 0; t < points.size(); ++t) {
      const RailInteractionPoint& p = points[t][j];
      const bool ok = p.status == "ok";
      csv += "," + csv_num(ok ? p.acc : nan_value) + "," + csv_num(ok ? p.defl : nan_value) + "," +
             csv_num(ok ? p.body_acc : nan_value) + "," + (ok && p.body_car > 0 ? std::to_string(p.body_car) : "nan") +
             "," + csv_num(p.forces_acc) + "," + csv_num(p.forces_defl) + "," + csv_num(p.dzeta_acc) + "," +
             csv_num(p.dzeta_defl);
    }
    csv += '\n';
  }
  return csv;
}

namespace detail {

const char* en1990_comfort_level(double b) {
  if (!std::isfinite(b)) return "unknown";
  return b <= 1.0 ? "very good" : b <= 1.3 ? "good" : b <= 2.0 ? "acceptable" : "beyond acceptable";
}

namespace {

void peak_json(const RailInteractionResult::Peak& p, const char* value_key, const char* speed_key,
               nlohmann::ordered_json& j) {
  j[value_key] = std::isfinite(p.speed) ? p.value : nan_value;  // null when no run gave it
  j[speed_key] = p.speed;
}

}  // namespace

nlohmann::ordered_json rail_interaction_json(const RailSetup& s, const std::vector<RailInteractionResult>& results) {
  using Json = nlohmann::ordered_json;
  const RailCheckSpec& r = *s.spec.rail;
  const double limit = en1990_deck_acceleration_limit_m_per_s2(r.ballasted);
  Json all = Json::object();
  for (std::size_t t = 0; t < results.size() && t < s.interaction.size(); ++t) {
    const RailInteractionResult& x = results[t];
    const RailInteractionSetup& train = s.interaction[t];
    Json& j = all[train.name];
    j["file"] = r.interaction_trains[t].source_file;
    j["cars"] = train.cars.size();
    j["axles"] = train.axle_loads.axles.size();
    j["weight_N"] = train.axle_loads.total_force_N();  // the static axle loads' sum
    j["length_m"] = train.length_m;
    j["model"] = name_of(rail_interaction_model_names, r.interaction_model);
    if (train.modal) {  // what the modal model ran with (docs/rail.md, "The interaction model")
      j["time_step_s"] = train.modal->time_step_s();
      j["modes_kept"] = train.modal->modes_kept();
      j["modes_kept_up_to_Hz"] = train.modal->mode_frequencies_Hz().back();
      j["wheel_hop_Hz"] = train.modal->highest_wheel_hop_Hz();
    }
    peak_json(x.acc, "max_acc_m_per_s2", "speed_at_max_acc_m_per_s", j);
    j["acceleration_limit_m_per_s2"] = limit;
    const bool complete = x.failed == 0;
    j["verdict"] = !complete ? "incomplete" : x.acc.value <= limit ? "pass" : "fail";
    j["utilisation"] = std::isfinite(x.acc.speed) ? x.acc.value / limit : nan_value;
    peak_json(x.defl, "max_defl_m", "speed_at_max_defl_m_per_s", j);
    peak_json(x.body_acc, "max_body_acc_m_per_s2", "speed_at_max_body_acc_m_per_s", j);
    j["body_acc_car"] = x.body_acc.car > 0 ? train.car_names.at(static_cast<std::size_t>(x.body_acc.car - 1)) : "";
    j["comfort_level"] = en1990_comfort_level(std::isfinite(x.body_acc.speed) ? x.body_acc.value : nan_value);
    Json forces;
    forces["damping_ratio"] = s.zeta_without_dzeta;  // null with [beam.damping] (its own, not one ratio)
    peak_json(x.forces_acc, "max_acc_m_per_s2", "speed_at_max_acc_m_per_s", forces);
    peak_json(x.forces_defl, "max_defl_m", "speed_at_max_defl_m_per_s", forces);
    j["moving_forces"] = forces;
    if (s.beam_with_dzeta) {
      Json dz;
      dz["damping_ratio"] = s.zeta_without_dzeta + s.delta_zeta;
      dz["delta_zeta"] = s.delta_zeta;
      peak_json(x.dzeta_acc, "max_acc_m_per_s2", "speed_at_max_acc_m_per_s", dz);
      peak_json(x.dzeta_defl, "max_defl_m", "speed_at_max_defl_m_per_s", dz);
      j["moving_forces_dzeta"] = dz;
    } else {
      j["moving_forces_dzeta"] = nullptr;  // [beam.damping]: no Table 6.6 ζ to add Δζ to
    }
    const RailInteractionResult::Reduction& red = x.largest_reduction;
    Json most;
    most["speed_m_per_s"] = red.speed;
    most["acc_m_per_s2"] = std::isfinite(red.speed) ? red.acc : nan_value;
    most["forces_acc_m_per_s2"] = std::isfinite(red.speed) ? red.forces_acc : nan_value;
    most["forces_dzeta_acc_m_per_s2"] = std::isfinite(red.speed) ? red.dzeta_acc : nan_value;
    j["largest_reduction"] = most;
    j["runs_not_ok"] = x.failed;
  }
  return all;
}

std::string rail_interaction_report(const RailSetup& s, const std::vector<RailInteractionResult>& results) {
  const RailCheckSpec& r = *s.spec.rail;
  const double limit = en1990_deck_acceleration_limit_m_per_s2(r.ballasted);
  const auto num = [](const RailInteractionResult::Peak& p, double scale, const char* format) {
    return std::isfinite(p.speed) ? fmt::format(fmt::runtime(format), scale * p.value) : std::string("—");
  };
  const auto kmh = [](const RailInteractionResult::Peak& p) {
    return std::isfinite(p.speed) ? fmt::format("{:.1f}", 3.6 * p.speed) : std::string("—");
  };
  std::string m = "\n## Real trains: the interaction model\n\n";
  // Table 6.6's ζ without Δζ, or, with [beam.damping], what that gives.
  const std::string damping = std::isfinite(s.zeta_without_dzeta) ? fmt::format("ζ = {:.3f} % (without Δζ)", 100 * s.zeta_without_dzeta)
                                                                   : std::string("the damping of [beam.damping]");
  if (r.interaction_model == RailInteractionModel::Modal && !s.interaction.empty() && s.interaction.front().modal) {
    const ModalTrainModel& model = *s.interaction.front().modal;
    m += fmt::format("Each real train of `interaction_trains` crosses at the same {} speeds as its cars: body and bogies "
                     "in bounce and pitch and wheelsets in bounce on their suspensions (the linear model of the "
                     "multibody railcar), each wheelset on its contact linearised at its static load, on the deck's "
                     "lowest {} vertical modes (up to {:.1f} Hz; the wheel hop is at {:.1f} Hz) with {}, "
                     "Newmark's average acceleration at a step of {:.3g} ms; the deck acceleration counts "
                     "the modes up to the cut-off of {:.2f} Hz. The same train's static axle loads then cross as moving "
                     "forces (the exact method of the HSLM runs)",
                     s.speeds_m_per_s.size(), model.modes_kept(), model.mode_frequencies_Hz().back(),
                     model.highest_wheel_hop_Hz(), damping, 1e3 * model.time_step_s(), s.cutoff_Hz);
  } else {
    m += fmt::format("Each real train of `interaction_trains` crosses at the same {} speeds as multibody vehicles (car "
                     "bodies, bogies and wheelsets on their suspensions, their wheels on their contact law rolling on "
                     "the deck) on the FE deck with {}, generalised-α with rtol = atol = 1e-5; "
                     "the deck acceleration counts the modes up to the cut-off of {:.2f} Hz. The same train's static "
                     "axle loads then cross as moving forces (the exact method of the HSLM runs)",
                     s.speeds_m_per_s.size(), damping, s.cutoff_Hz);
  }
  m += s.beam_with_dzeta ? fmt::format(" with ζ and with ζ + Δζ = {:.3f} % (§6.4.6.3.1(3), Δζ = {:.3f} % for L = {:g} m).\n\n",
                                       100 * (s.zeta_without_dzeta + s.delta_zeta), 100 * s.delta_zeta, s.span_for_damping_m)
                         : std::string(" on the same damping ([beam.damping] gives it: no Table 6.6 ζ to add Δζ to).\n\n");
  m += "| train | cars | deck acc, interaction (m/s²) | at (km/h) | moving forces, ζ (m/s²) | moving forces, ζ + Δζ (m/s²) | "
       "deflection, interaction (mm) | moving forces (mm) | car body acc (m/s²) | car | at (km/h) |\n"
       "|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|\n";
  for (std::size_t t = 0; t < results.size() && t < s.interaction.size(); ++t) {
    const RailInteractionResult& x = results[t];
    const RailInteractionSetup& train = s.interaction[t];
    const std::string car = x.body_acc.car > 0 ? train.car_names.at(static_cast<std::size_t>(x.body_acc.car - 1)) : "—";
    m += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", train.name, train.cars.size(),
                     num(x.acc, 1, "{:.3f}"), kmh(x.acc), num(x.forces_acc, 1, "{:.3f}"),
                     s.beam_with_dzeta ? num(x.dzeta_acc, 1, "{:.3f}") : std::string("—"), num(x.defl, 1e3, "{:.3f}"),
                     num(x.forces_defl, 1e3, "{:.3f}"), num(x.body_acc, 1, "{:.3f}"), car, kmh(x.body_acc));
  }
  m += "\n";
  for (std::size_t t = 0; t < results.size() && t < s.interaction.size(); ++t) {
    const RailInteractionResult& x = results[t];
    const std::string& name = s.interaction[t].name;
    if (!std::isfinite(x.acc.speed) || !std::isfinite(x.forces_acc.speed)) {
      m += fmt::format("{}: no finished interaction run to compare.\n\n", name);
      continue;
    }
    const double gain = x.forces_acc.value > 0.0 ? 1 - x.acc.value / x.forces_acc.value : nan_value;
    m += fmt::format("{}: the interaction gives a peak deck acceleration of {:.3f} m/s² ({} the limit of {:.1f} m/s²), "
                     "{:.1f} % {} than the same axle loads as moving forces ({:.3f} m/s²)",
                     name, x.acc.value, x.acc.value <= limit ? "within" : "beyond", limit, 100 * std::abs(gain),
                     gain >= 0 ? "less" : "more", x.forces_acc.value);
    if (s.beam_with_dzeta && std::isfinite(x.dzeta_acc.speed) && x.forces_acc.value > 0.0) {
      const double assumed = 1 - x.dzeta_acc.value / x.forces_acc.value;
      m += fmt::format("; Δζ assumed {:.1f} % less ({:.3f} m/s²), {} the interaction gave", 100 * assumed,
                       x.dzeta_acc.value, assumed <= gain ? "no more than" : "more than");
    }
    const RailInteractionResult::Reduction& red = x.largest_reduction;
    if (std::isfinite(red.speed) && red.forces_acc > 0.0) {
      m += fmt::format(". At the resonance it lowers most, the moving forces' peak of {:.3f} m/s² at {:.1f} km/h, the "
                       "interaction peaks at {:.3f} m/s² within ±5 % of that speed ({:+.1f} %)",
                       red.forces_acc, 3.6 * red.speed, red.acc, 100 * (red.acc / red.forces_acc - 1));
      if (s.beam_with_dzeta && std::isfinite(red.dzeta_acc)) {
        m += fmt::format(", Δζ at {:.3f} m/s² ({:+.1f} %)", red.dzeta_acc, 100 * (red.dzeta_acc / red.forces_acc - 1));
      }
    }
    m += fmt::format(". Car body: {:.3f} m/s² at most (EN 1990 A2.4.4.3, Table A2.9: {}).\n\n",
                     std::isfinite(x.body_acc.speed) ? x.body_acc.value : nan_value,
                     en1990_comfort_level(std::isfinite(x.body_acc.speed) ? x.body_acc.value : nan_value));
    if (x.failed > 0) m += fmt::format("{}: {} interaction run(s) did not finish (nan in interaction.csv).\n\n", name, x.failed);
  }
  m += "File: `interaction.csv` (speed, then per real train the interaction run's deck acceleration, deflection, car-body "
       "acceleration and its car, and the moving forces' acceleration and deflection without and with Δζ).\n";
  return m;
}

}  // namespace detail

}  // namespace vbi
