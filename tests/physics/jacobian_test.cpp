// The hand-derived derivatives of the plant (valve flow, flow functions, bump stops, the
// tabulated spring, the spool and the reservoir, and the whole ActivePlant / PassivePlant
// Jacobians) against central differences of the functions they differentiate, at many
// random points of every branch: both flow directions, choked and subsonic, the ISO 6358
// laminar region, the bump stops' engagement and full contact.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>

#include "airsusp/physics/air_spring_table.hpp"
#include "airsusp/physics/bump_stop.hpp"
#include "airsusp/physics/gas.hpp"
#include "airsusp/physics/iso6358.hpp"
#include "airsusp/physics/quarter_car.hpp"
#include "airsusp/physics/reservoir.hpp"
#include "airsusp/physics/spool.hpp"
#include "airsusp/physics/valve.hpp"

namespace airsusp::physics {
namespace {

constexpr double kTolerance = 1e-6;  // relative, where the function is smooth

/// df/dx at x by central differences with one Richardson step: (4 D(h/2) − D(h)) / 3, whose
/// error is O(h⁴) for a smooth f.
double central_difference(const std::function<double(double)>& f, double x, double h) {
  const auto d = [&](double step) { return (f(x + step) - f(x - step)) / (2.0 * step); };
  return (4.0 * d(0.5 * h) - d(h)) / 3.0;
}

/// |analytic − numeric| relative to the larger of the two and a scale the derivative is
/// naturally measured against (so that an exact 0 is compared with that scale).
double relative_error(double analytic, double numeric, double scale) {
  const double reference = std::max({std::fabs(analytic), std::fabs(numeric), scale});
  return std::fabs(analytic - numeric) / reference;
}

std::mt19937_64& generator() {
  static std::mt19937_64 g(20240611);
  return g;
}

double uniform(double low, double high) {
  return std::uniform_real_distribution<double>(low, high)(generator());
}

const GasParams kGas{};

// ---- Flow functions --------------------------------------------------------------------

TEST(FlowFunctionDerivative, MatchesCentralDifferencesOnTheSubsonicBranch) {
  for (double k : {1.2, 1.4, 1.67}) {
    const double b = critical_pressure_ratio(k);
    for (int i = 0; i < 200; ++i) {
      const double sigma = uniform(b + 1e-3, 0.995);
      const double numeric =
          central_difference([k](double s) { return flow_function(s, k); }, sigma, 1e-5);
      EXPECT_LT(relative_error(flow_function_derivative(sigma, k), numeric, 1e-3), kTolerance)
          << "k = " << k << ", sigma = " << sigma;
    }
  }
}

TEST(FlowFunctionDerivative, ZeroWhenChokedAndContinuousAtTheCriticalRatio) {
  for (double k : {1.2, 1.4, 1.67}) {
    const double b = critical_pressure_ratio(k);
    for (double sigma : {0.0, 0.2, 0.5 * b, b}) EXPECT_EQ(flow_function_derivative(sigma, k), 0.0);
    // b maximises the isentropic flow: the subsonic slope starts from 0 (φ is C¹ at b).
    EXPECT_LT(std::fabs(flow_function_derivative(b * (1.0 + 1e-9), k)), 1e-4);
    EXPECT_EQ(flow_function_derivative(1.0, k), -std::numeric_limits<double>::infinity());
    EXPECT_EQ(flow_function_derivative(1.5, k), 0.0);
  }
}

// ---- Valve flow ------------------------------------------------------------------------

/// A regime of the valve: command sign and the spring's pressure relative to the ports.
struct FlowCase {
  std::string name;
  double command_low_V, command_high_V;
  double pressure_low_Pa, pressure_high_Pa;
};

/// With Ps = 10 bar, Patm = 1 bar: b = 0.528 (orifice) and 0.3 (ISO 6358 defaults).
std::vector<FlowCase> orifice_cases() {
  return {
      {"charging, choked", 0.1, 4.9, 1.5e5, 5.2e5},
      {"charging, subsonic", 0.1, 4.9, 5.4e5, 9.8e5},
      {"reversed into the supply, subsonic", 0.1, 4.9, 10.2e5, 18.0e5},
      {"reversed into the supply, choked", 0.1, 4.9, 19.5e5, 30.0e5},
      {"venting, choked", -4.9, -0.1, 1.95e5, 9.0e5},
      {"venting, subsonic", -4.9, -0.1, 1.02e5, 1.85e5},
      {"reversed from the atmosphere, subsonic", -4.9, -0.1, 0.6e5, 0.98e5},
      {"reversed from the atmosphere, choked", -4.9, -0.1, 0.2e5, 0.5e5},
  };
}

/// The three partial derivatives of valve_mass_flow_kg_s against central differences.
void expect_flow_derivatives(const ValveParams& valve, double u, double p,
                             const std::string& what) {
  const ValveFlowDerivatives d = valve_mass_flow_derivatives(valve, kGas, u, p);
  const double flow = valve_mass_flow_kg_s(valve, kGas, u, p);
  ASSERT_NE(flow, 0.0) << what;
  // Steps well inside the branch: 1e-6 of the distance to the nearest pressure kink at most.
  const double other = u >= 0.0 ? valve.supply_pressure_Pa : kGas.atmospheric_pressure_Pa;
  const double h_p = std::min(1e-5 * p, 1e-2 * std::fabs(other - p));
  const double du = central_difference(
      [&](double v) { return valve_mass_flow_kg_s(valve, kGas, v, p); }, u, 1e-6);
  const double dp =
      central_difference([&](double q) { return valve_mass_flow_kg_s(valve, kGas, u, q); }, p, h_p);
  const double ds = central_difference(
      [&](double q) {
        ValveParams v = valve;
        v.supply_pressure_Pa = q;
        return valve_mass_flow_kg_s(v, kGas, u, p);
      },
      valve.supply_pressure_Pa, h_p);
  const double pressure_scale = std::fabs(flow) / p;
  EXPECT_LT(relative_error(d.d_command_kg_sV, du, std::fabs(flow / u)), kTolerance) << what;
  EXPECT_LT(relative_error(d.d_spring_pressure_kg_sPa, dp, pressure_scale), kTolerance) << what;
  EXPECT_LT(relative_error(d.d_supply_pressure_kg_sPa, ds, pressure_scale), kTolerance) << what;
  if (u < 0.0) {
    EXPECT_EQ(d.d_supply_pressure_kg_sPa, 0.0) << what;
  }
}

TEST(ValveFlowDerivatives, OrificeMatchesCentralDifferencesInEveryRegime) {
  const ValveParams valve;  // thesis orifice, Ps = 10 bar
  for (const FlowCase& c : orifice_cases()) {
    for (int i = 0; i < 50; ++i) {
      const double u = uniform(c.command_low_V, c.command_high_V);
      const double p = uniform(c.pressure_low_Pa, c.pressure_high_Pa);
      expect_flow_derivatives(valve, u, p,
                              c.name + ", u = " + std::to_string(u) + ", P = " + std::to_string(p));
    }
  }
}

TEST(ValveFlowDerivatives, ChokedFlowDoesNotDependOnTheDownstreamPressure) {
  const ValveParams valve;
  // Charging, choked: the spring is downstream. Venting, choked: the atmosphere is.
  EXPECT_EQ(valve_mass_flow_derivatives(valve, kGas, 2.0, 3e5).d_spring_pressure_kg_sPa, 0.0);
  const ValveFlowDerivatives vent = valve_mass_flow_derivatives(valve, kGas, -2.0, 5e5);
  EXPECT_LT(vent.d_spring_pressure_kg_sPa, 0.0);  // more pressure, more flow out
  EXPECT_EQ(valve_mass_flow_derivatives(valve, kGas, 2.0, 10e5).d_command_kg_sV, 0.0);  // ΔP = 0
}

std::vector<FlowCase> iso_cases(const ValveParams& valve) {
  const double b = valve.iso.critical_ratio;
  const double lam = valve.iso.laminar_ratio;
  const double ps = valve.supply_pressure_Pa;
  const double patm = kGas.atmospheric_pressure_Pa;
  return {
      {"charging, choked", 0.1, 4.9, 0.5e5, 0.99 * b * ps},
      {"charging, subsonic", 0.1, 4.9, 1.01 * b * ps, 0.99 * lam * ps},
      {"charging, laminar", 0.1, 4.9, ps * (1.0 - 0.8 * (1.0 - lam)),
       ps * (1.0 - 0.2 * (1.0 - lam))},
      {"charging beyond full opening", 5.5, 9.0, 2e5, 0.99 * b * ps},
      {"reversed into the supply, subsonic", 0.1, 4.9, 1.01 * ps / lam, 0.99 * ps / b},
      {"reversed into the supply, laminar", 0.1, 4.9, ps / (1.0 - 0.2 * (1.0 - lam)),
       ps / (1.0 - 0.8 * (1.0 - lam))},
      {"venting, choked", -4.9, -0.1, 1.01 * patm / b, 9e5},
      {"venting, subsonic", -4.9, -0.1, 1.01 * patm / lam, 0.99 * patm / b},
      {"reversed from the atmosphere, subsonic", -4.9, -0.1, 1.01 * b * patm, 0.99 * lam * patm},
  };
}

TEST(ValveFlowDerivatives, Iso6358MatchesCentralDifferencesInEveryRegimeWithTheLaminarRegion) {
  ValveParams valve;
  valve.iso6358 = true;
  valve.iso = iso6358_equivalent_to_orifice(valve.max_area_m2, kGas);
  valve.iso.critical_ratio = 0.3;  // a datasheet-like b, below the orifice's 0.528
  for (const FlowCase& c : iso_cases(valve)) {
    for (int i = 0; i < 50; ++i) {
      const double u = uniform(c.command_low_V, c.command_high_V);
      const double p = uniform(c.pressure_low_Pa, c.pressure_high_Pa);
      expect_flow_derivatives(valve, u, p,
                              c.name + ", u = " + std::to_string(u) + ", P = " + std::to_string(p));
    }
  }
  // Beyond full opening the flow no longer grows with the command.
  EXPECT_EQ(valve_mass_flow_derivatives(valve, kGas, 6.0, 3e5).d_command_kg_sV, 0.0);
  EXPECT_EQ(valve_mass_flow_derivatives(valve, kGas, -6.0, 3e5).d_command_kg_sV, 0.0);
}

TEST(Iso6358FlowDerivatives, AreTheDerivativesOfTheSignedFlowInBothDirections) {
  const Iso6358Params p = iso6358_equivalent_to_orifice(3e-5, kGas);
  for (int i = 0; i < 200; ++i) {
    const double up = uniform(1e5, 10e5);
    const double down = up * uniform(0.05, 1.9);
    if (std::fabs(down / up - 1.0) < 1e-2) continue;
    const double f = uniform(0.05, 0.95);
    const Iso6358FlowDerivatives d = iso6358_mass_flow_derivatives(p, up, down, 290.0, f);
    const double flow = iso6358_mass_flow_kg_s(p, up, down, 290.0, f);
    const double h = 1e-6 * std::fabs(up - down);
    const double n_up = central_difference(
        [&](double q) { return iso6358_mass_flow_kg_s(p, q, down, 290.0, f); }, up, h);
    const double n_down = central_difference(
        [&](double q) { return iso6358_mass_flow_kg_s(p, up, q, 290.0, f); }, down, h);
    const double n_f = central_difference(
        [&](double g) { return iso6358_mass_flow_kg_s(p, up, down, 290.0, g); }, f, 1e-4);
    const double scale = std::fabs(flow) / std::max(up, down);
    EXPECT_LT(relative_error(d.d_upstream_kg_sPa, n_up, scale), kTolerance);
    EXPECT_LT(relative_error(d.d_downstream_kg_sPa, n_down, scale), kTolerance);
    EXPECT_LT(relative_error(d.d_opening_kg_s, n_f, std::fabs(flow)), kTolerance);
  }
}

// ---- Bump stops ------------------------------------------------------------------------

TEST(BumpStopDerivatives, MatchCentralDifferencesInEngagementAndFullContact) {
  const BumpStopParams p;  // c_e = c_c = 0.1 m, w = 2 mm
  const double w = p.engagement_m;
  struct Range {
    const char* name;
    double low_m, high_m;
  };
  for (const Range& r : {Range{"extension, engaging", 0.1 + 0.01 * w, 0.1 + 0.99 * w},
                         Range{"extension, full contact", 0.1 + 1.01 * w, 0.13},
                         Range{"compression, engaging", -0.1 - 0.99 * w, -0.1 - 0.01 * w},
                         Range{"compression, full contact", -0.13, -0.1 - 1.01 * w}}) {
    for (int i = 0; i < 100; ++i) {
      const double zeta = uniform(r.low_m, r.high_m);
      const double rate = uniform(-2.0, 2.0);
      const BumpStopForceDerivatives d = bump_stop_force_derivatives(p, zeta, rate);
      const double h = 1e-3 * w;
      const double n_zeta =
          central_difference([&](double z) { return bump_stop_force_N(p, z, rate); }, zeta, h);
      const double n_rate =
          central_difference([&](double v) { return bump_stop_force_N(p, zeta, v); }, rate, 1e-4);
      // Scales: the stop's stiffness and its damping.
      EXPECT_LT(relative_error(d.d_travel_N_m, n_zeta, p.stiffness_N_m), kTolerance)
          << r.name << ", zeta = " << zeta;
      EXPECT_LT(relative_error(d.d_travel_rate_N_s_m, n_rate, p.damping_N_s_m), kTolerance)
          << r.name << ", zeta = " << zeta;
    }
  }
  const BumpStopForceDerivatives free = bump_stop_force_derivatives(p, 0.05, 1.0);
  EXPECT_EQ(free.d_travel_N_m, 0.0);
  EXPECT_EQ(free.d_travel_rate_N_s_m, 0.0);
}

TEST(BumpStopDerivatives, ContinuousAtContactAndAtTheEndOfTheEngagement) {
  const BumpStopParams p;
  const double w = p.engagement_m;
  for (double rate : {-1.0, 0.0, 1.5}) {
    // At contact the force is C¹: its slope starts from zero.
    EXPECT_NEAR(bump_stop_force_derivatives(p, 0.1 + 1e-13, rate).d_travel_N_m, 0.0, 1e-3);
    EXPECT_NEAR(bump_stop_force_derivatives(p, -0.1 - 1e-13, rate).d_travel_N_m, 0.0, 1e-3);
    // The cubic meets k δ + k3 δ³ with equal slope at δ = w.
    const double inside =
        bump_stop_force_derivatives(p, 0.1 + w * (1.0 - 1e-12), rate).d_travel_N_m;
    const double beyond =
        bump_stop_force_derivatives(p, 0.1 + w * (1.0 + 1e-12), rate).d_travel_N_m;
    EXPECT_NEAR(inside, beyond, 1e-6 * std::fabs(beyond));
  }
}

// ---- Tabulated air spring --------------------------------------------------------------

TEST(AirSpringGeometry, TheTableGivesItsOwnValuesAndTheCurvatureOfItsVolume) {
  const TabulatedAirSpring spring(default_double_convoluted_table(0.0075, 0.0011, 0.1));
  for (int i = 0; i < 300; ++i) {
    // Inside the table (knots every 0.02 m), and beyond both ends (linear extrapolation).
    const double zeta = uniform(-0.13, 0.13);
    const AirSpringGeometry g = spring.geometry(zeta);
    EXPECT_EQ(g.area_m2, spring.effective_area_m2(zeta));
    EXPECT_EQ(g.area_slope_m2_m, spring.effective_area_slope_m2_m(zeta));
    EXPECT_EQ(g.volume_m3, spring.volume_m3(zeta));
    EXPECT_EQ(g.volume_slope_m3_m, spring.volume_slope_m3_m(zeta));
    EXPECT_EQ(g.volume_curvature_m3_m2, spring.volume_curvature_m3_m2(zeta));
    const double to_knot = std::fabs(std::remainder(zeta, 0.02));
    if (to_knot < 1e-4) continue;  // the curvature jumps at the knots
    const double numeric =
        central_difference([&](double z) { return spring.volume_slope_m3_m(z); }, zeta, 1e-6);
    EXPECT_LT(relative_error(g.volume_curvature_m3_m2, numeric, 1e-4), kTolerance)
        << "zeta = " << zeta;
  }
  EXPECT_EQ(spring.geometry(0.2).volume_curvature_m3_m2, 0.0);
}

TEST(AirSpringGeometry, TheConstantSpringIsTheThesisOne) {
  const AirSpringParams spring;
  const AirSpringGeometry g = air_spring_geometry(spring, 0.03);
  EXPECT_EQ(g.volume_m3, air_spring_volume_m3(spring, 0.03));
  EXPECT_EQ(g.area_m2, spring.effective_area_m2);
  EXPECT_EQ(g.volume_slope_m3_m, spring.effective_area_m2);
  EXPECT_EQ(g.area_slope_m2_m, 0.0);
  EXPECT_EQ(g.volume_curvature_m3_m2, 0.0);
}

// ---- Spool and reservoir ---------------------------------------------------------------

TEST(SpoolJacobian, IsTheLinearLagAndTheClipPassesTheOpeningOnlyInside) {
  SpoolParams p;
  p.dead_band_V = 0.3;
  const auto j = spool_jacobian(p);
  for (int i = 0; i < 50; ++i) {
    const double s = uniform(-6.0, 6.0);
    const double v = uniform(-300.0, 300.0);
    const double u = uniform(-8.0, 8.0);  // held: saturation and dead band add nothing
    const double ds =
        central_difference([&](double q) { return spool_derivatives(p, q, v, u)[1]; }, s, 1e-4);
    const double dv =
        central_difference([&](double q) { return spool_derivatives(p, s, q, u)[1]; }, v, 1e-2);
    EXPECT_LT(relative_error(j[1][0], ds, 1.0), kTolerance);
    EXPECT_LT(relative_error(j[1][1], dv, 1.0), kTolerance);
    EXPECT_EQ(j[0][0], 0.0);
    EXPECT_EQ(j[0][1], 1.0);
    if (std::fabs(std::fabs(s) - p.max_command_V) < 1e-3) continue;
    const double clip = central_difference([&](double q) { return clip_opening_V(p, q); }, s, 1e-5);
    EXPECT_NEAR(clip_opening_slope(p, s), clip, 1e-9) << "s = " << s;
  }
  EXPECT_EQ(clip_opening_slope(p, 5.0), 1.0);  // the clamp's own branch at the limit
  EXPECT_EQ(clip_opening_slope(p, 5.2), 0.0);
  EXPECT_EQ(clip_opening_slope(p, -5.2), 0.0);
}

TEST(ReservoirRate, IsLinearInTheFlowDrawn) {
  const ReservoirParams r;
  const double slope = reservoir_rate_per_flow_Pa_kg(r, kGas);
  for (bool on : {false, true}) {
    const double numeric = central_difference(
        [&](double m) { return reservoir_pressure_rate_Pa_s(r, kGas, 9e5, m, on); }, 0.01, 1e-5);
    EXPECT_LT(relative_error(slope, numeric, 1.0), kTolerance);
  }
}

// ---- The plants ------------------------------------------------------------------------

/// Scales of the five states, to measure a row's error against the row's own size.
constexpr std::array<double, 5> kStateScale{0.01, 0.1, 0.01, 0.1, 1e5};

/// Checks ActivePlant::jacobian against central differences of ActivePlant::derivatives:
/// every row in the scaled max norm, max_j |ΔJ_ij| s_j ≤ tol · max_j |J_ij| s_j, with s_j the
/// state's scale (the command's is 1 V, the supply pressure's 1 bar).
void expect_plant_jacobian(const ActivePlant& plant, const ActiveState& x, double u,
                           const PlantInputs& in, const std::string& what) {
  const ActivePlantJacobian j = plant.jacobian(x, u, in);
  std::array<std::array<double, 7>, 5> numeric{};
  std::array<std::array<double, 7>, 5> analytic{};
  std::array<double, 7> scale{};
  // The supply pressure's column only where the inputs give one (a reservoir's).
  const std::size_t columns = std::isnan(in.supply_pressure_Pa) ? 6 : 7;
  for (std::size_t c = 0; c < columns; ++c) {
    scale[c] = c < 5 ? kStateScale[c] : (c == 5 ? 1.0 : 1e5);
    for (std::size_t r = 0; r < 5; ++r) {
      analytic[r][c] = c < 5 ? j.d_state[r][c] : (c == 5 ? j.d_command[r] : j.d_supply_pressure[r]);
      const auto f = [&](double value) {
        ActiveState y = x;
        double v = u;
        PlantInputs i = in;
        if (c < 5) y[c] = value;
        if (c == 5) v = value;
        if (c == 6) i.supply_pressure_Pa = value;
        return plant.derivatives(y, v, i)[r];
      };
      const double at = c < 5 ? x[c] : (c == 5 ? u : in.supply_pressure_Pa);
      numeric[r][c] = central_difference(f, at, 1e-5 * scale[c]);
    }
  }
  for (std::size_t r = 0; r < 5; ++r) {
    double size = 0.0;
    double error = 0.0;
    for (std::size_t c = 0; c < columns; ++c) {
      size = std::max(size, std::fabs(analytic[r][c]) * scale[c]);
      error = std::max(error, std::fabs(analytic[r][c] - numeric[r][c]) * scale[c]);
    }
    EXPECT_LE(error, kTolerance * size) << what << ": row " << r;
  }
}

/// A random state with the travel and the pressure in the given ranges.
ActiveState random_state(double travel_low, double travel_high, double p_low, double p_high) {
  const double x3 = uniform(-0.03, 0.03);
  return {x3 + uniform(travel_low, travel_high), uniform(-1.0, 1.0), x3, uniform(-2.0, 2.0),
          uniform(p_low, p_high)};
}

TEST(ActivePlantJacobian, ThesisPlantMatchesCentralDifferencesBothWaysChokedAndSubsonic) {
  const ActivePlant plant{ActivePlantParams{}};
  for (const FlowCase& c : orifice_cases()) {
    for (int i = 0; i < 30; ++i) {
      const ActiveState x = random_state(-0.05, 0.05, c.pressure_low_Pa, c.pressure_high_Pa);
      const double u = uniform(c.command_low_V, c.command_high_V);
      expect_plant_jacobian(plant, x, u, {uniform(-0.02, 0.05), uniform(-500.0, 500.0)}, c.name);
    }
  }
}

TEST(ActivePlantJacobian, RealisticPlantWithTableStopsAndASupplyPressure) {
  for (bool iso : {false, true}) {
    ActivePlantParams params;
    params.spring_table = std::make_shared<const TabulatedAirSpring>(
        default_double_convoluted_table(0.0075, 0.0011, 0.1));
    params.bump_stops = BumpStopParams{};
    params.valve.iso6358 = iso;
    params.valve.iso = iso6358_equivalent_to_orifice(params.valve.max_area_m2, params.gas);
    const ActivePlant plant(params);
    const std::vector<FlowCase> cases = iso ? iso_cases(params.valve) : orifice_cases();
    for (const FlowCase& c : cases) {
      if (c.pressure_high_Pa > 12e5 || c.pressure_low_Pa < 0.5e5) continue;  // table's range
      for (int i = 0; i < 30; ++i) {
        // Travel free, in the extension stop, or in the compression stop (past engagement
        // or within it), away from the table's knots.
        const int where = i % 4;
        double low = -0.09, high = 0.09;
        if (where == 1) low = 0.1025, high = 0.118;
        if (where == 2) low = -0.118, high = -0.1025;
        if (where == 3) low = 0.1002, high = 0.1018;
        ActiveState x = random_state(low, high, c.pressure_low_Pa, c.pressure_high_Pa);
        const double zeta = x[kBodyPosition] - x[kWheelPosition];
        if (std::fabs(std::remainder(zeta, 0.02)) < 1e-4) continue;
        const double u = uniform(c.command_low_V, c.command_high_V);
        PlantInputs in{0.01, 0.0, params.valve.supply_pressure_Pa};  // a reservoir's pressure
        expect_plant_jacobian(plant, x, u, in,
                              std::string(iso ? "ISO 6358, " : "orifice, ") + c.name + ", travel " +
                                  std::to_string(zeta));
      }
    }
  }
}

TEST(PassivePlantJacobian, IsTheLinearModelAndAddsTheStopsInContact) {
  PassivePlantParams params;
  params.bump_stops = BumpStopParams{};
  const PassivePlant plant(params);
  for (int i = 0; i < 200; ++i) {
    const double x3 = uniform(-0.03, 0.03);
    const double travel = i % 2 == 0 ? uniform(-0.09, 0.09) : uniform(0.1025, 0.12);
    const PassiveState x{x3 + travel, uniform(-1.0, 1.0), x3, uniform(-2.0, 2.0)};
    const PassivePlantJacobian j = plant.jacobian(x, {0.01, 100.0});
    for (std::size_t r = 0; r < 4; ++r) {
      double size = 0.0;
      double error = 0.0;
      for (std::size_t c = 0; c < 4; ++c) {
        const double numeric = central_difference(
            [&](double value) {
              PassiveState y = x;
              y[c] = value;
              return plant.derivatives(y, {0.01, 100.0})[r];
            },
            x[c], 1e-5 * kStateScale[c]);
        size = std::max(size, std::fabs(j[r][c]) * kStateScale[c]);
        error = std::max(error, std::fabs(j[r][c] - numeric) * kStateScale[c]);
      }
      EXPECT_LE(error, kTolerance * size) << "row " << r << ", travel " << travel;
    }
  }
  // Without contact it is the constant matrix of [2.1, 2.2].
  const PassivePlantJacobian free = PassivePlant(PassivePlantParams{}).jacobian({0, 0, 0, 0});
  const QuarterCarParams car;
  EXPECT_DOUBLE_EQ(free[1][0], -16812.0 / car.sprung_mass_kg);
  EXPECT_DOUBLE_EQ(free[3][2], (-16812.0 - car.tyre_stiffness_N_m) / car.unsprung_mass_kg);
  EXPECT_DOUBLE_EQ(free[3][1], car.damping_N_s_m / car.unsprung_mass_kg);
}

/// Off the road the tyre's force is the constant −F_static: the wheel row loses Kt, and
/// central differences (taken within the branch, away from the lift-off deflection
/// δ_s = F_static / Kt = 18.0 mm) agree, for both plants.
TEST(PlantJacobians, OffTheRoadTheTyreHasNoStiffness) {
  const QuarterCarParams car;
  const double lift_off = static_wheel_load_N(car) / car.tyre_stiffness_N_m;
  const PassivePlant passive{PassivePlantParams{}};
  const ActivePlant active{ActivePlantParams{}};
  for (int i = 0; i < 100; ++i) {
    const double road = uniform(-0.03, 0.03);
    const bool flying = i % 2 == 0;
    // The wheel 1 mm or more beyond the lift-off deflection, or as far within it.
    const double deflection =
        flying ? lift_off + uniform(0.001, 0.05) : uniform(-0.03, lift_off - 0.001);
    const double x3 = road + deflection;
    const PassiveState x{x3 + uniform(-0.05, 0.05), uniform(-1.0, 1.0), x3, uniform(-2.0, 2.0)};
    const PlantInputs in{road, uniform(-500.0, 500.0)};
    ASSERT_EQ(passive.tyre(x, road).in_contact, !flying);
    const PassivePlantJacobian j = passive.jacobian(x, in);
    const double expected_x3 =
        (-16812.0 - (flying ? 0.0 : car.tyre_stiffness_N_m)) / car.unsprung_mass_kg;
    EXPECT_DOUBLE_EQ(j[3][2], expected_x3);
    for (std::size_t r = 0; r < 4; ++r) {
      double size = 0.0;
      double error = 0.0;
      for (std::size_t c = 0; c < 4; ++c) {
        const double numeric = central_difference(
            [&](double value) {
              PassiveState y = x;
              y[c] = value;
              return passive.derivatives(y, in)[r];
            },
            x[c], 1e-5 * kStateScale[c]);
        size = std::max(size, std::fabs(j[r][c]) * kStateScale[c]);
        error = std::max(error, std::fabs(j[r][c] - numeric) * kStateScale[c]);
      }
      EXPECT_LE(error, kTolerance * size) << "passive row " << r << (flying ? ", flying" : "");
    }
    const ActiveState y{x[0], x[1], x[2], x[3], uniform(3e5, 7e5)};
    expect_plant_jacobian(active, y, uniform(-5.0, 5.0), in, flying ? "active, flying" : "active");
  }
}

}  // namespace
}  // namespace airsusp::physics
