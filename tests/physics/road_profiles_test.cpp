// Tests of the deterministic road profiles (steps, potholes, sines, chirps, tabulated roads,
// sums, bump trains) and of the monotone cubic (PCHIP) interpolation they share with the
// body-force table.

#include "airsusp/physics/road_profiles.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "airsusp/physics/interpolation.hpp"
#include "airsusp/physics/road.hpp"

namespace airsusp::physics {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// One-sided difference slopes just left and right of t [m/s], over a step h.
double left_slope(const Road& road, double t, double h = 1e-7) {
  return (road.height_m(t - h) - road.height_m(t - 2.0 * h)) / h;
}
double right_slope(const Road& road, double t, double h = 1e-7) {
  return (road.height_m(t + 2.0 * h) - road.height_m(t + h)) / h;
}

/// The message of the std::invalid_argument thrown by f (fails the test if none is thrown).
template <typename F>
std::string invalid_argument_message(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  ADD_FAILURE() << "no std::invalid_argument thrown";
  return {};
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// ---------------------------------------------------------------------------------------------
// StepRoad
// ---------------------------------------------------------------------------------------------

TEST(StepRoadTest, ZeroBeforeHalfwayAtMidRiseHeightAfter) {
  const StepRoad road(1.0, 0.05, 0.2);
  EXPECT_EQ(road.height_m(0.0), 0.0);
  EXPECT_EQ(road.height_m(0.999), 0.0);
  EXPECT_NEAR(road.height_m(1.1), 0.025, 1e-15);
  EXPECT_NEAR(road.height_m(1.05), 0.025 * (1.0 - std::cos(kPi / 4.0)), 1e-15);
  EXPECT_EQ(road.height_m(1.2), 0.05);
  EXPECT_EQ(road.height_m(10.0), 0.05);
}

TEST(StepRoadTest, RiseIsMonotoneAndC1AtBothCorners) {
  const StepRoad road(1.0, -0.03, 0.25);  // a step down
  double previous = road.height_m(1.0);
  for (int i = 1; i <= 1000; ++i) {
    const double r = road.height_m(1.0 + 0.25 * i / 1000.0);
    EXPECT_LE(r, previous + 1e-18);
    previous = r;
  }
  for (double corner : {1.0, 1.25}) {
    EXPECT_NEAR(road.height_m(corner - 1e-9), road.height_m(corner), 1e-12) << corner;
    EXPECT_NEAR(road.height_m(corner + 1e-9), road.height_m(corner), 1e-12) << corner;
    // Peak slope is π h /(2 T_r) ≈ 0.19 m/s; at the corners it is 0 on both sides.
    EXPECT_NEAR(left_slope(road, corner), 0.0, 1e-5) << corner;
    EXPECT_NEAR(right_slope(road, corner), 0.0, 1e-5) << corner;
  }
  EXPECT_NEAR(right_slope(road, 1.125), -kPi * 0.03 / (2.0 * 0.25), 1e-5);
}

TEST(StepRoadTest, BreakpointsAtStartAndEndOfRise) {
  EXPECT_EQ(StepRoad(1.0, 0.05, 0.2).breakpoints_s(), (std::vector<double>{1.0, 1.2}));
  EXPECT_EQ(StepRoad(1.0, 0.05, 0.0).breakpoints_s(), (std::vector<double>{1.0}));
}

TEST(StepRoadTest, SharpStepTakesItsRightLimitAtStart) {
  const StepRoad road(0.5, 0.04, 0.0);
  EXPECT_EQ(road.height_m(std::nextafter(0.5, 0.0)), 0.0);
  EXPECT_EQ(road.height_m(0.5), 0.04);
  EXPECT_EQ(road.height_m(3.0), 0.04);
}

TEST(StepRoadTest, RejectsNegativeOrNonFiniteRiseTime) {
  const std::string message = invalid_argument_message([] { StepRoad(1.0, 0.05, -0.1); });
  EXPECT_TRUE(contains(message, "rise_time_s = -0.1")) << message;
  EXPECT_TRUE(contains(message, ">= 0 s")) << message;
  EXPECT_THROW(StepRoad(kInf, 0.05, 0.1), std::invalid_argument);
  EXPECT_THROW(StepRoad(1.0, std::nan(""), 0.1), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// PotholeRoad
// ---------------------------------------------------------------------------------------------

TEST(PotholeRoadTest, ShapeGoesDownByDepthAndBack) {
  const PotholeRoad road(1.0, 0.04, 0.5, 0.1);
  EXPECT_EQ(road.height_m(0.99), 0.0);
  EXPECT_NEAR(road.height_m(1.05), -0.02, 1e-15);  // half-way down the entry edge
  EXPECT_EQ(road.height_m(1.1), -0.04);
  EXPECT_EQ(road.height_m(1.25), -0.04);
  EXPECT_EQ(road.height_m(1.39), -0.04);
  EXPECT_NEAR(road.height_m(1.45), -0.02, 1e-15);  // half-way up the exit edge
  EXPECT_EQ(road.height_m(1.5), 0.0);
  EXPECT_EQ(road.height_m(2.0), 0.0);
  for (int i = 0; i <= 1000; ++i) {
    const double r = road.height_m(0.9 + 0.7 * i / 1000.0);
    EXPECT_LE(r, 0.0);
    EXPECT_GE(r, -0.04);
  }
}

TEST(PotholeRoadTest, C1AtEveryCorner) {
  const PotholeRoad road(1.0, 0.04, 0.5, 0.1);
  for (double corner : {1.0, 1.1, 1.4, 1.5}) {
    EXPECT_NEAR(road.height_m(corner - 1e-9), road.height_m(corner), 1e-12) << corner;
    EXPECT_NEAR(road.height_m(corner + 1e-9), road.height_m(corner), 1e-12) << corner;
    EXPECT_NEAR(left_slope(road, corner), 0.0, 1e-5) << corner;
    EXPECT_NEAR(right_slope(road, corner), 0.0, 1e-5) << corner;
  }
  // Edges meeting in the middle (no flat bottom) still join smoothly at −d.
  const PotholeRoad vee(0.0, 0.02, 0.2, 0.1);
  EXPECT_NEAR(vee.height_m(0.1), -0.02, 1e-15);
  EXPECT_NEAR(left_slope(vee, 0.1), 0.0, 1e-5);
  EXPECT_NEAR(right_slope(vee, 0.1), 0.0, 1e-5);
}

TEST(PotholeRoadTest, BreakpointsAtTheFourCorners) {
  const std::vector<double> expected = {1.0, 1.1, 1.4, 1.5};
  const std::vector<double> got = PotholeRoad(1.0, 0.04, 0.5, 0.1).breakpoints_s();
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], expected[i], 1e-15);
  EXPECT_EQ(PotholeRoad(1.0, 0.04, 0.5, 0.0).breakpoints_s(), (std::vector<double>{1.0, 1.5}));
  EXPECT_EQ(PotholeRoad(0.0, 0.04, 0.5, 0.25).breakpoints_s().size(), 3u);
}

TEST(PotholeRoadTest, SharpEdgesHoldDepthOnHalfOpenInterval) {
  const PotholeRoad road(1.0, 0.03, 0.2, 0.0);
  EXPECT_EQ(road.height_m(std::nextafter(1.0, 0.0)), 0.0);
  EXPECT_EQ(road.height_m(1.0), -0.03);
  EXPECT_EQ(road.height_m(std::nextafter(1.2, 0.0)), -0.03);
  EXPECT_EQ(road.height_m(1.2), 0.0);
}

TEST(PotholeRoadTest, RejectsEdgesLongerThanHalfTheDuration) {
  const std::string message = invalid_argument_message([] { PotholeRoad(1.0, 0.04, 0.5, 0.3); });
  EXPECT_TRUE(contains(message, "edge_s = 0.3")) << message;
  EXPECT_TRUE(contains(message, "[0, 0.25] s")) << message;
  EXPECT_THROW(PotholeRoad(1.0, 0.04, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(PotholeRoad(1.0, 0.04, 0.5, -0.01), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// SineRoad
// ---------------------------------------------------------------------------------------------

TEST(SineRoadTest, FollowsTheSineBetweenStartAndEnd) {
  const SineRoad road(0.01, 2.0, 0.5, 2.0);
  EXPECT_EQ(road.height_m(0.49), 0.0);
  EXPECT_EQ(road.height_m(0.5), 0.0);
  EXPECT_NEAR(road.height_m(0.625), 0.01, 1e-15);   // quarter period
  EXPECT_NEAR(road.height_m(0.875), -0.01, 1e-15);  // three quarters
  EXPECT_NEAR(road.height_m(1.3), 0.01 * std::sin(2.0 * kPi * 2.0 * 0.8), 1e-15);
  EXPECT_EQ(road.height_m(2.0), 0.0);
  EXPECT_EQ(road.height_m(3.0), 0.0);
  // Continuous at the start, where the slope jumps from 0 to 2π f a.
  EXPECT_NEAR(right_slope(road, 0.5), 2.0 * kPi * 2.0 * 0.01, 1e-6);
  EXPECT_EQ(left_slope(road, 0.5), 0.0);
}

TEST(SineRoadTest, BreakpointsAtStartAndFiniteEnd) {
  EXPECT_EQ(SineRoad(0.01, 2.0, 0.5, 2.0).breakpoints_s(), (std::vector<double>{0.5, 2.0}));
  const SineRoad endless(0.01, 2.0, 0.5, kInf);
  EXPECT_EQ(endless.breakpoints_s(), (std::vector<double>{0.5}));
  EXPECT_NEAR(endless.height_m(1000.625), 0.01, 1e-12);
}

TEST(SineRoadTest, RejectsBadFrequencyAndEnd) {
  EXPECT_TRUE(contains(invalid_argument_message([] { SineRoad(0.01, 0.0, 0.0, 1.0); }),
                       "frequency_Hz = 0"));
  EXPECT_TRUE(
      contains(invalid_argument_message([] { SineRoad(0.01, 1.0, 1.0, 0.5); }), "end_s = 0.5"));
  const SineRoad empty(0.01, 1.0, 1.0, 1.0);  // an empty interval: flat
  EXPECT_EQ(empty.height_m(1.0), 0.0);
  EXPECT_EQ(empty.breakpoints_s(), (std::vector<double>{1.0}));
}

// ---------------------------------------------------------------------------------------------
// SweptSineRoad
// ---------------------------------------------------------------------------------------------

/// Sign changes of r over [t0, t1] sampled every dt.
int zero_crossings(const Road& road, double t0, double t1, double dt) {
  int crossings = 0;
  double previous = road.height_m(t0 + 0.5 * dt);
  for (double t = t0 + 1.5 * dt; t < t1; t += dt) {
    const double r = road.height_m(t);
    if ((r > 0.0) != (previous > 0.0)) ++crossings;
    previous = r;
  }
  return crossings;
}

TEST(SweptSineRoadTest, LinearSweepHasTheCyclesOfItsMeanFrequency) {
  // φ(T)/2π = (f0 + f1) T / 2 = (1 + 9) · 4 / 2 = 20 cycles: 40 zero crossings inside.
  const SweptSineRoad road(0.01, 1.0, 9.0, 1.0, 4.0, false);
  EXPECT_EQ(zero_crossings(road, 1.0, 5.0, 1e-4), 39);  // the 40th is at the end, t = 5
  EXPECT_NEAR(road.frequency_Hz(3.0), 5.0, 1e-12);
  // Locally the sine runs at f(τ): 2 f crossings a second around the middle (f linear in
  // τ, so its mean over a centred window is f there).
  EXPECT_NEAR(zero_crossings(road, 2.5, 3.5, 1e-5), 2.0 * 5.0, 1.0);
  for (int i = 0; i <= 4000; ++i) EXPECT_LE(std::fabs(road.height_m(1.0 + i * 1e-3)), 0.01);
  EXPECT_EQ(road.height_m(0.9), 0.0);
  EXPECT_EQ(road.height_m(1.0), 0.0);
  EXPECT_EQ(road.height_m(5.0), 0.0);
  EXPECT_NEAR(right_slope(road, 1.0), 2.0 * kPi * 1.0 * 0.01, 1e-5);
  EXPECT_EQ(road.breakpoints_s(), (std::vector<double>{1.0, 5.0}));
}

TEST(SweptSineRoadTest, LogarithmicSweepHasTheCyclesOfItsPhaseIntegral) {
  // φ(T)/2π = f0 T (k − 1)/ln k with f0 = 0.5 Hz, k = 16 and T = 4 ln 16 s is
  // 0.5 · 4 ln 16 · 15 / ln 16 = 30 cycles: 60 zero crossings, the last one at the end.
  const double duration = 4.0 * std::log(16.0);
  const SweptSineRoad road(0.02, 0.5, 8.0, 0.0, duration, true);
  EXPECT_EQ(zero_crossings(road, 0.0, duration, 1e-4), 59);
  EXPECT_NEAR(road.frequency_Hz(0.5 * duration), 2.0, 1e-12);  // geometric mean
  EXPECT_NEAR(road.frequency_Hz(duration), 8.0, 1e-12);
  // Locally the sine runs at f(τ): about 2 f crossings a second around 3/4 of the sweep.
  const double t_probe = 0.75 * duration;
  const double f_probe = road.frequency_Hz(t_probe);
  const int crossings = zero_crossings(road, t_probe - 0.5, t_probe + 0.5, 1e-5);
  EXPECT_NEAR(crossings, 2.0 * f_probe, 1.0);
}

TEST(SweptSineRoadTest, EqualEndFrequenciesGiveThePlainSine) {
  const SweptSineRoad sweep(0.01, 3.0, 3.0, 0.2, 2.0, true);
  const SineRoad sine(0.01, 3.0, 0.2, 2.2);
  for (int i = 0; i <= 250; ++i) {
    const double t = 0.1 + 0.01 * i;
    EXPECT_NEAR(sweep.height_m(t), sine.height_m(t), 1e-14) << t;
  }
}

// ---------------------------------------------------------------------------------------------
// MonotoneCubic (PCHIP) and TabulatedRoad
// ---------------------------------------------------------------------------------------------

TEST(MonotoneCubicTest, SlopesAndValuesMatchTheFormulasWorkedByHand) {
  // x = 0, 1, 2; y = 0, 1, 4: δ = 1, 3; interior d1 = 6/(3/1 + 3/3) = 1.5; end d0 from
  // ((2+1)·1 − 1·3)/2 = 0 → 0; end d2 = ((2+1)·3 − 1·1)/2 = 4.
  const MonotoneCubic uniform({0.0, 1.0, 2.0}, {0.0, 1.0, 4.0});
  EXPECT_EQ(uniform.slopes(), (std::vector<double>{0.0, 1.5, 4.0}));
  // p(0.5) = 0·½ + 0 + 1·½ + 1.5·(−⅛); p(1.5) = 1·½ + 1.5·⅛ + 4·½ + 4·(−⅛).
  EXPECT_DOUBLE_EQ(uniform.value(0.5), 0.3125);
  EXPECT_DOUBLE_EQ(uniform.value(1.5), 2.1875);

  // Non-uniform: x = 0, 1, 3; y = 0, 2, 3: h = 1, 2; δ = 2, 0.5; w1 = 5, w2 = 4:
  // d1 = 9/(5/2 + 4/0.5) = 6/7; d0 = ((2+2)·2 − 0.5)/3 = 2.5; d2 = (5·0.5 − 2·2)/3 < 0 → 0.
  const MonotoneCubic uneven({0.0, 1.0, 3.0}, {0.0, 2.0, 3.0});
  EXPECT_DOUBLE_EQ(uneven.slopes()[0], 2.5);
  EXPECT_DOUBLE_EQ(uneven.slopes()[1], 6.0 / 7.0);
  EXPECT_DOUBLE_EQ(uneven.slopes()[2], 0.0);
}

TEST(MonotoneCubicTest, TwoSamplesAndLinearDataGiveTheStraightLine) {
  const MonotoneCubic two({1.0, 3.0}, {2.0, 6.0});
  EXPECT_DOUBLE_EQ(two.value(2.5), 5.0);
  const MonotoneCubic line({0.0, 0.3, 1.0, 1.1, 4.0}, {1.0, 1.6, 3.0, 3.2, 9.0});
  for (int i = 0; i < 400; ++i) {
    const double x = 0.01 * i;
    EXPECT_NEAR(line.value(x), 1.0 + 2.0 * x, 1e-12) << x;
    EXPECT_NEAR(line.derivative(x + 1e-9), 2.0, 1e-9) << x;
  }
}

/// Samples of a measured-looking profile with flats, a steep rise, a peak and a dip.
const std::vector<double> kTimes = {0.0, 0.1, 0.25, 0.3, 0.32, 0.5, 0.7, 0.75, 1.0, 1.4};
const std::vector<double> kHeights = {0.0, 0.0, 0.002, 0.03, 0.031, 0.031, -0.01, -0.012, 0.0, 0.0};

TEST(TabulatedRoadTest, ReproducesEverySample) {
  const TabulatedRoad road(kTimes, kHeights);
  for (std::size_t k = 0; k < kTimes.size(); ++k) {
    EXPECT_DOUBLE_EQ(road.height_m(kTimes[k]), kHeights[k]) << k;
  }
}

TEST(TabulatedRoadTest, MonotoneAndWithinTheSamplesOnEveryInterval) {
  const TabulatedRoad road(kTimes, kHeights);
  for (std::size_t k = 0; k + 1 < kTimes.size(); ++k) {
    const double lo = std::min(kHeights[k], kHeights[k + 1]);
    const double hi = std::max(kHeights[k], kHeights[k + 1]);
    const double direction = kHeights[k + 1] >= kHeights[k] ? 1.0 : -1.0;
    double previous = kHeights[k];
    for (int i = 1; i <= 500; ++i) {
      const double t = kTimes[k] + (kTimes[k + 1] - kTimes[k]) * i / 500.0;
      const double r = road.height_m(t);
      EXPECT_GE(r, lo - 1e-15) << "interval " << k << " t " << t;
      EXPECT_LE(r, hi + 1e-15) << "interval " << k << " t " << t;
      EXPECT_GE(direction * (r - previous), -1e-15) << "interval " << k << " t " << t;
      previous = r;
    }
  }
  // Flat data stay flat (no ringing into the flats next to the steep rise).
  EXPECT_EQ(road.height_m(0.05), 0.0);
  EXPECT_DOUBLE_EQ(road.height_m(0.4), 0.031);
}

TEST(TabulatedRoadTest, C1AtInteriorSamplesConstantOutside) {
  const TabulatedRoad road(kTimes, kHeights);
  const MonotoneCubic& curve = road.curve();
  for (std::size_t k = 1; k + 1 < kTimes.size(); ++k) {
    const double t = kTimes[k];
    const double h = 1e-7;
    const double left = (road.height_m(t) - road.height_m(t - h)) / h;
    const double right = (road.height_m(t + h) - road.height_m(t)) / h;
    EXPECT_NEAR(left, right, 2e-4 * (1.0 + std::fabs(curve.slopes()[k]))) << "sample " << k;
    EXPECT_NEAR(right, curve.slopes()[k], 2e-4 * (1.0 + std::fabs(curve.slopes()[k])));
  }
  // derivative() agrees with central differences between samples.
  for (double t : {0.05, 0.2, 0.28, 0.41, 0.6, 0.72, 0.9, 1.2}) {
    const double fd = (road.height_m(t + 1e-7) - road.height_m(t - 1e-7)) / 2e-7;
    EXPECT_NEAR(curve.derivative(t), fd, 1e-5) << t;
  }
  EXPECT_EQ(road.height_m(-5.0), kHeights.front());
  EXPECT_EQ(road.height_m(9.0), kHeights.back());
  const TabulatedRoad raised({1.0, 2.0, 3.0}, {0.1, 0.2, 0.5});
  EXPECT_EQ(raised.height_m(0.0), 0.1);
  EXPECT_EQ(raised.height_m(7.0), 0.5);
}

TEST(TabulatedRoadTest, BreakpointsAtFirstAndLastTimeOnly) {
  EXPECT_EQ(TabulatedRoad(kTimes, kHeights).breakpoints_s(), (std::vector<double>{0.0, 1.4}));
}

TEST(TabulatedRoadTest, RejectsBadTablesNamingIndexAndValues) {
  std::string message = invalid_argument_message([] {
    TabulatedRoad({0.0, 1.0, 2.0}, {0.0, 1.0});
  });
  EXPECT_TRUE(contains(message, "TabulatedRoad")) << message;
  EXPECT_TRUE(contains(message, "t_s has 3 values but height_m has 2")) << message;

  message = invalid_argument_message([] { TabulatedRoad({0.0}, {0.0}); });
  EXPECT_TRUE(contains(message, "at least 2 samples, got 1")) << message;

  message = invalid_argument_message([] { TabulatedRoad({0.0, 0.2, 0.2}, {0.0, 1.0, 2.0}); });
  EXPECT_TRUE(contains(message, "t_s[2] = 0.2 is not after t_s[1] = 0.2")) << message;
  message = invalid_argument_message([] { TabulatedRoad({0.0, 0.3, 0.2}, {0.0, 1.0, 2.0}); });
  EXPECT_TRUE(contains(message, "t_s[2] = 0.2 is not after t_s[1] = 0.3")) << message;

  message = invalid_argument_message([] {
    TabulatedRoad({0.0, 0.1, 0.2}, {0.0, std::nan(""), 2.0});
  });
  EXPECT_TRUE(contains(message, "height_m[1] = nan is not finite")) << message;
  message = invalid_argument_message([] { TabulatedRoad({0.0, kInf}, {0.0, 1.0}); });
  EXPECT_TRUE(contains(message, "t_s[1] = inf is not finite")) << message;
}

// ---------------------------------------------------------------------------------------------
// SumRoad and bump trains
// ---------------------------------------------------------------------------------------------

TEST(SumRoadTest, AddsHeightsAndMergesBreakpoints) {
  auto step = std::make_shared<StepRoad>(1.0, 0.05, 0.2);
  auto sine = std::make_shared<SineRoad>(0.01, 2.0, 0.5, 2.0);
  const SumRoad sum({step, sine});
  for (double t : {0.0, 0.7, 1.1, 1.9, 2.5}) {
    EXPECT_DOUBLE_EQ(sum.height_m(t), step->height_m(t) + sine->height_m(t)) << t;
  }
  EXPECT_EQ(sum.breakpoints_s(), (std::vector<double>{0.5, 1.0, 1.2, 2.0}));
  EXPECT_THROW(SumRoad({step, nullptr}), std::invalid_argument);
}

TEST(BumpTrainTest, IsACosineBumpRoadWithEvenlySpacedBumps) {
  const auto road = make_bump_train(0.5, 0.025, 4.0, 3, 1.0);
  const auto* bumps = dynamic_cast<const CosineBumpRoad*>(road.get());
  ASSERT_NE(bumps, nullptr);
  ASSERT_EQ(bumps->bumps().size(), 3u);
  for (int k = 0; k < 3; ++k) {
    const double start = 0.5 + k;
    EXPECT_DOUBLE_EQ(bumps->bumps()[static_cast<std::size_t>(k)].start_s, start);
    EXPECT_NEAR(road->height_m(start + 0.125), 0.05, 1e-15);  // peak 2a at mid-bump
    EXPECT_EQ(road->height_m(start + 0.5), 0.0);              // flat between bumps
  }
  EXPECT_EQ(road->breakpoints_s(), (std::vector<double>{0.5, 0.75, 1.5, 1.75, 2.5, 2.75}));
  EXPECT_TRUE(make_bump_train(0.5, 0.025, 4.0, 0, 1.0)->breakpoints_s().empty());
  EXPECT_THROW(make_bump_train(0.5, 0.025, 4.0, -1, 1.0), std::invalid_argument);
  EXPECT_THROW(make_bump_train(0.5, 0.025, 0.0, 2, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace airsusp::physics
