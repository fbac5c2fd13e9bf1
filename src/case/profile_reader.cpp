#include "profile_reader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "vbi/case/case_error.hpp"
#include "vbi/profile/random_profile.hpp"
#include "vbi/units/quantity.hpp"

namespace vbi::detail {

namespace {

using profile::ProfileKind;
namespace dim = units::dim;

void read_defects(TableReader& t, profile::ProfileSpec& spec) {
  for (TableReader& d : t.tables("defects")) {
    profile::DefectSpec s;
    s.kind = d.enum_or("kind", profile::defect_kind_names, profile::DefectKind::dip);
    s.centre_m = d.quantity("at", dim::length, Range::any());
    s.length_m = d.quantity("length", dim::length, Range::positive());
    s.depth_m = d.quantity("depth", dim::length, Range::positive());
    d.finish();
    spec.defects.push_back(s);
  }
}

}  // namespace

profile::ProfileSpec read_profile(TableReader& t, const SourceLocation& file) {
  profile::ProfileSpec spec;
  spec.kind = t.enum_or("kind", profile::profile_kind_names, ProfileKind::Smooth);
  const bool random = profile::is_random(spec.kind);
  if (spec.kind == ProfileKind::Iso8608) {
    const std::string c = t.choice_or("class", {"A", "B", "C", "D", "E", "F", "G", "H"}, "C");
    spec.iso_class = c.front();
  } else if (t.has("class")) {
    t.fail("class", "only for kind = \"iso8608\" (the ISO 8608 road class)");
  }
  for (const char* key : {"seed", "min_wavelength", "max_wavelength"}) {
    if (!random && t.has(key)) t.fail(key, "only for a random profile (kind = \"iso8608\", \"german_*\" or \"fra*\")");
  }
  if (random) {
    spec.seed = static_cast<std::uint64_t>(t.integer_or("seed", 1, 0, (1LL << 62)));
    spec.min_wavelength_m = t.quantity_or("min_wavelength", dim::length, spec.min_wavelength_m, Range::positive());
    spec.max_wavelength_m = t.quantity_or("max_wavelength", dim::length, spec.max_wavelength_m, Range::positive());
    if (!(spec.max_wavelength_m > spec.min_wavelength_m)) {
      t.fail("max_wavelength", fmt::format("must be longer than min_wavelength ({} m)", spec.min_wavelength_m));
    }
    spec.from_m = t.optional_quantity("from", dim::length, Range::any());
    spec.to_m = t.optional_quantity("to", dim::length, Range::any());
    if (spec.from_m && spec.to_m && !(*spec.to_m > *spec.from_m)) {
      t.fail("to", fmt::format("must lie beyond from ({} m)", *spec.from_m));
    }
  } else {
    for (const char* key : {"from", "to"}) {
      if (t.has(key)) t.fail(key, "only for a random profile (a file's profile spans its own points)");
    }
  }
  if (spec.kind == ProfileKind::File) {
    std::filesystem::path p(t.string_or("file", ""));
    if (p.empty()) t.fail("file", "kind = \"file\" needs file = \"PATH.csv\" (columns x_m,z_m)");
    if (p.is_relative()) p = std::filesystem::path(file.file).parent_path() / p;
    spec.file = p.lexically_normal().string();
    try {
      spec.points = profile::read_profile_csv(spec.file);
    } catch (const std::exception& e) {
      t.fail("file", e.what());
    }
    // The run resamples the points onto a uniform grid at their smallest spacing.
    const auto& x = spec.points.x_m;
    double smallest_m = std::numeric_limits<double>::infinity();
    for (std::size_t i = 1; i < x.size(); ++i) smallest_m = std::min(smallest_m, x[i] - x[i - 1]);
    const double intervals = (x.back() - x.front()) / smallest_m;
    if (intervals > profile::SampledProfile::max_intervals) {
      t.fail("file", fmt::format("{}: {:.6g} m of points at their smallest spacing, {:.3g} m, is {:.3g} samples (limit "
                                 "{:.0e}): resample the file onto a coarser uniform grid",
                                 spec.file, x.back() - x.front(), smallest_m, intervals,
                                 profile::SampledProfile::max_intervals));
    }
  } else if (t.has("file")) {
    t.fail("file", "only for kind = \"file\"");
  }
  read_defects(t, spec);
  if (spec.kind == ProfileKind::Smooth && spec.defects.empty()) {
    t.fail("kind", "a smooth profile without [[profile.defects]] is no profile: remove [profile], or give a kind");
  }
  t.finish();
  return spec;
}

profile::ProfileSpec resolve_profile(const profile::ProfileSpec& spec, double first_m, double last_m,
                                     const SourceLocation& where) {
  profile::ProfileSpec s = spec;
  if (profile::is_random(s.kind)) {
    if (!s.from_m) s.from_m = first_m;
    if (!s.to_m) s.to_m = last_m;
    if (!(*s.to_m > *s.from_m)) {
      throw CaseError(where, "profile.to",
                      fmt::format(" = {} m: must lie beyond profile.from = {} m (the defaults are where the contact "
                                  "points start and end)",
                                  *s.to_m, *s.from_m));
    }
    // The grid's size follows from the extent and the shortest wave: refused in the case's
    // terms before the library lays it out.
    profile::RandomProfileOptions o;
    o.from_m = *s.from_m;
    o.to_m = *s.to_m;
    o.min_wavelength_m = s.min_wavelength_m;
    o.max_wavelength_m = s.max_wavelength_m;
    try {
      (void)profile::random_profile_grid(o);
    } catch (const std::invalid_argument&) {
      const double dx_m = o.min_wavelength_m / o.samples_per_min_wavelength;
      throw CaseError(where, "profile",
                      fmt::format(": a random profile from {:.6g} m to {:.6g} m (profile.from, profile.to) sampled at "
                                  "profile.min_wavelength / {} = {:.3g} m would be {:.3g} samples (limit 2^27 = {:.3g}): "
                                  "shorten the extent or raise min_wavelength",
                                  o.from_m, o.to_m, o.samples_per_min_wavelength, dx_m,
                                  std::max(o.to_m - o.from_m, o.max_wavelength_m) / dx_m, std::ldexp(1.0, 27)));
    }
  }
  return s;
}

// The foremost wheel at t = 0 (every wheel starts on the smooth road, where the static start
// holds, and rides onto the profile's taper) to the foremost at t_end at its starting speed (a
// vehicle that speeds up needs profile.to).
std::pair<double, double> contact_extent(const VehicleSimulationSpec& sim) {
  double first = -std::numeric_limits<double>::infinity(), last = first;
  for (const VehicleSpec& v : sim.vehicles) {
    for (const WheelSpec& w : v.wheels) {
      const double x0 = v.initial.q[mbd::coordinate_index(w.body, mbd::Coordinate::X)];
      first = std::max(first, x0);
      last = std::max(last, x0 + std::max(0.0, v.speed_m_per_s) * sim.t_end_s);
    }
  }
  return {first, last};
}

std::pair<double, double> contact_extent(const SimulationSpec& sim) {
  double first = -std::numeric_limits<double>::infinity(), last = first;
  for (double offset : sim.load.offsets()) {
    first = std::max(first, sim.load.path.start_m + offset);
    last = std::max(last, sim.load.path.position_m(sim.t_end_s) + offset);
  }
  return {first, last};
}

std::shared_ptr<const RoadProfile> build_case_profile(const std::optional<profile::ProfileSpec>& spec, double first_m,
                                                     double last_m, const SourceLocation& where) {
  if (!spec) return nullptr;
  try {
    return profile::build_road_profile(resolve_profile(*spec, first_m, last_m, where));
  } catch (const CaseError&) {
    throw;
  } catch (const std::exception& e) {
    throw CaseError(where, "profile", std::string(": ") + e.what());
  }
}

}  // namespace vbi::detail
