// Tests of the ISO 8608 random road (SPEC §6): class PSDs, the sinusoid sum, its spectrum
// measured by a Welch estimate, its RMS over a long realisation, seeding and the fade-in.

#include "airsusp/physics/iso8608.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/FFT>
#include <vector>

namespace airsusp::physics {
namespace {

constexpr double kPi = std::numbers::pi;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// The class 'A' + k.
char road_class(int k) { return static_cast<char>('A' + k); }

/// Road with its fade-in over before t = 0, so samples from t = 0 on are the stationary sum.
Iso8608Params stationary(char cls, std::uint64_t seed) {
  Iso8608Params params;
  params.road_class = cls;
  params.seed = seed;
  params.start_s = -1.0;
  return params;
}

std::vector<double> sample(const Road& road, double rate_Hz, std::size_t count) {
  std::vector<double> samples(count);
  for (std::size_t i = 0; i < count; ++i) {
    samples[i] = road.height_m(static_cast<double>(i) / rate_Hz);
  }
  return samples;
}

/// One-sided Welch PSD estimate of x sampled at fs [Hz], in [x-unit²/Hz] on the bins
/// f_k = k fs/L, k = 0 … L/2: Hann-windowed segments of L samples with 50 % overlap, each
/// with its mean removed, G(f_k) = 2 ⟨|X_k|²⟩ / (fs Σ w²) (k = 0 and L/2 not doubled).
std::vector<double> welch_psd(const std::vector<double>& x, double fs, std::size_t length) {
  std::vector<double> window(length);
  double window_power = 0.0;
  for (std::size_t i = 0; i < length; ++i) {
    window[i] =
        0.5 * (1.0 - std::cos(2.0 * kPi * static_cast<double>(i) / static_cast<double>(length)));
    window_power += window[i] * window[i];
  }
  Eigen::FFT<double> fft;
  std::vector<double> segment(length);
  std::vector<std::complex<double>> spectrum;
  std::vector<double> psd(length / 2 + 1, 0.0);
  int segments = 0;
  for (std::size_t begin = 0; begin + length <= x.size(); begin += length / 2) {
    double mean = 0.0;
    for (std::size_t i = 0; i < length; ++i) mean += x[begin + i];
    mean /= static_cast<double>(length);
    for (std::size_t i = 0; i < length; ++i) segment[i] = (x[begin + i] - mean) * window[i];
    fft.fwd(spectrum, segment);
    for (std::size_t k = 0; k < psd.size(); ++k) psd[k] += std::norm(spectrum[k]);
    ++segments;
  }
  for (std::size_t k = 0; k < psd.size(); ++k) {
    const double one_sided = (k == 0 || k == length / 2) ? 1.0 : 2.0;
    psd[k] *= one_sided / (segments * fs * window_power);
  }
  return psd;
}

// ---------------------------------------------------------------------------------------------
// Class PSDs
// ---------------------------------------------------------------------------------------------

TEST(Iso8608ClassTest, MeanPsdAtN0PerClass) {
  const double expected_1e6[] = {16, 64, 256, 1024, 4096, 16384, 65536, 262144};
  for (int k = 0; k < 8; ++k) {
    EXPECT_DOUBLE_EQ(iso8608_gd_n0_m3(road_class(k)), expected_1e6[k] * 1e-6) << road_class(k);
  }
}

TEST(Iso8608ClassTest, RejectsClassesOutsideAToH) {
  for (char bad : {'I', '@', 'a', 'c', ' ', '\0'}) {
    EXPECT_THROW(iso8608_gd_n0_m3(bad), std::invalid_argument) << int{bad};
  }
  try {
    iso8608_psd_m3('Z', 0.1);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& error) {
    EXPECT_TRUE(contains(error.what(), "'Z'")) << error.what();
    EXPECT_TRUE(contains(error.what(), "A, B, C, D, E, F, G, H")) << error.what();
  }
}

TEST(Iso8608ClassTest, PsdFallsWithTheInverseSquareOfN) {
  EXPECT_DOUBLE_EQ(iso8608_psd_m3('C', 0.1), 256e-6);
  EXPECT_DOUBLE_EQ(iso8608_psd_m3('C', 0.2), 64e-6);
  EXPECT_DOUBLE_EQ(iso8608_psd_m3('C', 1.0), 2.56e-6);
  EXPECT_DOUBLE_EQ(iso8608_psd_m3('C', 0.01), 25600e-6);
  EXPECT_THROW(iso8608_psd_m3('C', 0.0), std::invalid_argument);
  EXPECT_THROW(iso8608_psd_m3('C', -1.0), std::invalid_argument);
}

TEST(Iso8608ClassTest, RmsIsTheRootOfThePsdIntegral) {
  // Hand value: Gd(n0) n0² (1/n_min − 1/n_max) = 256e-6 · 0.01 · (100 − 0.1) = 2.557440e-4 m².
  EXPECT_NEAR(iso8608_rms_m('C', 0.01, 10.0), std::sqrt(2.55744e-4), 1e-12);
  // Numerical integral of the PSD (trapezoid on a fine log grid) over 0.05–5 cycles/m.
  const int steps = 200000;
  double integral = 0.0;
  const double ratio = std::pow(5.0 / 0.05, 1.0 / steps);
  for (int i = 0; i < steps; ++i) {
    const double a = 0.05 * std::pow(ratio, i);
    const double b = a * ratio;
    integral += 0.5 * (iso8608_psd_m3('E', a) + iso8608_psd_m3('E', b)) * (b - a);
  }
  EXPECT_NEAR(iso8608_rms_m('E', 0.05, 5.0), std::sqrt(integral), 1e-8);
  EXPECT_THROW(iso8608_rms_m('C', 0.0, 10.0), std::invalid_argument);
  EXPECT_THROW(iso8608_rms_m('C', 1.0, 1.0), std::invalid_argument);
}

TEST(Iso8608ClassTest, EachClassScalesByFourInPsdAndTwoInRms) {
  for (int k = 0; k + 1 < 8; ++k) {
    const char lower = road_class(k);
    const char upper = road_class(k + 1);
    EXPECT_DOUBLE_EQ(iso8608_psd_m3(upper, 0.37) / iso8608_psd_m3(lower, 0.37), 4.0) << upper;
    EXPECT_NEAR(iso8608_rms_m(upper, 0.01, 10.0) / iso8608_rms_m(lower, 0.01, 10.0), 2.0, 1e-14);
  }
}

// ---------------------------------------------------------------------------------------------
// The sinusoid sum
// ---------------------------------------------------------------------------------------------

TEST(Iso8608RoadTest, WavesAreLogSpacedAndCarryTheBandVariance) {
  const Iso8608Road road(Iso8608Params{});
  const std::vector<Iso8608Wave> waves = road.waves();
  ASSERT_EQ(waves.size(), 200u);
  const double ratio = std::pow(10.0 / 0.01, 1.0 / 200.0);
  double lower = 0.01;
  double total_width = 0.0;
  for (const Iso8608Wave& wave : waves) {
    const double upper = lower * ratio;
    EXPECT_NEAR(wave.n_cycles_m, std::sqrt(lower * upper), 1e-12 * wave.n_cycles_m);
    EXPECT_NEAR(wave.dn_cycles_m, upper - lower, 1e-12 * wave.dn_cycles_m);
    // SPEC §6: A_i = sqrt(2 Gd(n_i) Δn_i).
    EXPECT_NEAR(wave.amplitude_m,
                std::sqrt(2.0 * iso8608_psd_m3('C', wave.n_cycles_m) * wave.dn_cycles_m),
                1e-12 * wave.amplitude_m);
    EXPECT_GE(wave.phase_rad, 0.0);
    EXPECT_LT(wave.phase_rad, 2.0 * kPi);
    total_width += wave.dn_cycles_m;
    lower = upper;
  }
  EXPECT_NEAR(total_width, 10.0 - 0.01, 1e-10);
  // With geometric centres Σ A²/2 is the exact integral of Gd over the band, for any N.
  EXPECT_NEAR(road.rms_m() / iso8608_rms_m('C', 0.01, 10.0), 1.0, 1e-12);
  Iso8608Params few;
  few.wave_count = 7;
  few.n_min_cycles_m = 0.05;
  few.n_max_cycles_m = 5.0;
  EXPECT_NEAR(Iso8608Road(few).rms_m() / iso8608_rms_m('C', 0.05, 5.0), 1.0, 1e-12);
}

TEST(Iso8608RoadTest, HeightIsTheSumOfItsWavesInTimeAtSpeed) {
  Iso8608Params params;
  params.speed_m_s = 25.0;
  params.start_s = 0.3;
  params.fade_in_s = 0.0;
  const Iso8608Road road(params);
  for (double t : {0.3, 0.71, 2.0, 17.3, 1234.567, 86400.1}) {
    const double x = 25.0 * (t - 0.3);
    double z = 0.0;
    for (const Iso8608Wave& wave : road.waves()) {
      z += wave.amplitude_m * std::cos(2.0 * kPi * wave.n_cycles_m * x + wave.phase_rad);
    }
    // Both sides round the phase of a wave by about 2π f τ ε: the tolerance grows with t.
    EXPECT_NEAR(road.height_m(t), z, 1e-12 * (1.0 + t / 100.0)) << t;
  }
}

TEST(Iso8608RoadTest, PhasesComeFromMt19937_64ThroughOurOwnUniformMapping) {
  // The standard fixes std::mt19937_64; its first output for seed 1 is 2469588189546311528
  // on every platform. θ_0 = 2π (g >> 11) 2^−53.
  const std::uint64_t first_output = 2469588189546311528ULL;
  const double expected = 2.0 * kPi * static_cast<double>(first_output >> 11) / 9007199254740992.0;
  Iso8608Params params;
  params.seed = 1;
  EXPECT_DOUBLE_EQ(Iso8608Road(params).waves().front().phase_rad, expected);
}

TEST(Iso8608RoadTest, SameSeedSameRoadDifferentSeedDifferentRoad) {
  const Iso8608Road first(stationary('C', 42));
  const Iso8608Road again(stationary('C', 42));
  const Iso8608Road other(stationary('C', 43));
  int differing = 0;
  for (int i = 0; i < 1000; ++i) {
    const double t = 0.01 * i;
    EXPECT_EQ(first.height_m(t), again.height_m(t)) << t;  // bit for bit
    if (std::fabs(first.height_m(t) - other.height_m(t)) > 1e-4) ++differing;
  }
  EXPECT_GT(differing, 900);
}

TEST(Iso8608RoadTest, HeightsScaleByTwoFromClassToClass) {
  for (int k = 0; k + 1 < 8; ++k) {
    const Iso8608Road lower(stationary(road_class(k), 7));
    const Iso8608Road upper(stationary(road_class(k + 1), 7));
    for (double t : {0.0, 0.123, 1.5, 9.99}) {
      EXPECT_NEAR(upper.height_m(t), 2.0 * lower.height_m(t),
                  1e-12 * std::fabs(upper.height_m(t)) + 1e-18)
          << road_class(k + 1) << " at " << t;
    }
  }
}

TEST(Iso8608RoadTest, StartsFromZeroWithAC1FadeIn) {
  Iso8608Params params;
  params.start_s = 1.0;
  params.fade_in_s = 0.5;
  const Iso8608Road road(params);
  Iso8608Params unfaded_params = params;
  unfaded_params.fade_in_s = 0.0;
  const Iso8608Road unfaded(unfaded_params);

  EXPECT_EQ(road.height_m(0.0), 0.0);
  EXPECT_EQ(road.height_m(0.999), 0.0);
  EXPECT_EQ(road.height_m(1.0), 0.0);
  const double h = 1e-7;
  // C¹ at the start: value and slope 0 from both sides (the unfaded sum moves at ~ v·|z'|).
  EXPECT_NEAR(road.height_m(1.0 + h), 0.0, 1e-12);
  EXPECT_NEAR((road.height_m(1.0 + 2.0 * h) - road.height_m(1.0 + h)) / h, 0.0, 1e-5);
  // Half-way through the fade it is half the sum; from its end on it is the sum.
  EXPECT_NEAR(road.height_m(1.25), 0.5 * unfaded.height_m(1.25), 1e-15);
  EXPECT_EQ(road.height_m(1.5), unfaded.height_m(1.5));
  EXPECT_EQ(road.height_m(3.7), unfaded.height_m(3.7));
  // C¹ at the end of the fade.
  const double left = (road.height_m(1.5) - road.height_m(1.5 - h)) / h;
  const double right = (road.height_m(1.5 + h) - road.height_m(1.5)) / h;
  EXPECT_NEAR(left, right, 1e-3 * (1.0 + std::fabs(right)));
  EXPECT_EQ(road.breakpoints_s(), (std::vector<double>{1.0, 1.5}));
  // Without a fade the road jumps at the start (its right limit there) and only t_s is a
  // breakpoint.
  EXPECT_EQ(unfaded.breakpoints_s(), (std::vector<double>{1.0}));
  EXPECT_NE(unfaded.height_m(1.0), 0.0);
}

TEST(Iso8608RoadTest, RejectsBadParametersNamingTheField) {
  auto message_for = [](auto change) {
    Iso8608Params params;
    change(params);
    try {
      Iso8608Road road(params);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("no throw");
  };
  EXPECT_TRUE(contains(message_for([](Iso8608Params& p) { p.road_class = 'J'; }), "road_class"));
  EXPECT_TRUE(contains(message_for([](Iso8608Params& p) { p.speed_m_s = 0.0; }), "speed_m_s = 0"));
  EXPECT_TRUE(contains(message_for([](Iso8608Params& p) { p.n_min_cycles_m = -0.1; }),
                       "n_min_cycles_m = -0.1"));
  EXPECT_TRUE(contains(message_for([](Iso8608Params& p) { p.n_max_cycles_m = 0.005; }),
                       "n_max_cycles_m = 0.005"));
  EXPECT_TRUE(contains(message_for([](Iso8608Params& p) { p.wave_count = 0; }), "wave_count = 0"));
  EXPECT_TRUE(
      contains(message_for([](Iso8608Params& p) { p.fade_in_s = -1.0; }), "fade_in_s = -1"));
}

// ---------------------------------------------------------------------------------------------
// Statistics of a realisation
// ---------------------------------------------------------------------------------------------

/// Welch estimate of class C at 20 m/s against the class PSD over octave bands of
/// 0.05–5 cycles/m (1–100 Hz in time). G_d(n) = v G_t(f), n = f/v.
///
/// Tolerance: the sum is deterministic line power (each wave carries exactly A_i²/2), so a
/// band's power is off only by the waves its edges cut (±½ of a wave of ~20 per octave) and
/// by cross terms of waves closer than the Welch resolution (0.0625 Hz here). Each octave
/// within a factor 1.3 (|ln ratio| < 0.26) and the mean ln ratio within ±0.1 leaves room for
/// those while a neighbouring class, a factor 4 (|ln 4| = 1.39), fails every band; the test
/// checks that too, so it cannot pass for the wrong class. Over 12 seeds the worst band was
/// off by ln ratio 0.09 (the lowest octave, biased up by window leakage from the strong
/// waves below it) and the mean by under 0.02.
TEST(Iso8608StatisticsTest, WelchPsdMatchesClassCInOctaveBands) {
  const double speed = 20.0;
  const double rate = 512.0;            // Nyquist 256 Hz > n_max v = 200 Hz
  const std::size_t length = 8192;      // 16 s segments: bins of 0.0625 Hz
  const std::size_t count = 128 * 512;  // 128 s: 15 half-overlapping segments
  const Iso8608Road road(stationary('C', 2024));
  const std::vector<double> x = sample(road, rate, count);
  const std::vector<double> psd = welch_psd(x, rate, length);
  const double bin_Hz = rate / static_cast<double>(length);

  // The estimator itself, on a sine of known power a²/2 between two bins: the PSD summed
  // over its main lobe gives that power back.
  {
    const double amplitude = 0.01;
    const double frequency = 10.3 * bin_Hz;
    std::vector<double> sine(count);
    for (std::size_t i = 0; i < count; ++i) {
      sine[i] = amplitude * std::sin(2.0 * kPi * frequency * static_cast<double>(i) / rate);
    }
    const std::vector<double> sine_psd = welch_psd(sine, rate, length);
    double power = 0.0;
    for (std::size_t k = 5; k <= 16; ++k) power += sine_psd[k] * bin_Hz;
    EXPECT_NEAR(power / (0.5 * amplitude * amplitude), 1.0, 0.01);
  }

  std::vector<double> edges = {0.05};
  while (edges.back() * 2.0 < 5.0) edges.push_back(edges.back() * 2.0);
  edges.push_back(5.0);                       // last band 3.2–5 cycles/m
  double sum_log_ratio[3] = {0.0, 0.0, 0.0};  // against B, C, D
  const int bands = static_cast<int>(edges.size()) - 1;
  for (int b = 0; b < bands; ++b) {
    const double lo = edges[static_cast<std::size_t>(b)];
    const double hi = edges[static_cast<std::size_t>(b) + 1];
    double measured = 0.0;
    int bins = 0;
    for (std::size_t k = 1; k < psd.size(); ++k) {
      const double n = static_cast<double>(k) * bin_Hz / speed;
      if (n < lo || n >= hi) continue;
      measured += speed * psd[k];  // G_d(n) = v G_t(f)
      ++bins;
    }
    ASSERT_GT(bins, 5);
    measured /= bins;
    for (int c = 0; c < 3; ++c) {
      // Band mean of Gd: (1/(hi − lo)) ∫ Gd(n0) n0² n^−2 dn = Gd(n0) n0² / (lo hi).
      const double expected = iso8608_gd_n0_m3(static_cast<char>('B' + c)) * 0.01 / (lo * hi);
      const double log_ratio = std::log(measured / expected);
      sum_log_ratio[c] += log_ratio;
      if (c == 1) {
        EXPECT_LT(std::fabs(log_ratio), 0.26)
            << "band " << lo << "–" << hi << " cycles/m: " << measured << " vs " << expected
            << " m³";
      } else {
        EXPECT_GT(std::fabs(log_ratio), 1.0) << "class " << static_cast<char>('B' + c);
      }
    }
  }
  EXPECT_LT(std::fabs(sum_log_ratio[1] / bands), 0.1);
  EXPECT_GT(std::fabs(sum_log_ratio[0] / bands), 1.2);
  EXPECT_GT(std::fabs(sum_log_ratio[2] / bands), 1.2);
}

/// RMS of long realisations against sqrt(∫Gd dn) over 0.01–10 cycles/m, averaged over four
/// seeds. Most of the variance sits below 0.02 cycles/m (0.4 Hz at 20 m/s), where neighbouring
/// waves beat with periods of minutes; over 3000 s their cross terms moved the RMS by at most
/// 0.35 % for one seed and 0.11 % for a four-seed mean (40 seeds tried). The test asks 3 % of
/// each seed and 1 % of the mean; a missing factor 2 in A_i would be off by 41 %. The samples
/// are 1/20.7 s apart: the mean of z² needs no Nyquist rate, only a rate incommensurate with
/// the waves.
TEST(Iso8608StatisticsTest, RmsOfLongRealisationsMatchesTheClass) {
  const double rate = 20.7;
  const auto count = static_cast<std::size_t>(3000.0 * rate);
  double mean_variance = 0.0;
  const std::uint64_t seeds[] = {1, 2, 3, 4};
  for (std::uint64_t seed : seeds) {
    const std::vector<double> x = sample(Iso8608Road(stationary('C', seed)), rate, count);
    double variance = 0.0;
    for (double v : x) variance += v * v;
    variance /= static_cast<double>(count);
    EXPECT_NEAR(std::sqrt(variance) / iso8608_rms_m('C', 0.01, 10.0), 1.0, 0.03) << seed;
    mean_variance += variance / 4.0;
  }
  EXPECT_NEAR(std::sqrt(mean_variance) / iso8608_rms_m('C', 0.01, 10.0), 1.0, 0.01);
}

}  // namespace
}  // namespace airsusp::physics
