#pragma once
/// 3/3 proportional valve between supply, air spring and atmosphere (thesis §3.4).

#include "airsusp/physics/gas.hpp"
#include "airsusp/physics/iso6358.hpp"

namespace airsusp::physics {

/// Zero-lapped 3/3 proportional valve, spool dynamics neglected (Table A.1).
struct ValveParams {
  double max_area_m2 = 3.0e-5;         ///< Amax, orifice area at |u| = umax [m²]
  double max_command_V = 5.0;          ///< umax, the command of full opening [V]
  double supply_pressure_Pa = 10.0e5;  ///< Ps, supply pressure, absolute [Pa]
  /// false: the thesis' orifice [3.13–3.16]; true: ISO 6358 with `iso`, the opening
  /// |u| / umax (limited to 1) scaling its sonic conductance.
  bool iso6358 = false;
  Iso6358Params iso;
};

/// The two pressures across the open path of the valve for a command sign.
struct ValvePath {
  double upstream_Pa;    ///< the higher of the two pressures
  double downstream_Pa;  ///< the lower of the two pressures
  double direction;      ///< +1 when air flows into the spring, −1 out of it, 0 no difference
};

/// Path opened by a command sign: u > 0 connects supply and spring, u < 0 spring and
/// atmosphere. Air flows from the higher to the lower pressure (erratum 5 of SPEC §1).
ValvePath valve_path(const ValveParams& valve, const GasParams& gas, double command_V,
                     double spring_pressure_Pa);

/// Mass flow into the air spring [kg/s] [3.13–3.16]:
/// ṁ = direction · A_v P_up C0 φ(P_down / P_up), with A_v = Amax |u| / umax (not saturated).
double valve_mass_flow_kg_s(const ValveParams& valve, const GasParams& gas, double command_V,
                            double spring_pressure_Pa);

/// Flow gain G [kg/(s V)] such that ṁ = G u for a command of the sign of `command_sign`:
/// G = Amax P_up C0 φ(σ) / umax, signed by the flow direction; zero with no pressure difference.
double valve_flow_gain_kg_sV(const ValveParams& valve, const GasParams& gas, double command_sign,
                             double spring_pressure_Pa);

}  // namespace airsusp::physics
