// The contact point's motion back-calculated from a vehicle's own response
// (vbi/signal/contact_point.hpp) against the closed form: a sprung mass riding a contact point
// that moves as A sin ωt, in its steady state, gives back that motion.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <stdexcept>
#include <vector>

#include "vbi/signal/contact_point.hpp"

namespace vbi::signal {
namespace {

constexpr double kTwoPi = 6.283185307179586476925;

// Yang 2004's vehicle (1200 kg on 500 kN/m, 3.25 Hz) with damping c (ζ = c / (2 √(k m))) on a
// contact point moving as A sin ωt at the bridge's 2.08 Hz. Steady state: u = Im(H A e^{iωt}),
// H = (k + icω) / (k − mω² + icω); g = m ü + c u̇ + k u sampled at dt, and u_c back from g.
struct SprungMass {
  double m = 1200.0, k = 500e3, c = 0.0, A = 1e-3, w = kTwoPi * 2.08;
  std::vector<double> g(double dt, std::size_t n) const {
    const std::complex<double> H = std::complex<double>(k, c * w) / std::complex<double>(k - m * w * w, c * w);
    std::vector<double> out(n);
    for (std::size_t j = 0; j < n; ++j) {
      const std::complex<double> e = H * A * std::exp(std::complex<double>(0.0, w * static_cast<double>(j) * dt));
      const double u = e.imag();
      const double ud = (std::complex<double>(0.0, w) * e).imag();
      const double udd = (-w * w * e).imag();
      out[j] = m * udd + c * ud + k * u;
    }
    return out;
  }
};

// Undamped: u_c = g / k, exact to rounding (1e-12 of A).
TEST(ContactPoint, UndampedSprungMassGivesBackItsContactPointExactly) {
  const SprungMass s;
  const double dt = 0.01;
  const std::vector<double> uc = contact_point_response(s.g(dt, 500), dt, s.k, 0.0);
  for (std::size_t j = 0; j < uc.size(); ++j) {
    EXPECT_NEAR(uc[j], s.A * std::sin(s.w * static_cast<double>(j) * dt), 1e-12 * s.A) << j;
  }
}

// Damped (ζ = 0.1, τ = c/k = 0.01 s), from u_c(0) = 0. The step is exact for g linear between
// samples, so the error is that of g's linear interpolation, whose mean over a step, −Δt² g''/12,
// passes the filter 1/(1 + iωτ) unchanged: (ωΔt)²/12 = 1.42e-5 of A at dt = 1 ms, and measured
// so. Bound 2e-5 of A (the next order is (ωΔt)⁴), which a step taking g constant over the
// interval (½ ωΔt ≈ 6.5e-3 of A) or dropping its slope fails.
TEST(ContactPoint, DampedSprungMassGivesBackItsContactPointToTheSamplingError) {
  SprungMass s;
  s.c = 0.1 * 2.0 * std::sqrt(s.k * s.m);
  const double dt = 1e-3;
  const std::vector<double> uc = contact_point_response(s.g(dt, 3000), dt, s.k, s.c, 0.0);
  double worst = 0.0;
  for (std::size_t j = 0; j < uc.size(); ++j) {
    worst = std::max(worst, std::abs(uc[j] - s.A * std::sin(s.w * static_cast<double>(j) * dt)));
  }
  EXPECT_LT(worst, 2e-5 * s.A);
}

TEST(ContactPoint, BadInputNamesTheArgument) {
  const std::vector<double> g(10, 1.0);
  EXPECT_THROW((void)contact_point_response({}, 0.01, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW((void)contact_point_response(g, 0.0, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW((void)contact_point_response(g, 0.01, 0.0, 0.0), std::invalid_argument);
  try {
    (void)contact_point_response(g, 0.01, 1.0, -1.0);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("c = -1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vbi::signal
