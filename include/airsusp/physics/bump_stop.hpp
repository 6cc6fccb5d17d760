#pragma once
/// Progressive rubber bump stops at the two ends of the suspension stroke.
///
/// Travel ζ [m] is positive in extension (SPEC §1); the force acts between body and wheel,
/// and is reported as the force on the body, positive up (the wheel gets its opposite).
/// The extension stop (rebound stop) is touched at ζ = +c_e, the compression stop (jounce
/// bumper) at ζ = −c_c. The penetration into the touched stop is
///   δ = ζ − c_e  (extension),   δ = −ζ − c_c  (compression),   no contact for δ ≤ 0,
/// and the stop pushes back toward the middle of the stroke:
///   F_body = −F_el(δ) − c g(δ) ζ'   in extension,
///   F_body = +F_el(δ) − c g(δ) ζ'   in compression,
/// with the progressive rubber law F_el = k δ + k3 δ³ once the stop is engaged.
///
/// Contact. A force that starts at k δ has a kink at δ = 0 and a damping term c ζ' would
/// jump there; both trouble a stiff integrator. Over the first w = engagement_m of
/// penetration the stop engages smoothly:
///   g(δ) = 3 (δ/w)² − 2 (δ/w)³   (smoothstep, 0 → 1), g = 1 for δ ≥ w,
///   F_el(δ) = a δ² + b δ³ on [0, w], the cubic with F_el(0) = F_el'(0) = 0 that meets
///     k δ + k3 δ³ with equal value and slope at δ = w: with F_w = k w + k3 w³ and
///     K_w = k + 3 k3 w², a = (3 F_w − K_w w)/w², b = (K_w w − 2 F_w)/w³
///     (F_el' ≥ 0 on [0, w]; it peaks at 4k/3 when k3 w² ≪ k).
/// So the damping is scaled by the penetration and starts at zero, and F_body is C¹ in
/// (ζ, ζ') everywhere: zero with zero slope at contact, and k δ + k3 δ³ exactly for δ ≥ w.
/// w = 0 gives the bare law: the force is then only C⁰ in ζ at contact and the damping jumps
/// from 0 to −c ζ' when ζ' ≠ 0.
/// Energy. The elastic part is conservative, F_el = −dE/dζ with bump_stop_energy_J; the
/// damping part dissipates power −c g ζ'² ≤ 0. The contact force is not clipped at zero:
/// leaving a stop fast (c |ζ'| g > F_el) the damping briefly pulls, as in Kelvin–Voigt
/// contact models; clipping would cost the C¹ property.

namespace airsusp::physics {

/// Bump-stop parameters (the same for both ends except the clearances).
/// Validate with validate_bump_stop_params.
struct BumpStopParams {
  double extension_clearance_m = 0.1;    ///< c_e ≥ 0 [m]: free travel in extension
  double compression_clearance_m = 0.1;  ///< c_c ≥ 0 [m]: free travel in compression
  double stiffness_N_m = 2.0e5;          ///< k ≥ 0 [N/m]: F_el = k δ + k3 δ³
  double progressive_N_m3 = 5.0e8;       ///< k3 ≥ 0 [N/m³]
  double damping_N_s_m = 500.0;          ///< c ≥ 0 [N·s/m]: only while in contact, × g(δ)
  double engagement_m = 0.002;           ///< w ≥ 0 [m]: penetration of smooth engagement
};

/// Checks the ranges above (all finite). Throws std::invalid_argument naming the field, its
/// value and the accepted range.
void validate_bump_stop_params(const BumpStopParams& params);

/// Elastic force of the rubber F_el(δ) ≥ 0 [N] at penetration δ [m] (0 for δ ≤ 0).
double bump_stop_elastic_force_N(const BumpStopParams& params, double penetration_m);

/// Force of the bump stops on the body [N], positive up, at travel ζ [m] (positive =
/// extension) and travel rate ζ' [m/s]; zero for −c_c ≤ ζ ≤ c_e. See the header comment.
double bump_stop_force_N(const BumpStopParams& params, double travel_m, double travel_rate_m_s);

/// Slope of the elastic force dF_el/dδ [N/m] at penetration δ [m]: 2 a δ + 3 b δ² on the
/// engagement [0, w), k + 3 k3 δ² beyond, 0 for δ ≤ 0 (the branches of
/// bump_stop_elastic_force_N; continuous, as F_el is C¹).
double bump_stop_elastic_stiffness_N_m(const BumpStopParams& params, double penetration_m);

/// Partial derivatives of bump_stop_force_N.
struct BumpStopForceDerivatives {
  double d_travel_N_m = 0.0;         ///< ∂F/∂ζ [N/m]
  double d_travel_rate_N_s_m = 0.0;  ///< ∂F/∂ζ' [N·s/m]
};

/// The derivatives of bump_stop_force_N at travel ζ and rate ζ', on the branch it evaluates.
/// With δ the penetration of the touched stop, F_el' = bump_stop_elastic_stiffness_N_m and
/// g' = 6 s (1 − s) / w (s = δ/w, on the engagement; 0 beyond):
///   extension (δ = ζ − c_e > 0):    ∂F/∂ζ = −F_el'(δ) − c g'(δ) ζ',   ∂F/∂ζ' = −c g(δ),
///   compression (δ = −ζ − c_c > 0): ∂F/∂ζ = −F_el'(δ) + c g'(δ) ζ',   ∂F/∂ζ' = −c g(δ),
/// and 0 without contact. Continuous in ζ wherever w > 0 (F is C¹); with w = 0 the slope
/// jumps at contact and the one of the side evaluated (no contact at δ = 0) is returned.
BumpStopForceDerivatives bump_stop_force_derivatives(const BumpStopParams& params, double travel_m,
                                                     double travel_rate_m_s);

/// Elastic energy stored in the stops [J] at travel ζ [m]: E = ∫₀^δ F_el, so that the
/// elastic part of bump_stop_force_N is −dE/dζ. Zero inside the clearances.
double bump_stop_energy_J(const BumpStopParams& params, double travel_m);

}  // namespace airsusp::physics
