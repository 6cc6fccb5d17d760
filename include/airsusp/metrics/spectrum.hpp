#pragma once
/// Spectra of sampled signals: Welch's power spectral density and the single-bin DFT that
/// measures one sine's amplitude and phase (docs/frequency.md).
///
/// Welch PSD. The record x_0 … x_{n−1} at rate fs is cut into segments of L samples with
/// 50 % overlap (hop L/2; a tail shorter than a hop is left out), each segment's mean is
/// removed and it is multiplied by the periodic Hann window w_i = ½ (1 − cos(2π i / L)).
/// With X_k = Σ_i w_i x_i e^{−2πj i k / L} and U = Σ_i w_i², the one-sided density at
/// f_k = k fs / L, k = 0 … L/2, is the mean over the segments of
///   S_k = c_k |X_k|² / (fs U),   c_k = 1 at k = 0 and k = L/2, 2 between,
/// in the signal's unit squared per Hz ((m/s²)²/Hz for an acceleration). Its integral
/// Σ_k S_k fs/L is then the (windowed) mean square about each segment's mean: the variance
/// of a stationary signal (Parseval).
///
/// Segment length (default_segment_samples): the largest power of two not above half the
/// record nor 2 s of samples, and at least 8 — 1024 samples (1.024 s, 0.98 Hz resolution)
/// for a run of 2.048 s or more at 1 kHz.

#include <complex>
#include <cstddef>
#include <span>
#include <vector>

namespace airsusp::metrics {

/// A one-sided power spectral density.
struct PowerSpectrum {
  std::vector<double> frequency_Hz;  ///< f_k = k fs / L, k = 0 … L/2
  std::vector<double> density;       ///< S_k [signal unit² / Hz]
  double sample_rate_Hz = 0.0;       ///< fs
  std::size_t segment_samples = 0;   ///< L
  std::size_t segments = 0;          ///< how many segments were averaged
  /// Σ_k S_k fs / L [signal unit²]: the PSD's integral, the variance of a stationary signal.
  double integral() const;
};

/// The default segment length L for a record of n samples at fs [Hz] (see above).
std::size_t default_segment_samples(std::size_t samples, double sample_rate_Hz);

/// Welch's PSD of `x` sampled at fs [Hz] with segments of `segment_samples` (a power of two
/// ≥ 8, at most the record's length; 0: default_segment_samples). Throws
/// std::invalid_argument naming the value when the record is shorter than 8 samples, fs is
/// not positive and finite, or the segment length is not accepted.
PowerSpectrum welch_psd(std::span<const double> x, double sample_rate_Hz,
                        std::size_t segment_samples = 0);

/// The complex amplitude c of the component at frequency f [Hz] of samples x_i taken at
/// times t_i [s], over a window that holds whole periods and evenly spaced samples:
///   c = (2/N) Σ_i x_i e^{−jω t_i},  ω = 2π f,
/// so that x(t) ≈ Re(c e^{jωt}) = |c| cos(ωt + ∠c): |c| the amplitude, ∠c the phase [rad]
/// against cos(ωt). Exact for a sine of frequency f plus harmonics of it when the window
/// holds a whole number of periods, sampled more than twice per period of the highest
/// harmonic. Throws std::invalid_argument when the spans differ in length or are empty.
std::complex<double> sine_component(std::span<const double> x, std::span<const double> t_s,
                                    double frequency_Hz);

}  // namespace airsusp::metrics
