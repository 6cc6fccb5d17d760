#include "airsusp/physics/spool.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "airsusp/physics/interpolation.hpp"

namespace airsusp::physics {
namespace {

using detail::format_number;

[[noreturn]] void reject(const std::string& name, double value, const std::string& range) {
  throw std::invalid_argument("SpoolParams." + name + " = " + format_number(value) +
                              " is out of range; expected " + range);
}

}  // namespace

void validate_spool_params(const SpoolParams& p) {
  if (!std::isfinite(p.natural_frequency_Hz) || p.natural_frequency_Hz <= 0.0) {
    reject("natural_frequency_Hz", p.natural_frequency_Hz, "a finite f_n > 0 Hz");
  }
  if (!std::isfinite(p.damping_ratio) || p.damping_ratio < 0.0) {
    reject("damping_ratio", p.damping_ratio, "a finite damping ratio >= 0");
  }
  if (!std::isfinite(p.max_command_V) || p.max_command_V <= 0.0) {
    reject("max_command_V", p.max_command_V, "a finite umax > 0 V");
  }
  if (!std::isfinite(p.dead_band_V) || p.dead_band_V < 0.0 || p.dead_band_V >= p.max_command_V) {
    reject("dead_band_V", p.dead_band_V,
           "0 <= d < max_command_V = " + format_number(p.max_command_V) + " V");
  }
}

double effective_command_V(const SpoolParams& p, double command_V) {
  const double u =
      p.saturate ? std::clamp(command_V, -p.max_command_V, p.max_command_V) : command_V;
  const double magnitude = std::fabs(u) - p.dead_band_V;
  if (magnitude <= 0.0) return 0.0;
  return std::copysign(magnitude, u);
}

std::array<double, 2> spool_derivatives(const SpoolParams& p, double position_V,
                                        double velocity_V_s, double command_V) {
  const double omega = 2.0 * std::numbers::pi * p.natural_frequency_Hz;
  const double target = effective_command_V(p, command_V);
  return {velocity_V_s,
          omega * omega * (target - position_V) - 2.0 * p.damping_ratio * omega * velocity_V_s};
}

std::array<std::array<double, 2>, 2> spool_jacobian(const SpoolParams& p) {
  const double omega = 2.0 * std::numbers::pi * p.natural_frequency_Hz;
  return {{{0.0, 1.0}, {-omega * omega, -2.0 * p.damping_ratio * omega}}};
}

double spool_opening_fraction(const SpoolParams& p, double position_V) {
  return std::clamp(std::fabs(position_V) / p.max_command_V, 0.0, 1.0);
}

double clip_opening_V(const SpoolParams& p, double position_V) {
  return std::clamp(position_V, -p.max_command_V, p.max_command_V);
}

double clip_opening_slope(const SpoolParams& p, double position_V) {
  return position_V >= -p.max_command_V && position_V <= p.max_command_V ? 1.0 : 0.0;
}

}  // namespace airsusp::physics
