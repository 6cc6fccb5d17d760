// Tests of the force-tracking skyhook (include/airsusp/control/skyhook.hpp): signs of the
// command, its limits, the pressure loop on a frozen plant, the valve's infeasible region,
// no allocation in step, and the closed loop on test 2's 5 cm bump (SPEC §3) against the
// passive car, integrated here with a fixed-step RK4 between 1 ms ECU samples.

#include "airsusp/control/skyhook.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <new>
#include <numbers>
#include <random>
#include <stdexcept>

#include "../support/counting_allocator.hpp"
#include "airsusp/control/valve_inversion.hpp"
#include "airsusp/physics/air_spring.hpp"
#include "airsusp/physics/air_spring_table.hpp"
#include "airsusp/physics/quarter_car.hpp"
#include "airsusp/physics/valve.hpp"
#include "bump_harness.hpp"

namespace airsusp::control {
namespace {

using physics::ActivePlant;
using physics::ActivePlantParams;
using physics::ActiveState;
using physics::kBodyPosition;
using physics::kBodyVelocity;
using physics::kPressure;
using physics::kWheelPosition;
using physics::kWheelVelocity;
using physics::PlantInputs;

constexpr double kSamplePeriod_s = 1.0e-3;

ActiveState at_rest(const ActivePlantParams& model) {
  return {0.0, 0.0, 0.0, 0.0, physics::static_pressure_Pa(model)};
}

ControlDecision step_at(SkyhookController& law, const ActiveState& x) {
  return law.step(Measurement{0.0, x}, kSamplePeriod_s);
}

TEST(Skyhook, AtRestCommandsNothing) {
  const ActivePlantParams model;
  SkyhookController law(model, SkyhookParams{});
  const SkyhookOutput out = law.evaluate(at_rest(model));
  EXPECT_EQ(out.sky_force_N, 0.0);
  EXPECT_DOUBLE_EQ(out.reference_pressure_Pa, physics::static_pressure_Pa(model));
  EXPECT_EQ(out.mass_flow_demand_kg_s, 0.0);
  const ControlDecision d = step_at(law, at_rest(model));
  EXPECT_EQ(d.command_V, 0.0);
  EXPECT_FALSE(d.saturated);
  EXPECT_EQ(law.name(), "skyhook");
}

TEST(Skyhook, BodyMovingUpVentsAndMovingDownCharges) {
  const ActivePlantParams model;
  SkyhookController law(model, SkyhookParams{});
  const double p0 = physics::static_pressure_Pa(model);
  for (const double speed : {0.001, 0.01, 0.1, 0.5}) {
    ActiveState up = at_rest(model);
    up[kBodyVelocity] = speed;
    up[kWheelVelocity] = speed;  // no travel rate: only the skyhook term acts
    const SkyhookOutput rising = law.evaluate(up);
    EXPECT_LT(rising.sky_force_N, 0.0) << speed;  // force down on a rising body
    EXPECT_LT(rising.reference_pressure_Pa, p0) << speed;
    EXPECT_LT(step_at(law, up).command_V, 0.0) << "venting at x2 = " << speed;

    ActiveState down = up;
    down[kBodyVelocity] = -speed;
    down[kWheelVelocity] = -speed;
    const SkyhookOutput falling = law.evaluate(down);
    EXPECT_GT(falling.sky_force_N, 0.0) << speed;
    EXPECT_GT(falling.reference_pressure_Pa, p0) << speed;
    EXPECT_GT(step_at(law, down).command_V, 0.0) << "charging at x2 = " << -speed;
  }
}

TEST(Skyhook, CompressionIsVentedAtTheRateThatHoldsThePressure) {
  // Body still, wheel rising: the spring is compressed at ζ' = −0.2 m/s. The pressure is at
  // its reference, so the demand is the volume feed-forward alone, ṁ = P A ζ' / (R T).
  const ActivePlantParams model;
  SkyhookParams params;
  params.reference_rate_feedforward = false;
  SkyhookController law(model, params);
  ActiveState x = at_rest(model);
  x[kWheelVelocity] = 0.2;
  const SkyhookOutput out = law.evaluate(x);
  const double rt = model.gas.gas_constant_J_kgK * model.gas.temperature_K;
  EXPECT_NEAR(out.mass_flow_demand_kg_s, -x[kPressure] * model.spring.effective_area_m2 * 0.2 / rt,
              1e-12);
  EXPECT_LT(out.command_V, 0.0);
  // The flow that command gives holds P: P' = 0 with the travel frozen.
  const double flow =
      physics::valve_mass_flow_kg_s(model.valve, model.gas, out.command_V, x[kPressure]);
  EXPECT_NEAR(physics::air_spring_pressure_rate_Pa_s(model.spring, model.gas, x[kPressure], 0.0,
                                                     -0.2, flow),
              0.0, 1e-6);
}

TEST(Skyhook, CommandNeverExceedsTheLimitAndSaturationIsReported) {
  const ActivePlantParams model;
  std::mt19937 rng(20260101);
  std::uniform_real_distribution<double> position(-0.1, 0.1);
  std::uniform_real_distribution<double> velocity(-2.0, 2.0);
  std::uniform_real_distribution<double> pressure(0.9e5, 11.0e5);
  for (const double limit_V : {5.0, 2.0}) {
    SkyhookParams params;
    params.max_command_V = limit_V;
    SkyhookController law(model, params);
    int clipped = 0;
    for (int i = 0; i < 20000; ++i) {
      const ActiveState x{position(rng), velocity(rng), position(rng), velocity(rng),
                          pressure(rng)};
      const SkyhookOutput out = law.evaluate(x);
      ASSERT_LE(std::fabs(out.command_V), limit_V);
      ASSERT_TRUE(std::isfinite(out.command_V));
      const InvertedCommand raw =
          invert_valve(model.valve, model.gas, out.mass_flow_demand_kg_s, x[kPressure]);
      const bool clip = raw.feasible && std::fabs(raw.command_V) > limit_V;
      ASSERT_EQ(out.saturated, clip || !out.feasible);
      if (out.feasible && !out.saturated) {
        ASSERT_DOUBLE_EQ(out.command_V, raw.command_V);
      }
      clipped += clip;
    }
    EXPECT_GT(clipped, 1000) << "the sample should reach the limit often";
  }
}

TEST(Skyhook, NoPressureDropTheRightWayGivesZeroCommandReportedSaturated) {
  // Above the supply pressure a charging demand (fast extension) cannot be met: opening the
  // supply path would blow air back into the supply.
  const ActivePlantParams model;
  SkyhookController law(model, SkyhookParams{});
  ActiveState x = at_rest(model);
  x[kPressure] = 10.5e5;
  x[kBodyVelocity] = -0.5;   // P_ref at its upper limit, 7.5 bar
  x[kWheelVelocity] = -3.5;  // ζ' = +3 m/s
  const SkyhookOutput out = law.evaluate(x);
  ASSERT_GT(out.mass_flow_demand_kg_s, 0.0);
  EXPECT_FALSE(out.feasible);
  EXPECT_EQ(out.command_V, 0.0);
  EXPECT_TRUE(out.saturated);
  const ControlDecision d = step_at(law, x);
  EXPECT_EQ(d.command_V, 0.0);
  EXPECT_TRUE(d.saturated);
  EXPECT_GT(d.desired_mass_flow_kg_s, 0.0);
}

TEST(Skyhook, ReferenceStaysInsideTheSafePressureRange) {
  const ActivePlantParams model;
  SkyhookController law(model, SkyhookParams{});
  EXPECT_DOUBLE_EQ(law.min_reference_pressure_Pa(), 1.5e5);  // max(Patm, 1 bar) + 0.5 bar
  EXPECT_DOUBLE_EQ(law.max_reference_pressure_Pa(), 7.5e5);  // min(Ps, 8 bar) − 0.5 bar
  ActiveState x = at_rest(model);
  x[kBodyVelocity] = 5.0;
  EXPECT_DOUBLE_EQ(law.evaluate(x).reference_pressure_Pa, 1.5e5);
  EXPECT_TRUE(law.evaluate(x).reference_limited);
  x[kBodyVelocity] = -5.0;
  EXPECT_DOUBLE_EQ(law.evaluate(x).reference_pressure_Pa, 7.5e5);
}

TEST(Skyhook, AConstantAreaTableGivesTheSameLawAsTheConstantSpring) {
  const ActivePlantParams plain;
  ActivePlantParams tabulated = plain;
  tabulated.spring_table =
      std::make_shared<const physics::TabulatedAirSpring>(physics::constant_area_table(
          plain.spring.effective_area_m2, plain.spring.static_volume_m3, 0.1));
  const SkyhookController a(plain, SkyhookParams{});
  const SkyhookController b(tabulated, SkyhookParams{});
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const ActiveState x{0.05 * unit(rng), 0.5 * unit(rng), 0.02 * unit(rng), 0.5 * unit(rng),
                        physics::static_pressure_Pa(plain) + 1.5e5 * unit(rng)};
    const SkyhookOutput oa = a.evaluate(x), ob = b.evaluate(x);
    ASSERT_NEAR(oa.reference_pressure_Pa, ob.reference_pressure_Pa, 1e-6);
    ASSERT_NEAR(oa.mass_flow_demand_kg_s, ob.mass_flow_demand_kg_s,
                1e-9 * std::fabs(oa.mass_flow_demand_kg_s) + 1e-15);
    ASSERT_NEAR(oa.command_V, ob.command_V, 1e-9 * std::fabs(oa.command_V) + 1e-12);
  }
}

TEST(Skyhook, WithATabulatedSpringTheReferenceGivesTheSkyhookForce) {
  ActivePlantParams model;
  model.spring_table =
      std::make_shared<const physics::TabulatedAirSpring>(physics::default_double_convoluted_table(
          model.spring.effective_area_m2, model.spring.static_volume_m3, 0.1));
  const ActivePlant plant(model);
  const SkyhookController law(model, SkyhookParams{});
  for (const double zeta : {-0.06, -0.02, 0.0, 0.03, 0.07}) {
    // The pressure force at P_ref minus its static value must be F_sky.
    const ActiveState x{zeta, 0.05, 0.0, 0.05, plant.static_pressure()};
    const SkyhookOutput out = law.evaluate(x);
    ASSERT_FALSE(out.reference_limited);
    const double area = model.spring_table->effective_area_m2(zeta);
    const double static_force = (plant.static_pressure() - model.gas.atmospheric_pressure_Pa) *
                                model.spring_table->effective_area_m2(0.0);
    EXPECT_NEAR(
        (out.reference_pressure_Pa - model.gas.atmospheric_pressure_Pa) * area - static_force,
        out.sky_force_N, 1e-9 * std::fabs(out.sky_force_N))
        << zeta;
  }
}

TEST(Skyhook, InvalidParametersAreRejected) {
  const ActivePlantParams model;
  SkyhookParams p;
  p.pressure_loop_1_s = 0.0;
  EXPECT_THROW(SkyhookController(model, p), std::invalid_argument);
  p = SkyhookParams{};
  p.sky_damping_N_s_m = -1.0;
  EXPECT_THROW(SkyhookController(model, p), std::invalid_argument);
  p = SkyhookParams{};
  p.max_command_V = 0.0;
  EXPECT_THROW(SkyhookController(model, p), std::invalid_argument);
  p = SkyhookParams{};
  p.pressure_margin_Pa = 4.0e5;  // [5 bar, 4 bar] holds nothing
  EXPECT_THROW(SkyhookController(model, p), std::invalid_argument);
}

/// A law that has learned the static pressure at rest and keeps it (no levelling), so that
/// the pressure loop is seen alone.
SkyhookController without_levelling(const ActivePlantParams& model, const SkyhookParams& params) {
  SkyhookController law(model, params, std::numeric_limits<double>::infinity());
  law.step(Measurement{0.0, at_rest(model)}, kSamplePeriod_s);
  return law;
}

/// Integrates only the pressure of a plant whose mechanics are frozen at x (travel and its
/// rate held), under the law sampled every 1 ms with the command held; RK4 at 0.1 ms.
double frozen_plant_pressure(const ActivePlantParams& model, SkyhookController& law, ActiveState x,
                             double duration_s) {
  const ActivePlant plant(model);
  const int samples = static_cast<int>(std::lround(duration_s / kSamplePeriod_s));
  constexpr int kSubsteps = 10;
  const double h = kSamplePeriod_s / kSubsteps;
  for (int k = 0; k < samples; ++k) {
    const double u = step_at(law, x).command_V;
    for (int i = 0; i < kSubsteps; ++i) {
      auto rate = [&](double p) {
        ActiveState s = x;
        s[kPressure] = p;
        return plant.derivatives(s, u, PlantInputs{})[kPressure];
      };
      const double p = x[kPressure];
      const double k1 = rate(p);
      const double k2 = rate(p + 0.5 * h * k1);
      const double k3 = rate(p + 0.5 * h * k2);
      const double k4 = rate(p + h * k3);
      x[kPressure] = p + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
  }
  return x[kPressure];
}

TEST(Skyhook, PressureLoopConvergesToTheReferenceOnAFrozenPlant) {
  const ActivePlantParams model;
  const double p0 = physics::static_pressure_Pa(model);
  const double area = model.spring.effective_area_m2;
  SkyhookParams params;
  // A body sinking at 5 cm/s with the spring extended so far that the model's body
  // acceleration is zero at P_ref: the reference is then a fixed point of (3) with the
  // reference-rate feed-forward on, and the plant's mechanics may be held.
  const double x2 = -0.05;
  const double sky_force = -params.sky_damping_N_s_m * x2;
  const double zeta = sky_force / model.spring.stiffness_N_m;
  const double reference = p0 + sky_force / area;
  for (const bool feedforward : {true, false}) {
    params.reference_rate_feedforward = feedforward;
    for (const double start : {p0 - 1.0e5, p0, p0 + 1.5e5}) {
      SkyhookController law = without_levelling(model, params);
      const ActiveState x{zeta, x2, 0.0, x2, start};
      EXPECT_NEAR(frozen_plant_pressure(model, law, x, 0.5), reference, 1.0)
          << "feed-forward " << feedforward << ", from " << start << " Pa";
    }
  }
  // With a compression held at ζ' = −0.3 m/s the volume feed-forward keeps the loop on its
  // reference (feed-forward of Ṗ_ref off: x2'_model is not zero at this state).
  params.reference_rate_feedforward = false;
  SkyhookController law = without_levelling(model, params);
  const ActiveState compressed{0.0, x2, 0.0, x2 + 0.3, p0};
  EXPECT_NEAR(frozen_plant_pressure(model, law, compressed, 0.5), reference, 1.0);
}

TEST(Skyhook, PressureErrorDecaysAtTheLoopBandwidth) {
  // Unsaturated, the sampled loop gives e_{k+1} ≈ (1 − λT) e_k.
  const ActivePlantParams model;
  const double p0 = physics::static_pressure_Pa(model);
  SkyhookParams params;
  params.reference_rate_feedforward = false;
  SkyhookController law = without_levelling(model, params);
  const double error0 = 0.05e5;
  const ActiveState x{0.0, 0.0, 0.0, 0.0, p0 + error0};
  const double error = frozen_plant_pressure(model, law, x, 0.02) - p0;
  const double expected = error0 * std::pow(1.0 - params.pressure_loop_1_s * kSamplePeriod_s, 20);
  EXPECT_NEAR(error / expected, 1.0, 0.02);
}

TEST(Skyhook, StepDoesNotAllocate) {
  const ActivePlantParams model;
  SkyhookController law(model, SkyhookParams{});
  ActiveState x = at_rest(model);
  x[kBodyVelocity] = 0.2;
  const long before = g_allocations.load();
  double sum = 0.0;
  for (int i = 0; i < 1000; ++i) {
    x[kWheelVelocity] = 0.001 * i;
    sum += step_at(law, x).command_V;
  }
  EXPECT_EQ(g_allocations.load(), before);
  EXPECT_TRUE(std::isfinite(sum));
}

// ---- Closed loop on test 2 (tests/control/bump_harness.hpp) --------------------------

using bump_harness::BumpFigures;
using bump_harness::run_bump;
using bump_harness::run_passive_bump;

TEST(Skyhook, BeatsThePassiveCarOnTheFiveCentimetreBumpWithinFiveVolts) {
  const BumpFigures passive = run_passive_bump();
  // The harness against SPEC §4's accurate passive figures.
  EXPECT_NEAR(passive.peak_accel_m_s2, 4.07, 0.01);
  EXPECT_NEAR(passive.peak_extension_m, 0.0388, 0.0002);
  EXPECT_NEAR(passive.peak_compression_m, -0.0427, 0.0002);

  const ActivePlantParams model;
  SkyhookController law(model, SkyhookParams{});
  const BumpFigures active = run_bump(model, law);
  std::printf(
      "skyhook, test 2 at 1 kHz: peak |a| %.3f m/s² (passive %.3f), travel +%.4f/%.4f m "
      "(passive +%.4f/%.4f), tyre %.4f m (passive %.4f), command %.2f…%.2f V, pressure "
      "%.3f…%.3f bar, %d saturated samples\n",
      active.peak_accel_m_s2, passive.peak_accel_m_s2, active.peak_extension_m,
      active.peak_compression_m, passive.peak_extension_m, passive.peak_compression_m,
      active.peak_tyre_deflection_m, passive.peak_tyre_deflection_m, active.min_command_V,
      active.max_command_V, active.min_pressure_Pa / 1e5, active.max_pressure_Pa / 1e5,
      active.saturated_samples);
  EXPECT_GE(active.min_command_V, -5.0);
  EXPECT_LE(active.max_command_V, 5.0);
  EXPECT_LT(active.peak_accel_m_s2, 0.9 * passive.peak_accel_m_s2);
  EXPECT_LT(active.peak_extension_m, passive.peak_extension_m);
  EXPECT_GT(active.peak_compression_m, 1.1 * passive.peak_compression_m);
  EXPECT_GT(active.min_pressure_Pa, model.spring.min_pressure_Pa);
  EXPECT_LT(active.max_pressure_Pa, model.spring.max_pressure_Pa);
  EXPECT_GT(active.saturated_samples, 0) << "the valve's flow is the limit on this bump";
  // The price of the firm body: the wheel is held less well (about +20 % on this bump).
  EXPECT_LT(active.peak_tyre_deflection_m, 1.25 * passive.peak_tyre_deflection_m);
}

}  // namespace
}  // namespace airsusp::control
