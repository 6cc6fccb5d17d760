// The fourth-order Butterworth high-pass against its analogue magnitude 1 / √(1 + (fc/f)⁸):
// the formula, and the digital filter's steady-state gain on long sines.

#include "airsusp/metrics/high_pass.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace airsusp::metrics {
namespace {

constexpr double kPi = std::numbers::pi;

/// The Butterworth magnitude, for the tests' expectations.
double butterworth_gain(double corner_Hz, double f_Hz) {
  return 1.0 / std::sqrt(1.0 + std::pow(corner_Hz / f_Hz, 8));
}

TEST(HighPass, TheAnalogueSectionsAreAButterworthOfOrderFour) {
  for (double f : {1.0, 5.0, 10.0, 19.0, 20.0, 21.0, 40.0, 100.0, 400.0}) {
    EXPECT_NEAR(std::abs(butterworth_high_pass_response(20.0, f)), butterworth_gain(20.0, f), 1e-12)
        << f << " Hz";
  }
  EXPECT_NEAR(std::abs(butterworth_high_pass_response(20.0, 20.0)), 1.0 / std::sqrt(2.0), 1e-12);
  // 80 dB per decade below the corner.
  EXPECT_NEAR(std::abs(butterworth_high_pass_response(20.0, 2.0)), 1e-4, 1e-8);
  EXPECT_THROW(butterworth_high_pass_sections(0.0), std::invalid_argument);
}

/// Amplitude of the filtered sine over its last second (after the start-up transient),
/// from its RMS.
double steady_gain(double f_Hz, double rate_Hz) {
  std::vector<double> x;
  const int n = static_cast<int>(5.0 * rate_Hz);
  for (int i = 0; i < n; ++i) x.push_back(std::sin(2.0 * kPi * f_Hz * i / rate_Hz));
  const std::vector<double> y = high_pass(x, rate_Hz, 20.0);
  double sum = 0.0;
  const int last = static_cast<int>(rate_Hz);  // a whole number of periods for these f
  for (int i = n - last; i < n; ++i)
    sum += y[static_cast<std::size_t>(i)] * y[static_cast<std::size_t>(i)];
  return std::sqrt(2.0 * sum / last);
}

/// Pre-warped at the corner, the digital filter at 1 kHz has exactly the gain 1/√2 there; the
/// bilinear map's compression of the frequency axis elsewhere is below 0.1 % of the gain in
/// the band and follows the 80 dB per decade below it.
TEST(HighPass, TheDigitalFilterHasTheAnalogueGainAtTheCornerAndInTheBand) {
  EXPECT_NEAR(steady_gain(20.0, 1000.0), 1.0 / std::sqrt(2.0), 1e-4);
  for (double f : {40.0, 50.0, 100.0, 200.0}) {
    EXPECT_NEAR(steady_gain(f, 1000.0), butterworth_gain(20.0, f), 1e-3) << f << " Hz";
  }
  EXPECT_NEAR(steady_gain(5.0, 1000.0) / butterworth_gain(20.0, 5.0), 1.0, 0.02);
  EXPECT_THROW(high_pass(std::vector<double>{1.0}, 30.0, 20.0), std::invalid_argument);
}

}  // namespace
}  // namespace airsusp::metrics
