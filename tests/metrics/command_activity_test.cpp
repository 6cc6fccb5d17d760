// Reversals, time at the limit and the limit-cycle detector on synthetic commands with known
// answers, and the detector left silent by what is not a limit cycle.

#include "airsusp/metrics/command_activity.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <vector>

namespace airsusp::metrics {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kUmax_V = 5.0;

struct Signal {
  std::vector<double> t;
  std::vector<double> u;
};

/// u(t) at 1 kHz over [0, duration].
Signal sampled(double duration_s, const std::function<double(double)>& u) {
  Signal s;
  const auto n = static_cast<long>(std::llround(duration_s * 1000.0));
  for (long i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / 1000.0;
    s.t.push_back(t);
    s.u.push_back(u(t));
  }
  return s;
}

double clip(double u) { return std::clamp(u, -kUmax_V, kUmax_V); }

TEST(CommandReversals, CountsSignChangesBeyondTheHysteresisOnly) {
  // 7 Hz over 2 s: 28 half waves, 27 changes of side.
  const Signal s = sampled(2.0, [](double t) { return 3.0 * std::sin(2.0 * kPi * 7.0 * t); });
  EXPECT_EQ(command_reversals(s.u, 0.05), 27);
  // Chatter around 0 inside ±h: none; the same chatter on a slow swing: only the swing's.
  const Signal chatter =
      sampled(2.0, [](double t) { return 0.04 * std::sin(2.0 * kPi * 100.0 * t); });
  EXPECT_EQ(command_reversals(chatter.u, 0.05), 0);
  const Signal both = sampled(2.0, [](double t) {
    return 2.0 * std::sin(2.0 * kPi * 1.0 * t) + 0.04 * std::sin(2.0 * kPi * 100.0 * t);
  });
  EXPECT_EQ(command_reversals(both.u, 0.05), 3);
  // Reaching exactly ±h counts; zero never does.
  EXPECT_EQ(command_reversals(std::vector<double>{0.05, 0.0, -0.05, 0.0, 0.05}, 0.05), 2);
  EXPECT_EQ(command_reversals(std::vector<double>{0.0, 0.0}, 0.0), 0);
}

TEST(TimeAtLimit, CountsARequestBeyondTheLimitAndACommandClippedByItsLaw) {
  // u = 10 sin 2πt: |u| > 5 V for two thirds of each period.
  const Signal s = sampled(2.0, [](double t) { return 10.0 * std::sin(2.0 * kPi * t); });
  std::vector<double> clipped(s.u.size());
  std::transform(s.u.begin(), s.u.end(), clipped.begin(), clip);
  // Request beyond the limit, command through a saturating driver: once, not twice.
  EXPECT_NEAR(time_at_limit_s(s.t, s.u, clipped, kUmax_V), 4.0 / 3.0, 1e-5);
  // A law that clips its own command (request = command = ±5 V): still 4/3 s, within two
  // samples per stretch at the limit (an interval counts when both its ends are at it).
  const double own = time_at_limit_s(s.t, clipped, clipped, kUmax_V);
  EXPECT_LE(own, 4.0 / 3.0);
  EXPECT_GT(own, 4.0 / 3.0 - 4 * 2e-3);
  // Below the limit nothing counts, and neither does a single sample at it.
  const Signal low = sampled(1.0, [](double t) { return 4.9 * std::sin(2.0 * kPi * t); });
  EXPECT_EQ(time_at_limit_s(low.t, low.u, low.u, kUmax_V), 0.0);
  const std::vector<double> t{0.0, 0.001, 0.002};
  const std::vector<double> spike{0.0, 5.0, 0.0};
  EXPECT_EQ(time_at_limit_s(t, spike, spike, kUmax_V), 0.0);
  // From +5 V to −5 V in one sample is no time at the limit.
  const std::vector<double> flip{5.0, -5.0, -5.0};
  EXPECT_NEAR(time_at_limit_s(t, flip, flip, kUmax_V), 0.001, 1e-15);
}

TEST(LimitCycle, FindsASustainedOscillationWithItsFrequencyStartAndAmplitude) {
  // 52 Hz at ±3 V from 1 s to 2.5 s, quiet around it.
  const Signal s = sampled(4.0, [](double t) {
    return t >= 1.0 && t < 2.5 ? 3.0 * std::sin(2.0 * kPi * 52.0 * (t - 1.0)) : 0.0;
  });
  const auto c = find_limit_cycle(s.t, s.u, kUmax_V);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->frequency_Hz, 52.0, 0.5);
  EXPECT_NEAR(c->start_s, 1.0, 0.01);
  EXPECT_NEAR(c->duration_s, 1.5, 0.03);
  EXPECT_NEAR(c->amplitude_V, 3.0, 0.05);
  // A bang-bang cycle between the limits, on a slow drift of its centre.
  const Signal square = sampled(3.0, [](double t) {
    return clip(8.0 * std::sin(2.0 * kPi * 44.0 * t) + std::sin(2.0 * kPi * 0.5 * t));
  });
  const auto q = find_limit_cycle(square.t, square.u, kUmax_V);
  ASSERT_TRUE(q);
  EXPECT_NEAR(q->frequency_Hz, 44.0, 0.5);
  EXPECT_GT(q->duration_s, 2.9);
}

TEST(LimitCycle, IsNoneForWhatIsNotALimitCycle) {
  // Too slow: the wheel hop's 8 Hz, sustained and large.
  const Signal hop = sampled(3.0, [](double t) { return 4.0 * std::sin(2.0 * kPi * 8.0 * t); });
  EXPECT_FALSE(find_limit_cycle(hop.t, hop.u, kUmax_V));
  // Too small: 52 Hz at ±0.9 V (under 20 % of umax).
  const Signal small = sampled(3.0, [](double t) { return 0.9 * std::sin(2.0 * kPi * 52.0 * t); });
  EXPECT_FALSE(find_limit_cycle(small.t, small.u, kUmax_V));
  // Too short: a 0.3 s burst, as lightly damped ringing after a bump.
  const Signal burst = sampled(3.0, [](double t) {
    return t >= 1.0 && t < 1.3 ? 3.0 * std::sin(2.0 * kPi * 52.0 * (t - 1.0)) : 0.0;
  });
  EXPECT_FALSE(find_limit_cycle(burst.t, burst.u, kUmax_V));
  // Random control activity: band-limited noise of 5–40 Hz swinging over the whole range,
  // clipped at the limits, as a law on a rough road.
  std::mt19937_64 g(11);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * kPi);
  std::vector<std::pair<double, double>> components;
  for (double f = 5.0; f <= 40.0; f += 0.25) components.push_back({f, phase(g)});
  const Signal noise = sampled(10.0, [&](double t) {
    double u = 0.0;
    for (const auto& [f, p] : components) u += std::sin(2.0 * kPi * f * t + p);
    return clip(0.6 * u);
  });
  EXPECT_FALSE(find_limit_cycle(noise.t, noise.u, kUmax_V));
  // Nothing at all.
  const Signal zero = sampled(1.0, [](double) { return 0.0; });
  EXPECT_FALSE(find_limit_cycle(zero.t, zero.u, kUmax_V));
  EXPECT_FALSE(find_limit_cycle(std::vector<double>{}, std::vector<double>{}, kUmax_V));
}

}  // namespace
}  // namespace airsusp::metrics
