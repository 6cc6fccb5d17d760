#include "airsusp/physics/air_spring_table.hpp"

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace airsusp::physics {
namespace {

using detail::format_number;

constexpr const char* kTableContext = "air spring table";

[[noreturn]] void reject_entry(const std::string& column, std::size_t index, double value,
                               const std::string& why) {
  throw std::invalid_argument(std::string(kTableContext) + ": " + column + "[" +
                              std::to_string(index) + "] = " + format_number(value) + " " + why);
}

const AirSpringTable& validated(const AirSpringTable& table) {
  validate_air_spring_table(table);
  return table;
}

/// p(x) of a PCHIP inside its samples, continued by the tangent line at the nearer end.
double extrapolated_value(const MonotoneCubic& curve, double x) {
  if (x < curve.x_front()) {
    return curve.y().front() + curve.slopes().front() * (x - curve.x_front());
  }
  if (x > curve.x_back()) {
    return curve.y().back() + curve.slopes().back() * (x - curve.x_back());
  }
  return curve.value(x);
}

/// dp/dx of extrapolated_value: the end slopes on and beyond the end samples.
double extrapolated_derivative(const MonotoneCubic& curve, double x) {
  if (x <= curve.x_front()) return curve.slopes().front();
  if (x >= curve.x_back()) return curve.slopes().back();
  return curve.derivative(x);
}

/// Value, slope and curvature of extrapolated_value outside (x_0, x_{n−1}).
MonotoneCubic::Point extrapolated_point(const MonotoneCubic& curve, double x) {
  if (x == curve.x_front()) return {curve.y().front(), curve.slopes().front(), 0.0};
  if (x == curve.x_back()) return {curve.y().back(), curve.slopes().back(), 0.0};
  return {extrapolated_value(curve, x), extrapolated_derivative(curve, x), 0.0};
}

void check_positive(const char* function, const char* name, double value, const char* unit) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw std::invalid_argument(std::string(function) + ": " + name + " = " + format_number(value) +
                                " is out of range; expected a finite " + "value > 0 " + unit);
  }
}

}  // namespace

void validate_air_spring_table(const AirSpringTable& t) {
  const std::size_t n = t.travel_m.size();
  const auto check_size = [&](const char* column, std::size_t size) {
    if (size != n) {
      throw std::invalid_argument(std::string(kTableContext) + ": travel_m has " +
                                  std::to_string(n) + " values but " + column + " has " +
                                  std::to_string(size) + "; the columns must have the same size");
    }
  };
  check_size("effective_area_m2", t.effective_area_m2.size());
  check_size("volume_m3", t.volume_m3.size());
  if (n < 2) {
    throw std::invalid_argument(std::string(kTableContext) + ": needs at least 2 points, got " +
                                std::to_string(n));
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (const auto& [column, values] :
         {std::pair{"travel_m", &t.travel_m}, std::pair{"effective_area_m2", &t.effective_area_m2},
          std::pair{"volume_m3", &t.volume_m3}}) {
      if (!std::isfinite((*values)[i])) reject_entry(column, i, (*values)[i], "is not finite");
    }
    if (i > 0 && !(t.travel_m[i] > t.travel_m[i - 1])) {
      reject_entry("travel_m", i, t.travel_m[i],
                   "is not after travel_m[" + std::to_string(i - 1) +
                       "] = " + format_number(t.travel_m[i - 1]) +
                       "; the travel must be strictly increasing [m]");
    }
    if (!(t.effective_area_m2[i] > 0.0)) {
      reject_entry("effective_area_m2", i, t.effective_area_m2[i],
                   "is not positive; expected an area > 0 m^2");
    }
    if (!(t.volume_m3[i] > 0.0)) {
      reject_entry("volume_m3", i, t.volume_m3[i], "is not positive; expected a volume > 0 m^3");
    }
  }
}

TabulatedAirSpring::TabulatedAirSpring(const AirSpringTable& table)
    : table_(validated(table)),
      area_(table_.travel_m, table_.effective_area_m2, kTableContext, "travel_m",
            "effective_area_m2"),
      volume_(table_.travel_m, table_.volume_m3, kTableContext, "travel_m", "volume_m3") {}

double TabulatedAirSpring::effective_area_m2(double travel_m) const {
  return extrapolated_value(area_, travel_m);
}

double TabulatedAirSpring::effective_area_slope_m2_m(double travel_m) const {
  return extrapolated_derivative(area_, travel_m);
}

double TabulatedAirSpring::volume_m3(double travel_m) const {
  return extrapolated_value(volume_, travel_m);
}

double TabulatedAirSpring::volume_slope_m3_m(double travel_m) const {
  return extrapolated_derivative(volume_, travel_m);
}

double TabulatedAirSpring::volume_curvature_m3_m2(double travel_m) const {
  return volume_.second_derivative(travel_m);
}

