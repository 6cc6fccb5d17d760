#include "airsusp/control/valve_inversion.hpp"

#include <cmath>

#include "airsusp/physics/valve.hpp"

namespace airsusp::control {

InvertedCommand invert_valve(const physics::ValveParams& valve, const physics::GasParams& gas,
                             double mass_flow_kg_s, double pressure_Pa) noexcept {
  InvertedCommand out;
  if (mass_flow_kg_s == 0.0) return out;
  const double sign = mass_flow_kg_s > 0.0 ? 1.0 : -1.0;
  const physics::ValvePath path = physics::valve_path(valve, gas, sign, pressure_Pa);
  if (path.direction != sign) {
    out.feasible = false;
    out.command_V = sign * HUGE_VAL;
    return out;
  }
  const double gain = physics::valve_flow_gain_kg_sV(valve, gas, sign, pressure_Pa);
  out.command_V = mass_flow_kg_s / gain;
  out.feasible = std::isfinite(out.command_V);
  return out;
}

double mass_flow_for_pressure_rate(const physics::GasParams& gas, double area_m2, double volume_m3,
                                   double pressure_Pa, double pressure_rate_Pa_s,
                                   double travel_rate_m_s) noexcept {
  const double k = gas.polytropic_exponent;
  return (volume_m3 * pressure_rate_Pa_s + k * pressure_Pa * area_m2 * travel_rate_m_s) /
         (k * gas.gas_constant_J_kgK * gas.temperature_K);
}

}  // namespace airsusp::control
