// ISO 2631-1 Wk weighting and comfort figures against the standard's numbers (SPEC §6) and
// the analytic figures of a sine.

#include "airsusp/metrics/iso2631.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace airsusp::metrics {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRate_Hz = 1000.0;  // the trace's default sample rate

struct TablePoint {
  double f_Hz;
  double magnitude;
};

// |Wk| of SPEC §6 (ISO 2631-1, to three digits).
constexpr TablePoint kWkTable[] = {{0.5, 0.418},  {1.0, 0.482},  {2.0, 0.531}, {4.0, 0.967},
                                   {5.0, 1.039},  {6.3, 1.054},  {8.0, 1.036}, {10.0, 0.988},
                                   {16.0, 0.769}, {31.5, 0.405}, {80.0, 0.132}};

std::vector<double> sine(double amplitude, double f_Hz, double duration_s, double rate_Hz) {
  const auto n = static_cast<std::size_t>(std::llround(duration_s * rate_Hz)) + 1;
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = amplitude * std::sin(2.0 * kPi * f_Hz * static_cast<double>(i) / rate_Hz);
  }
  return x;
}

/// Amplitude of the component at f of the samples y[first, first + count), by projection on
/// sin and cos over (close to) a whole number of periods.
double amplitude_at(const std::vector<double>& y, std::size_t first, std::size_t count, double f_Hz,
                    double rate_Hz) {
  double s = 0.0, c = 0.0;
  for (std::size_t i = first; i < first + count; ++i) {
    const double phase = 2.0 * kPi * f_Hz * static_cast<double>(i) / rate_Hz;
    s += y[i] * std::sin(phase);
    c += y[i] * std::cos(phase);
  }
  return 2.0 / static_cast<double>(count) * std::hypot(s, c);
}

/// Steady-state gain of the digital Wk at f: 10 s to settle (the slowest pole, the 0.4 Hz
/// high-pass, decays as e^(−t/0.56 s)), then at least 10 s or 200 periods measured.
double digital_gain(double f_Hz, double rate_Hz) {
  const double periods = std::max(200.0, std::ceil(10.0 * f_Hz));
  const auto settle = static_cast<std::size_t>(10.0 * rate_Hz);
  const auto count = static_cast<std::size_t>(std::llround(periods * rate_Hz / f_Hz));
  const double duration_s = static_cast<double>(settle + count) / rate_Hz;
  const std::vector<double> y = wk_filter(sine(1.0, f_Hz, duration_s, rate_Hz), rate_Hz);
  return amplitude_at(y, settle, count, f_Hz, rate_Hz);
}

TEST(Wk, MagnitudeReproducesTheTableOfTheStandardToThreeDigits) {
  for (const auto& [f, expected] : kWkTable) {
    EXPECT_NEAR(std::abs(wk_response(f)), expected, 0.0005) << "at " << f << " Hz";
  }
}

TEST(Wk, RejectsDcAndIsUnityInTheUpperPlateau) {
  EXPECT_EQ(std::abs(wk_response(0.0)), 0.0);
  // The step section lifts the band above f6 to unity gain: |Wk| peaks near 6.3 Hz just above 1.
  double peak = 0.0;
  for (double f = 1.0; f < 20.0; f += 0.01) peak = std::max(peak, std::abs(wk_response(f)));
  EXPECT_GT(peak, 1.0);
  EXPECT_LT(peak, 1.07);
}

TEST(WkFilter, SteadyStateGainOnSinesMatchesWkAt1kHz) {
  // The bilinear map compresses frequency away from each section's pre-warp corner: the
  // error grows as (f / fs)², to 1.4 % at 80 Hz (see the header).
  for (double f : {0.5, 1.0, 2.0, 4.0, 5.0, 6.3, 8.0, 10.0, 16.0, 31.5, 50.0, 63.0, 80.0}) {
    const double expected = std::abs(wk_response(f));
    const double tolerance = f <= 63.0 ? 0.01 : 0.015;
    EXPECT_NEAR(digital_gain(f, kRate_Hz) / expected, 1.0, tolerance) << "at " << f << " Hz";
  }
}

TEST(WkFilter, DiscretisationErrorShrinksWithTheSampleRate) {
  // Four times the rate, a sixteenth of the warping error: within 0.2 % up to 80 Hz.
  for (double f : {0.5, 4.0, 16.0, 80.0}) {
    EXPECT_NEAR(digital_gain(f, 4.0 * kRate_Hz) / std::abs(wk_response(f)), 1.0, 0.002)
        << "at " << f << " Hz";
  }
  EXPECT_GT(
      std::fabs(digital_gain(80.0, kRate_Hz) / std::abs(wk_response(80.0)) - 1.0),
      4.0 * std::fabs(digital_gain(80.0, 4.0 * kRate_Hz) / std::abs(wk_response(80.0)) - 1.0));
}

TEST(WkFilter, AConstantAccelerationIsWeightedAway) {
  const std::vector<double> y = wk_filter(std::vector<double>(30000, 9.81), kRate_Hz);
  EXPECT_LT(std::fabs(y.back()), 1e-6);
}

TEST(WkFilter, StreamingAndBatchAgreeAndResetReturnsToRest) {
  const std::vector<double> x = sine(1.0, 3.0, 2.0, kRate_Hz);
  const std::vector<double> batch = wk_filter(x, kRate_Hz);
  WkFilter filter(kRate_Hz);
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t i = 0; i < x.size(); ++i) ASSERT_EQ(filter.step(x[i]), batch[i]) << i;
    filter.reset();
  }
}

