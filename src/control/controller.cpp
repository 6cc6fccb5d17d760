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
  // What a sensor of a road vehicle's suspension can read: beyond these a reading is a fault,
  // and a law that integrates it (the levelling estimate) would carry it for good.
  static constexpr double kLargest[] = {kMaxMeasuredPosition_m, kMaxMeasuredVelocity_m_s,
                                        kMaxMeasuredPosition_m, kMaxMeasuredVelocity_m_s,
                                        kMaxMeasuredPressure_Pa};
  static constexpr const char* kRanges[] = {"[-10, 10] m", "[-100, 100] m/s", "[-10, 10] m",
                                            "[-100, 100] m/s", "(0, 1e8] Pa, absolute"};
  if (!std::isfinite(measured.t_s)) {
    return "t_s: value " + number(measured.t_s) + " s is not finite";
  }
  for (std::size_t i = 0; i < measured.x.size(); ++i) {
    const double v = measured.x[i];
    // The text is made only for a refusal: a usable measurement costs no allocation.
    const auto what = [&] {
      return "x[" + std::to_string(i) + "] " + kNames[i] + ": value " + number(v) + " " +
             kUnits[i];
    };
    if (!std::isfinite(v)) return what() + " is not finite";
    if (i == physics::kPressure && !(v > 0.0)) {
      return what() + " is not positive; accepted " + kRanges[i];
    }
    if (std::fabs(v) > kLargest[i]) return what() + " is out of range; accepted " + kRanges[i];
  }
  const double supply = measured.supply_pressure_Pa;
  if (!std::isnan(supply) && !(supply > 0.0 && supply <= kMaxMeasuredPressure_Pa)) {
    return "supply_pressure_Pa: value " + number(supply) +
           " Pa is out of range; accepted (0, 1e8] Pa, absolute, or not measured (NaN)";
  }
  return "";
}

}  // namespace airsusp::control
