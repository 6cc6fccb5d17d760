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

/// Partial derivatives of valve_mass_flow_kg_s, on the branch it evaluates.
struct ValveFlowDerivatives {
  double d_command_kg_sV = 0.0;           ///< ∂ṁ/∂u [kg/(s·V)]
  double d_spring_pressure_kg_sPa = 0.0;  ///< ∂ṁ/∂P, P the spring's absolute pressure
  double d_supply_pressure_kg_sPa = 0.0;  ///< ∂ṁ/∂Ps (zero while u < 0: venting path)
};

/// The derivatives of valve_mass_flow_kg_s in the command, the spring's pressure and the
/// supply pressure. With `other` the pressure of the port the command's sign opens (Ps for
/// u ≥ 0, Patm for u < 0), the flow magnitude M = K(u) P_up Φ(σ), σ = P_down / P_up, gives
///   ∂M/∂P_up = K (Φ − σ Φ'),   ∂M/∂P_down = K Φ',
/// and ṁ = +M with P_up = other, P_down = P when air flows in (other > P), ṁ = −M with the
/// roles swapped when it flows out (other < P: venting, or the flow reversed into a supply
/// below the spring's pressure). Orifice [3.13–3.16]: K = Amax |u| C0 / umax, Φ = φ and Φ' =
/// flow_function_derivative (0 when choked, so a choked flow depends on P_up only), and
/// ∂ṁ/∂u = ṁ / u (linear in |u|: the gain G of valve_flow_gain_kg_sV). ISO 6358: the
/// derivatives of iso6358_mass_flow_derivatives with the opening f = |u| / umax (∂f/∂u =
/// sign(u) / umax up to full opening, 0 beyond). At u = 0 the flow is 0 and ∂ṁ/∂u is the
/// supply side's (u ≥ 0 picks the supply path). Where the two pressures are equal the flow
/// has an infinite (orifice) or laminar slope in P; all three are returned as 0 there.
ValveFlowDerivatives valve_mass_flow_derivatives(const ValveParams& valve, const GasParams& gas,
                                                 double command_V, double spring_pressure_Pa);

/// Flow gain G [kg/(s V)] such that ṁ = G u for a command of the sign of `command_sign`:
/// G = Amax P_up C0 φ(σ) / umax, signed by the flow direction; zero with no pressure difference.
double valve_flow_gain_kg_sV(const ValveParams& valve, const GasParams& gas, double command_sign,
                             double spring_pressure_Pa);

}  // namespace airsusp::physics
