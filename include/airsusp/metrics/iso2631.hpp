#pragma once
/// ISO 2631-1:1997 whole-body vibration: the frequency weighting Wk (vertical, seated) and
/// the comfort figures computed from it (SPEC §6).
///
/// Wk is the product of four transfer functions of the Laplace variable s = j 2π f
/// (ISO 2631-1 Annex A, ω_i = 2π f_i):
///
///   band limiting, high-pass  H_h(s) = 1 / (1 + √2 ω1/s + (ω1/s)²)            f1 = 0.4 Hz
///   band limiting, low-pass   H_l(s) = 1 / (1 + √2 s/ω2 + (s/ω2)²)            f2 = 100 Hz
///   a–v transition            H_t(s) = (1 + s/ω3) / (1 + s/(Q4 ω4) + (s/ω4)²)
///                                                     f3 = f4 = 12.5 Hz, Q4 = 0.63
///   upward step               H_s(s) = (1 + s/(Q5 ω5) + (s/ω5)²) / (1 + s/(Q6 ω6) + (s/ω6)²)
///                                      · (ω5/ω6)²      f5 = 2.37 Hz, Q5 = 0.91,
///                                                      f6 = 3.35 Hz, Q6 = 0.91
///
///   Wk(s) = H_h(s) H_l(s) H_t(s) H_s(s)
///
/// (Q1 = Q2 = 1/√2 give the √2 of the band limits.) Its magnitude is tabulated in SPEC §6:
/// 0.418 at 0.5 Hz, 1.054 at 6.3 Hz, 0.132 at 80 Hz, ...

#include <array>
#include <complex>
#include <span>
#include <string>
#include <vector>

namespace airsusp::metrics {

// Corner frequencies [Hz] and quality factors of Wk (ISO 2631-1 Annex A, SPEC §6).
inline constexpr double kWkHighPassCorner_Hz = 0.4;   ///< f1
inline constexpr double kWkLowPassCorner_Hz = 100.0;  ///< f2
inline constexpr double kWkTransitionZero_Hz = 12.5;  ///< f3
inline constexpr double kWkTransitionPole_Hz = 12.5;  ///< f4
inline constexpr double kWkTransitionQ = 0.63;        ///< Q4
inline constexpr double kWkStepZero_Hz = 2.37;        ///< f5
inline constexpr double kWkStepZeroQ = 0.91;          ///< Q5
inline constexpr double kWkStepPole_Hz = 3.35;        ///< f6
inline constexpr double kWkStepPoleQ = 0.91;          ///< Q6

/// Lowest sample rate the digital Wk filter accepts [Hz]: 2.5 f2, so that the band limit
/// f2 = 100 Hz lies well below the Nyquist frequency.
inline constexpr double kWkMinSampleRate_Hz = 250.0;

/// One second-order section of an analogue transfer function,
/// H(s) = (n2 s² + n1 s + n0) / (d2 s² + d1 s + d0), s in rad/s, with the frequency at
/// which its bilinear discretisation is pre-warped (the natural frequency of its poles).
struct AnalogSection {
  double n2, n1, n0;
  double d2, d1, d0;
  double prewarp_Hz;
};

/// The four sections of Wk in the order H_h, H_l, H_t, H_s (see the file comment).
std::array<AnalogSection, 4> wk_analog_sections();

/// Analogue Wk at frequency f [Hz]: Wk(j 2π f), dimensionless (acceleration in, weighted
/// acceleration out). |Wk| reproduces the table of SPEC §6 to three digits.
std::complex<double> wk_response(double f_Hz);

/// Coefficients of a digital biquad normalised to a0 = 1:
/// H(z) = (b0 + b1 z⁻¹ + b2 z⁻²) / (1 + a1 z⁻¹ + a2 z⁻²).
struct Biquad {
  double b0, b1, b2;
  double a1, a2;
  /// One sample through the section in transposed direct form II, its two delays `state`.
  double step(double x, std::array<double, 2>& state) const {
    const double y = b0 * x + state[0];
    state[0] = b1 * x - a1 * y + state[1];
    state[1] = b2 * x - a2 * y;
    return y;
  }
};

/// Bilinear transform of one analogue section at sample rate fs, pre-warped at the
/// section's `prewarp_Hz` = f0: s = K (1 − z⁻¹) / (1 + z⁻¹) with K = ω0 / tan(ω0 / (2 fs)),
/// so the digital response equals the analogue one exactly at f0 (and at DC and, mapped to
/// Nyquist, at infinity). Throws std::invalid_argument when fs is not finite and positive or
/// f0 is not below fs / 2.
Biquad bilinear_prewarped(const AnalogSection& section, double sample_rate_Hz);

/// The digital Wk: the four sections of `wk_analog_sections`, each discretised by
/// `bilinear_prewarped` at its own pole corner (f1, f2, f4, f6), run as cascaded biquads in
/// direct form II transposed:
///   y = b0 x + s1;  s1 ← b1 x − a1 y + s2;  s2 ← b2 x − a2 y.
/// At 1 kHz its gain lies below |Wk| by under 0.3 % up to 31.5 Hz, 0.75 % at 63 Hz and
/// 1.4 % at 80 Hz: away from the pre-warp frequencies the bilinear map compresses the
/// frequency axis, an error that falls as (f / fs)². Starts at rest (zero input and output
/// before the first sample). A plain object with no heap allocation: `step` can run sample
/// by sample on a target.
class WkFilter {
 public:
  /// Throws std::invalid_argument unless sample_rate_Hz is finite and ≥ 250 Hz
  /// (kWkMinSampleRate_Hz).
  explicit WkFilter(double sample_rate_Hz);

