// Tests of the progressive bump stops: zero inside the clearances, the rubber law beyond the
// engagement, C¹ at contact and at the end of the engagement, a conservative elastic part
// and a damping part that only dissipates.

#include "airsusp/physics/bump_stop.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace airsusp::physics {
namespace {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// dF/dζ from one side by a first-order difference: side = +1 right, −1 left.
double one_sided_slope(const BumpStopParams& p, double travel_m, double rate_m_s, double side,
                       double h_m) {
  return side *
         (bump_stop_force_N(p, travel_m + side * h_m, rate_m_s) -
          bump_stop_force_N(p, travel_m, rate_m_s)) /
         h_m;
}

TEST(BumpStopTest, ZeroInsideTheClearances) {
  BumpStopParams p;
  p.compression_clearance_m = 0.07;
  for (double z = -0.07; z <= 0.1; z += 1e-4) {
    for (double rate : {-2.0, 0.0, 1.5}) {
      EXPECT_EQ(bump_stop_force_N(p, z, rate), 0.0) << "z = " << z << ", rate = " << rate;
    }
    EXPECT_EQ(bump_stop_energy_J(p, z), 0.0);
  }
  EXPECT_EQ(bump_stop_force_N(p, 0.1, 3.0), 0.0);
  EXPECT_EQ(bump_stop_force_N(p, -0.07, -3.0), 0.0);
}

/// Beyond the engagement the stops follow F = k δ + k3 δ³ + c ζ' toward the middle.
TEST(BumpStopTest, PushesBackTowardTheMiddleWithTheRubberLaw) {
  const BumpStopParams p;
  for (double delta : {0.002, 0.005, 0.02, 0.04}) {
    const double law = p.stiffness_N_m * delta + p.progressive_N_m3 * delta * delta * delta;
    for (double rate : {-0.5, 0.0, 0.8}) {
      EXPECT_NEAR(bump_stop_force_N(p, p.extension_clearance_m + delta, rate),
                  -law - p.damping_N_s_m * rate, 1e-9 * law)
          << "extension, delta = " << delta;
      EXPECT_NEAR(bump_stop_force_N(p, -p.compression_clearance_m - delta, rate),
                  law - p.damping_N_s_m * rate, 1e-9 * law)
          << "compression, delta = " << delta;
    }
  }
  // At rest the elastic force always points to the middle, growing with the penetration.
  double previous = 0.0;
  for (double delta = 1e-5; delta < 0.05; delta += 1e-5) {
    const double push = -bump_stop_force_N(p, p.extension_clearance_m + delta, 0.0);
    EXPECT_GT(push, previous) << "delta = " << delta;
    EXPECT_DOUBLE_EQ(bump_stop_force_N(p, -p.compression_clearance_m - delta, 0.0), push);
    previous = push;
  }
}

/// C¹ at contact: the force and both partial derivatives start from zero, at any rate; and
/// C¹ where the smooth engagement hands over to the bare law (δ = w).
TEST(BumpStopTest, C1AtContactAndAtTheEndOfTheEngagement) {
  const BumpStopParams p;
  constexpr double kH = 1e-8;
  for (double rate : {-1.0, 0.0, 0.6}) {
    for (double contact : {p.extension_clearance_m, -p.compression_clearance_m}) {
      EXPECT_EQ(bump_stop_force_N(p, contact, rate), 0.0);
      const double left = one_sided_slope(p, contact, rate, -1.0, kH);
      const double right = one_sided_slope(p, contact, rate, +1.0, kH);
      EXPECT_NEAR(left, 0.0, 1e-4 * p.stiffness_N_m) << "contact " << contact << ", rate " << rate;
      EXPECT_NEAR(right, 0.0, 1e-4 * p.stiffness_N_m) << "contact " << contact << ", rate " << rate;
      // ∂F/∂ζ' = −c g(δ) starts at zero.
      const double inside = contact > 0 ? contact + kH : contact - kH;
      EXPECT_NEAR(bump_stop_force_N(p, inside, rate + 1.0) - bump_stop_force_N(p, inside, rate),
                  0.0, 1e-9 * p.damping_N_s_m);
    }
    for (double handover :
         {p.extension_clearance_m + p.engagement_m, -p.compression_clearance_m - p.engagement_m}) {
      const double left = one_sided_slope(p, handover, rate, -1.0, kH);
      const double right = one_sided_slope(p, handover, rate, +1.0, kH);
      EXPECT_NEAR(left, right, 1e-4 * p.stiffness_N_m) << "handover " << handover;
      EXPECT_NEAR(std::fabs(right),
                  p.stiffness_N_m + 3.0 * p.progressive_N_m3 * p.engagement_m * p.engagement_m,
                  1e-4 * p.stiffness_N_m);
    }
  }
  // The slope never jumps anywhere along the stroke: neighbouring central differences stay
  // within what the largest curvature allows.
  // Over [0.0995, 0.1025] m (contact at 0.1, handover at 0.102) |d²F/dζ²| stays below
  // 4k/w + 6 c |ζ'|/w² ≈ 6.3e8 N/m², so a step of 1e-7 m moves the slope by < 63 N/m; a
  // kink of the size of k would move it by 2e5 N/m.
  constexpr double kStep = 1e-7;
  const auto central = [&](double z) {
    return (bump_stop_force_N(p, z + kH, 0.3) - bump_stop_force_N(p, z - kH, 0.3)) / (2.0 * kH);
  };
  double previous = central(0.0995);
  for (double z = 0.0995 + kStep; z < 0.1025; z += kStep) {
    const double slope = central(z);
    EXPECT_LT(std::fabs(slope - previous), 1e-3 * p.stiffness_N_m) << "z = " << z;
    previous = slope;
  }
}

/// The bare law (w = 0) is continuous but kinks at contact, as documented.
TEST(BumpStopTest, ZeroEngagementIsTheBareLaw) {
  BumpStopParams p;
  p.engagement_m = 0.0;
  EXPECT_EQ(bump_stop_force_N(p, p.extension_clearance_m, 0.0), 0.0);
  EXPECT_NEAR(one_sided_slope(p, p.extension_clearance_m, 0.0, +1.0, 1e-9), -p.stiffness_N_m,
              1e-3 * p.stiffness_N_m);
  const double delta = 1e-4;
  EXPECT_NEAR(bump_stop_force_N(p, p.extension_clearance_m + delta, 0.0),
              -(p.stiffness_N_m * delta + p.progressive_N_m3 * delta * delta * delta), 1e-9);
  EXPECT_NEAR(
      bump_stop_energy_J(p, p.extension_clearance_m + delta),
      0.5 * p.stiffness_N_m * delta * delta + 0.25 * p.progressive_N_m3 * std::pow(delta, 4),
      1e-15);
}

/// The elastic part is the negative gradient of the stored energy: a conservative spring.
TEST(BumpStopTest, ElasticForceIsMinusTheEnergyGradient) {
  const BumpStopParams p;
  constexpr double kH = 1e-7;
  for (double z : {0.1005, 0.1013, 0.1019, 0.105, 0.13, -0.1007, -0.1016, -0.12}) {
    const double fd = -(bump_stop_energy_J(p, z + kH) - bump_stop_energy_J(p, z - kH)) / (2.0 * kH);
    const double force = bump_stop_force_N(p, z, 0.0);
    EXPECT_NEAR(fd, force, 1e-6 * std::fabs(force) + 1e-6) << "z = " << z;
    EXPECT_GT(bump_stop_energy_J(p, z), 0.0);
  }
}

/// The damping part takes power out of the relative motion: (F(ζ, ζ') − F(ζ, 0)) ζ' ≤ 0.
TEST(BumpStopTest, DampingOnlyDissipates) {
  const BumpStopParams p;
  for (double z = -0.14; z <= 0.14; z += 0.0007) {
    for (double rate = -2.0; rate <= 2.0; rate += 0.25) {
      const double damping = bump_stop_force_N(p, z, rate) - bump_stop_force_N(p, z, 0.0);
      EXPECT_LE(damping * rate, 0.0) << "z = " << z << ", rate = " << rate;
    }
  }
}

/// A mass that runs into a stop and comes back: without damping it leaves with the speed it
/// came with (energy conserved); with damping it leaves slower, by exactly the energy the
/// damping dissipated on the way.
TEST(BumpStopTest, BounceConservesOrDissipatesEnergy) {
  struct Bounce {
    double exit_speed_m_s;
    double dissipated_J;
    double max_penetration_m;
  };
  const double mass_kg = 290.0;
  const auto bounce = [&](const BumpStopParams& p, double entry_rate_m_s) {
    // State (ζ, ζ', dissipated energy), m ζ'' = F(ζ, ζ'), RK4.
    const double start = entry_rate_m_s > 0 ? p.extension_clearance_m : -p.compression_clearance_m;
    double x[3] = {start, entry_rate_m_s, 0.0};
    const auto f = [&](const double* y, double* dy) {
      const double force = bump_stop_force_N(p, y[0], y[1]);
      dy[0] = y[1];
      dy[1] = force / mass_kg;
      dy[2] = -(force - bump_stop_force_N(p, y[0], 0.0)) * y[1];
    };
    const double dt = 2e-6;
    double deepest = 0.0;
    for (int step = 0; step < 1000000; ++step) {
      double k1[3], k2[3], k3[3], k4[3], tmp[3];
      f(x, k1);
      for (int i = 0; i < 3; ++i) tmp[i] = x[i] + 0.5 * dt * k1[i];
      f(tmp, k2);
      for (int i = 0; i < 3; ++i) tmp[i] = x[i] + 0.5 * dt * k2[i];
      f(tmp, k3);
      for (int i = 0; i < 3; ++i) tmp[i] = x[i] + dt * k3[i];
      f(tmp, k4);
      for (int i = 0; i < 3; ++i) x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
      deepest = std::max(deepest, std::fabs(x[0] - start));
      const bool out = entry_rate_m_s > 0 ? x[0] < start : x[0] > start;
      if (out) break;
    }
    // Energy bookkeeping at the exit point (outside, the stop stores nothing).
    return Bounce{std::fabs(x[1]), x[2], deepest};
  };
  for (double entry : {1.0, -1.5}) {
    BumpStopParams elastic;
    elastic.damping_N_s_m = 0.0;
    const Bounce free = bounce(elastic, entry);
    EXPECT_NEAR(free.exit_speed_m_s, std::fabs(entry), 1e-6) << entry;
    EXPECT_GT(free.max_penetration_m, 0.02);

    const BumpStopParams damped;
    const Bounce lossy = bounce(damped, entry);
    EXPECT_LT(lossy.exit_speed_m_s, 0.99 * std::fabs(entry)) << entry;
    EXPECT_GT(lossy.dissipated_J, 0.0);
    const double kinetic_loss =
        0.5 * mass_kg * (entry * entry - lossy.exit_speed_m_s * lossy.exit_speed_m_s);
    EXPECT_NEAR(kinetic_loss, lossy.dissipated_J, 1e-3 * lossy.dissipated_J + 1e-3) << entry;
  }
}

TEST(BumpStopTest, ValidationNamesTheFieldAndTheRange) {
  EXPECT_NO_THROW(validate_bump_stop_params(BumpStopParams{}));
  const auto message = [](BumpStopParams p) {
    try {
      validate_bump_stop_params(p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  BumpStopParams p;
  p.stiffness_N_m = -1.0;
  EXPECT_TRUE(contains(message(p),
                       "BumpStopParams.stiffness_N_m = -1 is out of range; expected "
                       "a finite value >= 0 N/m"))
      << message(p);
  p = BumpStopParams{};
  p.extension_clearance_m = std::nan("");
  EXPECT_TRUE(contains(message(p), "extension_clearance_m = nan")) << message(p);
  p = BumpStopParams{};
  p.engagement_m = -0.001;
  EXPECT_TRUE(contains(message(p), "engagement_m = -0.001")) << message(p);
  p = BumpStopParams{};
  p.damping_N_s_m = -5.0;
  EXPECT_TRUE(contains(message(p), "damping_N_s_m = -5")) << message(p);
}

}  // namespace
}  // namespace airsusp::physics
