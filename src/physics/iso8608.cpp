#include "airsusp/physics/iso8608.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "airsusp/physics/interpolation.hpp"

namespace airsusp::physics {
namespace {

using detail::format_number;

[[noreturn]] void reject(const std::string& name, const std::string& value,
                         const std::string& range) {
  throw std::invalid_argument("Iso8608Params." + name + " = " + value +
                              " is out of range; expected " + range);
}

/// 2^−53: maps the top 53 bits of a 64-bit integer onto [0, 1) with every double exact.
constexpr double kTwoPowMinus53 = 1.0 / 9007199254740992.0;

double unit_interval(std::uint64_t bits) {
  return static_cast<double>(bits >> 11) * kTwoPowMinus53;
}

/// cos(2π c) for any c with |c| < 2^51 cycles, without a libm call, so the sum's loop
/// vectorises. The whole cycles go first: r = c − round(c) in [−½, ½], exact (round by adding
/// and subtracting 1.5 · 2^52); then cos(2π r) = sin(y), y = 2π (¼ − |r|) in [−π/2, π/2],
/// by the Taylor series of sin to y^21 (truncation below 2e-18, rounding about 2e-16).
/// Reducing in cycles rather than radians loses nothing: ω τ carries the same rounding.
inline double cos_of_cycles(double cycles) {
  constexpr double kRound = 6755399441055744.0;  // 1.5 · 2^52
  const double whole = (cycles + kRound) - kRound;
  const double r = cycles - whole;
  const double y = 2.0 * std::numbers::pi * (0.25 - std::fabs(r));
  const double y2 = y * y;
  // sin y = y Σ_k (−1)^k y^2k / (2k+1)!, k = 0 … 10, by Horner from the top.
  double p = -1.9572941063391261e-20;   // −1/21!
  p = p * y2 + 8.2206352466243295e-18;  // +1/19!
  p = p * y2 - 2.8114572543455206e-15;  // −1/17!
  p = p * y2 + 7.6471637318198164e-13;  // +1/15!
  p = p * y2 - 1.6059043836821613e-10;  // −1/13!
  p = p * y2 + 2.5052108385441720e-08;  // +1/11!
  p = p * y2 - 2.7557319223985893e-06;  // −1/9!
  p = p * y2 + 1.9841269841269841e-04;  // +1/7!
  p = p * y2 - 8.3333333333333333e-03;  // −1/5!
  p = p * y2 + 1.6666666666666667e-01;  // +1/3!
  p = p * y2 - 1.0;
  return -y * p;
}

}  // namespace

double iso8608_gd_n0_m3(char road_class) {
  if (road_class < 'A' || road_class > 'H') {
    throw std::invalid_argument(std::string("ISO 8608 road class '") + road_class +
                                "' is not one of A, B, C, D, E, F, G, H");
  }
  // A = 16e-6 m³, ×4 a class.
  const int index = road_class - 'A';
  return 16.0e-6 * std::ldexp(1.0, 2 * index);
}

double iso8608_psd_m3(char road_class, double n_cycles_m) {
  const double gd_n0 = iso8608_gd_n0_m3(road_class);
  if (!(n_cycles_m > 0.0) || !std::isfinite(n_cycles_m)) {
    throw std::invalid_argument(
        "iso8608_psd_m3: spatial frequency n = " + format_number(n_cycles_m) +
        " cycles/m is out of range; expected a finite n > 0");
  }
  const double ratio = kIso8608ReferenceWavenumber_cycles_m / n_cycles_m;
  return gd_n0 * ratio * ratio;
}

double iso8608_rms_m(char road_class, double n_min_cycles_m, double n_max_cycles_m) {
  const double gd_n0 = iso8608_gd_n0_m3(road_class);
  if (!(n_min_cycles_m > 0.0) || !(n_max_cycles_m > n_min_cycles_m) ||
      !std::isfinite(n_max_cycles_m)) {
    throw std::invalid_argument("iso8608_rms_m: band [" + format_number(n_min_cycles_m) + ", " +
                                format_number(n_max_cycles_m) +
                                "] cycles/m is out of range; expected 0 < n_min < n_max, finite");
  }
  constexpr double n0 = kIso8608ReferenceWavenumber_cycles_m;
  return std::sqrt(gd_n0 * n0 * n0 * (1.0 / n_min_cycles_m - 1.0 / n_max_cycles_m));
}

Iso8608Road::Iso8608Road(const Iso8608Params& params) : params_(params) {
  const Iso8608Params& p = params_;
  if (p.road_class < 'A' || p.road_class > 'H') {
    reject("road_class", std::string("'") + p.road_class + "'", "one of A, B, C, D, E, F, G, H");
  }
  if (!(p.speed_m_s > 0.0) || !std::isfinite(p.speed_m_s)) {
    reject("speed_m_s", format_number(p.speed_m_s), "a finite speed > 0 m/s");
  }
  if (!(p.n_min_cycles_m > 0.0) || !std::isfinite(p.n_min_cycles_m)) {
    reject("n_min_cycles_m", format_number(p.n_min_cycles_m), "a finite value > 0 cycles/m");
  }
  if (!(p.n_max_cycles_m > p.n_min_cycles_m) || !std::isfinite(p.n_max_cycles_m)) {
    reject("n_max_cycles_m", format_number(p.n_max_cycles_m),
           "a finite value > n_min_cycles_m = " + format_number(p.n_min_cycles_m) + " cycles/m");
  }
  if (p.wave_count < 1) reject("wave_count", std::to_string(p.wave_count), "a count >= 1");
  if (!std::isfinite(p.start_s)) reject("start_s", format_number(p.start_s), "a finite time in s");
  if (!(p.fade_in_s >= 0.0) || !std::isfinite(p.fade_in_s)) {
    reject("fade_in_s", format_number(p.fade_in_s), "a finite duration >= 0 s");
  }

  fade_end_s_ = p.start_s + p.fade_in_s;
  const auto count = static_cast<std::size_t>(p.wave_count);
  const double gd_n0 = iso8608_gd_n0_m3(p.road_class);
  constexpr double n0 = kIso8608ReferenceWavenumber_cycles_m;
  const double log_ratio = std::log(p.n_max_cycles_m / p.n_min_cycles_m);
  std::mt19937_64 engine(p.seed);
  amplitude_m_.resize(count);
  frequency_Hz_.resize(count);
  phase_cycles_.resize(count);
  n_cycles_m_.resize(count);
  dn_cycles_m_.resize(count);
  const double n_waves = static_cast<double>(count);
  for (std::size_t i = 0; i < count; ++i) {
    const double lower = p.n_min_cycles_m * std::exp(log_ratio * static_cast<double>(i) / n_waves);
    const double upper =
        i + 1 == count
            ? p.n_max_cycles_m
            : p.n_min_cycles_m * std::exp(log_ratio * static_cast<double>(i + 1) / n_waves);
    const double centre = std::sqrt(lower * upper);
    const double width = upper - lower;
    // Gd(n_i) Δn_i = Gd(n0) n0² Δn_i / (e_i e_{i+1}) = Gd(n0) n0² (1/e_i − 1/e_{i+1}).
    const double band_variance = gd_n0 * n0 * n0 * (1.0 / lower - 1.0 / upper);
    n_cycles_m_[i] = centre;
    dn_cycles_m_[i] = width;
    amplitude_m_[i] = std::sqrt(2.0 * band_variance);
    frequency_Hz_[i] = centre * p.speed_m_s;
    phase_cycles_[i] = unit_interval(engine());
  }
}

double Iso8608Road::unfaded_height_m(double tau_s) const {
  const std::size_t count = amplitude_m_.size();
  const double* amplitude = amplitude_m_.data();
  const double* frequency = frequency_Hz_.data();
  const double* phase = phase_cycles_.data();
  double height = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    height += amplitude[i] * cos_of_cycles(frequency[i] * tau_s + phase[i]);
  }
  return height;
}

double Iso8608Road::height_m(double t_s) const {
  if (t_s < params_.start_s) return 0.0;
  const double tau = t_s - params_.start_s;
  const double z = unfaded_height_m(tau);
  if (t_s >= fade_end_s_) return z;
  return z * 0.5 * (1.0 - std::cos(std::numbers::pi * tau / params_.fade_in_s));
}

std::vector<double> Iso8608Road::breakpoints_s() const {
  if (params_.fade_in_s == 0.0) return {params_.start_s};
  return {params_.start_s, fade_end_s_};
}

std::vector<Iso8608Wave> Iso8608Road::waves() const {
  std::vector<Iso8608Wave> out(amplitude_m_.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = {n_cycles_m_[i], dn_cycles_m_[i], amplitude_m_[i],
              2.0 * std::numbers::pi * phase_cycles_[i]};
  }
  return out;
}

double Iso8608Road::rms_m() const {
  double variance = 0.0;
  for (double a : amplitude_m_) variance += 0.5 * a * a;
  return std::sqrt(variance);
}

}  // namespace airsusp::physics
