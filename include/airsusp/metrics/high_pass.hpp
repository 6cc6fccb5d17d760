#pragma once
/// A fourth-order Butterworth high-pass filter, for what the ISO 2631-1 Wk weighting hides:
/// Wk falls off above its transition at 12.5 Hz (|Wk| = 0.13 at 80 Hz), so the body's
/// vibration from a valve that chatters at 50 Hz hardly shows in a_w.
///
///   H(s) = Π_{k=1,2} s² / (s² + (ω_c / Q_k) s + ω_c²),   ω_c = 2π f_c,
///   Q_1 = 1 / (2 cos(π/8)) = 0.5412,  Q_2 = 1 / (2 cos(3π/8)) = 1.3066,
///   |H(j 2π f)| = 1 / √(1 + (f_c / f)⁸)
///
/// (the poles of a Butterworth filter, equally spaced on the circle of radius ω_c). It is
/// discretised section by section by the bilinear transform pre-warped at f_c (as the Wk
/// filter is, `bilinear_prewarped`), so that the digital filter's gain at f_c is exactly
/// 1/√2.

#include <array>
#include <complex>
#include <span>
#include <vector>

#include "airsusp/metrics/iso2631.hpp"

namespace airsusp::metrics {

/// The corner of the high-frequency figure of RunMetrics [Hz]: above the wheel hop (about
/// 10 Hz) and the spool's 60 Hz well within the band.
inline constexpr double kHighFrequencyCorner_Hz = 20.0;

/// The two analogue sections of the fourth-order Butterworth high-pass at corner_Hz, each
/// with its pre-warp frequency at the corner. Throws std::invalid_argument unless the corner
/// is finite and positive.
std::array<AnalogSection, 2> butterworth_high_pass_sections(double corner_Hz);

/// The analogue response H(j 2π f) of the filter (see the file comment), dimensionless.
std::complex<double> butterworth_high_pass_response(double corner_Hz, double f_Hz);

/// The signal x, sampled uniformly at sample_rate_Hz, through the digital filter from rest
/// (zero input and output before the first sample), in direct form II transposed. Throws
/// std::invalid_argument unless the corner lies in (0, sample_rate_Hz / 2).
std::vector<double> high_pass(std::span<const double> x, double sample_rate_Hz, double corner_Hz);

}  // namespace airsusp::metrics
