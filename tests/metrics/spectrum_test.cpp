// Tests of the spectra (include/airsusp/metrics/spectrum.hpp): Welch's PSD keeps the
// variance (Parseval) and puts a sine's power at its frequency; the single-bin DFT returns
// a sine's amplitude and phase exactly over whole periods.

#include "airsusp/metrics/spectrum.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

namespace airsusp::metrics {
namespace {

constexpr double kPi = std::numbers::pi;

double variance(const std::vector<double>& x) {
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  double sum = 0.0;
  for (double v : x) sum += (v - mean) * (v - mean);
  return sum / static_cast<double>(x.size());
}

TEST(WelchPsd, IntegralEqualsTheVarianceOfWhiteNoiseWithinOnePercent) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.3, 0.8);  // an offset: removed per segment
  std::vector<double> x(1 << 18);
  for (double& v : x) v = noise(rng);
  const double fs = 1000.0;
  const PowerSpectrum p = welch_psd(x, fs);
  EXPECT_EQ(p.segment_samples, 1024u);  // 2 s of samples caps it at 1024 (< 2000)
  EXPECT_EQ(p.segments, (x.size() - 1024) / 512 + 1);
  EXPECT_NEAR(p.integral() / variance(x), 1.0, 0.01);
  // White: flat at σ²/(fs/2) on average, one-sided.
  const double level = 2.0 * 0.8 * 0.8 / fs;
  double mean = 0.0;
  for (std::size_t k = 1; k + 1 < p.density.size(); ++k) mean += p.density[k];
  mean /= static_cast<double>(p.density.size() - 2);
  EXPECT_NEAR(mean / level, 1.0, 0.01);
}

TEST(WelchPsd, IntegralEqualsTheVarianceOfTwoSinesAndNoiseWithinOnePercent) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 0.05);
  const double fs = 500.0;
  std::vector<double> x(60000);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double t = static_cast<double>(i) / fs;
    x[i] = 0.7 * std::sin(2.0 * kPi * 1.3 * t) + 0.2 * std::cos(2.0 * kPi * 11.7 * t) + noise(rng);
  }
  // Segments of 8.192 s hold ten periods of the slower sine: a segment of few periods and
  // its own mean removed weighs a sine's power by where its crests fall in the window.
  const PowerSpectrum p = welch_psd(x, fs, 4096);
  EXPECT_NEAR(p.integral() / variance(x), 1.0, 0.01);
}

TEST(WelchPsd, SinePeaksAtItsFrequencyWithItsPowerUnderThePeak) {
  const double fs = 1024.0;
  const double f0 = 37.0;  // a bin of 1024-sample segments (1 Hz apart)
  const double a = 2.5;
  std::vector<double> x(16384);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = a * std::sin(2.0 * kPi * f0 * static_cast<double>(i) / fs + 0.4);
  }
  const PowerSpectrum p = welch_psd(x, fs, 1024);
  const auto peak = std::max_element(p.density.begin(), p.density.end()) - p.density.begin();
  EXPECT_DOUBLE_EQ(p.frequency_Hz[static_cast<std::size_t>(peak)], f0);
  // The Hann window spreads the sine over its bin and the two beside it; their sum times
  // the bin width is its mean square a²/2.
  double power = 0.0;
  for (std::ptrdiff_t k = peak - 1; k <= peak + 1; ++k) power += p.density[static_cast<std::size_t>(k)];
  EXPECT_NEAR(power * fs / 1024.0, a * a / 2.0, 1e-9 * a * a);
  // And nothing away from it.
  EXPECT_LT(p.density[static_cast<std::size_t>(peak) + 5], 1e-20);
}

TEST(WelchPsd, RefusesShortRecordsBadRatesAndSegments) {
  const std::vector<double> x(100, 1.0);
  EXPECT_THROW(welch_psd(std::vector<double>(4, 0.0), 1000.0), std::invalid_argument);
  EXPECT_THROW(welch_psd(x, 0.0), std::invalid_argument);
  EXPECT_THROW(welch_psd(x, 1000.0, 48), std::invalid_argument);   // not a power of two
  EXPECT_THROW(welch_psd(x, 1000.0, 128), std::invalid_argument);  // longer than the record
  EXPECT_EQ(default_segment_samples(100, 1000.0), 32u);            // ≤ 50, a power of two
  EXPECT_EQ(default_segment_samples(3001, 1000.0), 1024u);
  EXPECT_EQ(default_segment_samples(100000, 100.0), 128u);         // ≤ 2 s = 200 samples
}

TEST(SineComponent, ReturnsAmplitudeAndPhaseOverWholePeriodsExactly) {
  const double f = 3.7;
  const int per_period = 64;
  const int periods = 5;
  std::vector<double> t, x;
  for (int i = 0; i < per_period * periods; ++i) {
    const double ti = 2.0 + static_cast<double>(i) / (per_period * f);
    t.push_back(ti);
    // The fundamental, a second harmonic and an offset: only the first counts.
    x.push_back(0.9 * std::cos(2.0 * kPi * f * ti - 0.6) + 0.3 * std::sin(4.0 * kPi * f * ti) +
                5.0);
  }
  const std::complex<double> c = sine_component(x, t, f);
  EXPECT_NEAR(std::abs(c), 0.9, 1e-12);
  EXPECT_NEAR(std::arg(c), -0.6, 1e-12);
  EXPECT_THROW(sine_component(x, std::vector<double>(3, 0.0), f), std::invalid_argument);
}

}  // namespace
}  // namespace airsusp::metrics
