#include "airsusp/physics/gas.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace airsusp::physics {
namespace {

/// The k-dependent constants of the flow function, computed once per exponent and thread:
/// flow_function runs in every right-hand side, and each costs a pow.
struct FlowConstants {
  double k;
  double inverse_k;       ///< 1/k
  double critical_ratio;  ///< b
  double choked_value;    ///< φ(b)
};

const FlowConstants& flow_constants(double k) {
  thread_local FlowConstants c{std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0, 0.0};
  if (!(c.k == k)) c = {k, 1.0 / k, critical_pressure_ratio(k), choked_flow_function(k)};
  return c;
}

}  // namespace

double critical_pressure_ratio(double k) { return std::pow(2.0 / (k + 1.0), k / (k - 1.0)); }

double choked_flow_function(double k) {
  return std::sqrt((k - 1.0) / 2.0) * std::pow(2.0 / (k + 1.0), (k + 1.0) / (2.0 * (k - 1.0)));
}

double flow_function(double sigma, double k) {
  const FlowConstants& c = flow_constants(k);
  if (sigma <= c.critical_ratio) return c.choked_value;
  if (sigma >= 1.0) return 0.0;
  // σ^(2/k) − σ^((k+1)/k) = q (q − σ) with q = σ^(1/k): one pow instead of two.
  const double q = std::pow(sigma, c.inverse_k);
  return std::sqrt(std::max(q * (q - sigma), 0.0));
}

double flow_function_derivative(double sigma, double k) {
  const FlowConstants& c = flow_constants(k);
  if (sigma <= c.critical_ratio || sigma > 1.0) return 0.0;
  if (sigma == 1.0) return -std::numeric_limits<double>::infinity();
  // φ² = q² − σ q with q = σ^(1/k): d(φ²)/dσ = (2/k) q²/σ − ((k+1)/k) q.
  const double q = std::pow(sigma, c.inverse_k);
  const double phi = std::sqrt(std::max(q * (q - sigma), 0.0));
  if (phi == 0.0) return -std::numeric_limits<double>::infinity();
  const double slope_of_square = c.inverse_k * (2.0 * q * q / sigma - (k + 1.0) * q);
  return slope_of_square / (2.0 * phi);
}

double orifice_constant(const GasParams& gas) {
  const double k = gas.polytropic_exponent;
  return std::sqrt(2.0 * k / (gas.gas_constant_J_kgK * gas.temperature_K * (k - 1.0)));
}

}  // namespace airsusp::physics
