#pragma once
// Everything a transient run needs, in SI, built from a case or by hand in C++.

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "vbi/beam/beam_model.hpp"
#include "vbi/enum_names.hpp"
#include "vbi/integrate/integrator.hpp"
#include "vbi/loads/moving_load.hpp"
#include "vbi/loads/road_profile.hpp"

namespace vbi {

enum class ProbeQuantity {
  Deflection,        ///< w(x, t), m (up +)
  Velocity,          ///< ∂w/∂t, m/s
  Acceleration,      ///< ∂²w/∂t², m/s²
  Longitudinal,      ///< u(x, t), m
  Rotation,          ///< θ = ∂w/∂x, rad
  ContactForce,      ///< force between moving mass and beam, N (compression +)
  MassDisplacement,  ///< vertical displacement of the moving mass, m (up +)
  Moment,            ///< bending moment M(x, t), N m (sagging +); the exact method only
};
/// The case-file names ([[probes]] quantity), also summary.json's; all but contact_force and
/// mass_displacement are the beam's.
inline constexpr EnumNames<ProbeQuantity, 8> probe_quantity_names{{{ProbeQuantity::Deflection, "deflection"},
                                                                   {ProbeQuantity::Velocity, "velocity"},
                                                                   {ProbeQuantity::Acceleration, "acceleration"},
                                                                   {ProbeQuantity::Longitudinal, "longitudinal"},
                                                                   {ProbeQuantity::Rotation, "rotation"},
                                                                   {ProbeQuantity::Moment, "moment"},
                                                                   {ProbeQuantity::ContactForce, "contact_force"},
                                                                   {ProbeQuantity::MassDisplacement, "mass_displacement"}}};

struct Probe {
  std::string name;
  ProbeQuantity quantity = ProbeQuantity::Deflection;
  double x_m = 0.0;  ///< for beam quantities
  /// Acceleration probes: count only the vertical modes up to this frequency (EN 1991-2's rule
  /// for deck acceleration; every method, beam_dynamics.hpp); 0 counts every mode.
  double cutoff_Hz = 0.0;
};

[[nodiscard]] const char* to_string(ProbeQuantity q);
[[nodiscard]] const char* unit_of(ProbeQuantity q);

/// A reduced beam: the lowest vertical modes (a count, or all below a cut-off), plus a
/// static correction of the probes for the truncated modes (mode-acceleration method:
/// v = Φ q + (K⁻¹ − Φ Ω⁻² Φᵀ) P(t)).
struct BeamReduction {
  bool enabled = false;
  int mode_count = 0;            ///< 0: use the cut-off
  double cutoff_Hz = 0.0;        ///< used when mode_count = 0
  bool static_correction = true;
  bool include_longitudinal = false;
};

struct SimulationSpec {
  /// The built beam: shared and immutable, never null in a valid spec. Copies of a spec (the
  /// points of a sweep with the same beam) share one built beam instead of copying it.
  std::shared_ptr<const BeamModel> beam;
  MovingLoadSpec load;
  IntegratorOptions integrator;
  BeamReduction reduction;
  std::vector<Probe> probes;
  double t_end_s = 0.0;
  double output_interval_s = 0.0;
  /// Restart the integrator where a contact point crosses a node, enters or leaves: the
  /// load path is only piecewise smooth there.
  bool restart_at_nodes = true;
  /// The road's surface profile r(x) (approach, deck and exit), which a moving mass rides;
  /// null: a smooth road. Moving forces do not see it.
  std::shared_ptr<const RoadProfile> road_profile;
};

}  // namespace vbi
