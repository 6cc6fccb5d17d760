// Tests of the ISO 6358 valve flow model (SPEC §6): continuity of ψ(σ) including at b and
// σ_lam, zero flow with a finite slope at σ = 1, monotonicity in the pressure drop, and the
// equivalence with the thesis' isentropic orifice at the same choked flow.

#include "airsusp/physics/iso6358.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "airsusp/physics/gas.hpp"
#include "airsusp/physics/valve.hpp"

namespace airsusp::physics {
namespace {

constexpr double kT_K = 290.0;

/// A datasheet-like path: C = 5 dm³/(s·bar), b = 0.3, σ_lam = 0.999.
Iso6358Params datasheet_valve() {
  Iso6358Params p;
  p.sonic_conductance_m3_sPa = 5.0 * kCubicDecimetrePerSecondBar_m3_sPa;
  return p;
}

/// ψ computed here from the standard's formula, independent of the library.
double reference_psi(double sigma, double b, double sigma_lam) {
  const auto ellipse = [&](double s) {
    const double x = (s - b) / (1.0 - b);
    return std::sqrt(1.0 - x * x);
  };
  if (sigma <= b) return 1.0;
  if (sigma <= sigma_lam) return ellipse(sigma);
  if (sigma >= 1.0) return 0.0;
  return ellipse(sigma_lam) * (1.0 - sigma) / (1.0 - sigma_lam);
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(Iso6358Test, DatasheetUnitConversion) {
  // 1 dm³/(s·bar) = 1e-3 m³ / (s · 1e5 Pa).
  EXPECT_DOUBLE_EQ(kCubicDecimetrePerSecondBar_m3_sPa, 1e-3 / 1e5);
}

TEST(Iso6358Test, FlowFunctionMatchesTheStandardsFormula) {
  for (double b : {0.0, 0.3, 0.528}) {
    for (double sigma = -0.1; sigma <= 1.1; sigma += 0.0013) {
      EXPECT_NEAR(iso6358_flow_function(sigma, b, 0.999), reference_psi(sigma, b, 0.999), 1e-12)
          << "b = " << b << ", sigma = " << sigma;
    }
  }
}

TEST(Iso6358Test, ChokedFlowIsCRho0PupSqrtT0OverT) {
  const Iso6358Params p = datasheet_valve();
  for (double up_Pa : {2e5, 5e5, 10e5}) {
    const double expected = p.sonic_conductance_m3_sPa * p.reference_density_kg_m3 * up_Pa *
                            std::sqrt(p.reference_temperature_K / kT_K);
    for (double sigma : {0.0, 0.1, 0.2, 0.3}) {
      EXPECT_NEAR(iso6358_mass_flow_kg_s(p, up_Pa, sigma * up_Pa, kT_K, 1.0), expected,
                  1e-14 * expected)
          << "P_up = " << up_Pa << ", sigma = " << sigma;
    }
  }
  // Hotter air flows less: ṁ ∝ sqrt(T0 / T).
  const double cold = iso6358_mass_flow_kg_s(p, 6e5, 1e5, 250.0, 1.0);
  const double hot = iso6358_mass_flow_kg_s(p, 6e5, 1e5, 360.0, 1.0);
  EXPECT_NEAR(hot / cold, std::sqrt(250.0 / 360.0), 1e-14);
}

/// ψ, and so the flow, is continuous in σ: no gap at σ = b or σ = σ_lam, and nowhere else
/// a step larger than the steepest slope (the laminar one) allows.
TEST(Iso6358Test, FlowContinuousInSigmaEverywhereIncludingAtBAndSigmaLam) {
  for (double b : {0.2, 0.3, 0.528}) {
    for (double sigma_lam : {0.99, 0.999}) {
      for (double at : {b, sigma_lam}) {
        const double left = iso6358_flow_function(at * (1.0 - 1e-13), b, sigma_lam);
        const double right = iso6358_flow_function(at * (1.0 + 1e-13), b, sigma_lam);
        EXPECT_NEAR(left, right, 1e-10) << "b = " << b << ", at = " << at;
        EXPECT_NEAR(iso6358_flow_function(at, b, sigma_lam), left, 1e-10);
      }
      const double psi_lam = iso6358_flow_function(sigma_lam, b, sigma_lam);
      const double steepest = psi_lam / (1.0 - sigma_lam);
      constexpr double kStep = 1e-6;
      double worst = 0.0;
      for (double sigma = 0.0; sigma < 1.0 + kStep; sigma += kStep) {
        const double jump = std::fabs(iso6358_flow_function(sigma + kStep, b, sigma_lam) -
                                      iso6358_flow_function(sigma, b, sigma_lam));
        worst = std::max(worst, jump / kStep);
      }
      EXPECT_LE(worst, steepest * (1.0 + 1e-6)) << "b = " << b << ", sigma_lam = " << sigma_lam;
    }
  }
}

/// C¹ at b (both one-sided slopes vanish); a slope jump, documented, at σ_lam.
TEST(Iso6358Test, SlopeAtCriticalRatioIsZeroAndJumpsAtLaminarRatio) {
  const double b = 0.3;
  const double sigma_lam = 0.999;
  EXPECT_DOUBLE_EQ(iso6358_flow_function_derivative(b, b, sigma_lam), 0.0);
  EXPECT_NEAR(iso6358_flow_function_derivative(b + 1e-9, b, sigma_lam), 0.0, 1e-8);
  const double ellipse_slope = iso6358_flow_function_derivative(sigma_lam - 1e-12, b, sigma_lam);
  const double laminar_slope = iso6358_flow_function_derivative(sigma_lam, b, sigma_lam);
  EXPECT_NEAR(ellipse_slope, -26.7, 0.1);
  EXPECT_NEAR(laminar_slope, -53.4, 0.1);
}

TEST(Iso6358Test, DerivativeMatchesFiniteDifferences) {
  const Iso6358Params p = datasheet_valve();
  const double up_Pa = 8e5;
  constexpr double kH = 1e-7;
  for (double sigma : {0.1, 0.31, 0.5, 0.7, 0.9, 0.99, 0.998, 0.9993, 0.9999}) {
    const double fd = (iso6358_mass_flow_kg_s(p, up_Pa, (sigma + kH) * up_Pa, kT_K, 0.7) -
                       iso6358_mass_flow_kg_s(p, up_Pa, (sigma - kH) * up_Pa, kT_K, 0.7)) /
                      (2.0 * kH);
    const double analytic = iso6358_flow_derivative_dsigma(p, up_Pa, sigma * up_Pa, kT_K, 0.7);
    EXPECT_NEAR(analytic, fd, 1e-6 * std::fabs(fd) + 1e-12) << "sigma = " << sigma;
    // The same for reversed ports: the derivative is of the magnitude at the higher pressure.
    EXPECT_DOUBLE_EQ(iso6358_flow_derivative_dsigma(p, sigma * up_Pa, up_Pa, kT_K, 0.7), analytic);
  }
}

/// At σ = 1 the flow is zero, with a finite slope in the pressure difference equal on both
/// sides: the signed flow is C¹ through ΔP = 0.
TEST(Iso6358Test, ZeroAtEqualPressuresWithFiniteSlope) {
  const Iso6358Params p = datasheet_valve();
  const double p_Pa = 5e5;
  EXPECT_EQ(iso6358_mass_flow_kg_s(p, p_Pa, p_Pa, kT_K, 1.0), 0.0);
  const double conductance = iso6358_laminar_conductance_kg_sPa(p, kT_K, 1.0);
  EXPECT_TRUE(std::isfinite(conductance));
  EXPECT_GT(conductance, 0.0);
  // G = C ρ0 sqrt(T0/T) ψ(σ_lam) / (1 − σ_lam).
  const double psi_lam = reference_psi(p.laminar_ratio, p.critical_ratio, p.laminar_ratio);
  EXPECT_NEAR(conductance,
              p.sonic_conductance_m3_sPa * p.reference_density_kg_m3 *
                  std::sqrt(p.reference_temperature_K / kT_K) * psi_lam / (1.0 - p.laminar_ratio),
              1e-12 * conductance);
  for (double dp_Pa : {1.0, 10.0, 100.0}) {
    const double forward = iso6358_mass_flow_kg_s(p, p_Pa + dp_Pa / 2, p_Pa - dp_Pa / 2, kT_K, 1.0);
    const double backward =
        iso6358_mass_flow_kg_s(p, p_Pa - dp_Pa / 2, p_Pa + dp_Pa / 2, kT_K, 1.0);
    EXPECT_NEAR(forward / dp_Pa, conductance, 1e-3 * conductance) << dp_Pa;
    EXPECT_DOUBLE_EQ(backward, -forward) << dp_Pa;
  }
  EXPECT_NEAR(iso6358_flow_derivative_dsigma(p, p_Pa, p_Pa, kT_K, 1.0), -conductance * p_Pa,
              1e-12 * conductance * p_Pa);
  // Without the laminar region the slope at σ = 1 is infinite.
  Iso6358Params no_laminar = p;
  no_laminar.laminar_ratio = 1.0;
  EXPECT_TRUE(std::isinf(iso6358_laminar_conductance_kg_sPa(no_laminar, kT_K, 1.0)));
}

/// A larger pressure drop never gives less flow: lowering the downstream pressure at a fixed
/// upstream one, or raising the upstream pressure at a fixed downstream one.
TEST(Iso6358Test, MonotoneInThePressureDrop) {
  const Iso6358Params p = datasheet_valve();
  const double up_Pa = 6e5;
  double previous = -1.0;
  for (double down_Pa = up_Pa; down_Pa >= 0.0; down_Pa -= 37.0) {
    const double flow = iso6358_mass_flow_kg_s(p, up_Pa, down_Pa, kT_K, 1.0);
    EXPECT_GE(flow, previous) << "P_down = " << down_Pa;
    previous = flow;
  }
  const double down_Pa = 1e5;
  previous = 0.0;
  for (double up = down_Pa + 11.0; up <= 12e5; up += 53.0) {
    const double flow = iso6358_mass_flow_kg_s(p, up, down_Pa, kT_K, 1.0);
    EXPECT_GT(flow, previous) << "P_up = " << up;
    previous = flow;
  }
}

TEST(Iso6358Test, OpeningScalesTheConductanceAndIsClipped) {
  const Iso6358Params p = datasheet_valve();
  const double full = iso6358_mass_flow_kg_s(p, 6e5, 4e5, kT_K, 1.0);
  EXPECT_NEAR(iso6358_mass_flow_kg_s(p, 6e5, 4e5, kT_K, 0.25), 0.25 * full, 1e-15);
  EXPECT_EQ(iso6358_mass_flow_kg_s(p, 6e5, 4e5, kT_K, 0.0), 0.0);
  EXPECT_EQ(iso6358_mass_flow_kg_s(p, 6e5, 4e5, kT_K, -0.5), 0.0);
  EXPECT_DOUBLE_EQ(iso6358_mass_flow_kg_s(p, 6e5, 4e5, kT_K, 1.7), full);
}

TEST(Iso6358Test, NonPositivePressuresGiveNoNaN) {
  const Iso6358Params p = datasheet_valve();
  EXPECT_EQ(iso6358_mass_flow_kg_s(p, 0.0, 0.0, kT_K, 1.0), 0.0);
  EXPECT_EQ(iso6358_mass_flow_kg_s(p, -1e5, -2e5, kT_K, 1.0), 0.0);
  // A negative lower pressure counts as vacuum downstream: choked flow.
  EXPECT_DOUBLE_EQ(iso6358_mass_flow_kg_s(p, 3e5, -1.0, kT_K, 1.0),
                   iso6358_mass_flow_kg_s(p, 3e5, 0.0, kT_K, 1.0));
}

/// The equivalent C makes the ISO model's choked flow equal the thesis orifice's
/// A P_up C0 φ(b) — tested against the project's valve model, charging and venting.
TEST(Iso6358Test, EquivalentConductanceGivesTheOrificesChokedFlow) {
  const GasParams gas;  // Table A.1: k 1.4, R 287, T 290 K
  const ValveParams valve;
  const Iso6358Params iso = iso6358_equivalent_to_orifice(valve.max_area_m2, gas);
  EXPECT_NEAR(iso.critical_ratio, 0.528282, 1e-6);
  EXPECT_NEAR(iso.sonic_conductance_m3_sPa / kCubicDecimetrePerSecondBar_m3_sPa, 5.98, 0.01);
  // Venting from P to Patm, choked while Patm / P ≤ b.
  for (double spring_Pa : {2e5, 3e5, 4.79e5, 8e5}) {
    const double orifice = -valve_mass_flow_kg_s(valve, gas, -valve.max_command_V, spring_Pa);
    const double model =
        iso6358_mass_flow_kg_s(iso, spring_Pa, gas.atmospheric_pressure_Pa, gas.temperature_K, 1.0);
    EXPECT_NEAR(model, orifice, 1e-12 * orifice) << "P = " << spring_Pa;
  }
  // Charging from Ps = 10 bar into P ≤ b Ps, at half opening.
  for (double spring_Pa : {1e5, 3e5, 5.2e5}) {
    const double orifice = valve_mass_flow_kg_s(valve, gas, 0.5 * valve.max_command_V, spring_Pa);
    const double model =
        iso6358_mass_flow_kg_s(iso, valve.supply_pressure_Pa, spring_Pa, gas.temperature_K, 0.5);
    EXPECT_NEAR(model, orifice, 1e-12 * orifice) << "P = " << spring_Pa;
  }
  // Another temperature and exponent: the identity holds by construction.
  GasParams hot;
  hot.temperature_K = 330.0;
  hot.polytropic_exponent = 1.3;
  const Iso6358Params iso_hot = iso6358_equivalent_to_orifice(2e-5, hot);
  const double choked = 2e-5 * 7e5 * orifice_constant(hot) * choked_flow_function(1.3);
  EXPECT_NEAR(iso6358_mass_flow_kg_s(iso_hot, 7e5, 1e5, hot.temperature_K, 1.0), choked,
              1e-12 * choked);
}

/// Above b the ISO ellipse and the isentropic curve are two shapes of the same size: up to
/// σ_lam they differ by less than 0.5 % of the choked flow (the ellipse is a classic fit of
/// the nozzle); in the laminar region, where the line replaces the square-root approach to
/// zero, by at most ψ(σ_lam)/4 ≈ 1.6 % (the largest gap between √t and t on [0, 1] is ¼).
TEST(Iso6358Test, EquivalentConductanceTracksTheOrificeInSubsonicFlow) {
  const GasParams gas;
  const ValveParams valve;
  const Iso6358Params iso = iso6358_equivalent_to_orifice(valve.max_area_m2, gas);
  const double up_Pa = 10e5;
  const double choked = valve.max_area_m2 * up_Pa * orifice_constant(gas) *
                        choked_flow_function(gas.polytropic_exponent);
  double worst_subsonic = 0.0;
  double worst_laminar = 0.0;
  for (double sigma = 0.5; sigma <= 1.0; sigma += 1e-5) {
    const double orifice = valve.max_area_m2 * up_Pa * orifice_constant(gas) *
                           flow_function(sigma, gas.polytropic_exponent);
    const double model = iso6358_mass_flow_kg_s(iso, up_Pa, sigma * up_Pa, gas.temperature_K, 1.0);
    double& worst = sigma <= iso.laminar_ratio ? worst_subsonic : worst_laminar;
    worst = std::max(worst, std::fabs(model - orifice) / choked);
  }
  EXPECT_LT(worst_subsonic, 0.005);
  const double psi_lam =
      iso6358_flow_function(iso.laminar_ratio, iso.critical_ratio, iso.laminar_ratio);
  EXPECT_LT(worst_laminar, psi_lam / 4.0 + 0.002);
  EXPECT_LT(worst_laminar, 0.017);
}

TEST(Iso6358Test, ValidationNamesTheFieldAndTheRange) {
  EXPECT_NO_THROW(validate_iso6358_params(datasheet_valve()));
  const auto message = [](Iso6358Params p) {
    try {
      validate_iso6358_params(p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  Iso6358Params p = datasheet_valve();
  p.sonic_conductance_m3_sPa = -1e-8;
  EXPECT_TRUE(contains(message(p), "sonic_conductance_m3_sPa = -1e-08")) << message(p);
  p = datasheet_valve();
  p.critical_ratio = 1.0;
  EXPECT_TRUE(contains(message(p), "critical_ratio = 1")) << message(p);
  p = datasheet_valve();
  p.laminar_ratio = 0.2;
  EXPECT_TRUE(contains(message(p), "laminar_ratio = 0.2")) << message(p);
  EXPECT_TRUE(contains(message(p), "critical_ratio = 0.3 < laminar_ratio <= 1")) << message(p);
  p = datasheet_valve();
  p.reference_temperature_K = 0.0;
  EXPECT_TRUE(contains(message(p), "reference_temperature_K = 0")) << message(p);
  p = datasheet_valve();
  p.reference_density_kg_m3 = std::nan("");
  EXPECT_TRUE(contains(message(p), "reference_density_kg_m3 = nan")) << message(p);
  EXPECT_THROW(iso6358_equivalent_to_orifice(-1e-5, GasParams{}), std::invalid_argument);
}

}  // namespace
}  // namespace airsusp::physics