  /// Weighted acceleration [m/s²] for the next input sample [m/s²].
  double step(double accel_m_s2);
  /// Back to rest.
  void reset();

  double sample_rate_Hz() const { return sample_rate_Hz_; }
  const std::array<Biquad, 4>& biquads() const { return biquads_; }

 private:
  double sample_rate_Hz_;
  std::array<Biquad, 4> biquads_;
  std::array<std::array<double, 2>, 4> state_{};  ///< s1, s2 of each section
};

/// Wk-weighted acceleration [m/s²] of an acceleration [m/s²] sampled uniformly at
/// sample_rate_Hz, from rest. Throws std::invalid_argument for a rate below 250 Hz.
std::vector<double> wk_filter(std::span<const double> accel_m_s2, double sample_rate_Hz);

/// Comfort figures of ISO 2631-1 for one signal. Integrals are by the trapezoidal rule
/// over the samples, the duration T = (N − 1) / fs.
struct ComfortFigures {
  double rms_m_s2 = 0.0;           ///< unweighted RMS, [1/T ∫ a² dt]^½
  double weighted_rms_m_s2 = 0.0;  ///< a_w = [1/T ∫ a_w² dt]^½ [ISO 2631-1 §6.1]
  double crest_factor = 0.0;       ///< max |a_w(t)| / a_w; 0 when a_w = 0
  /// Fourth-power vibration dose value VDV = [∫ a_w⁴ dt]^¼ [m/s^1.75] [ISO 2631-1 §6.3.2].
  /// Always computed; ISO 2631-1 (§6.2.1) asks for it when the crest factor exceeds 9.
  double vdv_m_s1_75 = 0.0;
  std::string comfort_band;  ///< `comfort_band(weighted_rms_m_s2)`
};

/// Comfort band of ISO 2631-1 Annex C (SPEC §6) for a weighted RMS a_w [m/s²]. The
/// standard's bands overlap:
///   < 0.315 not uncomfortable, 0.315–0.63 a little uncomfortable, 0.5–1 fairly uncomfortable,
///   0.8–1.6 uncomfortable, 1.25–2.5 very uncomfortable, > 2 extremely uncomfortable;
/// the band returned is the highest one whose lower limit a_w reaches (a_w ≥ limit), so
/// 0.315 is "a little uncomfortable", 0.5 "fairly", 0.8 "uncomfortable", 1.25 "very" and
/// 2 "extremely uncomfortable". Throws std::invalid_argument for a negative or non-finite a_w.
std::string comfort_band(double weighted_rms_m_s2);

/// Comfort figures of an acceleration [m/s²] sampled uniformly at sample_rate_Hz: weights
/// it with `wk_filter` (from rest) and calls `comfort_figures_of_weighted`.
ComfortFigures comfort_figures(std::span<const double> accel_m_s2, double sample_rate_Hz);

/// Comfort figures from an acceleration and its Wk-weighted version (equal lengths, the
/// same uniform sample rate), for a caller that weighted the signal itself or wants to
/// leave out the filter's start-up transient. Throws std::invalid_argument when the lengths
/// differ or the rate is not finite and positive.
ComfortFigures comfort_figures_of_weighted(std::span<const double> accel_m_s2,
                                           std::span<const double> weighted_m_s2,
                                           double sample_rate_Hz);

}  // namespace airsusp::metrics
