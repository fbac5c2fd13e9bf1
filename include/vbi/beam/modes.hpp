#pragma once
// Natural modes of the undamped beam: K φ = ω² M φ on the active DOFs.
//
// Small models (up to `dense_limit` DOFs) use Eigen's dense generalized self-adjoint solver.
// Larger ones use subspace iteration (Bathe, Finite Element Procedures, §11.6): a block of
// q = max(2p, p + 8) vectors, X ← (K + σM)⁻¹ M X with one sparse CHOLMOD factorisation,
// then a Rayleigh–Ritz projection, until the p wanted eigenvalues change by less than
// `tolerance` (relative). σ = 0 unless K is singular (an unrestrained rigid-body motion),
// then a small shift. Memory stays O(n q); nothing n × n is formed.

#include <atomic>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "vbi/enum_names.hpp"

namespace vbi {

enum class ModeMethod { Automatic, Dense, SubspaceIteration };
/// The case-file names ([modes] method).
inline constexpr EnumNames<ModeMethod, 3> mode_method_names{
    {{ModeMethod::Automatic, "auto"}, {ModeMethod::Dense, "dense"}, {ModeMethod::SubspaceIteration, "subspace"}}};

struct ModeOptions {
  int count = 10;
  ModeMethod method = ModeMethod::Automatic;
  int dense_limit = 600;
  double tolerance = 1e-12;
  int max_iterations = 500;
};

struct ModalBasis {
  std::vector<double> omega_rad_per_s;  ///< ascending
  Eigen::MatrixXd shapes;               ///< active DOFs × count, M-orthonormal (φᵀ M φ = I)
  ModeMethod method_used = ModeMethod::Dense;
  int iterations = 0;
};

/// Lowest `options.count` modes (fewer if the model has fewer DOFs) of any K, M pair.
/// `stop`: as for compute_beam_modes.
[[nodiscard]] ModalBasis compute_modes(const Eigen::SparseMatrix<double>& stiffness,
                                       const Eigen::SparseMatrix<double>& mass, const ModeOptions& options,
                                       const std::atomic<bool>* stop = nullptr);

}  // namespace vbi

namespace vbi {

class BeamModel;

/// A beam mode is vertical (bending) or longitudinal (axial): the two are uncoupled, so
/// each mode's kinetic energy φᵀMφ sits almost wholly in w/θ or in u DOFs.
enum class BeamModeKind { Vertical, Longitudinal };

struct BeamModes {
  ModalBasis basis;
  std::vector<BeamModeKind> kind;
  [[nodiscard]] std::vector<double> frequencies_Hz() const;
  /// Indices (into basis) of the vertical modes, ascending.
  [[nodiscard]] std::vector<int> vertical() const;
};

/// `stop`: polled at every subspace iteration; when raised, throws vbi::Interrupted
/// (vbi/interrupted.hpp). The dense solver is one library call and does not poll.
[[nodiscard]] BeamModes compute_beam_modes(const BeamModel& model, const ModeOptions& options,
                                           const std::atomic<bool>* stop = nullptr);
[[nodiscard]] const char* to_string(BeamModeKind kind);

}  // namespace vbi
