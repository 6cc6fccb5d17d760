#include "airsusp/metrics/high_pass.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace airsusp::metrics {

std::array<AnalogSection, 2> butterworth_high_pass_sections(double corner_Hz) {
  if (!std::isfinite(corner_Hz) || corner_Hz <= 0.0) {
    throw std::invalid_argument(fmt::format(
        "butterworth_high_pass_sections: corner {} Hz must be finite and positive", corner_Hz));
  }
  const double w = 2.0 * std::numbers::pi * corner_Hz;
  std::array<AnalogSection, 2> sections{};
  for (std::size_t k = 0; k < 2; ++k) {
    // Q_k = 1 / (2 cos((2k + 1) π / 8)); the section s² / (s² + (ω/Q) s + ω²), divided by ω².
    const double q =
        1.0 / (2.0 * std::cos((2.0 * static_cast<double>(k) + 1.0) * std::numbers::pi / 8.0));
    sections[k] = AnalogSection{.n2 = 1.0 / (w * w),
                                .n1 = 0.0,
                                .n0 = 0.0,
                                .d2 = 1.0 / (w * w),
                                .d1 = 1.0 / (q * w),
                                .d0 = 1.0,
                                .prewarp_Hz = corner_Hz};
  }
  return sections;
}

std::complex<double> butterworth_high_pass_response(double corner_Hz, double f_Hz) {
  const std::complex<double> s(0.0, 2.0 * std::numbers::pi * f_Hz);
  std::complex<double> h(1.0, 0.0);
  for (const AnalogSection& a : butterworth_high_pass_sections(corner_Hz)) {
    h *= (a.n2 * s * s + a.n1 * s + a.n0) / (a.d2 * s * s + a.d1 * s + a.d0);
  }
  return h;
}

std::vector<double> high_pass(std::span<const double> x, double sample_rate_Hz, double corner_Hz) {
  std::array<Biquad, 2> biquads{};
  const auto sections = butterworth_high_pass_sections(corner_Hz);
  for (std::size_t i = 0; i < 2; ++i) biquads[i] = bilinear_prewarped(sections[i], sample_rate_Hz);
  std::array<std::array<double, 2>, 2> state{};
  std::vector<double> y(x.size());
  for (std::size_t n = 0; n < x.size(); ++n) {
    double v = x[n];
    for (std::size_t i = 0; i < 2; ++i) v = biquads[i].step(v, state[i]);
    y[n] = v;
  }
  return y;
}

}  // namespace airsusp::metrics
