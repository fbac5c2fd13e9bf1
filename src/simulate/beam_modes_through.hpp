#pragma once
// The beam's modes up to a frequency: compute_beam_modes with ever more modes (doubling from
// options.count) until the last one computed lies above the cut-off (mode_cutoff.hpp's
// inclusive rule) or every mode is computed. The caller picks the kinds and the modes it keeps.

#include <algorithm>

#include "vbi/beam/beam_model.hpp"
#include "vbi/beam/mode_cutoff.hpp"
#include "vbi/beam/modes.hpp"

namespace vbi::simulate_detail {

[[nodiscard]] inline BeamModes beam_modes_through(const BeamModel& beam, double cutoff_Hz, ModeOptions options) {
  const int n_active = beam.active_dof_count();
  options.count = std::min(n_active, options.count);
  for (;;) {
    BeamModes modes = compute_beam_modes(beam, options);
    const auto f = modes.frequencies_Hz();
    if (options.count >= n_active || (!f.empty() && !mode_within_cutoff(f.back(), cutoff_Hz))) return modes;
    options.count = std::min(n_active, 2 * options.count);
  }
}

}  // namespace vbi::simulate_detail