TEST(WkFilter, RejectsRatesBelow250HzWithTheValueAndTheRange) {
  const std::vector<double> x(10, 0.0);
  try {
    wk_filter(x, 200.0);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("200"), std::string::npos) << what;
    EXPECT_NE(what.find("250"), std::string::npos) << what;
  }
  EXPECT_THROW(wk_filter(x, std::nan("")), std::invalid_argument);
  EXPECT_THROW(WkFilter(249.9), std::invalid_argument);
  EXPECT_THROW(comfort_figures(x, 100.0), std::invalid_argument);
  EXPECT_NO_THROW(wk_filter(x, 250.0));
}

TEST(ComfortFigures, WeightedRmsOfASineIsWkTimesAmplitudeOverRootTwo) {
  const double amplitude = 2.0;
  for (double f : {0.5, 1.0, 4.0, 8.0, 16.0}) {
    // 200 s, a whole number of periods: the start-up transient (largest near the 0.4 Hz
    // band limit, 0.2 % of a_w at 0.5 Hz) is a small share of it.
    const ComfortFigures c = comfort_figures(sine(amplitude, f, 200.0, kRate_Hz), kRate_Hz);
    const double expected = std::abs(wk_response(f)) * amplitude / std::sqrt(2.0);
    EXPECT_NEAR(c.weighted_rms_m_s2 / expected, 1.0, 0.003) << "at " << f << " Hz";
    EXPECT_NEAR(c.rms_m_s2, amplitude / std::sqrt(2.0), 1e-9) << "at " << f << " Hz";
  }
}

TEST(ComfortFigures, SettledSineHasCrestFactorRootTwoAndTheAnalyticVdv) {
  const double amplitude = 1.5, f = 4.0;
  const std::vector<double> x = sine(amplitude, f, 70.0, kRate_Hz);
  const std::vector<double> y = wk_filter(x, kRate_Hz);
  const auto settle = static_cast<std::size_t>(10.0 * kRate_Hz);  // 40 periods
  const std::span<const double> xs(x.data() + settle, x.size() - settle);
  const std::span<const double> ys(y.data() + settle, y.size() - settle);
  const ComfortFigures c = comfort_figures_of_weighted(xs, ys, kRate_Hz);
  const double weighted_amplitude = std::abs(wk_response(f)) * amplitude;
  const double duration_s = static_cast<double>(ys.size() - 1) / kRate_Hz;  // 60 s
  EXPECT_NEAR(c.crest_factor, std::sqrt(2.0), 1e-3);
  EXPECT_NEAR(c.weighted_rms_m_s2 / (weighted_amplitude / std::sqrt(2.0)), 1.0, 1e-4);
  // ∫ (B sin ωt)⁴ dt = 3 B⁴ T / 8 over whole periods.
  const double vdv = weighted_amplitude * std::pow(3.0 * duration_s / 8.0, 0.25);
  EXPECT_NEAR(c.vdv_m_s1_75 / vdv, 1.0, 1e-4);
}

TEST(ComfortFigures, VdvAndRmsFormulasExactOnAGivenWeightedSine) {
  // The weighted signal given directly: the figures' integrals alone.
  const double amplitude = 0.8, duration_s = 12.0;
  const std::vector<double> y = sine(amplitude, 2.5, duration_s, kRate_Hz);
  const ComfortFigures c = comfort_figures_of_weighted(y, y, kRate_Hz);
  EXPECT_NEAR(c.weighted_rms_m_s2, amplitude / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(c.vdv_m_s1_75, amplitude * std::pow(3.0 * duration_s / 8.0, 0.25), 1e-12);
  EXPECT_NEAR(c.crest_factor, std::sqrt(2.0), 1e-9);
  EXPECT_EQ(c.comfort_band, "fairly uncomfortable");  // a_w = 0.8 / √2 = 0.566 m/s²
}

TEST(ComfortFigures, SilenceHasZeroFiguresAndMismatchedLengthsThrow) {
  const std::vector<double> zeros(1000, 0.0);
  const ComfortFigures c = comfort_figures(zeros, kRate_Hz);
  EXPECT_EQ(c.weighted_rms_m_s2, 0.0);
  EXPECT_EQ(c.crest_factor, 0.0);
  EXPECT_EQ(c.vdv_m_s1_75, 0.0);
  EXPECT_EQ(c.comfort_band, "not uncomfortable");
  const std::vector<double> shorter(999, 0.0);
  EXPECT_THROW(comfort_figures_of_weighted(zeros, shorter, kRate_Hz), std::invalid_argument);
}

TEST(ComfortBand, HighestBandWhoseLowerLimitIsReached) {
  struct Case {
    double a_w_m_s2;
    const char* band;
  };
  const Case cases[] = {
      {0.0, "not uncomfortable"},
      {0.3149, "not uncomfortable"},
      {0.315, "a little uncomfortable"},
      {0.4999, "a little uncomfortable"},
      {0.5, "fairly uncomfortable"},
      {0.63, "fairly uncomfortable"},
      {0.7999, "fairly uncomfortable"},
      {0.8, "uncomfortable"},
      {1.0, "uncomfortable"},
      {1.2499, "uncomfortable"},
      {1.25, "very uncomfortable"},
      {1.6, "very uncomfortable"},
      {1.9999, "very uncomfortable"},
      {2.0, "extremely uncomfortable"},
      {2.5, "extremely uncomfortable"},
      {50.0, "extremely uncomfortable"},
  };
  for (const Case& c : cases) EXPECT_EQ(comfort_band(c.a_w_m_s2), c.band) << c.a_w_m_s2;
  EXPECT_THROW(comfort_band(-0.1), std::invalid_argument);
  EXPECT_THROW(comfort_band(std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace airsusp::metrics
