#include "airsusp/metrics/iso2631.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace airsusp::metrics {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double angular(double f_Hz) { return kTwoPi * f_Hz; }

std::complex<double> evaluate(const AnalogSection& h, std::complex<double> s) {
  return (h.n2 * s * s + h.n1 * s + h.n0) / (h.d2 * s * s + h.d1 * s + h.d0);
}

void require_rate(double sample_rate_Hz, const char* what) {
  if (!std::isfinite(sample_rate_Hz) || sample_rate_Hz < kWkMinSampleRate_Hz) {
    throw std::invalid_argument(fmt::format(
        "{}: sample rate {} Hz is outside the accepted range: finite and at least {} Hz (the "
        "Wk weighting extends to f2 = {} Hz, which must lie well below the Nyquist frequency)",
        what, sample_rate_Hz, kWkMinSampleRate_Hz, kWkLowPassCorner_Hz));
  }
}

/// ∫ g(x) dt by the trapezoidal rule over uniform samples dt apart.
template <class F>
double trapezoid(std::span<const double> x, double dt, F g) {
  double sum = 0.0;
  for (std::size_t i = 1; i < x.size(); ++i) sum += 0.5 * (g(x[i - 1]) + g(x[i]));
  return sum * dt;
}

/// [1/T ∫ x² dt]^½ over uniform samples, T = (N − 1) dt; |x0| for a single sample.
double uniform_rms(std::span<const double> x, double dt) {
  if (x.empty()) return 0.0;
  if (x.size() == 1) return std::fabs(x.front());
  const double duration = static_cast<double>(x.size() - 1) * dt;
  return std::sqrt(trapezoid(x, dt, [](double v) { return v * v; }) / duration);
}

}  // namespace

std::array<AnalogSection, 4> wk_analog_sections() {
  const double w1 = angular(kWkHighPassCorner_Hz);
  const double w2 = angular(kWkLowPassCorner_Hz);
  const double w3 = angular(kWkTransitionZero_Hz);
  const double w4 = angular(kWkTransitionPole_Hz);
  const double w5 = angular(kWkStepZero_Hz);
  const double w6 = angular(kWkStepPole_Hz);
  const double sqrt2 = std::numbers::sqrt2;  // 1 / Q1 = 1 / Q2
  const double step_gain = (w5 / w6) * (w5 / w6);
  // Each the standard's "1 + ..." form, multiplied through where needed:
  // H_h = (s/ω1)² / (1 + √2 s/ω1 + (s/ω1)²) is 1 / (1 + √2 ω1/s + (ω1/s)²).
  const AnalogSection high_pass{.n2 = 1.0 / (w1 * w1),
                                .n1 = 0.0,
                                .n0 = 0.0,
                                .d2 = 1.0 / (w1 * w1),
                                .d1 = sqrt2 / w1,
                                .d0 = 1.0,
                                .prewarp_Hz = kWkHighPassCorner_Hz};
  const AnalogSection low_pass{.n2 = 0.0,
                               .n1 = 0.0,
                               .n0 = 1.0,
                               .d2 = 1.0 / (w2 * w2),
                               .d1 = sqrt2 / w2,
                               .d0 = 1.0,
                               .prewarp_Hz = kWkLowPassCorner_Hz};
  const AnalogSection transition{.n2 = 0.0,
                                 .n1 = 1.0 / w3,
                                 .n0 = 1.0,
                                 .d2 = 1.0 / (w4 * w4),
                                 .d1 = 1.0 / (kWkTransitionQ * w4),
                                 .d0 = 1.0,
                                 .prewarp_Hz = kWkTransitionPole_Hz};
  const AnalogSection upward_step{.n2 = step_gain / (w5 * w5),
                                  .n1 = step_gain / (kWkStepZeroQ * w5),
                                  .n0 = step_gain,
                                  .d2 = 1.0 / (w6 * w6),
                                  .d1 = 1.0 / (kWkStepPoleQ * w6),
                                  .d0 = 1.0,
                                  .prewarp_Hz = kWkStepPole_Hz};
  return {high_pass, low_pass, transition, upward_step};
}

std::complex<double> wk_response(double f_Hz) {
  const std::complex<double> s(0.0, angular(f_Hz));
  std::complex<double> h(1.0, 0.0);
  for (const AnalogSection& section : wk_analog_sections()) h *= evaluate(section, s);
  return h;
}

