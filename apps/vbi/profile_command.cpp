// vbi profile: a case's road profile as its runs see it: DIR/profile.csv (x_m,z_m, readable
// back as a kind = "file" profile) and, for a random or measured profile, DIR/psd.csv (its
// Welch spectrum against the target spectrum).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>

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

std::string profile_csv(const ProfileSamples& p) {
  std::string csv = "x_m,z_m\n";
  for (std::size_t i = 0; i < p.x_m.size(); ++i) csv += fmt::format("{:.12g},{:.12g}\n", p.x_m[i], p.z_m[i]);
  return csv;
}

std::string psd_csv(const ProfilePsd& e) {
  std::string csv = "n_cycles_per_m,wavelength_m,psd_m3,target_psd_m3\n";
  for (std::size_t i = 0; i < e.n_cycles_per_m.size(); ++i) {
    csv += fmt::format("{:.12g},{:.12g},{:.12g},{:.12g}\n", e.n_cycles_per_m[i], e.wavelength_m[i], e.psd_m3[i],
                       e.target_psd_m3[i]);
  }
  return csv;
}

}  // namespace

int profile(const CommonOptions& o) {
  std::optional<CaseProfile> p;
  ProfileSamples samples;
  try {
    const CaseSpec spec = load_case(o.case_path, o.overrides);
    if (!spec.profile) {
      fmt::print(stderr, "error: {}: no [profile] table (docs/case-format.md, \"[profile]\")\n", o.case_path);
      return exit_bad_input;
    }
    const auto beam = std::make_shared<const BeamModel>(BeamModel::build(spec.beam));
    // The same sanity pass as vbi run (its --strict too): the profile is sampled along this beam.
    if (report_warnings(o, physics_warnings_before(spec, *beam))) return exit_bad_input;
    p = case_profile(spec, beam);
    samples = sample_case_profile(*p, o.case_path);
  } catch (const CaseError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return exit_bad_input;
  } catch (const BeamError& e) {
    fmt::print(stderr, "error: {}: {}\n", o.case_path, e.what());
    return exit_bad_input;
  }
  // A spectrum needs a Welch segment of at least 8 samples, twice over.
  const std::optional<ProfilePsd> psd = case_profile_psd(*p);
  const bool spectrum = psd.has_value();
  const std::vector<std::string> files = spectrum ? std::vector<std::string>{"profile.csv", "psd.csv"}
                                                  : std::vector<std::string>{"profile.csv"};
  const double rms = psd ? psd->rms_m : 0.0, target_rms = psd ? psd->target_rms_m : std::nan("");
  const std::string profile_text = profile_csv(samples);
  const std::string psd_text = spectrum ? psd_csv(*psd) : std::string();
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
