#pragma once
// The error bar of a run's answers: each probe's extremes and impact factor on the case's mesh
// of N elements a span, against the same run on 2N (and 4N) elements and at a tenth of its
// tolerances. The refined runs themselves are the case room's (vbi/case/error_estimate_runs.hpp);
// this header holds what they produce and the arithmetic of Richardson extrapolation.
//
// Mesh part. Values v₁, v₂ (, v₃) on N, 2N (, 4N) elements converge as v(h) = v∞ + C hᵖ:
//   two meshes, a known order p:  v∞ ≈ v₂ + (v₂ − v₁) / (2ᵖ − 1)
//   three meshes:                 p = log₂(|v₂ − v₁| / |v₃ − v₂|), v∞ ≈ v₃ + (v₃ − v₂) / (2ᵖ − 1)
// and the error of the run's own value is |v₁ − v∞|.
// Tolerance part (step-integrated methods): |v(rtol) − v(rtol / 10)| on the case's mesh.
// The estimate is their sum.

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace vbi {

/// The order a two-mesh estimate assumes: the Hermite beam element's. Its deflections and
/// frequencies converge as h⁴, its curvatures as h²; 2 is the cautious choice (with it the
/// estimate is at most 25 % larger than with 4); the orders observed on the Table 1 moving load
/// range from 1 to 6.8 (docs/validation.md, "Error estimates").
inline constexpr double known_mesh_order = 2.0;
/// Observed orders are clamped to [1, 8]: below 1 the meshes are not converging (the
/// extrapolation then moves a full difference beyond the finest), above 8 the two finer values
/// agree to rounding or to their tolerance and the finest is taken as converged.
inline constexpr double min_observed_order = 1.0;
inline constexpr double max_observed_order = 8.0;

/// One quantity's estimate: absolute, in the quantity's unit.
struct QuantityError {
  double error = 0.0;            ///< mesh + tolerance + modes
  double mesh_error = 0.0;       ///< |v₁ − v∞|
  double tolerance_error = 0.0;  ///< |v(rtol) − v(rtol / 10)|; 0 for the exact method
  /// A modal beam's truncation: |v(modes) − v(full FE)| on the case's mesh; 0 on a full FE beam.
  double modes_error = 0.0;
  double extrapolated = 0.0;     ///< v∞ of the meshes (Richardson)
};

struct ProbeErrorEstimate {
  std::string probe;
  QuantityError max, min;
  std::optional<QuantityError> impact_factor;
};

/// The order of an estimate's extrapolation (mesh_order below).
struct MeshOrder {
  std::optional<double> observed;
  double order = known_mesh_order;
  bool order_observed = false;  ///< the order is the observed one (not the known, not the clamp for "none")
};

struct ErrorEstimate {
  std::vector<int> elements_per_span;  ///< N, 2N (, 4N)
  /// With three meshes the order pooled over every probe quantity, else the element's known one.
  MeshOrder order;
  std::vector<double> rtol;    ///< the case's, and the tight run's (step-integrated methods only)
  bool covers_modes = false;   ///< a modal beam: its truncation was measured against full FE
  std::vector<ProbeErrorEstimate> probes;  ///< in the run's probe order
  int refined_runs = 0;
  double wall_time_s = 0.0;  ///< of the refined runs together
};

/// The observed order of values coarse to fine on meshes refined by 2, pooled: log₂ of
/// Σ |v₂ − v₁| / s over Σ |v₃ − v₂| / s for every quantity (triples, each with its scale s > 0).
/// Absent when the sums give no order (every difference 0, or the finer ones all 0).
struct MeshTriple {
  double coarse = 0.0, middle = 0.0, fine = 0.0;
  double scale = 1.0;
};
[[nodiscard]] std::optional<double> pooled_observed_order(std::span<const MeshTriple> triples);

/// v∞ of values coarse to fine (two or three, meshes refined by 2) at order p > 0; throws
/// std::invalid_argument otherwise.
[[nodiscard]] double richardson_extrapolate(std::span<const double> coarse_to_fine, double order);

/// The order an estimate on `meshes` meshes uses: with three, the pooled observed order of the
/// triples clamped to [min_observed_order, max_observed_order] (max_observed_order when there is
/// none: the finer meshes agree); with two, known_mesh_order.
[[nodiscard]] MeshOrder mesh_order(std::span<const MeshTriple> triples, std::size_t meshes);
/// summary.json's order_source: "observed", "converged" (three meshes, the finer two agree) or
/// "known" (two meshes: known_mesh_order).
[[nodiscard]] const char* order_source(const MeshOrder& order, std::size_t meshes);

/// An estimate above a relative tolerance: error > tol × |value|, an estimate equal to the
/// tolerance (or within 4 ulp of it: tol × value is how the user reads the bound) passes.
[[nodiscard]] bool exceeds_tolerance(double error, double value, double tolerance);

/// One quantity's error: the values coarse to fine at `order`, the base mesh's value at the
/// tight tolerance (the base value itself when there is no tight run) and, for a modal beam,
/// on the full FE model (the base value itself for a full FE beam).
[[nodiscard]] QuantityError quantity_error(std::span<const double> coarse_to_fine, double order, double tight_value,
                                           double full_model_value);

}  // namespace vbi
