#pragma once
/// Transmissibility from the road height to the body acceleration, the suspension travel
/// and the dynamic tyre load, linearised about static equilibrium (docs/frequency.md).
///
/// For a road r(t) = Re(e^{jωt}) [m] each quantity q settles to Re(H_q e^{jωt}) at the
/// fundamental; H_q is its transmissibility, |H_q| the gain and ∠H_q the phase (a lag
/// negative):
///   body acceleration  H_a = jω X2            [(m/s²)/m]
///   travel             H_ζ = X1 − X3          [m/m], ζ positive in extension
///   dynamic tyre load  H_F = Kt (1 − X3)      [N/m], Kt (r − x3)
/// with X the state's fundamental per metre of road.
///
/// Passive car. x' = A x + E r with A = PassivePlant::jacobian at rest and
/// E = (0, 0, 0, Kt/Mus): X = (jωI − A)⁻¹ E, the 2-DOF quarter car's transfer functions.
/// Active sampled loop. X of road_response (linear_loop.hpp): the held, sampled law.

#include <complex>
#include <vector>

#include "airsusp/analysis/linear_loop.hpp"
#include "airsusp/physics/quarter_car.hpp"

namespace airsusp::analysis {

/// The three transmissibilities at one frequency, per metre of road.
struct Transmissibility {
  std::complex<double> body_accel_m_s2_per_m;
  std::complex<double> travel_m_per_m;
  std::complex<double> tyre_load_N_per_m;
};

/// The quantities of a Transmissibility from the fundamental X (x1, x2, x3, x4, …) of the
/// state per metre of road at frequency f [Hz] and the tyre stiffness Kt [N/m].
Transmissibility transmissibility_of_state(const Eigen::VectorXcd& state, double frequency_Hz,
                                           double tyre_stiffness_N_m);

/// The passive car linearised at its static point, at frequency f > 0 [Hz].
Transmissibility passive_transmissibility(const physics::PassivePlantParams& params,
                                          double frequency_Hz);

/// The linearised sampled active loop, at frequency f > 0 [Hz] below the ECU's Nyquist
/// frequency; `car` gives the tyre stiffness.
Transmissibility loop_transmissibility(const LinearLoop& loop,
                                       const physics::QuarterCarParams& car, double frequency_Hz);

/// Largest |z| of the closed loop's poles (eigenvalues of F + g h): below 1, stable.
double closed_loop_spectral_radius(const LinearLoop& loop);

/// `points` ≥ 2 frequencies from f_min to f_max [Hz] (0 < f_min < f_max) spaced evenly in
/// log f, both ends included (exactly).
std::vector<double> log_spaced_frequencies(double f_min_Hz, double f_max_Hz, int points);

}  // namespace airsusp::analysis
