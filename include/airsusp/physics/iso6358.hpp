#pragma once
/// ISO 6358 flow model of a pneumatic valve: sonic conductance C, critical ratio b and a
/// laminar region near zero pressure difference (SPEC §6, last bullet).
///
/// Pneumatic valve datasheets give the flow of a path as ISO 6358 (ISO 6358-1:2013)
/// parameters rather than an orifice area. With σ = P_down / P_up the flow through the
/// fully open path is
///   ṁ = C ρ0 P_up sqrt(T0 / T_up) ψ(σ),
///   ψ(σ) = 1                                  for σ ≤ b           (choked),
///   ψ(σ) = sqrt(1 − ((σ − b)/(1 − b))²)        for b < σ ≤ σ_lam  (subsonic, elliptic),
///   ψ(σ) = ψ(σ_lam) (1 − σ)/(1 − σ_lam)        for σ_lam < σ ≤ 1  (laminar, linear).
/// Continuity: ψ is continuous on [0, 1]; it is also C¹ at σ = b (both one-sided slopes are
/// 0), but only C⁰ at σ = σ_lam, where the slope jumps from the ellipse's
/// −x/((1 − b) ψ(σ_lam)), x = (σ_lam − b)/(1 − b), to the laminar −ψ(σ_lam)/(1 − σ_lam)
/// (about twice as steep: −26.7 and −53.4 with b = 0.3, σ_lam = 0.999). The laminar line
/// gives the flow a finite slope at zero pressure difference: near σ = 1
///   ṁ ≈ G_lam (P_up − P_down),  G_lam = C ρ0 sqrt(T0/T) ψ(σ_lam) / (1 − σ_lam),
/// the same on both sides of ΔP = 0, so the signed flow of iso6358_mass_flow_kg_s is C¹ in
/// the pressure difference there (without the laminar region the slope would be infinite).
/// The 2013 edition of ISO 6358 also has a subsonic index m (the exponent ½ here); it is not
/// modelled.

#include "airsusp/physics/gas.hpp"

