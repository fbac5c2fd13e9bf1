// Spectra of sampled signals (vbi/signal/spectrum.hpp) against their closed forms: a sinusoid's
// peak where and as high as the sinusoid, two sinusoids in the order of their amplitudes, and
// Welch's estimate integrating to the mean square.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "vbi/signal/spectrum.hpp"

namespace vbi::signal {
namespace {

constexpr double kTwoPi = 6.283185307179586476925;

std::vector<double> sampled(double dt, std::size_t n, const std::vector<std::pair<double, double>>& waves,
                            double offset) {
  std::vector<double> x(n, offset);
  for (std::size_t j = 0; j < n; ++j) {
    for (const auto& [a, f] : waves) x[j] += a * std::sin(kTwoPi * f * static_cast<double>(j) * dt + 0.3);
  }
  return x;
}

// 0.3 sin(2π 2.08 t) + 0.05 (Yang 2004's bridge frequency) over 10 s at 100 Hz, padded 8-fold: the
// bins are 1/(8192 · 0.01) = 0.0122 Hz apart and 2.08 Hz lies between two. The parabola through
// the peak's bins finds the frequency to a small part of a bin and the height to the window's
// curvature there: measured 7e-6 Hz and 2e-5 of the height. Bounds 0.005 of a padded bin
// (6e-5 Hz) and 1e-3 of the height: what a drive-by identification reads off (Yang 2004 asks for
// f₁ within 2 %) with margin, and failed by an unrefined bin (up to half a bin, 6e-3 Hz) or a
// window gain left in (Hann's 0.5).
TEST(Spectrum, SinusoidsPeakSitsAtItsFrequencyAndHasItsAmplitude) {
  const double dt = 0.01;
  const Spectrum s = amplitude_spectrum(sampled(dt, 1000, {{0.3, 2.08}}, 0.05), dt);
  ASSERT_EQ(s.f_Hz.size(), 8192U / 2 + 1);
  const double df = s.f_Hz[1];
  EXPECT_NEAR(df, 1.0 / 81.92, 1e-15);
  const std::vector<Peak> p = strongest_peaks(s, 1);
  ASSERT_EQ(p.size(), 1U);
  EXPECT_NEAR(p[0].f_Hz, 2.08, 0.005 * df);
  EXPECT_NEAR(p[0].value, 0.3, 1e-3 * 0.3);
  // The window-weighted mean is removed: nothing at f = 0 (rounding of the sums only).
  EXPECT_LT(s.value[0], 1e-12 * 0.3);
}

// A vehicle's 3.25 Hz (amplitude 1) over a bridge's 2.08 Hz (0.4): two peaks, strongest first,
// and a minimum separation that keeps the Hann side lobes of the strong one out (the first side
// lobe sits 2.5 unpadded bins off, at 3.2 % of the peak, below the weak wave's 40 %).
TEST(Spectrum, TwoSinusoidsGiveTwoPeaksStrongestFirst) {
  const double dt = 0.01;
  const Spectrum s = amplitude_spectrum(sampled(dt, 2000, {{1.0, 3.25}, {0.4, 2.08}}, 0.0), dt);
  const std::vector<Peak> p = strongest_peaks(s, 2, 0.3);
  ASSERT_EQ(p.size(), 2U);
  const double df = s.f_Hz[1];
  // (each wave's leakage under the other's peak: measured below 5e-5 of the height; bound 2e-3)
  EXPECT_NEAR(p[0].f_Hz, 3.25, 0.005 * df);
  EXPECT_NEAR(p[1].f_Hz, 2.08, 0.005 * df);
  EXPECT_NEAR(p[0].value, 1.0, 2e-3);
  EXPECT_NEAR(p[1].value, 0.4, 2e-3);
  // Restricted to a band, only the weak one.
  const std::vector<Peak> band = strongest_peaks(s, 1, 0.0, 1.5, 2.5);
  ASSERT_EQ(band.size(), 1U);
  EXPECT_NEAR(band[0].f_Hz, 2.08, 0.005 * df);
}

// Parseval for Welch's estimate: Σ G Δf = the mean square of the signal less its mean, a²/2 for
// a sinusoid. The Hann window's power is divided out, so the sum holds to the segments' own
// means and the leakage past the bins (measured 2.3e-4; bound 1e-3, which a one-sided factor or
// the window's power left out would miss by 2× or more).
TEST(Spectrum, WelchPsdOfASinusoidIntegratesToItsMeanSquare) {
  const double dt = 0.01, a = 0.3;
  const Spectrum g = welch_psd(sampled(dt, 4096, {{a, 2.08}}, 0.05), dt, 512);
  const double df = g.f_Hz[1] - g.f_Hz[0];
  EXPECT_NEAR(g.f_Hz[0], df, 1e-15);
  double sum = 0.0;
  for (const double v : g.value) sum += v * df;
  EXPECT_NEAR(sum, 0.5 * a * a, 1e-3 * 0.5 * a * a);
  const std::vector<Peak> p = strongest_peaks(g, 1);
  ASSERT_EQ(p.size(), 1U);
  EXPECT_NEAR(p[0].f_Hz, 2.08, 0.5 * df);  // unpadded bins of 0.195 Hz
}

TEST(Spectrum, BadInputNamesTheArgument) {
  const std::vector<double> three{1.0, 2.0, 3.0}, many(100, 1.0);
  try {
    (void)amplitude_spectrum(three, 0.01);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("3 samples"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)amplitude_spectrum(many, 0.0), std::invalid_argument);
  EXPECT_THROW((void)amplitude_spectrum(many, 0.01, 0), std::invalid_argument);
  EXPECT_THROW((void)welch_psd(many, 0.01, 200), std::invalid_argument);
  EXPECT_THROW((void)welch_psd(many, 0.01, 4), std::invalid_argument);
  EXPECT_THROW((void)strongest_peaks(Spectrum{{0.0, 1.0}, {1.0}}, 1), std::invalid_argument);
}

}  // namespace
}  // namespace vbi::signal
