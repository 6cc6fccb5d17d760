#pragma once
/// Properties of the working gas (air) shared by the air spring and the valve.

namespace airsusp::physics {

/// Air as an ideal gas with a polytropic change of state (thesis Table A.1).
struct GasParams {
  double polytropic_exponent = 1.4;        ///< k [-], > 1
  double gas_constant_J_kgK = 287.0;       ///< specific gas constant R [J/(kg K)]
  double temperature_K = 290.0;            ///< working temperature T [K], uniform
  double atmospheric_pressure_Pa = 1.0e5;  ///< ambient pressure, absolute [Pa]
};

/// Critical pressure ratio b = (2/(k+1))^(k/(k−1)) (0.528 for k = 1.4; erratum 3 of SPEC §1).
double critical_pressure_ratio(double polytropic_exponent);

/// Flow function of an isentropic orifice with the constant C0 factored out (SPEC §1):
/// φ(σ) = sqrt(σ^(2/k) − σ^((k+1)/k)) for b ≤ σ ≤ 1, and φ(b) below b (choked flow).
/// Continuous at σ = b, zero at σ = 1 (erratum 1 of SPEC §1). σ = P_down / P_up in [0, 1].
double flow_function(double pressure_ratio, double polytropic_exponent);

/// dφ/dσ [-] of flow_function, on the branch flow_function evaluates: 0 in choked flow
/// (σ ≤ b, φ constant), and on b < σ < 1
///   φ' = ((2/k) σ^(2/k − 1) − ((k+1)/k) σ^(1/k)) / (2 φ),
/// which is 0 at σ = b too (b is where the isentropic flow peaks, so φ is C¹ there but not
/// C²) and tends to −∞ as σ → 1 (the flow's infinite slope at zero pressure difference);
/// −∞ at σ = 1 itself, 0 above it.
double flow_function_derivative(double pressure_ratio, double polytropic_exponent);

/// Value of the flow function in choked flow: sqrt((k−1)/2) (2/(k+1))^((k+1)/(2(k−1))).
double choked_flow_function(double polytropic_exponent);

/// Orifice constant C0 = sqrt(2k / (R T (k−1))) [s/m], so that ṁ = A_v P_up C0 φ(σ).
double orifice_constant(const GasParams& gas);

}  // namespace airsusp::physics
