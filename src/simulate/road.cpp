#include "vbi/simulate/road.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace vbi {

Road::Road(const BeamDynamics* deck, double deck_length_m, std::shared_ptr<const RoadProfile> profile)
    : deck_(deck), deck_length_m_(deck_length_m), profile_(std::move(profile)) {}

bool Road::at_deck_end(double x_m) const {
  const double band = 1e-10 * std::max(1.0, deck_length_m_);
  return std::abs(x_m) <= band || std::abs(x_m - deck_length_m_) <= band;
}

bool Road::on_deck(double x_m, double vx_m_per_s) const {
  if (vx_m_per_s == 0.0 || !at_deck_end(x_m)) return on_deck(x_m);
  // At x = 0 forwards is onto the deck, at x = L backwards.
  return std::abs(x_m) < std::abs(x_m - deck_length_m_) ? vx_m_per_s > 0.0 : vx_m_per_s < 0.0;
}

RoadSurface Road::surface(double x_m, double vx_m_per_s, const ConstVectorRef& d, const ConstVectorRef& dv,
                          BeamDynamics::Shape& shape) const {
  RoadSurface s;
  s.on_deck = on_deck(x_m, vx_m_per_s);
  if (deck_ != nullptr && s.on_deck) {
    deck_->shape_at(x_m, shape);
    s.height_m = shape.w_of(d);
    s.slope = shape.dot(shape.dw, shape.mdw, d);
    s.height_rate_m_per_s = shape.w_of(dv);
    s.axial_rate_m_per_s = shape.u_of(dv);
  }
  if (profile_) {  // (skipped on a smooth road: its results stay bit-identical)
    const ProfilePoint r = profile_->at(x_m);
    s.height_m += r.height_m;
    s.slope += r.slope;
    s.profile_curvature_per_m = r.curvature_per_m;
  }
  return s;
}

double Road::height_m(double x_m, const ConstVectorRef& d, BeamDynamics::Shape& shape) const {
  double z = 0.0;
  if (deck_ != nullptr && on_deck(x_m)) {
    deck_->shape_at(x_m, shape);
    z = shape.w_of(d);
  }
  if (profile_) z += profile_->at(x_m).height_m;
  return z;
}

double profile_step_limit_s(const RoadProfile* profile, double speed_m_per_s) {
  if (profile == nullptr || !(speed_m_per_s > 0.0)) return 0.0;
  const double wavelength = profile->shortest_wavelength_m();
  if (!(wavelength > 0.0)) return 0.0;
  return wavelength / speed_m_per_s / 8.0;
}

double tighter_step_limit(double a_s, double b_s) {
  if (!(a_s > 0.0)) return b_s;
  if (!(b_s > 0.0)) return a_s;
  return std::min(a_s, b_s);
}

}  // namespace vbi
