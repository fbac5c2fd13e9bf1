// vbi profile: a case's road profile as its runs see it: DIR/profile.csv (x_m,z_m, readable
// back as a kind = "file" profile) and, for a random or measured profile, DIR/psd.csv (its
// Welch spectrum against the target spectrum).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include <fmt/format.h>

#include "commands.hpp"
#include "result_lock.hpp"
#include "run_support.hpp"
#include "vbi/case/case_profile.hpp"
#include "vbi/case/load_case.hpp"
#include "vbi/output/atomic_file.hpp"
#include "vbi/profile/psd_estimate.hpp"

namespace vbi::cli {
namespace {

namespace fs = std::filesystem;

// As many samples as a kind = "file" profile reads back (SampledProfile::from_points).
constexpr double kMaxSamples = 5e7;

// The base's own grid (the run reads the spline through it); for defects alone 64 points over
// the shortest one.
double sample_spacing_m(const CaseProfile& p) {
  double dx = p.base ? p.base->dx_m() : std::numeric_limits<double>::infinity();
  for (const auto& d : p.spec.defects) dx = std::min(dx, d.length_m / 64.0);
  return dx;
}

// The sample count follows from the defects' positions, not from anything typed as a size:
// two defects 1e9 m apart would be 1e11 samples. Refused before any work, with the estimate.
void check_sample_count(const CaseProfile& p, const std::string& case_path) {
  const double dx = sample_spacing_m(p);
  const double samples = std::ceil((p.to_m - p.from_m) / dx);
  if (samples <= kMaxSamples) return;
  throw CaseError(SourceLocation{case_path, 0, 0}, p.base ? "profile" : "profile.defects",
                  fmt::format(": profile.csv from {:.6g} m to {:.6g} m at {:.3g} m a sample{} would be {:.3g} samples "
                              "(limit {:.0e}, what a kind = \"file\" profile reads back); move the defects closer "
                              "together, or onto the path the vehicles travel",
                              p.from_m, p.to_m, dx,
                              p.base ? "" : " (a 64th of the shortest defect)", samples, kMaxSamples));
}

std::string profile_csv(const CaseProfile& p) {
  const double dx = sample_spacing_m(p);
  const auto count = static_cast<std::size_t>(std::ceil((p.to_m - p.from_m) / dx - 1e-6));  // (12-digit x of a file)
  std::string csv = "x_m,z_m\n";
  for (std::size_t i = 0; i <= count; ++i) {
    const double x = std::min(p.to_m, p.from_m + static_cast<double>(i) * dx);
    csv += fmt::format("{:.12g},{:.12g}\n", x, p.road->at(x).height_m);
  }
  return csv;
}

// The estimate over segments of a quarter of the record (a power of two), so that each bin
// averages ~7 periodograms; the target where there is one.
std::string psd_csv(const CaseProfile& p, double& rms_m, double& target_rms_m) {
  const auto& z = p.base->heights_m();
  std::size_t segment = 8;
  while (segment * 8 <= z.size()) segment *= 2;
  const profile::PsdEstimate est = profile::welch_psd(z, p.base->dx_m(), segment);
  const bool random = profile::is_random(p.spec.kind);
  const auto spectrum = random ? std::optional(profile::spectrum_of(p.spec)) : std::nullopt;
  const double n_lo = 1.0 / p.spec.max_wavelength_m, n_hi = 1.0 / p.spec.min_wavelength_m;
  std::string csv = "n_cycles_per_m,wavelength_m,psd_m3,target_psd_m3\n";
  for (std::size_t i = 0; i < est.n_cycles_per_m.size(); ++i) {
    const double n = est.n_cycles_per_m[i];
    if (!(n > 0.0)) continue;
    const double target = spectrum && n >= n_lo && n <= n_hi ? spectrum->psd_m3(n) : std::nan("");
    csv += fmt::format("{:.12g},{:.12g},{:.12g},{:.12g}\n", n, 1.0 / n, est.psd_m3[i], target);
  }
  double ss = 0.0;
  for (const double v : z) ss += v * v;
  rms_m = std::sqrt(ss / static_cast<double>(z.size()));
  target_rms_m = spectrum ? std::sqrt(spectrum->variance_m2(n_lo, n_hi)) : std::nan("");
  return csv;
}

}  // namespace

int profile(const CommonOptions& o) {
  std::optional<CaseProfile> p;
  try {
    const CaseSpec spec = load_case(o.case_path, o.overrides);
    if (!spec.profile) {
      fmt::print(stderr, "error: {}: no [profile] table (docs/case-format.md, \"[profile]\")\n", o.case_path);
      return exit_bad_input;
    }
    const BeamModel beam = BeamModel::build(spec.beam);
    // The same sanity pass as vbi run (its --strict too): the profile is sampled along this beam.
    if (report_warnings(o, physics_warnings_before(spec, beam))) return exit_bad_input;
    p = case_profile(spec, beam);
    check_sample_count(*p, o.case_path);
  } catch (const CaseError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return exit_bad_input;
  } catch (const BeamError& e) {
    fmt::print(stderr, "error: {}: {}\n", o.case_path, e.what());
    return exit_bad_input;
  }
  // A spectrum needs a Welch segment of at least 8 samples, twice over.
  const bool spectrum = p->base && p->base->heights_m().size() >= 16;
  const std::vector<std::string> files = spectrum ? std::vector<std::string>{"profile.csv", "psd.csv"}
                                                  : std::vector<std::string>{"profile.csv"};
  double rms = 0.0, target_rms = std::nan("");
  const std::string profile_text = profile_csv(*p);
  const std::string psd_text = spectrum ? psd_csv(*p, rms, target_rms) : std::string();
  try {
    const fs::path dir = default_output_dir(o);
    int refused = 0;
    const auto dir_lock = claim_result_dir(dir, files, o.force, refused);
    if (!dir_lock) return refused;
    write_file_atomically(dir / "profile.csv", profile_text);
    if (spectrum) write_file_atomically(dir / "psd.csv", psd_text);
    if (!o.quiet) {
      fmt::print("profile of {}: {} from {:.6g} m to {:.6g} m", o.case_path,
                 name_of(profile::profile_kind_names, p->spec.kind), p->from_m, p->to_m);
      if (spectrum) fmt::print(", rms {:.4g} mm", 1e3 * rms);
      if (p->base && !spectrum)
        fmt::print(", {} samples: too few for a spectrum (psd.csv needs 16)", p->base->heights_m().size());
      if (std::isfinite(target_rms)) fmt::print(" (the spectrum's band: {:.4g} mm, before the end tapers)", 1e3 * target_rms);
      if (!p->spec.defects.empty()) fmt::print(", {} defect{}", p->spec.defects.size(), p->spec.defects.size() == 1 ? "" : "s");
      fmt::print("\nwrote {}\n", (dir / (spectrum ? "profile.csv and psd.csv" : "profile.csv")).string());
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return exit_output;
  }
  return exit_ok;
}

}  // namespace vbi::cli
