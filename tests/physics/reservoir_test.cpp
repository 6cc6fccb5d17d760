// Tests of the finite supply reservoir and its compressor: the pressure falls with the
// outflow at P' = −k R T ṁ / V_r, the compressor refills it, and the pressure switch's
// hysteresis cycles the pressure between cut-in and cut-out with the predicted period.

#include "airsusp/physics/reservoir.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "airsusp/physics/gas.hpp"

namespace airsusp::physics {
namespace {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(ReservoirTest, PressureFallsWithOutflowAtThePredictedRate) {
  const ReservoirParams tank;  // 5 L
  const GasParams gas;         // k 1.4, R 287, T 290 K
  // k R T / V = 1.4 · 287 · 290 / 0.005 = 2.33044e7 Pa/kg.
  const double per_kg = 1.4 * 287.0 * 290.0 / 0.005;
  EXPECT_NEAR(per_kg, 2.33044e7, 1.0);
  for (double out : {0.0, 0.001, 0.01, 0.05}) {
    EXPECT_NEAR(reservoir_pressure_rate_Pa_s(tank, gas, 8e5, out, false), -per_kg * out,
                1e-9 * per_kg * out + 1e-12)
        << "outflow " << out;
  }
  // The compressor adds its flow; a draw equal to it holds the pressure.
  EXPECT_NEAR(reservoir_pressure_rate_Pa_s(tank, gas, 9.5e5, 0.0, true), per_kg * 0.002, 1e-6);
  EXPECT_EQ(reservoir_pressure_rate_Pa_s(tank, gas, 9.5e5, 0.002, true), 0.0);
  // Air pushed back into the reservoir (negative outflow) raises its pressure.
  EXPECT_GT(reservoir_pressure_rate_Pa_s(tank, gas, 9.5e5, -0.003, false), 0.0);
  // Isothermal: the same with k = 1.
  GasParams isothermal = gas;
  isothermal.polytropic_exponent = 1.0;
  EXPECT_NEAR(reservoir_pressure_rate_Pa_s(tank, isothermal, 8e5, 0.01, false),
              -per_kg / 1.4 * 0.01, 1e-6);
}

/// Integrated over a draw of known size, the pressure drop is k R T Δm / V_r.
TEST(ReservoirTest, DrawOfKnownMassDropsThePressureByKRTDeltaMOverV) {
  const ReservoirParams tank;
  const GasParams gas;
  double pressure = tank.initial_pressure_Pa;
  const double dt = 1e-3;
  double drawn_kg = 0.0;
  for (int i = 0; i < 500; ++i) {
    // A valve event: a half-sine draw peaking at 20 g/s over 0.5 s (midpoint rule).
    const double t_mid = (static_cast<double>(i) + 0.5) * dt;
    const double out = 0.02 * std::sin(3.14159265358979323846 * t_mid / 0.5);
    pressure += dt * reservoir_pressure_rate_Pa_s(tank, gas, pressure, out, false);
    drawn_kg += dt * out;
  }
  const double expected =
      tank.initial_pressure_Pa - gas.polytropic_exponent * gas.gas_constant_J_kgK *
                                     gas.temperature_K * drawn_kg / tank.volume_m3;
  EXPECT_NEAR(pressure, expected, 1e-6);
  EXPECT_NEAR(drawn_kg, 0.02 * 0.5 * 2.0 / 3.14159265358979323846, 1e-7);
  EXPECT_LT(pressure, tank.initial_pressure_Pa - 1.4e5);  // ~1.48 bar for ~6.4 g
}

TEST(ReservoirTest, CompressorSwitchHasHysteresis) {
  const ReservoirParams tank;  // cut-in 9 bar, cut-out 10 bar
  EXPECT_TRUE(compressor_state(tank, 8.9e5, false));
  EXPECT_TRUE(compressor_state(tank, 9.0e5, false));   // at cut-in
  EXPECT_FALSE(compressor_state(tank, 9.5e5, false));  // in the band: keeps its state
  EXPECT_TRUE(compressor_state(tank, 9.5e5, true));
  EXPECT_TRUE(compressor_state(tank, 9.99e5, true));
  EXPECT_FALSE(compressor_state(tank, 10.0e5, true));  // at cut-out
  EXPECT_FALSE(compressor_state(tank, 11e5, true));
}

/// Under a steady draw below the compressor's flow the pressure cycles between cut-in and
/// cut-out: it falls at k R T ṁ_out / V and rises at k R T (ṁ_c − ṁ_out) / V, so the period
/// is ΔP V / (k R T) · (1/ṁ_out + 1/(ṁ_c − ṁ_out)).
TEST(ReservoirTest, HysteresisCyclesThePressureWithThePredictedPeriod) {
  const ReservoirParams tank;
  const GasParams gas;
  const double out = 0.0005;
  const double per_kg =
      gas.polytropic_exponent * gas.gas_constant_J_kgK * gas.temperature_K / tank.volume_m3;
  const double band = tank.cut_out_Pa - tank.cut_in_Pa;
  const double period = band / per_kg * (1.0 / out + 1.0 / (tank.compressor_flow_kg_s - out));
  EXPECT_NEAR(period, 11.44, 0.01);

  double pressure = tank.initial_pressure_Pa;
  bool on = false;
  const double dt = 1e-4;
  std::vector<double> switch_on_s;
  std::vector<double> switch_off_s;
  double lowest = pressure;
  double highest = pressure;
  for (int i = 1; i <= 600000; ++i) {  // 60 s
    pressure += dt * reservoir_pressure_rate_Pa_s(tank, gas, pressure, out, on);
    const bool next = compressor_state(tank, pressure, on);
    const double t = static_cast<double>(i) * dt;
    if (next && !on) switch_on_s.push_back(t);
    if (!next && on) switch_off_s.push_back(t);
    on = next;
    lowest = std::min(lowest, pressure);
    highest = std::max(highest, pressure);
  }
  // Starting at cut-out and off, it first falls for band / (per_kg out) = 8.58 s.
  ASSERT_GE(switch_on_s.size(), 5u);
  ASSERT_GE(switch_off_s.size(), 4u);
  EXPECT_NEAR(switch_on_s.front(), band / (per_kg * out), 2 * dt);
  for (std::size_t k = 1; k < switch_on_s.size(); ++k) {
    EXPECT_NEAR(switch_on_s[k] - switch_on_s[k - 1], period, 2 * dt) << k;
  }
  for (std::size_t k = 0; k < switch_off_s.size(); ++k) {
    EXPECT_NEAR(switch_off_s[k] - switch_on_s[k],
                band / (per_kg * (tank.compressor_flow_kg_s - out)), 2 * dt)
        << k;
  }
  // The pressure stays within the band, give or take one step.
  EXPECT_GE(lowest, tank.cut_in_Pa - per_kg * out * dt * 1.001);
  EXPECT_LE(highest, tank.cut_out_Pa + per_kg * (tank.compressor_flow_kg_s - out) * dt * 1.001);
}

/// A draw above the compressor's flow empties the reservoir even with the compressor on.
TEST(ReservoirTest, DrawAboveCompressorFlowStillFalls) {
  const ReservoirParams tank;
  const GasParams gas;
  EXPECT_LT(reservoir_pressure_rate_Pa_s(tank, gas, 8e5, 0.003, true), 0.0);
}

TEST(ReservoirTest, ValidationNamesTheFieldAndTheRange) {
  EXPECT_NO_THROW(validate_reservoir_params(ReservoirParams{}));
  const auto message = [](ReservoirParams p) {
    try {
      validate_reservoir_params(p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  ReservoirParams p;
  p.volume_m3 = 0.0;
  EXPECT_TRUE(contains(message(p), "ReservoirParams.volume_m3 = 0 is out of range")) << message(p);
  p = ReservoirParams{};
  p.cut_out_Pa = 8e5;
  EXPECT_TRUE(contains(message(p),
                       "cut_out_Pa = 8e+05 is out of range; expected a finite "
                       "absolute pressure > cut_in_Pa = 9e+05 Pa"))
      << message(p);
  p = ReservoirParams{};
  p.compressor_flow_kg_s = -0.001;
  EXPECT_TRUE(contains(message(p), "compressor_flow_kg_s = -0.001")) << message(p);
  p = ReservoirParams{};
  p.initial_pressure_Pa = std::nan("");
  EXPECT_TRUE(contains(message(p), "initial_pressure_Pa = nan")) << message(p);
}

}  // namespace
}  // namespace airsusp::physics
