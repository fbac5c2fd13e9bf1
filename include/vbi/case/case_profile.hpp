#pragma once
// A case's road profile as its run builds it ([profile], docs/case-format.md), for tools that
// show it (vbi profile): the spec with its extent resolved, the profile every wheel reads, and
// its smooth part alone (whose spectrum can be compared with the target).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vbi/beam/beam_model.hpp"
#include "vbi/case/case_spec.hpp"
#include "vbi/profile/profile_spec.hpp"

namespace vbi {

struct CaseProfile {
  profile::ProfileSpec spec;                            ///< from/to resolved for a random kind
  std::shared_ptr<const RoadProfile> road;              ///< what the wheels read (base + defects)
  std::shared_ptr<const profile::SampledProfile> base;  ///< the random or file part (null: defects only)
  double from_m = 0.0, to_m = 0.0;                      ///< where the profile is not zero
};

/// nullopt when the case has no [profile]. Throws CaseError as make_vehicle_simulation /
/// make_simulation do (the case must be runnable; a null beam too).
[[nodiscard]] std::optional<CaseProfile> case_profile(const CaseSpec& spec,
                                                     const std::shared_ptr<const BeamModel>& beam);

/// profile.csv's points: from from_m to to_m at the base's own grid (the spline the run reads
/// through it), or for defects alone 64 points over the shortest one. Throws CaseError naming
/// `profile` (or `profile.defects`) beyond 5e7 points, what a kind = "file" profile reads back.
struct ProfileSamples {
  std::vector<double> x_m, z_m;
};
[[nodiscard]] ProfileSamples sample_case_profile(const CaseProfile& p, const std::string& case_path);

/// psd.csv: the Welch estimate of the base's heights over segments of a quarter of the
/// record (a power of two), and the target spectrum where there is one (NaN elsewhere).
struct ProfilePsd {
  std::vector<double> n_cycles_per_m, wavelength_m, psd_m3, target_psd_m3;
  double rms_m = 0.0;         ///< of the base's heights
  double target_rms_m = 0.0;  ///< the target's over its band; NaN without a target
};
/// nullopt without a base of at least 16 samples (a Welch segment of 8, twice over).
[[nodiscard]] std::optional<ProfilePsd> case_profile_psd(const CaseProfile& p);

}  // namespace vbi
