#include "airsusp/physics/iso6358.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "airsusp/physics/interpolation.hpp"

namespace airsusp::physics {
namespace {

using detail::format_number;

[[noreturn]] void reject(const std::string& name, double value, const std::string& range) {
  throw std::invalid_argument("Iso6358Params." + name + " = " + format_number(value) +
                              " is out of range; expected " + range);
}

double clipped_opening(double opening_fraction) { return std::clamp(opening_fraction, 0.0, 1.0); }

/// f C ρ0 sqrt(T0/T) [kg/(s·Pa)]: the flow per pascal of upstream pressure in choked flow.
double choked_conductance_kg_sPa(const Iso6358Params& p, double temperature_K,
                                 double opening_fraction) {
  return clipped_opening(opening_fraction) * p.sonic_conductance_m3_sPa *
         p.reference_density_kg_m3 * std::sqrt(p.reference_temperature_K / temperature_K);
}

}  // namespace

void validate_iso6358_params(const Iso6358Params& p) {
  const double b = p.critical_ratio;
  if (!std::isfinite(p.sonic_conductance_m3_sPa) || p.sonic_conductance_m3_sPa < 0.0) {
    reject("sonic_conductance_m3_sPa", p.sonic_conductance_m3_sPa,
           "a finite C >= 0 m^3/(s Pa) (1 dm^3/(s bar) = 1e-8 m^3/(s Pa))");
  }
  if (!std::isfinite(b) || b < 0.0 || b >= 1.0) {
    reject("critical_ratio", b, "0 <= b < 1");
  }
  if (!std::isfinite(p.laminar_ratio) || p.laminar_ratio <= b || p.laminar_ratio > 1.0) {
    reject("laminar_ratio", p.laminar_ratio,
           "critical_ratio = " + format_number(b) + " < laminar_ratio <= 1");
  }
  if (!std::isfinite(p.reference_temperature_K) || p.reference_temperature_K <= 0.0) {
    reject("reference_temperature_K", p.reference_temperature_K, "a finite T0 > 0 K");
  }
  if (!std::isfinite(p.reference_density_kg_m3) || p.reference_density_kg_m3 <= 0.0) {
    reject("reference_density_kg_m3", p.reference_density_kg_m3, "a finite rho0 > 0 kg/m^3");
  }
}

double iso6358_flow_function(double sigma, double b, double sigma_lam) {
  if (sigma >= 1.0) return 0.0;
  if (sigma <= b) return 1.0;
  const auto ellipse = [b](double s) {
    const double x = (s - b) / (1.0 - b);
    return std::sqrt(std::max(1.0 - x * x, 0.0));
  };
  if (sigma <= sigma_lam) return ellipse(sigma);
  // Laminar line from (σ_lam, ψ(σ_lam)) to (1, 0).
  return ellipse(sigma_lam) * (1.0 - sigma) / (1.0 - sigma_lam);
}

double iso6358_flow_function_derivative(double sigma, double b, double sigma_lam) {
  if (sigma <= b || sigma > 1.0) return 0.0;
  if (sigma >= sigma_lam) {
    if (sigma_lam >= 1.0) return -std::numeric_limits<double>::infinity();
    return -iso6358_flow_function(sigma_lam, b, sigma_lam) / (1.0 - sigma_lam);
  }
  const double x = (sigma - b) / (1.0 - b);
  const double psi = std::sqrt(std::max(1.0 - x * x, 0.0));
  if (psi == 0.0) return -std::numeric_limits<double>::infinity();
  return -x / ((1.0 - b) * psi);
}

double iso6358_mass_flow_kg_s(const Iso6358Params& p, double upstream_Pa, double downstream_Pa,
                              double temperature_K, double opening_fraction) {
  const double high_Pa = std::max(upstream_Pa, downstream_Pa);
  const double low_Pa = std::min(upstream_Pa, downstream_Pa);
  if (!(high_Pa > 0.0) || high_Pa == low_Pa) return 0.0;
  const double direction = upstream_Pa >= downstream_Pa ? 1.0 : -1.0;
  const double sigma = std::max(low_Pa, 0.0) / high_Pa;
  return direction * choked_conductance_kg_sPa(p, temperature_K, opening_fraction) * high_Pa *
         iso6358_flow_function(sigma, p.critical_ratio, p.laminar_ratio);
}

Iso6358FlowDerivatives iso6358_mass_flow_derivatives(const Iso6358Params& p, double upstream_Pa,
                                                     double downstream_Pa, double temperature_K,
                                                     double opening_fraction) {
  Iso6358FlowDerivatives d;
  const double high_Pa = std::max(upstream_Pa, downstream_Pa);
  const double low_Pa = std::min(upstream_Pa, downstream_Pa);
  if (!(high_Pa > 0.0) || high_Pa == low_Pa) return d;
  const double direction = upstream_Pa >= downstream_Pa ? 1.0 : -1.0;
  const double sigma = std::max(low_Pa, 0.0) / high_Pa;
  const double psi = iso6358_flow_function(sigma, p.critical_ratio, p.laminar_ratio);
  // A negative lower pressure counts as σ = 0: the flow no longer depends on it.
  const double psi_slope =
      low_Pa > 0.0 ? iso6358_flow_function_derivative(sigma, p.critical_ratio, p.laminar_ratio)
                   : 0.0;
  const double full_open = choked_conductance_kg_sPa(p, temperature_K, 1.0);
  const double opening = clipped_opening(opening_fraction);
  const double d_high = opening * full_open * (psi - sigma * psi_slope);
  const double d_low = opening * full_open * psi_slope;
  const bool opening_free = opening_fraction >= 0.0 && opening_fraction <= 1.0;
  d.d_opening_kg_s = opening_free ? direction * full_open * high_Pa * psi : 0.0;
  // ṁ = direction · M(P_hi, P_lo): upstream is the higher port when direction = +1.
  d.d_upstream_kg_sPa = direction * (direction > 0.0 ? d_high : d_low);
  d.d_downstream_kg_sPa = direction * (direction > 0.0 ? d_low : d_high);
  return d;
}

double iso6358_flow_derivative_dsigma(const Iso6358Params& p, double upstream_Pa,
                                      double downstream_Pa, double temperature_K,
                                      double opening_fraction) {
  const double high_Pa = std::max(upstream_Pa, downstream_Pa);
  const double low_Pa = std::min(upstream_Pa, downstream_Pa);
  if (!(high_Pa > 0.0)) return 0.0;
  const double sigma = std::max(low_Pa, 0.0) / high_Pa;
  return choked_conductance_kg_sPa(p, temperature_K, opening_fraction) * high_Pa *
         iso6358_flow_function_derivative(sigma, p.critical_ratio, p.laminar_ratio);
}

double iso6358_laminar_conductance_kg_sPa(const Iso6358Params& p, double temperature_K,
                                          double opening_fraction) {
  // ṁ = G P_up ψ_lam (1 − σ)/(1 − σ_lam) = G ψ_lam (P_up − P_down)/(1 − σ_lam).
  return -choked_conductance_kg_sPa(p, temperature_K, opening_fraction) *
         iso6358_flow_function_derivative(1.0, p.critical_ratio, p.laminar_ratio);
}

Iso6358Params iso6358_equivalent_to_orifice(double area_m2, const GasParams& gas) {
  if (!std::isfinite(area_m2) || area_m2 < 0.0) {
    throw std::invalid_argument(
        "iso6358_equivalent_to_orifice: area_m2 = " + format_number(area_m2) +
        " is out of range; expected a finite area >= 0 m^2");
  }
  Iso6358Params p;
  const double k = gas.polytropic_exponent;
  p.critical_ratio = critical_pressure_ratio(k);
  const double choked_orifice_kg_sPa = area_m2 * orifice_constant(gas) * choked_flow_function(k);
  p.sonic_conductance_m3_sPa =
      choked_orifice_kg_sPa /
      (p.reference_density_kg_m3 * std::sqrt(p.reference_temperature_K / gas.temperature_K));
  return p;
}

}  // namespace airsusp::physics
