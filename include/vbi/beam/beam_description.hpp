#pragma once
// What a beam is, in SI, before any matrix exists: spans, sections, supports and
// foundations. Built by the case loader or by hand in C++; BeamModel::build checks it.

#include <optional>
#include <vector>

#include "vbi/enum_names.hpp"

namespace vbi {

struct SectionProperties {
  double EI_Nm2 = 0.0;                    ///< flexural rigidity
  double EA_N = 0.0;                      ///< axial rigidity
  double mass_per_length_kg_per_m = 0.0;  ///< m (the paper's M_B)
  bool operator==(const SectionProperties&) const = default;
};

struct Span {
  double length_m = 0.0;
  SectionProperties section;
  bool operator==(const Span&) const = default;
};

/// Overrides the section of its span(s) over [from, to] (non-uniform beams).
struct Segment {
  double from_m = 0.0;
  double to_m = 0.0;
  SectionProperties section;
  bool operator==(const Segment&) const = default;
};

/// Springs and dampers at one point: vertical (on w), longitudinal (on u), rotational (on θ).
struct PointSprings {
  double vertical_N_per_m = 0.0;
  double longitudinal_N_per_m = 0.0;
  double rotational_Nm_per_rad = 0.0;
  double vertical_damping_Ns_per_m = 0.0;
  double longitudinal_damping_Ns_per_m = 0.0;
  double rotational_damping_Nms_per_rad = 0.0;
  bool operator==(const PointSprings&) const = default;
};

/// Support at a span boundary. Pinned: u, w fixed. Roller: w fixed. Clamped: u, w, θ fixed.
/// Free: nothing. Elastic: nothing fixed, springs act (`springs`).
enum class SupportKind { Free, Pinned, Roller, Clamped, Elastic };
/// The case-file names ([beam] supports).
inline constexpr EnumNames<SupportKind, 5> support_kind_names{{{SupportKind::Free, "free"},
                                                               {SupportKind::Pinned, "pinned"},
                                                               {SupportKind::Roller, "roller"},
                                                               {SupportKind::Clamped, "clamped"},
                                                               {SupportKind::Elastic, "elastic"}}};

struct Support {
  SupportKind kind = SupportKind::Pinned;
  PointSprings springs;  ///< used by Elastic (and added to any kind's free DOFs)
  bool operator==(const Support&) const = default;
};

/// Continuous foundation over [from, to] per unit length: the paper's K_vc, C_vc, K_lc, C_lc.
struct ContinuousFoundation {
  double from_m = 0.0;
  double to_m = 0.0;
  double vertical_N_per_m2 = 0.0;
  double vertical_damping_Ns_per_m2 = 0.0;
  double longitudinal_N_per_m2 = 0.0;
  double longitudinal_damping_Ns_per_m2 = 0.0;
  bool operator==(const ContinuousFoundation&) const = default;
};

/// Discrete foundation at x (a node is placed there): the paper's F_vd, F_ld, F_nr terms.
/// These forces are linear in the nodal DOFs, so they are assembled as nodal stiffness
/// and damping entries — the same equations, kept implicit for the integrator.
struct DiscreteFoundation {
  double x_m = 0.0;
  PointSprings springs;
  bool operator==(const DiscreteFoundation&) const = default;
};

enum class MassMatrixKind { Consistent, Lumped };
/// The case-file names ([beam] mass_matrix).
inline constexpr EnumNames<MassMatrixKind, 2> mass_matrix_kind_names{
    {{MassMatrixKind::Consistent, "consistent"}, {MassMatrixKind::Lumped, "lumped"}}};

/// C = alpha M + beta K_beam (+ foundation dampers). Either given directly or from damping
/// ratios at two modes of the undamped beam: ζ_i = alpha / (2 ω_i) + beta ω_i / 2.
struct RayleighDamping {
  double alpha_per_s = 0.0;
  double beta_s = 0.0;
  bool operator==(const RayleighDamping&) const = default;
};
struct ModalDampingRatios {
  int mode_a = 1;
  int mode_b = 2;
  double ratio_a = 0.0;
  double ratio_b = 0.0;
  bool operator==(const ModalDampingRatios&) const = default;
};

struct BeamDescription {
  std::vector<Span> spans;
  int elements_per_span = 4;
  std::vector<Support> supports;  ///< spans.size() + 1, at the span boundaries
  std::vector<Segment> segments;
  std::vector<ContinuousFoundation> continuous_foundations;
  std::vector<DiscreteFoundation> discrete_foundations;
  MassMatrixKind mass_matrix = MassMatrixKind::Consistent;
  std::optional<RayleighDamping> rayleigh;
  std::optional<ModalDampingRatios> modal_damping;
  bool operator==(const BeamDescription&) const = default;
};

}  // namespace vbi
