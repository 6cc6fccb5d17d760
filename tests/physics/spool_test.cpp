// Tests of the valve spool as a second-order lag (SPEC §7): step response against the
// analytic solution (overshoot, peak time, rise time, steady state), command saturation and
// the continuity of the dead band.

#include "airsusp/physics/spool.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace airsusp::physics {
namespace {

constexpr double kPi = std::numbers::pi;

/// Classical RK4 of the spool under a constant command from (s0, v0), for duration_s.
struct Trajectory {
  std::vector<double> t_s;
  std::vector<double> s_V;
};

Trajectory simulate(const SpoolParams& p, double command_V, double duration_s, double dt_s,
                    SpoolState x = {0.0, 0.0}) {
  Trajectory out;
  const auto f = [&](const SpoolState& y) {
    return spool_derivatives(p, y[kSpoolPosition], y[kSpoolVelocity], command_V);
  };
  const auto steps = static_cast<long>(std::llround(duration_s / dt_s));
  out.t_s.push_back(0.0);
  out.s_V.push_back(x[0]);
  for (long i = 0; i < steps; ++i) {
    const SpoolState k1 = f(x);
    const SpoolState k2 = f({x[0] + 0.5 * dt_s * k1[0], x[1] + 0.5 * dt_s * k1[1]});
    const SpoolState k3 = f({x[0] + 0.5 * dt_s * k2[0], x[1] + 0.5 * dt_s * k2[1]});
    const SpoolState k4 = f({x[0] + dt_s * k3[0], x[1] + dt_s * k3[1]});
    for (std::size_t j = 0; j < 2; ++j) {
      x[j] += dt_s / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
    }
    out.t_s.push_back(static_cast<double>(i + 1) * dt_s);
    out.s_V.push_back(x[0]);
  }
  return out;
}

/// Unit step response of ωn² / (s² + 2ζωn s + ωn²) from rest, 0 < ζ < 1.
double analytic_step(double t_s, double natural_frequency_Hz, double zeta) {
  const double wn = 2.0 * kPi * natural_frequency_Hz;
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  return 1.0 - std::exp(-zeta * wn * t_s) *
                   (std::cos(wd * t_s) + zeta / std::sqrt(1.0 - zeta * zeta) * std::sin(wd * t_s));
}

/// First time the analytic unit step response reaches `level` (< 1), by bisection.
double analytic_crossing(double level, double natural_frequency_Hz, double zeta) {
  const double wd = 2.0 * kPi * natural_frequency_Hz * std::sqrt(1.0 - zeta * zeta);
  double lo = 0.0;
  double hi = kPi / wd;  // the response rises monotonically up to its first peak
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (analytic_step(mid, natural_frequency_Hz, zeta) < level ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

/// First time a sampled trajectory reaches `level`, linearly interpolated between samples.
double sampled_crossing(const Trajectory& tr, double level) {
  for (std::size_t i = 1; i < tr.s_V.size(); ++i) {
    if (tr.s_V[i] >= level) {
      const double f = (level - tr.s_V[i - 1]) / (tr.s_V[i] - tr.s_V[i - 1]);
      return tr.t_s[i - 1] + f * (tr.t_s[i] - tr.t_s[i - 1]);
    }
  }
  return std::nan("");
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(SpoolTest, StepResponseMatchesTheAnalyticSecondOrderLag) {
  const SpoolParams p;  // 60 Hz, ζ = 0.7
  const double step_V = 2.0;
  const Trajectory tr = simulate(p, step_V, 0.05, 1e-6);
  double worst = 0.0;
  for (std::size_t i = 0; i < tr.t_s.size(); i += 97) {
    worst = std::max(worst, std::fabs(tr.s_V[i] - step_V * analytic_step(tr.t_s[i], 60.0, 0.7)));
  }
  EXPECT_LT(worst, 1e-10);
}

TEST(SpoolTest, StepOvershootPeakTimeRiseTimeAndSteadyState) {
  const SpoolParams p;
  const double zeta = p.damping_ratio;
  const double wn = 2.0 * kPi * p.natural_frequency_Hz;
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  const double step_V = 2.0;
  const Trajectory tr = simulate(p, step_V, 0.2, 1e-6);

  // Overshoot e^{−πζ/√(1−ζ²)} = 4.60 % at ζ = 0.7, at the peak time π/ωd.
  const auto peak = std::max_element(tr.s_V.begin(), tr.s_V.end());
  const double overshoot = (*peak - step_V) / step_V;
  const double expected_overshoot = std::exp(-kPi * zeta / std::sqrt(1.0 - zeta * zeta));
  EXPECT_NEAR(expected_overshoot, 0.0460, 1e-4);
  EXPECT_NEAR(overshoot, expected_overshoot, 1e-8);
  const double peak_time = tr.t_s[static_cast<std::size_t>(peak - tr.s_V.begin())];
  EXPECT_NEAR(peak_time, kPi / wd, 2e-6);

  // 10–90 % rise time: the analytic crossing times, and the textbook fit within 3 %.
  const double rise = sampled_crossing(tr, 0.9 * step_V) - sampled_crossing(tr, 0.1 * step_V);
  const double analytic_rise = analytic_crossing(0.9, p.natural_frequency_Hz, zeta) -
                               analytic_crossing(0.1, p.natural_frequency_Hz, zeta);
  EXPECT_NEAR(rise, analytic_rise, 1e-8);
  const double textbook = (1.0 - 0.4167 * zeta + 2.917 * zeta * zeta) / wn;
  EXPECT_NEAR(textbook, 5.67e-3, 0.01e-3);
  EXPECT_NEAR(rise, textbook, 0.03 * textbook);

  // Unit static gain: the spool settles at the command.
  EXPECT_NEAR(tr.s_V.back(), step_V, 1e-9);
  const auto rest = spool_derivatives(p, step_V, 0.0, step_V);
  EXPECT_EQ(rest[0], 0.0);
  EXPECT_EQ(rest[1], 0.0);
}

TEST(SpoolTest, SaturationLimitsTheCommand) {
  SpoolParams p;
  EXPECT_EQ(effective_command_V(p, 8.0), 5.0);
  EXPECT_EQ(effective_command_V(p, -12.0), -5.0);
  EXPECT_EQ(effective_command_V(p, 3.0), 3.0);
  const Trajectory tr = simulate(p, 8.0, 0.2, 1e-5);
  EXPECT_NEAR(tr.s_V.back(), 5.0, 1e-9);
  EXPECT_NEAR(spool_opening_fraction(p, tr.s_V.back()), 1.0, 1e-12);
  // Overshooting past umax the opening stays at 1.
  EXPECT_GT(*std::max_element(tr.s_V.begin(), tr.s_V.end()), 5.0);
  EXPECT_EQ(spool_opening_fraction(p, 5.2), 1.0);
  EXPECT_EQ(clip_opening_V(p, 5.2), 5.0);
  EXPECT_EQ(clip_opening_V(p, -7.0), -5.0);

  p.saturate = false;
  EXPECT_EQ(effective_command_V(p, 8.0), 8.0);
  const Trajectory free_tr = simulate(p, 8.0, 0.2, 1e-5);
  EXPECT_NEAR(free_tr.s_V.back(), 8.0, 1e-9);
  EXPECT_EQ(spool_opening_fraction(p, free_tr.s_V.back()), 1.0);
}

TEST(SpoolTest, OpeningIsPositionOverMaxCommandClipped) {
  const SpoolParams p;
  EXPECT_DOUBLE_EQ(spool_opening_fraction(p, 2.5), 0.5);
  EXPECT_DOUBLE_EQ(spool_opening_fraction(p, -1.0), 0.2);
  EXPECT_EQ(spool_opening_fraction(p, 0.0), 0.0);
  for (double s : {-6.0, -3.0, 0.4, 4.9, 9.0}) {
    EXPECT_DOUBLE_EQ(std::fabs(clip_opening_V(p, s)) / p.max_command_V,
                     spool_opening_fraction(p, s));
  }
}

/// The dead band maps |u| ≤ d to 0 and shifts the rest by d: continuous, odd,
/// non-decreasing and 1-Lipschitz; after saturation the largest command is umax − d.
TEST(SpoolTest, DeadBandIsContinuousOddAndShifted) {
  SpoolParams p;
  p.dead_band_V = 0.5;
  EXPECT_EQ(effective_command_V(p, 0.3), 0.0);
  EXPECT_EQ(effective_command_V(p, -0.5), 0.0);
  EXPECT_EQ(effective_command_V(p, 0.5), 0.0);
  EXPECT_NEAR(effective_command_V(p, 0.5 + 1e-9), 1e-9, 1e-15);
  EXPECT_DOUBLE_EQ(effective_command_V(p, 2.0), 1.5);
  EXPECT_DOUBLE_EQ(effective_command_V(p, -2.0), -1.5);
  EXPECT_DOUBLE_EQ(effective_command_V(p, 9.0), 4.5);
  constexpr double kStep = 1e-4;
  double previous = effective_command_V(p, -7.0);
  for (double u = -7.0 + kStep; u <= 7.0; u += kStep) {
    const double value = effective_command_V(p, u);
    EXPECT_GE(value, previous) << "u = " << u;
    EXPECT_LE(value - previous, kStep * (1.0 + 1e-9)) << "u = " << u;
    EXPECT_DOUBLE_EQ(effective_command_V(p, -u), -value) << "u = " << u;
    previous = value;
  }
  // Inside the dead band the spool stays shut.
  const Trajectory tr = simulate(p, 0.4, 0.1, 1e-5);
  EXPECT_EQ(*std::max_element(tr.s_V.begin(), tr.s_V.end()), 0.0);
}

TEST(SpoolTest, ValidationNamesTheFieldAndTheRange) {
  EXPECT_NO_THROW(validate_spool_params(SpoolParams{}));
  const auto message = [](SpoolParams p) {
    try {
      validate_spool_params(p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  SpoolParams p;
  p.natural_frequency_Hz = 0.0;
  EXPECT_TRUE(contains(message(p), "SpoolParams.natural_frequency_Hz = 0")) << message(p);
  p = SpoolParams{};
  p.damping_ratio = -0.1;
  EXPECT_TRUE(contains(message(p), "damping_ratio = -0.1")) << message(p);
  p = SpoolParams{};
  p.max_command_V = -5.0;
  EXPECT_TRUE(contains(message(p), "max_command_V = -5")) << message(p);
  p = SpoolParams{};
  p.dead_band_V = 5.0;
  EXPECT_TRUE(contains(message(p),
                       "dead_band_V = 5 is out of range; expected 0 <= d < "
                       "max_command_V = 5 V"))
      << message(p);
}

}  // namespace
}  // namespace airsusp::physics
