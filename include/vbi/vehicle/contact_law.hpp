#pragma once
// The normal contact law of a wheel on the road, as a value: one struct per law, each with the
// same four members, held in one variant (`NormalContactLaw`). The wheel code calls the free
// functions at the bottom and never asks which law it has, except for the rigid law, whose force
// is a Lagrange multiplier of the coupled solve rather than a function of the overlap.
//
// Overlap δ = R − (y_centre − z(x_centre)) (> 0 in contact, z the road's surface):
//   Hertz   N = K_H δ^{3/2}   (Park & Park, Eq. 27)
//   Linear  N = k δ
//   Rigid   δ = 0 is a constraint; N is its multiplier (tensile values are reported, not clipped)
// The compliant laws are unilateral (N = 0 for δ ≤ 0) and may add contact damping c δ̇
// (WheelSpec::damping_N_s_per_m), never making N tensile.
//
// To add a law: a struct with elastic_force_N, stiffness_N_per_m, potential_J and
// overlap_under_m, an entry in the variant, and a case-file name in contact_law_names.

#include <cmath>
#include <variant>

#include "vbi/enum_names.hpp"

namespace vbi {

/// Which law a wheel has (the case-file key `contact` names it).
enum class ContactLaw { Hertz, Linear, Rigid };
/// The case-file names ([[vehicles.wheels]] contact).
inline constexpr EnumNames<ContactLaw, 3> contact_law_names{
    {{ContactLaw::Hertz, "hertz"}, {ContactLaw::Linear, "linear"}, {ContactLaw::Rigid, "rigid"}}};

/// N = K_H δ^{3/2}.
struct HertzContact {
  double constant_N_per_m1_5 = 0.0;  ///< K_H
  static constexpr ContactLaw kind = ContactLaw::Hertz;
  [[nodiscard]] double elastic_force_N(double overlap_m) const { return constant_N_per_m1_5 * overlap_m * std::sqrt(overlap_m); }
  [[nodiscard]] double stiffness_N_per_m(double overlap_m) const { return 1.5 * constant_N_per_m1_5 * std::sqrt(overlap_m); }
  [[nodiscard]] double potential_J(double overlap_m) const { return 0.4 * constant_N_per_m1_5 * std::pow(overlap_m, 2.5); }
  [[nodiscard]] double overlap_under_m(double load_N) const { return std::pow(load_N / constant_N_per_m1_5, 2.0 / 3.0); }
  friend bool operator==(const HertzContact&, const HertzContact&) = default;
};

/// N = k δ.
struct LinearContact {
  double spring_N_per_m = 0.0;  ///< k
  static constexpr ContactLaw kind = ContactLaw::Linear;
  [[nodiscard]] double elastic_force_N(double overlap_m) const { return spring_N_per_m * overlap_m; }
  [[nodiscard]] double stiffness_N_per_m(double /*overlap_m*/) const { return spring_N_per_m; }
  [[nodiscard]] double potential_J(double overlap_m) const { return 0.5 * spring_N_per_m * overlap_m * overlap_m; }
  [[nodiscard]] double overlap_under_m(double load_N) const { return load_N / spring_N_per_m; }
  friend bool operator==(const LinearContact&, const LinearContact&) = default;
};

/// δ = 0 held by a constraint: no force law of its own (the coupled solve gives N), no stored
/// energy, no overlap under load.
struct RigidContact {
  static constexpr ContactLaw kind = ContactLaw::Rigid;
  [[nodiscard]] double elastic_force_N(double /*overlap_m*/) const { return 0.0; }
  [[nodiscard]] double stiffness_N_per_m(double /*overlap_m*/) const { return 0.0; }
  [[nodiscard]] double potential_J(double /*overlap_m*/) const { return 0.0; }
  [[nodiscard]] double overlap_under_m(double /*load_N*/) const { return 0.0; }
  friend bool operator==(const RigidContact&, const RigidContact&) = default;
};

using NormalContactLaw = std::variant<HertzContact, LinearContact, RigidContact>;

[[nodiscard]] inline ContactLaw kind_of(const NormalContactLaw& law) {
  return std::visit([](const auto& l) { return l.kind; }, law);
}
[[nodiscard]] inline bool is_rigid(const NormalContactLaw& law) { return std::holds_alternative<RigidContact>(law); }

/// The elastic normal force at overlap δ: 0 out of contact (δ ≤ 0) and for the rigid law.
[[nodiscard]] inline double elastic_force_N(const NormalContactLaw& law, double overlap_m) {
  if (!(overlap_m > 0.0)) return 0.0;
  return std::visit([overlap_m](const auto& l) { return l.elastic_force_N(overlap_m); }, law);
}
/// dN/dδ at δ (0 out of contact).
[[nodiscard]] inline double contact_stiffness_N_per_m(const NormalContactLaw& law, double overlap_m) {
  if (!(overlap_m > 0.0)) return 0.0;
  return std::visit([overlap_m](const auto& l) { return l.stiffness_N_per_m(overlap_m); }, law);
}
/// The energy stored in the contact at δ (0 out of contact).
[[nodiscard]] inline double contact_potential_J(const NormalContactLaw& law, double overlap_m) {
  if (!(overlap_m > 0.0)) return 0.0;
  return std::visit([overlap_m](const auto& l) { return l.potential_J(overlap_m); }, law);
}
/// The overlap at which the elastic force equals `load_N` (0 for the rigid law).
[[nodiscard]] inline double overlap_under_m(const NormalContactLaw& law, double load_N) {
  return std::visit([load_N](const auto& l) { return l.overlap_under_m(load_N); }, law);
}
/// The law's constant, for messages and checks: K_H, k, or 0 for the rigid law.
[[nodiscard]] inline double law_constant(const NormalContactLaw& law) {
  if (const auto* h = std::get_if<HertzContact>(&law)) return h->constant_N_per_m1_5;
  if (const auto* k = std::get_if<LinearContact>(&law)) return k->spring_N_per_m;
  return 0.0;
}

}  // namespace vbi
