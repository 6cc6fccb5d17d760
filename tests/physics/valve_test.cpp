// Tests of the isentropic orifice flow function and the 3/3 proportional valve (SPEC §1,
// errata 1, 2, 3 and 5).

#include "airsusp/physics/valve.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "airsusp/physics/gas.hpp"

namespace airsusp::physics {
namespace {

constexpr double kK = 1.4;  // polytropic exponent of Table A.1

/// Orifice mass flow magnitude computed here from the textbook formula, independent of the
/// library: |ṁ| = (Amax |u| / umax) P_up C0 φ(σ), C0 = sqrt(2k / (R T (k − 1))),
/// φ(σ) = sqrt(σ^(2/k) − σ^((k+1)/k)) above the critical ratio and its value there below.
double reference_flow_magnitude(const ValveParams& valve, const GasParams& gas, double command_V,
                                double upstream_Pa, double downstream_Pa) {
  const double k = gas.polytropic_exponent;
  const double c0 = std::sqrt(2.0 * k / (gas.gas_constant_J_kgK * gas.temperature_K * (k - 1.0)));
  const double b = std::pow(2.0 / (k + 1.0), k / (k - 1.0));
  const double sigma = std::max(downstream_Pa / upstream_Pa, b);
  const double phi = std::sqrt(std::pow(sigma, 2.0 / k) - std::pow(sigma, (k + 1.0) / k));
  return valve.max_area_m2 * std::fabs(command_V) / valve.max_command_V * upstream_Pa * c0 * phi;
}

// ---------------------------------------------------------------------------------------------
// Flow function φ(σ)
// ---------------------------------------------------------------------------------------------

/// Erratum 3: the critical ratio is (2/(k+1))^(k/(k−1)) = 0.528 for air.
TEST(FlowFunctionTest, CriticalRatioIs0528ForAir) {
  EXPECT_NEAR(critical_pressure_ratio(kK), 0.528282, 1e-6);
}

/// Erratum 1: in choked flow (σ below b) φ takes the continuous constant
/// sqrt((k−1)/2)(2/(k+1))^((k+1)/(2(k−1))) ≈ 0.2588, not the thesis' 0.58.
TEST(FlowFunctionTest, ChokedValueIsTheContinuousConstant) {
  const double expected =
      std::sqrt((kK - 1.0) / 2.0) * std::pow(2.0 / (kK + 1.0), (kK + 1.0) / (2.0 * (kK - 1.0)));
  EXPECT_NEAR(expected, 0.2588, 1e-4);
  EXPECT_DOUBLE_EQ(choked_flow_function(kK), expected);
  for (double sigma : {0.0, 0.1, 0.3, 0.5, 0.52}) {
    EXPECT_DOUBLE_EQ(flow_function(sigma, kK), expected) << "sigma = " << sigma;
  }
}

/// Erratum 1: φ is continuous at σ = b — the left (choked) and right (subsonic) limits agree.
TEST(FlowFunctionTest, ContinuousAtCriticalRatio) {
  for (double k : {1.2, 1.3, 1.4, 1.67}) {
    const double b = critical_pressure_ratio(k);
    const double left = flow_function(b * (1.0 - 1e-12), k);
    const double right = flow_function(b * (1.0 + 1e-12), k);
    const double at = flow_function(b, k);
    EXPECT_NEAR(left, right, 1e-9) << "k = " << k;
    EXPECT_NEAR(at, right, 1e-9) << "k = " << k;
    // The subsonic branch evaluated by hand at b equals the choked constant.
    const double subsonic_at_b = std::sqrt(std::pow(b, 2.0 / k) - std::pow(b, (k + 1.0) / k));
    EXPECT_NEAR(subsonic_at_b, choked_flow_function(k), 1e-12) << "k = " << k;
  }
}

/// No pressure difference, no flow: φ(1) = 0.
TEST(FlowFunctionTest, ZeroAtEqualPressures) {
  EXPECT_EQ(flow_function(1.0, kK), 0.0);
  EXPECT_GT(flow_function(1.0 - 1e-6, kK), 0.0);
}

/// On [b, 1] the flow falls as the pressure ratio rises: φ is monotone non-increasing.
TEST(FlowFunctionTest, MonotoneNonIncreasingAboveCriticalRatio) {
  const double b = critical_pressure_ratio(kK);
  constexpr int kSamples = 10000;
  double previous = flow_function(b, kK);
  for (int i = 1; i <= kSamples; ++i) {
    const double sigma = b + (1.0 - b) * i / kSamples;
    const double value = flow_function(sigma, kK);
    ASSERT_LE(value, previous) << "sigma = " << sigma;
    ASSERT_TRUE(std::isfinite(value));
    previous = value;
  }
  EXPECT_EQ(previous, 0.0);
}

/// The subsonic branch matches the formula of SPEC §1 at interior points.
TEST(FlowFunctionTest, SubsonicBranchMatchesFormula) {
  for (double sigma : {0.55, 0.6, 0.7, 0.8, 0.9, 0.99}) {
    const double expected = std::sqrt(std::pow(sigma, 2.0 / kK) - std::pow(sigma, (kK + 1.0) / kK));
    EXPECT_NEAR(flow_function(sigma, kK), expected, 1e-15) << "sigma = " << sigma;
  }
}

/// C0 = sqrt(2k / (R T (k−1))) with Table A.1 values.
TEST(FlowFunctionTest, OrificeConstant) {
  const GasParams gas;
  EXPECT_NEAR(orifice_constant(gas), std::sqrt(2.8 / (287.0 * 290.0 * 0.4)), 1e-15);
}

// ---------------------------------------------------------------------------------------------
// Valve mass flow
// ---------------------------------------------------------------------------------------------

class ValveTest : public ::testing::Test {
 protected:
  ValveParams valve;
  GasParams gas;
  double supply() const { return valve.supply_pressure_Pa; }
  double atmosphere() const { return gas.atmospheric_pressure_Pa; }
};

/// A closed valve (u = 0) passes no air, whatever the spring pressure.
TEST_F(ValveTest, ZeroCommandGivesZeroFlow) {
  for (double p : {0.5e5, 1.0e5, 4.79e5, 10.0e5, 12.0e5}) {
    EXPECT_EQ(valve_mass_flow_kg_s(valve, gas, 0.0, p), 0.0) << "P = " << p;
  }
}

/// u > 0 connects the supply: with P < Ps air flows into the spring.
TEST_F(ValveTest, PositiveCommandChargesBelowSupply) {
  for (double p : {1.0e5, 3.0e5, 4.79e5, 8.0e5, 9.99e5}) {
    const double flow = valve_mass_flow_kg_s(valve, gas, 2.0, p);
    EXPECT_GT(flow, 0.0) << "P = " << p;
    const ValvePath path = valve_path(valve, gas, 2.0, p);
    EXPECT_EQ(path.direction, 1.0);
    EXPECT_EQ(path.upstream_Pa, supply());
    EXPECT_EQ(path.downstream_Pa, p);
  }
}

/// u < 0 connects the atmosphere: with P > Patm air leaves the spring.
TEST_F(ValveTest, NegativeCommandVentsAboveAtmosphere) {
  for (double p : {1.01e5, 2.0e5, 4.79e5, 8.0e5, 12.0e5}) {
    const double flow = valve_mass_flow_kg_s(valve, gas, -2.0, p);
    EXPECT_LT(flow, 0.0) << "P = " << p;
    const ValvePath path = valve_path(valve, gas, -2.0, p);
    EXPECT_EQ(path.direction, -1.0);
    EXPECT_EQ(path.upstream_Pa, p);
    EXPECT_EQ(path.downstream_Pa, atmosphere());
  }
}

/// Erratum 5: with P > Ps a charging command opens the supply path and air flows back
/// into the supply (out of the spring), with σ = Ps / P; never NaN, never against the
/// pressure difference.
TEST_F(ValveTest, ChargingAboveSupplyFlowsBackToSupply) {
  for (double p : {10.5e5, 12.0e5, 15.0e5, 19.0e5, 25.0e5}) {
    const double u = 3.0;
    const double flow = valve_mass_flow_kg_s(valve, gas, u, p);
    ASSERT_TRUE(std::isfinite(flow)) << "P = " << p;
    EXPECT_LT(flow, 0.0) << "P = " << p;
    const double expected = reference_flow_magnitude(valve, gas, u, p, supply());
    EXPECT_NEAR(-flow, expected, 1e-12 * expected) << "P = " << p;
  }
  // At P = Ps exactly there is no pressure difference and no flow.
  EXPECT_EQ(valve_mass_flow_kg_s(valve, gas, 3.0, supply()), 0.0);
}

/// Erratum 5 mirrored: with P < Patm a venting command lets the atmosphere in.
TEST_F(ValveTest, VentingBelowAtmosphereGivesInflow) {
  for (double p : {0.3e5, 0.5e5, 0.9e5, 0.99e5}) {
    const double u = -3.0;
    const double flow = valve_mass_flow_kg_s(valve, gas, u, p);
    ASSERT_TRUE(std::isfinite(flow)) << "P = " << p;
    EXPECT_GT(flow, 0.0) << "P = " << p;
    const double expected = reference_flow_magnitude(valve, gas, u, atmosphere(), p);
    EXPECT_NEAR(flow, expected, 1e-12 * expected) << "P = " << p;
  }
  EXPECT_EQ(valve_mass_flow_kg_s(valve, gas, -3.0, atmosphere()), 0.0);
}

/// Spool dynamics are neglected and the opening is A_v = Amax |u| / umax: the flow is
/// proportional to the command of one sign (doubling u doubles ṁ).
TEST_F(ValveTest, FlowIsProportionalToCommand) {
  for (double p : {0.8e5, 2.0e5, 4.79e5, 9.0e5, 12.0e5}) {
    for (double u : {0.1, 0.7, 2.5, -0.1, -0.7, -2.5}) {
      const double single = valve_mass_flow_kg_s(valve, gas, u, p);
      const double twice = valve_mass_flow_kg_s(valve, gas, 2.0 * u, p);
      EXPECT_NEAR(twice, 2.0 * single, 1e-14 * std::fabs(single)) << "P = " << p << " u = " << u;
      // The gain form ṁ = G u agrees with the flow.
      const double gain = valve_flow_gain_kg_sV(valve, gas, u, p);
      EXPECT_NEAR(gain * u, single, 1e-14 * std::fabs(single)) << "P = " << p << " u = " << u;
    }
  }
}

/// The magnitude is Amax |u|/umax · P_up · C0 · φ(σ), computed independently, in both the
/// choked (σ < 0.528) and the subsonic regime, on both paths.
TEST_F(ValveTest, FlowMagnitudeMatchesOrificeFormula) {
  struct Case {
    double command_V;
    double pressure_Pa;
  };
  for (const Case c : {Case{5.0, 1.0e5}, Case{5.0, 4.79e5}, Case{1.0, 5.3e5}, Case{2.0, 8.0e5},
                       Case{0.3, 9.9e5}, Case{-5.0, 4.79e5}, Case{-1.0, 1.8e5}, Case{-2.0, 1.2e5},
                       Case{-0.5, 1.001e5}, Case{-4.0, 8.0e5}}) {
    const bool charging = c.command_V > 0.0;
    const double upstream = charging ? supply() : c.pressure_Pa;
    const double downstream = charging ? c.pressure_Pa : atmosphere();
    const double expected = reference_flow_magnitude(valve, gas, c.command_V, upstream, downstream);
    const double flow = valve_mass_flow_kg_s(valve, gas, c.command_V, c.pressure_Pa);
    EXPECT_NEAR(std::fabs(flow), expected, 1e-12 * expected)
        << "u = " << c.command_V << " P = " << c.pressure_Pa;
    EXPECT_EQ(flow > 0.0, charging);
  }
  // A hand value: full opening charging the static spring (choked: σ = 0.479 < 0.528).
  const double c0 = std::sqrt(2.0 * 1.4 / (287.0 * 290.0 * 0.4));
  const double by_hand = 3.0e-5 * 10.0e5 * c0 * 0.2588;
  EXPECT_NEAR(valve_mass_flow_kg_s(valve, gas, 5.0, 4.79e5), by_hand, 2e-4 * by_hand);
}

/// The flow is continuous in the spring pressure across the choking point of each path.
TEST_F(ValveTest, FlowContinuousAcrossChoking) {
  const double b = critical_pressure_ratio(gas.polytropic_exponent);
  // Charging chokes at P = b Ps, venting at P = Patm / b.
  for (const auto& [u, p_crit] : {std::pair{2.0, b * 10.0e5}, std::pair{-2.0, 1.0e5 / b}}) {
    const double below = valve_mass_flow_kg_s(valve, gas, u, p_crit * (1.0 - 1e-12));
    const double above = valve_mass_flow_kg_s(valve, gas, u, p_crit * (1.0 + 1e-12));
    EXPECT_NEAR(below, above, 1e-9 * std::fabs(above)) << "u = " << u;
  }
}

}  // namespace
}  // namespace airsusp::physics
