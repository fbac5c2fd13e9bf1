#pragma once
// The one rule for "does this mode count below that cut-off frequency".
//
// A cut-off is often a computed frequency itself: EN 1990's max(30 Hz, 1.5 f₁, f₃) is f₃
// whenever f₃ governs, and the mode it names must count. Two eigensolvers (the dense w–θ
// block, the whole problem, subspace iteration) give the same mode to ~1e-13 relative, so a
// bare f <= cutoff keeps or drops that mode by rounding, and the answer jumps with the mesh.
// The rule counts a mode when f <= cutoff (1 + 1e-9): the inclusive side, with a tolerance
// 10⁴ above eigensolver rounding and far below any frequency change a mesh refinement makes.

namespace vbi {

/// Relative tolerance of every frequency cut-off (inclusive side).
inline constexpr double cutoff_relative_tolerance = 1e-9;

/// True when a mode of frequency f counts under the cut-off (see the file comment).
[[nodiscard]] constexpr bool mode_within_cutoff(double f_Hz, double cutoff_Hz) {
  return f_Hz <= cutoff_Hz * (1.0 + cutoff_relative_tolerance);
}

}  // namespace vbi
