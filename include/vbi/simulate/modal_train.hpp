#pragma once
// A train of railway cars crossing a beam, as the railway check's interaction model runs it
// (docs/rail.md, "The interaction model"; theory.md, "A train on the modal beam"):
//
//   - each car is the 10-DOF linear model of a railcar (vbi/vehicle/builders.hpp): body and
//     bogies in bounce and pitch, the four wheelsets in bounce, on the primary and secondary
//     suspensions. It is what the built multibody railcar linearises to about its static
//     equilibrium (tests/vehicle/builders_test.cpp holds the two to 1e-8 in frequency);
//   - each wheelset presses on the road through its contact law linearised at its static load
//     (Hertz: k = 1.5 K_H δ₀^{1/2}), with the wheel's contact damping c. The contact is held:
//     a wheel whose force would turn tensile ends the run as failed (the multibody run lets it
//     lift off; the linear model does not);
//   - the beam is its lowest vertical modes (M-orthonormal Φ, Ω, damping Φᵀ C Φ), the modes
//     above them entering the deflection probes as a static correction (K⁻¹ − Φ Ω⁻² Φᵀ) P(t);
//   - everything moves at one constant speed v; wheel j is at x_j(t) = x_j0 + v t.
//
// Coordinates: q (modal amplitudes), per car z = [y_B, θ_B, y_f, θ_f, y_r, θ_r, y_1 .. y_4]
// from static equilibrium on level rigid ground (up +, θ counter-clockwise +, x forward). With
// u_j = φ(x_j)ᵀ q the deck's rise under wheel j (0 off the deck, rigid ground) and
// u̇_j = φ(x_j)ᵀ q̇ + v φ'(x_j)ᵀ q,
//   N_j = N0_j + k_j (u_j − y_j) + c (u̇_j − ẏ_j)           (the wheel force, pressing +)
//   q̈ + D q̇ + Ω² q = −Σ_j φ(x_j) N_j                      (wheels on 0 ≤ x ≤ L)
//   M_c z̈ + C_c ż + K_c z = Σ_{j ∈ c} e_j (N_j − N0_j)
// integrated by the Newmark average-acceleration rule (β = 1/4, γ = 1/2: the trapezoidal rule,
// second order, no numerical damping) at a fixed step. Each car's effective matrix
// K_c + a₀ M_c + a₁ C_c (with its contact springs) does not change from step to step, so it is
// inverted once; each step condenses the cars onto the beam's modes, solves the modes × modes
// system and recovers the cars: the cost of a step is linear in the cars and the wheels on the
// deck, and the whole run is milliseconds.
//
// The deck acceleration at a probe counts the modes up to a cut-off (EN 1990 A2.4.4.2.1(4):
// the modes the check counts); peaks are the largest |value| over the steps, refined by the
// parabola through the three samples around each.

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "vbi/beam/beam_model.hpp"
#include "vbi/loads/train.hpp"
#include "vbi/vehicle/builders.hpp"
#include "vbi/vehicle/contact_law.hpp"

namespace vbi {

struct ModalTrainSpec {
  std::shared_ptr<const BeamModel> beam;
  /// Front to rear, placed coupler to coupler as build_train places them (leading_axles).
  std::vector<RailcarParameters> cars;
  /// Every wheel's law (Hertz or linear; rigid is refused) and contact damping.
  NormalContactLaw contact = HertzContact{};
  double contact_damping_N_s_per_m = 0.0;
  double gravity_m_per_s2 = 9.80665;
  /// Deck points: the deflection and the acceleration at each.
  std::vector<double> deck_x_m;
  /// The deck acceleration counts the modes up to this frequency (mode_within_cutoff); 0: all kept.
  double acceleration_cutoff_Hz = 0.0;
  /// The beam modes kept in the dynamics: every vertical mode up to this frequency (and at least
  /// those the acceleration counts). 0: the rule, max(2 × the acceleration cut-off, 1.5 × the
  /// highest wheel hop) (docs/rail.md, "The interaction model").
  double mode_cutoff_Hz = 0.0;
  /// The fixed step; 0: the rule, 1 / (40 f) with f the larger of the highest counted mode and
  /// the highest wheel hop.
  double time_step_s = 0.0;
  /// The leading wheel's distance before the deck (x = 0) at t = 0.
  double lead_in_m = 1.0;
  /// The run ends this long after the last wheel leaves the deck.
  double after_exit_s = 0.0;
  /// false: the wheel forces stay at their static values (the same axle loads as moving
  /// forces on the same modal beam and step: a check of the beam side against the exact method).
  bool vehicle_dynamics = true;
};

enum class ModalTrainStatus { Ok, ContactLost, Interrupted };

/// One crossing: peaks of |value| over the run.
struct ModalTrainResult {
  ModalTrainStatus status = ModalTrainStatus::Ok;
  std::string message;               ///< why it is not Ok
  std::vector<double> deflection_m;  ///< per deck point
  std::vector<double> acceleration_m_per_s2;      ///< per deck point, modes up to the cut-off
  std::vector<double> body_acceleration_m_per_s2;  ///< per car, the body's vertical ÿ_B
  double min_contact_force_N = 0.0;  ///< the smallest wheel force on the deck (pressing +)
  long steps = 0;
};

/// What does not change with the speed: the modes, the cars' condensed matrices at the step,
/// the probes. Immutable; run() may be called from several threads at once.
class ModalTrainModel {
 public:
  /// Throws std::invalid_argument for a bad spec (no beam or cars, a rigid contact law, a deck
  /// point off the beam) and BeamError / std::runtime_error when the modes cannot be found.
  explicit ModalTrainModel(ModalTrainSpec spec);
  ~ModalTrainModel();
  ModalTrainModel(ModalTrainModel&&) noexcept;
  ModalTrainModel& operator=(ModalTrainModel&&) noexcept;

  /// The train crossing at `speed` (> 0) from its start lead_in_m before the deck until
  /// after_exit_s after its last wheel has left. `stop`: polled every few thousand steps.
  [[nodiscard]] ModalTrainResult run(double speed_m_per_s, const std::atomic<bool>* stop = nullptr) const;

  [[nodiscard]] const ModalTrainSpec& spec() const;
  /// The static wheel loads (N, pressing +) at their distance behind the leading wheel, front to
  /// rear: the moving-force model of the same train.
  [[nodiscard]] const std::vector<TrainAxle>& static_axle_loads() const;
  /// From the leading wheel to the last.
  [[nodiscard]] double length_m() const;
  [[nodiscard]] double time_step_s() const;
  [[nodiscard]] int modes_kept() const;
  [[nodiscard]] int modes_counted() const;  ///< by the acceleration cut-off
  [[nodiscard]] const std::vector<double>& mode_frequencies_Hz() const;  ///< of the kept modes
  /// √(k_j / m_w) / 2π over the wheels: the wheelset bouncing on its linearised contact.
  [[nodiscard]] double highest_wheel_hop_Hz() const;
  /// The steps of a run at `speed`.
  [[nodiscard]] long steps_at(double speed_m_per_s) const;

 private:
  struct Impl;
  std::unique_ptr<const Impl> impl_;
};

[[nodiscard]] const char* to_string(ModalTrainStatus status);

}  // namespace vbi
