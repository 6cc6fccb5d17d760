#include "airsusp/physics/gas.hpp"

#include <algorithm>
#include <cmath>

namespace airsusp::physics {

double critical_pressure_ratio(double k) { return std::pow(2.0 / (k + 1.0), k / (k - 1.0)); }

double choked_flow_function(double k) {
  return std::sqrt((k - 1.0) / 2.0) * std::pow(2.0 / (k + 1.0), (k + 1.0) / (2.0 * (k - 1.0)));
}

double flow_function(double sigma, double k) {
  const double b = critical_pressure_ratio(k);
  if (sigma <= b) return choked_flow_function(k);
  if (sigma >= 1.0) return 0.0;
  const double value = std::pow(sigma, 2.0 / k) - std::pow(sigma, (k + 1.0) / k);
  return std::sqrt(std::max(value, 0.0));
}

double orifice_constant(const GasParams& gas) {
  const double k = gas.polytropic_exponent;
  return std::sqrt(2.0 * k / (gas.gas_constant_J_kgK * gas.temperature_K * (k - 1.0)));
}

}  // namespace airsusp::physics