namespace airsusp::physics {

/// 1 dm³/(s·bar), the datasheet unit of the sonic conductance, in m³/(s·Pa).
inline constexpr double kCubicDecimetrePerSecondBar_m3_sPa = 1.0e-8;

/// ISO 6358 parameters of one fully open valve path. Validate with validate_iso6358_params.
struct Iso6358Params {
  /// C, sonic conductance [m³/(s·Pa)], ≥ 0. Datasheets give dm³/(s·bar):
  /// 1 dm³/(s·bar) = 1e-8 m³/(s·Pa) (kCubicDecimetrePerSecondBar_m3_sPa). 0 by default: a
  /// closed path until a datasheet value is given.
  double sonic_conductance_m3_sPa = 0.0;
  double critical_ratio = 0.3;  ///< b [-], 0 ≤ b < 1
  /// σ_lam [-], b < σ_lam ≤ 1: above it ψ is linearised to 0 at σ = 1 (1 disables it, and
  /// the slope at zero pressure difference becomes infinite).
  double laminar_ratio = 0.999;
  double reference_temperature_K = 293.15;  ///< T0 of ISO 8778 standard air [K], > 0
  double reference_density_kg_m3 = 1.185;   ///< ρ0 of ISO 8778 standard air [kg/m³], > 0
};

/// Checks the ranges above (all finite). Throws std::invalid_argument naming the field, its
/// value and the accepted range. Call it once where the parameters are read; the flow
/// functions below do not validate (they run inside the integrator's right-hand side).
void validate_iso6358_params(const Iso6358Params& params);

/// ISO 6358 flow function ψ(σ) [-] of the header comment, for a pressure ratio
/// σ = P_down / P_up (σ ≤ b, including σ < 0, gives 1; σ ≥ 1 gives 0). Continuous in σ.
double iso6358_flow_function(double pressure_ratio, double critical_ratio, double laminar_ratio);

/// dψ/dσ [-]: 0 for σ ≤ b, −x/((1 − b) ψ) with x = (σ − b)/(1 − b) on (b, σ_lam), and the
/// laminar slope −ψ(σ_lam)/(1 − σ_lam) on [σ_lam, 1] (σ_lam belongs to the laminar side);
/// 0 above 1. Discontinuous only at σ_lam (see the header comment).
double iso6358_flow_function_derivative(double pressure_ratio, double critical_ratio,
                                        double laminar_ratio);

/// Signed mass flow [kg/s] from the port at `upstream_Pa` to the port at `downstream_Pa`
/// (absolute pressures) through a path opened to `opening_fraction` [-]:
///   ṁ = f C ρ0 P_up sqrt(T0 / T) ψ(P_down / P_up),
/// where f is the opening clipped to [0, 1] (it scales the conductance C). T = temperature_K
/// (> 0) is the temperature of the gas that flows. If downstream_Pa > upstream_Pa the air
/// flows the other way and the result is −ṁ(downstream_Pa, upstream_Pa): the flow is odd
/// in the pressure difference and, with the laminar region, C¹ through zero. Zero for equal
/// pressures or when the higher pressure is not positive; a negative lower pressure counts
/// as σ = 0.
double iso6358_mass_flow_kg_s(const Iso6358Params& params, double upstream_Pa, double downstream_Pa,
                              double temperature_K, double opening_fraction);

/// Partial derivatives of iso6358_mass_flow_kg_s, on the branch it evaluates.
struct Iso6358FlowDerivatives {
  double d_upstream_kg_sPa = 0.0;    ///< ∂ṁ/∂(upstream_Pa) [kg/(s·Pa)]
  double d_downstream_kg_sPa = 0.0;  ///< ∂ṁ/∂(downstream_Pa) [kg/(s·Pa)]
  double d_opening_kg_s = 0.0;       ///< ∂ṁ/∂(opening_fraction) [kg/s]; 0 outside [0, 1]
};

/// The derivatives of iso6358_mass_flow_kg_s in its pressures and opening. With the higher
/// pressure P_hi, the lower P_lo, σ = P_lo / P_hi and the flow magnitude
/// M = f G P_hi ψ(σ) (G = C ρ0 sqrt(T0/T)):
///   ∂M/∂P_hi = f G (ψ − σ ψ'),   ∂M/∂P_lo = f G ψ',   ∂M/∂f = G P_hi ψ (0 where f is clipped),
/// signed by the direction (ṁ = +M when upstream_Pa is the higher, else −M with the roles
/// of the ports swapped). ψ' is iso6358_flow_function_derivative: 0 in choked flow, the
/// ellipse's slope, and the laminar slope on [σ_lam, 1]. Zero for equal pressures (where the
/// laminar region makes the flow C¹: the derivative is then ±G_lam, not returned) and when
/// the higher pressure is not positive.
Iso6358FlowDerivatives iso6358_mass_flow_derivatives(const Iso6358Params& params,
                                                     double upstream_Pa, double downstream_Pa,
                                                     double temperature_K, double opening_fraction);

/// ∂|ṁ|/∂σ [kg/s] at a fixed higher pressure P_hi = max(upstream_Pa, downstream_Pa),
/// temperature and opening, σ = P_lo / P_hi: f C ρ0 P_hi sqrt(T0/T) dψ/dσ (≤ 0). The chain
/// rule gives ∂|ṁ|/∂P_lo = (∂|ṁ|/∂σ) / P_hi. At σ_lam it is the laminar side's slope.
double iso6358_flow_derivative_dsigma(const Iso6358Params& params, double upstream_Pa,
                                      double downstream_Pa, double temperature_K,
                                      double opening_fraction);

/// Conductance at zero pressure difference [kg/(s·Pa)]: G_lam = dṁ/d(P_up − P_down) at
/// P_up = P_down, f C ρ0 sqrt(T0/T) ψ(σ_lam) / (1 − σ_lam) (infinite for σ_lam = 1).
double iso6358_laminar_conductance_kg_sPa(const Iso6358Params& params, double temperature_K,
                                          double opening_fraction);

/// ISO 6358 parameters of the same size as the thesis' isentropic orifice of area A:
/// b = critical_pressure_ratio(k) (0.528 for k = 1.4) and C such that the choked flows are
/// equal at the gas temperature T,
///   C ρ0 P_up sqrt(T0/T) = A P_up C0 φ(b)  ⇒  C = A C0 φ(b) / (ρ0 sqrt(T0/T)),
/// C0 = orifice_constant(gas), φ(b) = choked_flow_function(k) [3.13–3.16]; the other fields
/// keep their defaults (laminar ratio 0.999, ISO 8778 reference air). For the thesis' Amax
/// = 3e-5 m² at T = 290 K this is C ≈ 5.98e-8 m³/(s·Pa) ≈ 5.98 dm³/(s·bar). Below b the two
/// models then agree exactly; above it, up to σ_lam, the ellipse and the isentropic
/// φ(σ)/φ(b) differ by less than 0.2 % of the choked flow, and in the laminar region (the
/// line against the orifice's square-root approach to zero) by at most ψ(σ_lam)/4 ≈ 1.6 %
/// (tested). area_m2 must be finite and ≥ 0 (else std::invalid_argument).
Iso6358Params iso6358_equivalent_to_orifice(double area_m2, const GasParams& gas);

}  // namespace airsusp::physics
