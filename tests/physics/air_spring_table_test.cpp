// Tests of the tabulated (height-dependent) air spring: the thermodynamic stiffness [3.9
// generalised] against the closed spring's force (P V^k constant) by finite differences,
// reduction to the thesis' constant-area spring, the default double-convoluted table's
// shape, and the validation of tables.

#include "airsusp/physics/air_spring_table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "airsusp/physics/air_spring.hpp"
#include "airsusp/physics/gas.hpp"

namespace airsusp::physics {
namespace {

constexpr double kArea_m2 = 0.0075;    // Table A.1
constexpr double kVolume_m3 = 0.0011;  // Table A.1
constexpr double kStroke_m = 0.1;
/// P0 = Patm + Mb g / A with Mb = 290 kg, g = 9.81 m/s² (4.7932 bar).
constexpr double kStaticPressure_Pa = 1.0e5 + 290.0 * 9.81 / kArea_m2;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::string validation_message(const AirSpringTable& table) {
  try {
    validate_air_spring_table(table);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return {};
}

/// Absolute pressure of a closed spring (ṁ = 0) at travel ζ, polytropic from (ζ_ref, P_ref):
/// P V^k = P_ref V(ζ_ref)^k.
double closed_pressure_Pa(const TabulatedAirSpring& spring, const GasParams& gas,
                          double reference_travel_m, double reference_pressure_Pa,
                          double travel_m) {
  return reference_pressure_Pa *
         std::pow(spring.volume_m3(reference_travel_m) / spring.volume_m3(travel_m),
                  gas.polytropic_exponent);
}

/// −dF/dζ of the closed spring by central differences, F = (P − Patm) A.
double closed_force_slope_N_m(const TabulatedAirSpring& spring, const GasParams& gas,
                              double reference_travel_m, double reference_pressure_Pa,
                              double travel_m, double h_m) {
  const auto force = [&](double z) {
    return spring.force_N(
        gas, closed_pressure_Pa(spring, gas, reference_travel_m, reference_pressure_Pa, z), z);
  };
  return -(force(travel_m + h_m) - force(travel_m - h_m)) / (2.0 * h_m);
}

TEST(AirSpringTableTest, ConstantAreaTableIsTheThesisSpring) {
  const GasParams gas;
  const AirSpringParams thesis;
  const TabulatedAirSpring spring(constant_area_table(kArea_m2, kVolume_m3, kStroke_m));
  for (double z : {-0.15, -0.1, -0.05, 0.0, 0.03, 0.1, 0.2}) {  // inside and beyond the table
    EXPECT_NEAR(spring.effective_area_m2(z), kArea_m2, 1e-18) << z;
    EXPECT_NEAR(spring.effective_area_slope_m2_m(z), 0.0, 1e-18) << z;
    EXPECT_NEAR(spring.volume_m3(z), air_spring_volume_m3(thesis, z), 1e-18) << z;
    EXPECT_NEAR(spring.volume_slope_m3_m(z), kArea_m2, 1e-17) << z;
    for (double p : {1.5e5, kStaticPressure_Pa, 8e5}) {
      EXPECT_NEAR(spring.force_N(gas, p, z), (p - gas.atmospheric_pressure_Pa) * kArea_m2, 1e-9);
      for (double rate : {-0.4, 0.0, 0.7}) {
        for (double flow : {-0.01, 0.0, 0.02}) {
          const double expected = air_spring_pressure_rate_Pa_s(thesis, gas, p, z, rate, flow);
          EXPECT_NEAR(spring.pressure_rate_Pa_s(gas, p, z, rate, flow), expected,
                      1e-12 * std::fabs(expected) + 1e-9);
        }
      }
    }
  }
}

/// With a constant area the generalised [3.9] is the closed spring's k P A² / V.
TEST(AirSpringTableTest, ConstantAreaStiffnessIsKPASquaredOverV) {
  const GasParams gas;
  const TabulatedAirSpring spring(constant_area_table(kArea_m2, kVolume_m3, kStroke_m));
  const double k = gas.polytropic_exponent;
  for (double z : {-0.08, -0.02, 0.0, 0.04, 0.09}) {
    for (double p : {2e5, kStaticPressure_Pa, 7e5}) {
      const double volume = kVolume_m3 + kArea_m2 * z;
      const double expected = k * p * kArea_m2 * kArea_m2 / volume;
      EXPECT_NEAR(spring.thermodynamic_stiffness_N_m(gas, p, z), expected, 1e-12 * expected)
          << "z = " << z << ", P = " << p;
    }
  }
  // At the thesis' static point: 1.4 · 4.7932 bar · 0.0075² / 0.0011 = 34.31 kN/m.
  EXPECT_NEAR(spring.thermodynamic_stiffness_N_m(gas, kStaticPressure_Pa, 0.0), 34314.6, 0.5);
}

/// K(ζ, P) is the slope of the force of a closed spring (P V^k constant) along the travel,
/// checked by central finite differences to 1e-6, for the constant and the tabulated shape.
TEST(AirSpringTableTest, StiffnessMatchesFiniteDifferenceOfClosedSpringForce) {
  const GasParams gas;
  for (const AirSpringTable& table :
       {constant_area_table(kArea_m2, kVolume_m3, kStroke_m),
        default_double_convoluted_table(kArea_m2, kVolume_m3, kStroke_m)}) {
    const TabulatedAirSpring spring(table);
    // Points away from the table's knots (every 0.02 m), where the PCHIP is smooth, and two
    // beyond the table, where it is extrapolated.
    for (double z : {-0.125, -0.085, -0.031, 0.013, 0.047, 0.091, 0.115}) {
      const double pressure = closed_pressure_Pa(spring, gas, 0.0, kStaticPressure_Pa, z);
      const double analytic = spring.thermodynamic_stiffness_N_m(gas, pressure, z);
      const double fd = closed_force_slope_N_m(spring, gas, 0.0, kStaticPressure_Pa, z, 1e-6);
      EXPECT_NEAR(analytic, fd, 1e-6 * std::fabs(analytic)) << "z = " << z;
    }
  }
}

/// The pressure rate of a closed spring is the pressure's slope along P V^k = const times ζ'.
TEST(AirSpringTableTest, ClosedSpringPressureRateFollowsPolytrope) {
  const GasParams gas;
  const TabulatedAirSpring spring(default_double_convoluted_table(kArea_m2, kVolume_m3, kStroke_m));
  constexpr double kH = 1e-6;
  for (double z : {-0.073, -0.011, 0.029, 0.067}) {
    const double p = closed_pressure_Pa(spring, gas, 0.0, kStaticPressure_Pa, z);
    const double slope = (closed_pressure_Pa(spring, gas, 0.0, kStaticPressure_Pa, z + kH) -
                          closed_pressure_Pa(spring, gas, 0.0, kStaticPressure_Pa, z - kH)) /
                         (2.0 * kH);
    const double rate_m_s = 0.37;
    EXPECT_NEAR(spring.pressure_rate_Pa_s(gas, p, z, rate_m_s, 0.0), slope * rate_m_s,
                1e-6 * std::fabs(slope * rate_m_s))
        << "z = " << z;
    // The mass-flow term: P' = k R T ṁ / V at rest.
    const double flow = 0.004;
    EXPECT_NEAR(spring.pressure_rate_Pa_s(gas, p, z, 0.0, flow),
                gas.polytropic_exponent * gas.gas_constant_J_kgK * gas.temperature_K * flow /
                    spring.volume_m3(z),
                1e-9);
  }
}

TEST(AirSpringTableTest, DefaultDoubleConvolutedTableHasThePlausibleShape) {
  const AirSpringTable table = default_double_convoluted_table(kArea_m2, kVolume_m3, kStroke_m);
  EXPECT_EQ(table.travel_m.size(), 11u);
  EXPECT_NO_THROW(validate_air_spring_table(table));
  const TabulatedAirSpring spring(table);
  EXPECT_DOUBLE_EQ(spring.effective_area_m2(0.0), kArea_m2);
  EXPECT_DOUBLE_EQ(spring.volume_m3(0.0), kVolume_m3);
  // The area falls a few % in extension and rises in compression.
  EXPECT_NEAR(spring.effective_area_m2(kStroke_m) / kArea_m2, 0.96, 1e-12);
  EXPECT_NEAR(spring.effective_area_m2(-kStroke_m) / kArea_m2, 1.04, 1e-12);
  double previous_area = spring.effective_area_m2(-kStroke_m);
  for (double z = -kStroke_m + 1e-4; z <= kStroke_m; z += 1e-4) {
    const double area = spring.effective_area_m2(z);
    EXPECT_LT(area, previous_area) << "z = " << z;
    previous_area = area;
    // Volume nearly linear with slope ≈ A: dV/dζ follows A(ζ), V within 2 % of A·stroke of
    // the straight line.
    EXPECT_NEAR(spring.volume_slope_m3_m(z) / area, 1.0, 0.01) << "z = " << z;
    EXPECT_NEAR(spring.volume_m3(z), kVolume_m3 + kArea_m2 * z, 0.02 * kArea_m2 * kStroke_m)
        << "z = " << z;
    EXPECT_GT(spring.volume_m3(z), 0.0);
  }
  // A falling area stiffens the spring: −(P − Patm) dA/dζ > 0 adds to k P A V'/V.
  const GasParams gas;
  const TabulatedAirSpring constant(constant_area_table(kArea_m2, kVolume_m3, kStroke_m));
  const double tabulated_K = spring.thermodynamic_stiffness_N_m(gas, kStaticPressure_Pa, 0.0);
  const double constant_K = constant.thermodynamic_stiffness_N_m(gas, kStaticPressure_Pa, 0.0);
  EXPECT_GT(tabulated_K, constant_K);
  EXPECT_LT(tabulated_K, 1.05 * constant_K);
}

TEST(AirSpringTableTest, InterpolationPassesThroughPointsAndIsC1AtTheTableEnds) {
  const AirSpringTable table = default_double_convoluted_table(kArea_m2, kVolume_m3, kStroke_m);
  const TabulatedAirSpring spring(table);
  for (std::size_t i = 0; i < table.travel_m.size(); ++i) {
    EXPECT_NEAR(spring.effective_area_m2(table.travel_m[i]), table.effective_area_m2[i], 1e-18);
    EXPECT_NEAR(spring.volume_m3(table.travel_m[i]), table.volume_m3[i], 1e-18);
  }
  constexpr double kEps = 1e-9;
  for (double end : {spring.min_travel_m(), spring.max_travel_m()}) {
    // Values 2ε apart differ by about 2ε times the slope (≤ 0.01 m² here).
    EXPECT_NEAR(spring.volume_m3(end - kEps), spring.volume_m3(end + kEps), 2.0e-11);
    EXPECT_NEAR(spring.effective_area_m2(end - kEps), spring.effective_area_m2(end + kEps),
                2.0e-11);
    EXPECT_NEAR(spring.volume_slope_m3_m(end - kEps), spring.volume_slope_m3_m(end + kEps), 1e-9);
    EXPECT_NEAR(spring.effective_area_slope_m2_m(end - kEps),
                spring.effective_area_slope_m2_m(end + kEps), 1e-9);
  }
  EXPECT_DOUBLE_EQ(spring.min_travel_m(), -kStroke_m);
  EXPECT_DOUBLE_EQ(spring.max_travel_m(), kStroke_m);
}

TEST(AirSpringTableTest, ValidationNamesIndexAndValue) {
  const AirSpringTable good{{-0.1, 0.0, 0.1}, {0.0076, 0.0075, 0.0074}, {0.0004, 0.0011, 0.0018}};
  EXPECT_TRUE(validation_message(good).empty());

  AirSpringTable t = good;
  t.volume_m3.pop_back();
  EXPECT_TRUE(contains(validation_message(t), "travel_m has 3 values but volume_m3 has 2"))
      << validation_message(t);
  t = AirSpringTable{{0.0}, {0.0075}, {0.0011}};
  EXPECT_TRUE(contains(validation_message(t), "needs at least 2 points, got 1"))
      << validation_message(t);
  t = good;
  t.travel_m[2] = 0.0;
  EXPECT_TRUE(contains(validation_message(t), "travel_m[2] = 0 is not after travel_m[1] = 0"))
      << validation_message(t);
  t = good;
  t.effective_area_m2[1] = -0.0075;
  EXPECT_TRUE(contains(validation_message(t), "effective_area_m2[1] = -0.0075 is not positive"))
      << validation_message(t);
  t = good;
  t.volume_m3[0] = 0.0;
  EXPECT_TRUE(contains(validation_message(t), "volume_m3[0] = 0 is not positive"))
      << validation_message(t);
  t = good;
  t.travel_m[1] = std::nan("");
  EXPECT_TRUE(contains(validation_message(t), "travel_m[1] = nan is not finite"))
      << validation_message(t);
  t = good;
  t.effective_area_m2[0] = 0.0;
  EXPECT_THROW(TabulatedAirSpring{t}, std::invalid_argument);
}

/// Erratum 4 of SPEC §1: A = 0.021 m² with V0 = 0.0011 m³ has no volume left at −5.2 cm.
TEST(AirSpringTableTest, BuildersRejectAVolumeThatVanishesInsideTheStroke) {
  try {
    constant_area_table(0.021, 0.0011, 0.1);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(contains(e.what(), "static_volume_m3 = 0.0011")) << e.what();
    EXPECT_TRUE(contains(e.what(), "m^3 is too small")) << e.what();
  }
  EXPECT_THROW(default_double_convoluted_table(0.021, 0.0011, 0.1), std::invalid_argument);
  EXPECT_NO_THROW(default_double_convoluted_table(0.021, 0.0011 * 0.021 / 0.0075, 0.1));
  EXPECT_THROW(default_double_convoluted_table(kArea_m2, kVolume_m3, 0.0), std::invalid_argument);
  EXPECT_THROW(constant_area_table(-kArea_m2, kVolume_m3, kStroke_m), std::invalid_argument);
}

}  // namespace
}  // namespace airsusp::physics
