#pragma once
/// Stability margins of a linearised sampled loop (linear_loop.hpp), broken at the valve
/// command, L(z) in the negative-feedback convention:
///  - closed-loop poles z_i of F + g h, with their s-plane equivalents s_i = ln(z_i) / T
///    (natural frequency |s| / 2π, damping −Re s / |s|);
///  - gain margins both ways: the loop gain k at which a pole reaches the unit circle, from
///    the phase crossovers (L(e^{jωT}) real and negative: k = −1 / L), the nearest above 1
///    (up) and below 1 (down), in dB; none where no crossover bounds that direction;
///  - phase margin at the gain crossovers (|L| = 1): 180° + ∠L wrapped into (−180°, 180°],
///    the one nearest zero — the smallest phase change that puts L on −1 there, positive a
///    lag, negative a lead (a stable loop with several crossovers can have a negative one:
///    a lead of that much destabilises it); the delay margin, the smallest lag that closes
///    the gap at any crossover, (∠L + 180° mod 360°) / ω_c;
///  - none of these for an unstable closed loop (a margin is a stable loop's distance from
///    instability): only its poles and crossovers;
///  - the balanced disk margin (Seiler, Packard and Gahinet, IEEE Control Systems 40(5),
///    2020): α = 1 / max_ω |S − ½| = 2 / max_ω |(1 − L) / (1 + L)|, the loop tolerating any
///    simultaneous gain and phase change in the disk through [(2 − α)/(2 + α),
///    (2 + α)/(2 − α)] — in dB ±20 log10((2 + α)/(2 − α)) — and ±2 atan(α/2) in phase.
/// Frequencies are searched from 1 mHz to the Nyquist frequency on a logarithmic grid and
/// refined by bisection (crossings) or golden section (the disk's peak).

#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "airsusp/analysis/linear_loop.hpp"

namespace airsusp::analysis {

struct ClosedLoopPole {
  std::complex<double> z;     ///< eigenvalue of the sampled closed loop
  std::complex<double> s;     ///< ln(z) / T [1/s]; for z = 0, −inf
  double frequency_Hz = 0.0;  ///< |s| / 2π (the Nyquist frequency's share for z < 0)
  double damping = 1.0;       ///< −Re s / |s|
};

struct LoopMargins {
  ValveSide side = ValveSide::kCharging;
  bool stable = false;           ///< every pole strictly inside the unit circle
  double spectral_radius = 0.0;  ///< max |z|
  /// One pole of each conjugate pair (Im s ≥ 0) with z ≠ 0, by frequency.
  std::vector<ClosedLoopPole> poles;
  int poles_at_origin = 0;                    ///< z = 0: delay states and dead-beat modes
  std::optional<double> gain_margin_up_dB;    ///< none: no bound upwards
  std::optional<double> gain_margin_up_Hz;    ///< its phase crossover
  std::optional<double> gain_margin_down_dB;  ///< > 0: how far the gain may fall
  std::optional<double> gain_margin_down_Hz;
  std::optional<double> phase_margin_deg;  ///< none: |L| never crosses 1
  std::optional<double> phase_margin_Hz;   ///< its gain crossover
  std::optional<double> delay_margin_s;
  std::optional<double> delay_margin_Hz;
  double disk_margin = 0.0;                   ///< α
  std::optional<double> disk_gain_margin_dB;  ///< none: α ≥ 2 (any gain)
  double disk_phase_margin_deg = 0.0;
  double disk_margin_Hz = 0.0;  ///< where |S − ½| peaks
  std::vector<double> gain_crossovers_Hz;
  std::vector<double> phase_crossovers_Hz;
};

/// The margins of one linearised loop.
LoopMargins loop_margins(const LinearLoop& loop);

/// Both sides of the valve of one set-up, and the worse of the two for each figure.
struct MarginsReport {
  std::string controller;          ///< its name
  std::string design_fingerprint;  ///< the set-up's
  LinearLoop charging_loop, venting_loop;
  LoopMargins charging, venting;
  /// Per figure the smaller margin of the two sides (the poles of the less stable side).
  LoopMargins worst;
};

/// Linearises and analyses both sides; throws LinearisationError as linearise_loop does.
MarginsReport margins_report(const sim::RunSetup& setup);

}  // namespace airsusp::analysis
