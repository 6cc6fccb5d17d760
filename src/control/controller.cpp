#include "airsusp/control/controller.hpp"

#include <cstdio>

namespace airsusp::control {

namespace {

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

}  // namespace

std::string measurement_problem(const Measurement& measured) {
  static constexpr const char* kNames[] = {"x1 (body position)", "x2 (body velocity)",
                                           "x3 (wheel position)", "x4 (wheel velocity)",
                                           "P (spring pressure)"};
  static constexpr const char* kUnits[] = {"m", "m/s", "m", "m/s", "Pa"};
  if (!std::isfinite(measured.t_s)) {
    return "t_s: value " + number(measured.t_s) + " s is not finite";
  }
  for (std::size_t i = 0; i < measured.x.size(); ++i) {
    const double v = measured.x[i];
    const std::string what = "x[" + std::to_string(i) + "] " + kNames[i] + ": value " +
                             number(v) + " " + kUnits[i];
    if (!std::isfinite(v)) return what + " is not finite";
    if (i == physics::kPressure && !(v > 0.0)) {
      return what + " is not positive; accepted (0, inf) Pa, absolute";
    }
  }
  const double supply = measured.supply_pressure_Pa;
  if (!std::isnan(supply) && !(std::isfinite(supply) && supply > 0.0)) {
    return "supply_pressure_Pa: value " + number(supply) +
           " Pa is out of range; accepted (0, inf) Pa, absolute, or not measured (NaN)";
  }
  return "";
}

}  // namespace airsusp::control