AirSpringGeometry TabulatedAirSpring::geometry(double travel_m) const {
  MonotoneCubic::Point area{};
  MonotoneCubic::Point volume{};
  if (travel_m > area_.x_front() && travel_m < area_.x_back()) {
    // Both curves are on the same travel samples: one interval search for the two.
    const std::size_t k = area_.interval_of(travel_m);
    area = area_.evaluate_in(k, travel_m);
    volume = volume_.evaluate_in(k, travel_m);
  } else {
    area = extrapolated_point(area_, travel_m);
    volume = extrapolated_point(volume_, travel_m);
  }
  return {area.value, area.first, volume.value, volume.first, volume.second};
}

double TabulatedAirSpring::force_N(const GasParams& gas, double pressure_Pa,
                                   double travel_m) const {
  return (pressure_Pa - gas.atmospheric_pressure_Pa) * effective_area_m2(travel_m);
}

double TabulatedAirSpring::thermodynamic_stiffness_N_m(const GasParams& gas, double pressure_Pa,
                                                       double travel_m) const {
  // Closed spring: P V^k = const ⇒ dP/dζ = −k P V'/V, and F = (P − Patm) A, so
  // −dF/dζ = k P A V'/V − (P − Patm) A'.
  const double k = gas.polytropic_exponent;
  return k * pressure_Pa * effective_area_m2(travel_m) * volume_slope_m3_m(travel_m) /
             volume_m3(travel_m) -
         (pressure_Pa - gas.atmospheric_pressure_Pa) * effective_area_slope_m2_m(travel_m);
}

double TabulatedAirSpring::pressure_rate_Pa_s(const GasParams& gas, double pressure_Pa,
                                              double travel_m, double travel_rate_m_s,
                                              double mass_flow_kg_s) const {
  const double k = gas.polytropic_exponent;
  return (k * gas.gas_constant_J_kgK * gas.temperature_K * mass_flow_kg_s -
          k * pressure_Pa * volume_slope_m3_m(travel_m) * travel_rate_m_s) /
         volume_m3(travel_m);
}

AirSpringTable constant_area_table(double area_m2, double static_volume_m3, double stroke_m) {
  constexpr const char* kFunction = "constant_area_table";
  check_positive(kFunction, "area_m2", area_m2, "m^2");
  check_positive(kFunction, "static_volume_m3", static_volume_m3, "m^3");
  check_positive(kFunction, "stroke_m", stroke_m, "m");
  const double lowest_m3 = static_volume_m3 - area_m2 * stroke_m;
  if (!(lowest_m3 > 0.0)) {
    throw std::invalid_argument(
        std::string(kFunction) + ": static_volume_m3 = " + format_number(static_volume_m3) +
        " m^3 is too small for area_m2 = " + format_number(area_m2) +
        " m^2 over stroke_m = " + format_number(stroke_m) + " m: the volume at travel -" +
        format_number(stroke_m) + " m would be " + format_number(lowest_m3) + " m^3; expected > 0");
  }
  return AirSpringTable{{-stroke_m, stroke_m},
                        {area_m2, area_m2},
                        {lowest_m3, static_volume_m3 + area_m2 * stroke_m}};
}

AirSpringTable default_double_convoluted_table(double area_m2, double static_volume_m3,
                                               double stroke_m) {
  constexpr const char* kFunction = "default_double_convoluted_table";
  check_positive(kFunction, "area_m2", area_m2, "m^2");
  check_positive(kFunction, "static_volume_m3", static_volume_m3, "m^3");
  check_positive(kFunction, "stroke_m", stroke_m, "m");
  // Area shape A(x) = A (1 − a1 x − a3 x³) and its integral, x = ζ / stroke.
  constexpr double kLinear = 0.03;
  constexpr double kCubic = 0.01;
  constexpr int kHalfPoints = 5;
  AirSpringTable table;
  for (int i = -kHalfPoints; i <= kHalfPoints; ++i) {
    const double x = static_cast<double>(i) / kHalfPoints;
    const double x2 = x * x;
    table.travel_m.push_back(stroke_m * x);
    table.effective_area_m2.push_back(area_m2 * (1.0 - kLinear * x - kCubic * x2 * x));
    table.volume_m3.push_back(
        static_volume_m3 + area_m2 * stroke_m * (x - 0.5 * kLinear * x2 - 0.25 * kCubic * x2 * x2));
  }
  if (!(table.volume_m3.front() > 0.0)) {
    throw std::invalid_argument(
        std::string(kFunction) + ": static_volume_m3 = " + format_number(static_volume_m3) +
        " m^3 is too small for area_m2 = " + format_number(area_m2) + " m^2 over stroke_m = " +
        format_number(stroke_m) + " m: the volume at travel -" + format_number(stroke_m) +
        " m would be " + format_number(table.volume_m3.front()) + " m^3; expected > 0");
  }
  return table;
}

}  // namespace airsusp::physics
