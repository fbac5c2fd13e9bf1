#include "vbi/case/physics_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "vbi/mbd/model.hpp"

namespace vbi {
namespace {

// Thresholds (docs/case-format.md, "Warnings"). Each is past anything a real bridge, vehicle or
// laboratory beam has, so a warning means a typo or a unit slip, not an unusual structure.
constexpr double min_frequency_Hz = 0.01, max_frequency_Hz = 1e5;  // f1 of a span, pinned-pinned
constexpr double min_mass_kg_per_m = 1e-3, max_mass_kg_per_m = 1e6;
constexpr double max_friction = 1.5;           // rubber on dry asphalt ~1.0-1.2, steel on steel ~0.6
constexpr double max_deceleration_m_per_s2 = 15.0;  // ~1.5 g: more than any tyre or rail transmits
constexpr double max_deflection_over_span = 0.05;   // small-deflection theory: w/L well below 1/20
constexpr double max_body_rotation_rad = 0.5;        // ~29 degrees: a vehicle on a road turned over

void check_section(std::vector<PhysicsWarning>& out, const std::string& key, const SectionProperties& s, double length_m) {
  if (s.mass_per_length_kg_per_m < min_mass_kg_per_m || s.mass_per_length_kg_per_m > max_mass_kg_per_m) {
    out.push_back({key + ".mass_per_length",
                   fmt::format("{:.3g} kg/m is outside {:g} to {:g} kg/m, the range of any structure",
                               s.mass_per_length_kg_per_m, min_mass_kg_per_m, max_mass_kg_per_m)});
  }
  if (!(s.mass_per_length_kg_per_m > 0.0) || !(length_m > 0.0)) return;
  // First bending frequency of the span as if pinned at both ends: (pi / 2 L^2) sqrt(EI / m).
  const double f1 = std::numbers::pi / (2.0 * length_m * length_m) * std::sqrt(s.EI_Nm2 / s.mass_per_length_kg_per_m);
  if (f1 < min_frequency_Hz || f1 > max_frequency_Hz) {
    out.push_back({key + ".EI", fmt::format("EI = {:.3g} N m^2 with m = {:.3g} kg/m gives a first bending frequency of "
                                            "{:.3g} Hz over {:.3g} m (pinned-pinned estimate), outside {:g} Hz to {:g} "
                                            "Hz of any structure",
                                            s.EI_Nm2, s.mass_per_length_kg_per_m, f1, length_m, min_frequency_Hz,
                                            max_frequency_Hz)});
  }
}

// Wheel centres' x at t = 0 of one vehicle.
std::pair<double, double> wheel_extent(const VehicleSpec& v) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const WheelSpec& w : v.wheels) {
    const double x = v.initial.q[mbd::coordinate_index(w.body, mbd::Coordinate::X)];
    lo = std::min(lo, x - w.radius_m);
    hi = std::max(hi, x + w.radius_m);
  }
  return {lo, hi};
}

}  // namespace

