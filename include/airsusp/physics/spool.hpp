#pragma once
/// Spool of a proportional valve as a second-order lag behind its command, with command
/// saturation and a dead band (SPEC §7: valve spool dynamics; the thesis neglects them).
///
/// The spool position s is expressed in volts-equivalent of opening: in steady state s
/// equals the effective command u_eff [V]. Its dynamics
///   s'' = ωn² (u_eff − s) − 2 ζ ωn s',   ωn = 2π f_n,
/// are a linear second-order lag of unit static gain. A step of u_eff from rest gives
///   s(t) = u_eff [1 − e^(−ζ ωn t) (cos ωd t + ζ/√(1 − ζ²) sin ωd t)],  ωd = ωn √(1 − ζ²),
/// overshoot e^(−π ζ / √(1 − ζ²)) (4.6 % at ζ = 0.7), peak at π/ωd, and a 10–90 % rise time
/// ≈ (1 − 0.4167 ζ + 2.917 ζ²)/ωn (5.67 ms at 60 Hz, ζ = 0.7).
/// The valve uses the opening |s|/umax clipped to [0, 1], and the sign of s picks the path
/// (s > 0 supply → spring, s < 0 spring → atmosphere), as the command does in valve.hpp.
/// The spool has no end stops of its own: without saturation s can exceed umax; only the
/// opening is clipped.

#include <array>

namespace airsusp::physics {

/// Spool parameters. Validate with validate_spool_params.
struct SpoolParams {
  double natural_frequency_Hz = 60.0;  ///< f_n > 0 [Hz] (ωn = 2π f_n)
  double damping_ratio = 0.7;          ///< ζ ≥ 0 [-]
  double max_command_V = 5.0;          ///< umax > 0 [V]: saturation limit and full opening
  double dead_band_V = 0.0;            ///< d, 0 ≤ d < umax [V]: commands |u| ≤ d do nothing
  bool saturate = true;                ///< clip the command to ±umax before the dead band
};

/// Named indices of the spool state.
enum SpoolStateIndex : int {
  kSpoolPosition = 0,  ///< s [V-equivalent of opening]
  kSpoolVelocity = 1,  ///< s' [V/s]
};

using SpoolState = std::array<double, 2>;

/// Checks the ranges above (all finite). Throws std::invalid_argument naming the field, its
/// value and the accepted range.
void validate_spool_params(const SpoolParams& params);

/// The command the spool follows [V]. First the saturation (if `saturate`):
/// u_sat = clamp(u, −umax, umax); then the dead band of an overlapped spool:
///   u_eff = 0                      for |u_sat| ≤ d,
///   u_eff = u_sat − d · sign(u_sat) otherwise,
/// which is continuous (it starts from 0 at |u_sat| = d), odd, non-decreasing and
/// 1-Lipschitz in u: the dead band shifts the characteristic, it does not rescale it. So with
/// d > 0 and saturation the largest effective command is umax − d, and the largest opening
/// (umax − d)/umax: the overlap eats the first d volts of the stroke.
double effective_command_V(const SpoolParams& params, double command_V);

/// Time derivative of the spool state {s', s''} [V/s, V/s²] for the position s [V], its
/// velocity s' [V/s] and the command u [V]: s'' = ωn² (u_eff(u) − s) − 2 ζ ωn s'.
std::array<double, 2> spool_derivatives(const SpoolParams& params, double position_V,
                                        double velocity_V_s, double command_V);

/// ∂{s', s''}/∂{s, s'} of spool_derivatives, row-major: [[0, 1], [−ωn², −2 ζ ωn]]. The
/// command is held between samples, so its saturation and dead band add no state dependence.
std::array<std::array<double, 2>, 2> spool_jacobian(const SpoolParams& params);

/// Opening fraction of the valve [-] at spool position s [V]: clamp(|s| / umax, 0, 1).
double spool_opening_fraction(const SpoolParams& params, double position_V);

/// The spool position as a valve command [V]: clamp(s, −umax, umax). Its sign picks the path
/// and |result| / umax = spool_opening_fraction(s), so it can be handed to the orifice model
/// (valve_mass_flow_kg_s, whose opening is |u| / umax and not saturated) as the command.
double clip_opening_V(const SpoolParams& params, double position_V);

/// d clip_opening_V/ds [-]: 1 for −umax ≤ s ≤ umax (where the clamp returns s itself), 0
/// beyond, where the opening is full and no longer moves with the spool.
double clip_opening_slope(const SpoolParams& params, double position_V);

}  // namespace airsusp::physics
