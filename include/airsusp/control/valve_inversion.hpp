#pragma once
/// The valve inversion [4.21]: the command that gives a wanted mass flow at the spring's
/// pressure, through the path the flow's sign picks (charging from the supply, venting to
/// the atmosphere). Shared by every law that plans in mass flow.

#include "airsusp/physics/quarter_car.hpp"

namespace airsusp::control {

struct InvertedCommand {
  double command_V = 0.0;  ///< not limited; ±inf where infeasible
  bool feasible = true;    ///< false where the path has no pressure drop the right way
};

/// u = ṁ / G(sign ṁ, P) with G = Amax P_up C0 φ(σ) / umax; ṁ = 0 gives u = 0.
InvertedCommand invert_valve(const physics::ValveParams& valve, const physics::GasParams& gas,
                             double mass_flow_kg_s, double pressure_Pa) noexcept;

/// The mass flow into a spring of volume V that gives the pressure rate P' at travel rate ζ':
/// ṁ = (V P' + k P A ζ') / (k R T) [3.7 solved for ṁ].
double mass_flow_for_pressure_rate(const physics::GasParams& gas, double area_m2, double volume_m3,
                                   double pressure_Pa, double pressure_rate_Pa_s,
                                   double travel_rate_m_s) noexcept;

}  // namespace airsusp::control
