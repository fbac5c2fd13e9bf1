#include "vbi/case/case_profile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "profile_reader.hpp"
#include "vbi/case/case_error.hpp"
#include "vbi/profile/psd_estimate.hpp"

namespace vbi {

std::optional<CaseProfile> case_profile(const CaseSpec& spec, const std::shared_ptr<const BeamModel>& beam) {
  if (!spec.profile) return std::nullopt;
  const SourceLocation where{spec.info.source_file, 0, 0};
  std::pair<double, double> extent;
  if (spec.vehicles) {
    extent = detail::contact_extent(make_vehicle_simulation(spec, beam));
  } else {
    extent = detail::contact_extent(make_simulation(spec, beam));  // refuses moving forces
  }
  CaseProfile out;
  out.spec = detail::resolve_profile(*spec.profile, extent.first, extent.second, where);
  try {
    out.base = profile::build_base_profile(out.spec);
    out.road = profile::build_road_profile(out.spec);
  } catch (const std::exception& e) {
    throw CaseError(where, "profile", std::string(": ") + e.what());
  }
  double from = std::numeric_limits<double>::infinity(), to = -from;
  if (out.base) {
    from = out.base->x0_m();
    to = out.base->x_end_m();
  }
  for (const auto& d : out.spec.defects) {
    from = std::min(from, d.centre_m - d.length_m / 2);
    to = std::max(to, d.centre_m + d.length_m / 2);
  }
  out.from_m = from;
  out.to_m = to;
  return out;
}

namespace {

// As many samples as a kind = "file" profile reads back (SampledProfile::from_points).
constexpr double kMaxSamples = 5e7;

double sample_spacing_m(const CaseProfile& p) {
  double dx = p.base ? p.base->dx_m() : std::numeric_limits<double>::infinity();
  for (const auto& d : p.spec.defects) dx = std::min(dx, d.length_m / 64.0);
  return dx;
}

}  // namespace

ProfileSamples sample_case_profile(const CaseProfile& p, const std::string& case_path) {
  const double dx = sample_spacing_m(p);
  // The count follows from the defects' positions, not from anything typed as a size: two
  // defects 1e9 m apart would be 1e11 samples. Refused before any work, with the estimate.
  const double samples = std::ceil((p.to_m - p.from_m) / dx);
  if (!(samples <= kMaxSamples)) {
    throw CaseError(SourceLocation{case_path, 0, 0}, p.base ? "profile" : "profile.defects",
                    fmt::format(": profile.csv from {:.6g} m to {:.6g} m at {:.3g} m a sample{} would be {:.3g} samples "
                                "(limit {:.0e}, what a kind = \"file\" profile reads back); move the defects closer "
                                "together, or onto the path the vehicles travel",
                                p.from_m, p.to_m, dx, p.base ? "" : " (a 64th of the shortest defect)", samples, kMaxSamples));
  }
  const auto count = static_cast<std::size_t>(std::ceil((p.to_m - p.from_m) / dx - 1e-6));  // (12-digit x of a file)
  ProfileSamples out;
  out.x_m.reserve(count + 1);
  out.z_m.reserve(count + 1);
  for (std::size_t i = 0; i <= count; ++i) {
    const double x = std::min(p.to_m, p.from_m + static_cast<double>(i) * dx);
    out.x_m.push_back(x);
    out.z_m.push_back(p.road->at(x).height_m);
  }
  return out;
}

std::optional<ProfilePsd> case_profile_psd(const CaseProfile& p) {
  if (!p.base || p.base->heights_m().size() < 16) return std::nullopt;
  const auto& z = p.base->heights_m();
  std::size_t segment = 8;
  while (segment * 8 <= z.size()) segment *= 2;
  const profile::PsdEstimate est = profile::welch_psd(z, p.base->dx_m(), segment);
  const bool random = profile::is_random(p.spec.kind);
  const auto spectrum = random ? std::optional(profile::spectrum_of(p.spec)) : std::nullopt;
  const double n_lo = 1.0 / p.spec.max_wavelength_m, n_hi = 1.0 / p.spec.min_wavelength_m;
  ProfilePsd out;
  for (std::size_t i = 0; i < est.n_cycles_per_m.size(); ++i) {
    const double n = est.n_cycles_per_m[i];
    if (!(n > 0.0)) continue;
    out.n_cycles_per_m.push_back(n);
    out.wavelength_m.push_back(1.0 / n);
    out.psd_m3.push_back(est.psd_m3[i]);
    out.target_psd_m3.push_back(spectrum && n >= n_lo && n <= n_hi ? spectrum->psd_m3(n) : std::nan(""));
  }
  double ss = 0.0;
  for (const double v : z) ss += v * v;
  out.rms_m = std::sqrt(ss / static_cast<double>(z.size()));
  out.target_rms_m = spectrum ? std::sqrt(spectrum->variance_m2(n_lo, n_hi)) : std::nan("");
  return out;
}

}  // namespace vbi