Biquad bilinear_prewarped(const AnalogSection& h, double sample_rate_Hz) {
  if (!std::isfinite(sample_rate_Hz) || sample_rate_Hz <= 0.0) {
    throw std::invalid_argument(fmt::format(
        "bilinear_prewarped: sample rate {} Hz must be finite and positive", sample_rate_Hz));
  }
  if (!(h.prewarp_Hz > 0.0) || h.prewarp_Hz >= 0.5 * sample_rate_Hz) {
    throw std::invalid_argument(fmt::format(
        "bilinear_prewarped: pre-warp frequency {} Hz must lie in (0, {}) Hz, below the "
        "Nyquist frequency of {} Hz sampling",
        h.prewarp_Hz, 0.5 * sample_rate_Hz, sample_rate_Hz));
  }
  // s = K (1 − z⁻¹)/(1 + z⁻¹); multiplying through by (1 + z⁻¹)² gives, for c2 s² + c1 s + c0:
  // (c2 K² + c1 K + c0) + 2 (c0 − c2 K²) z⁻¹ + (c2 K² − c1 K + c0) z⁻².
  const double w0 = angular(h.prewarp_Hz);
  const double k = w0 / std::tan(w0 / (2.0 * sample_rate_Hz));
  const double k2 = k * k;
  const double a0 = h.d2 * k2 + h.d1 * k + h.d0;
  Biquad q{};
  q.b0 = (h.n2 * k2 + h.n1 * k + h.n0) / a0;
  q.b1 = 2.0 * (h.n0 - h.n2 * k2) / a0;
  q.b2 = (h.n2 * k2 - h.n1 * k + h.n0) / a0;
  q.a1 = 2.0 * (h.d0 - h.d2 * k2) / a0;
  q.a2 = (h.d2 * k2 - h.d1 * k + h.d0) / a0;
  return q;
}

WkFilter::WkFilter(double sample_rate_Hz) : sample_rate_Hz_(sample_rate_Hz), biquads_{} {
  require_rate(sample_rate_Hz, "Wk filter");
  const auto sections = wk_analog_sections();
  for (std::size_t i = 0; i < sections.size(); ++i) {
    biquads_[i] = bilinear_prewarped(sections[i], sample_rate_Hz);
  }
}

double WkFilter::step(double accel_m_s2) {
  double x = accel_m_s2;
  for (std::size_t i = 0; i < biquads_.size(); ++i) x = biquads_[i].step(x, state_[i]);
  return x;
}

void WkFilter::reset() { state_ = {}; }

std::vector<double> wk_filter(std::span<const double> accel_m_s2, double sample_rate_Hz) {
  require_rate(sample_rate_Hz, "wk_filter");
  WkFilter filter(sample_rate_Hz);
  std::vector<double> out;
  out.reserve(accel_m_s2.size());
  for (double a : accel_m_s2) out.push_back(filter.step(a));
  return out;
}

std::string comfort_band(double weighted_rms_m_s2) {
  const double a = weighted_rms_m_s2;
  if (!std::isfinite(a) || a < 0.0) {
    throw std::invalid_argument(fmt::format(
        "comfort_band: weighted RMS acceleration {} m/s^2 must be finite and non-negative", a));
  }
  // Lower limits of the bands of ISO 2631-1 Annex C, highest first.
  struct Band {
    double lower_m_s2;
    const char* name;
  };
  static constexpr Band kBands[] = {{2.0, "extremely uncomfortable"},
                                    {1.25, "very uncomfortable"},
                                    {0.8, "uncomfortable"},
                                    {0.5, "fairly uncomfortable"},
                                    {0.315, "a little uncomfortable"}};
  for (const Band& band : kBands) {
    if (a >= band.lower_m_s2) return band.name;
  }
  return "not uncomfortable";
}

ComfortFigures comfort_figures_of_weighted(std::span<const double> accel_m_s2,
                                           std::span<const double> weighted_m_s2,
                                           double sample_rate_Hz) {
  if (accel_m_s2.size() != weighted_m_s2.size()) {
    throw std::invalid_argument(
        fmt::format("comfort_figures_of_weighted: {} acceleration samples but {} weighted ones",
                    accel_m_s2.size(), weighted_m_s2.size()));
  }
  if (!std::isfinite(sample_rate_Hz) || sample_rate_Hz <= 0.0) {
    throw std::invalid_argument(
        fmt::format("comfort_figures_of_weighted: sample rate {} Hz must be finite and positive",
                    sample_rate_Hz));
  }
  const double dt = 1.0 / sample_rate_Hz;
  ComfortFigures c;
  c.rms_m_s2 = uniform_rms(accel_m_s2, dt);
  c.weighted_rms_m_s2 = uniform_rms(weighted_m_s2, dt);
  double peak = 0.0;
  for (double v : weighted_m_s2) peak = std::max(peak, std::fabs(v));
  c.crest_factor = c.weighted_rms_m_s2 > 0.0 ? peak / c.weighted_rms_m_s2 : 0.0;
  const double dose = trapezoid(weighted_m_s2, dt, [](double v) { return (v * v) * (v * v); });
  c.vdv_m_s1_75 = std::pow(dose, 0.25);
  c.comfort_band = comfort_band(c.weighted_rms_m_s2);
  return c;
}

ComfortFigures comfort_figures(std::span<const double> accel_m_s2, double sample_rate_Hz) {
  require_rate(sample_rate_Hz, "comfort_figures");
  const std::vector<double> weighted = wk_filter(accel_m_s2, sample_rate_Hz);
  return comfort_figures_of_weighted(accel_m_s2, weighted, sample_rate_Hz);
}

}  // namespace airsusp::metrics
