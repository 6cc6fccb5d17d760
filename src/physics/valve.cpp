#include "airsusp/physics/valve.hpp"

#include <cmath>

namespace airsusp::physics {

ValvePath valve_path(const ValveParams& valve, const GasParams& gas, double command_V,
                     double spring_pressure_Pa) {
  const double other_Pa = command_V >= 0.0 ? valve.supply_pressure_Pa : gas.atmospheric_pressure_Pa;
  if (other_Pa > spring_pressure_Pa) return {other_Pa, spring_pressure_Pa, +1.0};
  if (other_Pa < spring_pressure_Pa) return {spring_pressure_Pa, other_Pa, -1.0};
  return {spring_pressure_Pa, other_Pa, 0.0};
}

double valve_flow_gain_kg_sV(const ValveParams& valve, const GasParams& gas, double command_sign,
                             double spring_pressure_Pa) {
  const ValvePath path = valve_path(valve, gas, command_sign, spring_pressure_Pa);
  if (path.direction == 0.0) return 0.0;
  if (valve.iso6358) {
    // Full opening's flow per volt of command (the opening is linear in |u| up to umax).
    const double sign = command_sign >= 0.0 ? 1.0 : -1.0;
    return path.direction * sign *
           iso6358_mass_flow_kg_s(valve.iso, path.upstream_Pa, path.downstream_Pa,
                                  gas.temperature_K, 1.0) /
           valve.max_command_V;
  }
  const double sigma = path.downstream_Pa / path.upstream_Pa;
  // ṁ = direction · (Amax |u| / umax) P_up C0 φ; as a gain on u of sign s, |u| = s u.
  const double sign = command_sign >= 0.0 ? 1.0 : -1.0;
  return path.direction * sign * valve.max_area_m2 / valve.max_command_V * path.upstream_Pa *
         orifice_constant(gas) * flow_function(sigma, gas.polytropic_exponent);
}

double valve_mass_flow_kg_s(const ValveParams& valve, const GasParams& gas, double command_V,
                            double spring_pressure_Pa) {
  if (command_V == 0.0) return 0.0;
  if (valve.iso6358) {
    const ValvePath path = valve_path(valve, gas, command_V, spring_pressure_Pa);
    if (path.direction == 0.0) return 0.0;
    const double opening = std::fabs(command_V) / valve.max_command_V;
    return path.direction * iso6358_mass_flow_kg_s(valve.iso, path.upstream_Pa, path.downstream_Pa,
                                                   gas.temperature_K, opening);
  }
  return valve_flow_gain_kg_sV(valve, gas, command_V, spring_pressure_Pa) * command_V;
}

ValveFlowDerivatives valve_mass_flow_derivatives(const ValveParams& valve, const GasParams& gas,
                                                 double command_V, double spring_pressure_Pa) {
  ValveFlowDerivatives d;
  const ValvePath path = valve_path(valve, gas, command_V, spring_pressure_Pa);
  if (path.direction == 0.0) return d;
  const double sign = command_V >= 0.0 ? 1.0 : -1.0;
  const bool into_spring = path.direction > 0.0;  // P_up is the other port's, P_down = P
  double d_up = 0.0;                              // ∂ṁ/∂P_up of the signed flow
  double d_down = 0.0;                            // ∂ṁ/∂P_down
  if (valve.iso6358) {
    const double opening = std::fabs(command_V) / valve.max_command_V;
    const Iso6358FlowDerivatives iso = iso6358_mass_flow_derivatives(
        valve.iso, path.upstream_Pa, path.downstream_Pa, gas.temperature_K, opening);
    d_up = path.direction * iso.d_upstream_kg_sPa;
    d_down = path.direction * iso.d_downstream_kg_sPa;
    d.d_command_kg_sV = path.direction * iso.d_opening_kg_s * sign / valve.max_command_V;
  } else {
    const double k = gas.polytropic_exponent;
    const double sigma = path.downstream_Pa / path.upstream_Pa;
    const double phi = flow_function(sigma, k);
    const double phi_slope = flow_function_derivative(sigma, k);
    const double gain_per_pressure =
        valve.max_area_m2 / valve.max_command_V * orifice_constant(gas);
    const double opening = std::fabs(command_V) * gain_per_pressure;  // K of the header
    d_up = path.direction * opening * (phi - sigma * phi_slope);
    d_down = path.direction * opening * phi_slope;
    d.d_command_kg_sV = path.direction * sign * gain_per_pressure * path.upstream_Pa * phi;
  }
  const double d_other = into_spring ? d_up : d_down;
  d.d_spring_pressure_kg_sPa = into_spring ? d_down : d_up;
  d.d_supply_pressure_kg_sPa = command_V >= 0.0 ? d_other : 0.0;
  return d;
}

}  // namespace airsusp::physics
