#pragma once
/// A finite supply reservoir refilled by a compressor with a pressure switch (the thesis
/// assumes an infinite supply at Ps = 10 bar).
///
/// Change of state: polytropic with the gas' exponent k at the working temperature T, the
/// same model as the air spring [3.4, 3.7]: with a fixed volume V_r,
///   P' = (k R T / V_r) (ṁ_compressor − ṁ_out),
/// where ṁ_compressor = compressor_flow_kg_s while the compressor runs, else 0. Why not
/// isothermal: the thermal time constant of a 5 L steel tank is of the order of 10–20 s (our
/// estimate, m c_v / (h A_wall) with natural convection inside),
/// longer than a valve event or a thesis run (3–6 s), so a draw during a run is nearer
/// adiabatic (k = 1.4) than isothermal. Pass a GasParams with polytropic_exponent = 1 for
/// the isothermal tank (slow compressor cycles). As in the air spring, T is held fixed,
/// so P V = m R T does not give the mass in the polytropic case; the model is the rate.
/// The compressor delivers a constant mass flow (a real one's flow falls with pressure).
///
/// Compressor switch with hysteresis: it switches on at or below the cut-in pressure and
/// off at or above the cut-out pressure, and keeps its state in between, so the reservoir
/// cycles between cut_in_Pa and cut_out_Pa under a steady draw below the compressor flow.

namespace airsusp::physics {

struct GasParams;

/// Reservoir and compressor parameters; pressures absolute. Validate with
/// validate_reservoir_params.
struct ReservoirParams {
  double volume_m3 = 0.005;             ///< V_r > 0 [m³]
  double initial_pressure_Pa = 10.0e5;  ///< P_r(0) > 0, absolute [Pa]
  double compressor_flow_kg_s = 0.002;  ///< ṁ_compressor ≥ 0 while running [kg/s]
  double cut_in_Pa = 9.0e5;             ///< compressor on at P ≤ cut_in, absolute [Pa], > 0
  double cut_out_Pa = 10.0e5;           ///< compressor off at P ≥ cut_out > cut_in [Pa]
};

/// Checks the ranges above (all finite). Throws std::invalid_argument naming the field, its
/// value and the accepted range.
void validate_reservoir_params(const ReservoirParams& params);

/// Rate of the reservoir's absolute pressure [Pa/s]:
///   P' = (k R T / V_r) (ṁ_compressor − ṁ_out),
/// with ṁ_out [kg/s] the flow the valves draw (negative if air flows back into the
/// reservoir) and ṁ_compressor = compressor_flow_kg_s if `compressor_on`, else 0.
/// `pressure_Pa` does not enter at the fixed working temperature (the polytropic rate
/// kRT/V ṁ equals k (P/m) ṁ); it is part of the signature for a pressure-dependent
/// compressor curve.
double reservoir_pressure_rate_Pa_s(const ReservoirParams& params, const GasParams& gas,
                                    double pressure_Pa, double mass_flow_out_kg_s,
                                    bool compressor_on);

/// ∂P'/∂ṁ_out of reservoir_pressure_rate_Pa_s [Pa/kg]: −k R T / V_r. The rate is linear in
/// the flow drawn and does not depend on the pressure, so this is its whole Jacobian.
double reservoir_rate_per_flow_Pa_kg(const ReservoirParams& params, const GasParams& gas);

/// The compressor's state after seeing `pressure_Pa` [Pa, absolute], given whether it was
/// running: on if P ≤ cut_in, off if P ≥ cut_out, else unchanged (`was_on`).
bool compressor_state(const ReservoirParams& params, double pressure_Pa, bool was_on);

}  // namespace airsusp::physics