std::vector<PhysicsWarning> physics_warnings_before(const CaseSpec& spec, const BeamModel& beam) {
  std::vector<PhysicsWarning> out;
  if (spec.rho_infinity_ignored) {
    out.push_back({"integrator.rho_infinity",
                   fmt::format("ignored: only the generalised-α method (method = \"alpha\") has numerical damping; "
                               "this run's method is \"{}\"",
                               name_of(integration_method_names, spec.integrator.method))});
  }
  const BeamDescription& d = spec.beam;
  for (std::size_t i = 0; i < d.spans.size(); ++i) {
    check_section(out, fmt::format("beam.spans[{}]", i), d.spans[i].section, d.spans[i].length_m);
  }
  for (std::size_t i = 0; i < d.segments.size(); ++i) {
    // A segment's frequency estimate uses the span it lies in: a short stiff piece is fine.
    double span_length = beam.length_m();
    double x0 = 0.0;
    for (const Span& s : d.spans) {
      if (d.segments[i].from_m >= x0 && d.segments[i].from_m < x0 + s.length_m) span_length = s.length_m;
      x0 += s.length_m;
    }
    check_section(out, fmt::format("beam.segments[{}]", i), d.segments[i].section, span_length);
  }
  const double end_s = spec.output.t_end_s.value_or(std::numeric_limits<double>::infinity());
  if (spec.load) {
    const MovingPath& p = spec.load->path;
    if (-p.acceleration_m_per_s2 > max_deceleration_m_per_s2) {
      out.push_back({"load.acceleration",
                     fmt::format("a deceleration of {:.3g} m/s^2 ({:.2g} g) is more than any tyre or rail contact "
                                 "transmits (~{:g} m/s^2)",
                                 -p.acceleration_m_per_s2, -p.acceleration_m_per_s2 / 9.80665, max_deceleration_m_per_s2)});
    }
    const auto offsets = spec.load->offsets();
    const double front = *std::max_element(offsets.begin(), offsets.end());
    const double rear = *std::min_element(offsets.begin(), offsets.end());
    const double reach = p.position_m(std::min(end_s, p.stop_time_s()));
    if (p.start_m + rear > beam.length_m() || reach + front < 0.0) {
      out.push_back({"load.start", fmt::format("the load never meets the beam (0 to {:.6g} m) before the run ends; its "
                                               "impact factor means nothing",
                                               beam.length_m())});
    }
  }
  if (spec.vehicles) {
    const auto& cars = spec.vehicles->vehicles;
    // The [[vehicles]] table of vehicle i (a train is one vehicle per car) and whether it was built.
    const auto table_of = [&](std::size_t i) { return i < spec.vehicles->table.size() ? spec.vehicles->table[i] : i; };
    const auto built_of = [&](std::size_t i) { return i < spec.vehicles->built.size() && spec.vehicles->built[i]; };
    for (std::size_t i = 0; i < cars.size(); ++i) {
      const VehicleSpec& v = cars[i];
      for (std::size_t j = 0; j < v.wheels.size(); ++j) {
        const WheelSpec& w = v.wheels[j];
        if (w.traction != WheelTraction::FreeRolling && w.friction_coefficient > max_friction) {
          out.push_back({built_of(i) ? fmt::format("vehicles[{}].friction", table_of(i))
                                     : fmt::format("vehicles[{}].wheels[{}].friction", table_of(i), j),
                         fmt::format("mu = {:.3g} is beyond any tyre or rail (at most ~1.2; warned above {:g})",
                                     w.friction_coefficient, max_friction)});
        }
      }
      if (v.wheels.empty()) continue;
      const auto [lo, hi] = wheel_extent(v);
      const double reach = hi + v.speed_m_per_s * end_s;  // free rolling: no faster than its speed
      if (lo > beam.length_m() || (std::isfinite(end_s) && reach < 0.0) || (v.speed_m_per_s == 0.0 && hi < 0.0)) {
        out.push_back({fmt::format("vehicles[{}].start", table_of(i)),
                       fmt::format("vehicle '{}' never meets the bridge (0 to {:.6g} m) before the run ends", v.name,
                                   beam.length_m())});
      }
      for (std::size_t k = 0; k < i; ++k) {
        if (cars[k].wheels.empty()) continue;
        if (table_of(k) == table_of(i)) continue;  // the cars of one train may share a span (articulation)
        const auto [lo_k, hi_k] = wheel_extent(cars[k]);
        if (lo < hi_k && lo_k < hi) {
          out.push_back({fmt::format("vehicles[{}].start", table_of(i)),
                         fmt::format("vehicle '{}' overlaps vehicle '{}' at t = 0 (their wheels span {:.4g} to {:.4g} m "
                                     "and {:.4g} to {:.4g} m)",
                                     v.name, cars[k].name, lo, hi, lo_k, hi_k)});
        }
      }
    }
  }
  return out;
}

std::vector<PhysicsWarning> physics_warnings_after(const CaseSpec& spec, const RunSummary& summary) {
  std::vector<PhysicsWarning> out;
  double shortest = std::numeric_limits<double>::infinity();
  for (const Span& s : spec.beam.spans) shortest = std::min(shortest, s.length_m);
  for (const ProbeSummary& p : summary.probes) {
    if (p.quantity == "deflection") {
      const double w = std::max(std::abs(p.max.value), std::abs(p.min.value));
      if (w > max_deflection_over_span * shortest) {
        out.push_back({"probes." + p.probe.name,
                       fmt::format("a deflection of {:.3g} m is {:.2g} of the span ({:.4g} m): beyond small-deflection "
                                   "theory (warned above span/20)",
                                   w, w / shortest, shortest)});
      }
    } else if (p.quantity == "phi") {
      const double phi = std::max(std::abs(p.max.value), std::abs(p.min.value));
      if (phi > max_body_rotation_rad) {
        out.push_back({"probes." + p.probe.name,
                       fmt::format("the body turned by {:.3g} rad ({:.0f} degrees): a vehicle on a road does not "
                                   "(warned above {:g} rad); check the friction and the braking",
                                   phi, phi * 180.0 / std::numbers::pi, max_body_rotation_rad)});
      }
    }
  }
  // The error bar against output.error_tolerance (relative: of |IF| for the impact factor, of the
  // probe's largest |value| for its extremes); exceeds_tolerance says where the edge is.
  if (spec.output.error_tolerance && summary.error_estimate) {
    const double tol = *spec.output.error_tolerance;
    for (const ProbeErrorEstimate& e : summary.error_estimate->probes) {
      const auto p = std::find_if(summary.probes.begin(), summary.probes.end(),
                                  [&](const ProbeSummary& q) { return q.probe.name == e.probe; });
      if (p == summary.probes.end()) continue;
      const double scale = std::max(std::abs(p->max.value), std::abs(p->min.value));
      auto check = [&](const char* what, double value, double error, double of) {
        if (!exceeds_tolerance(error, of, tol)) return;
        out.push_back({"output.error_tolerance",
                       fmt::format("probe {}: {} {:.6g} has an estimated error of {:.3g}, {:.3g} % of {:.6g}: above "
                                   "the tolerance of {:g} % (refine beam.elements_per_span or tighten integrator.rtol)",
                                   e.probe, what, value, error, 100.0 * error / of, of, 100.0 * tol)});
      };
      if (e.impact_factor && p->impact_factor) {
        check("impact factor", p->impact_factor->value, e.impact_factor->error, std::abs(p->impact_factor->value));
      }
      check("max", p->max.value, e.max.error, scale);
      check("min", p->min.value, e.min.error, scale);
    }
  }
  return out;
}

}  // namespace vbi
