#include "airsusp/metrics/spectrum.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <unsupported/Eigen/FFT>

namespace airsusp::metrics {

namespace {

constexpr std::size_t kMinSegment = 8;
constexpr double kMaxSegment_s = 2.0;

bool power_of_two(std::size_t n) { return n > 0 && (n & (n - 1)) == 0; }

}  // namespace

double PowerSpectrum::integral() const {
  if (segment_samples == 0) return 0.0;
  const double bin_Hz = sample_rate_Hz / static_cast<double>(segment_samples);
  double sum = 0.0;
  for (double s : density) sum += s;
  return sum * bin_Hz;
}

std::size_t default_segment_samples(std::size_t samples, double sample_rate_Hz) {
  const double cap = std::min(0.5 * static_cast<double>(samples), kMaxSegment_s * sample_rate_Hz);
  std::size_t length = kMinSegment;
  while (static_cast<double>(2 * length) <= cap) length *= 2;
  return length;
}

PowerSpectrum welch_psd(std::span<const double> x, double sample_rate_Hz,
                        std::size_t segment_samples) {
  if (!(std::isfinite(sample_rate_Hz) && sample_rate_Hz > 0.0)) {
    throw std::invalid_argument(
        fmt::format("welch_psd: sample rate {} Hz; accepted (0, inf) Hz", sample_rate_Hz));
  }
  if (x.size() < kMinSegment) {
    throw std::invalid_argument(fmt::format(
        "welch_psd: a record of {} samples; accepted at least {} samples", x.size(), kMinSegment));
  }
  const std::size_t length =
      segment_samples == 0 ? default_segment_samples(x.size(), sample_rate_Hz) : segment_samples;
  if (!power_of_two(length) || length < kMinSegment || length > x.size()) {
    throw std::invalid_argument(fmt::format(
        "welch_psd: segment of {} samples; accepted a power of two in [{}, {}] (the record)",
        length, kMinSegment, x.size()));
  }
  // The periodic Hann window and its power U = Σ w².
  std::vector<double> window(length);
  double power = 0.0;
  for (std::size_t i = 0; i < length; ++i) {
    window[i] = 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * static_cast<double>(i) /
                                      static_cast<double>(length)));
    power += window[i] * window[i];
  }
  const std::size_t hop = length / 2;
  const std::size_t bins = length / 2 + 1;
  PowerSpectrum out;
  out.sample_rate_Hz = sample_rate_Hz;
  out.segment_samples = length;
  out.density.assign(bins, 0.0);
  out.frequency_Hz.resize(bins);
  for (std::size_t k = 0; k < bins; ++k) {
    out.frequency_Hz[k] = static_cast<double>(k) * sample_rate_Hz / static_cast<double>(length);
  }
  Eigen::FFT<double> fft;
  std::vector<double> segment(length);
  std::vector<std::complex<double>> spectrum;
  for (std::size_t start = 0; start + length <= x.size(); start += hop) {
    double mean = 0.0;
    for (std::size_t i = 0; i < length; ++i) mean += x[start + i];
    mean /= static_cast<double>(length);
    for (std::size_t i = 0; i < length; ++i) segment[i] = (x[start + i] - mean) * window[i];
    fft.fwd(spectrum, segment);
    for (std::size_t k = 0; k < bins; ++k) {
      const double one_sided = (k == 0 || k == length / 2) ? 1.0 : 2.0;
      out.density[k] += one_sided * std::norm(spectrum[k]) / (sample_rate_Hz * power);
    }
    ++out.segments;
  }
  for (double& s : out.density) s /= static_cast<double>(out.segments);
  return out;
}

std::complex<double> sine_component(std::span<const double> x, std::span<const double> t_s,
                                    double frequency_Hz) {
  if (x.size() != t_s.size() || x.empty()) {
    throw std::invalid_argument(fmt::format(
        "sine_component: {} samples at {} times; accepted as many samples as times, at least one",
        x.size(), t_s.size()));
  }
  const double omega = 2.0 * std::numbers::pi * frequency_Hz;
  std::complex<double> sum = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) sum += x[i] * std::polar(1.0, -omega * t_s[i]);
  return 2.0 * sum / static_cast<double>(x.size());
}

}  // namespace airsusp::metrics
