#include "airsusp/analysis/margins.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

#include "airsusp/analysis/balance.hpp"

namespace airsusp::analysis {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kMinFrequency_Hz = 1e-3;
constexpr int kGridPoints = 4000;

double to_dB(double gain) { return 20.0 * std::log10(gain); }

/// x in (−π, π].
double wrap_pi(double x) {
  x = std::fmod(x + kPi, 2.0 * kPi);
  if (x < 0.0) x += 2.0 * kPi;
  return x - kPi;
}

/// A root of f between a and b (f(a), f(b) of opposite signs) by bisection in log frequency.
double bisect(const std::function<double(double)>& f, double a, double b) {
  double fa = f(a);
  for (int i = 0; i < 80; ++i) {
    const double mid = std::sqrt(a * b);
    const double fm = f(mid);
    if ((fm > 0.0) == (fa > 0.0)) {
      a = mid;
      fa = fm;
    } else {
      b = mid;
    }
    if (b / a - 1.0 < 1e-13) break;
  }
  return std::sqrt(a * b);
}

std::vector<ClosedLoopPole> poles_of(const Eigen::MatrixXd& closed, double T, int& at_origin,
                                     double& radius) {
  std::vector<ClosedLoopPole> out;
  at_origin = 0;
  radius = 0.0;
  if (closed.rows() == 0) return out;
  // Balanced first: the eigenvalues are then accurate to rounding, not to rounding times
  // the matrix's norm (balance.hpp).
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(balance(closed).matrix, false);
  for (const std::complex<double>& z : solver.eigenvalues()) {
    radius = std::max(radius, std::abs(z));
    if (std::abs(z) < 1e-6) {
      ++at_origin;
      continue;
    }
    if (z.imag() < 0.0) continue;  // its conjugate stands for the pair
    ClosedLoopPole p;
    p.z = z;
    p.s = std::log(z) / T;
    p.frequency_Hz = std::abs(p.s) / (2.0 * kPi);
    p.damping = std::abs(p.s) > 0.0 ? -p.s.real() / std::abs(p.s) : 1.0;
    out.push_back(p);
  }
  std::sort(out.begin(), out.end(),
            [](const auto& a, const auto& b) { return a.frequency_Hz < b.frequency_Hz; });
  return out;
}

}  // namespace

LoopMargins loop_margins(const LinearLoop& loop) {
  LoopMargins m;
  m.side = loop.side;
  const double T = loop.sample_period_s;
  m.poles = poles_of(loop.closed_a, T, m.poles_at_origin, m.spectral_radius);
  m.stable = m.spectral_radius < 1.0;

  const double nyquist = 0.5 / T;
  const double top = nyquist * (1.0 - 1e-9);
  std::vector<double> f(kGridPoints);
  std::vector<std::complex<double>> l(kGridPoints);
  for (int i = 0; i < kGridPoints; ++i) {
    f[static_cast<std::size_t>(i)] =
        kMinFrequency_Hz *
        std::pow(top / kMinFrequency_Hz, static_cast<double>(i) / (kGridPoints - 1));
    l[static_cast<std::size_t>(i)] = loop_response(loop, f[static_cast<std::size_t>(i)]);
  }
  const auto magnitude_minus_one = [&](double hz) {
    return std::abs(loop_response(loop, hz)) - 1.0;
  };
  const auto imaginary = [&](double hz) { return loop_response(loop, hz).imag(); };

  // Phase crossovers: L real and negative; the loop gain k = −1/L puts a pole on the circle.
  std::vector<std::pair<double, double>> critical;  // (gain, frequency)
  for (std::size_t i = 1; i < f.size(); ++i) {
    if ((l[i - 1].imag() > 0.0) == (l[i].imag() > 0.0)) continue;
    const double hz = bisect(imaginary, f[i - 1], f[i]);
    const std::complex<double> at = loop_response(loop, hz);
    if (at.real() >= 0.0) continue;
    m.phase_crossovers_Hz.push_back(hz);
    critical.emplace_back(-1.0 / at.real(), hz);
  }
  // At the Nyquist frequency L is real (z = −1): a crossover there too when negative.
  const std::complex<double> at_nyquist = loop_response(loop, nyquist);
  if (at_nyquist.real() < 0.0) {
    m.phase_crossovers_Hz.push_back(nyquist);
    critical.emplace_back(-1.0 / at_nyquist.real(), nyquist);
  }
  for (const auto& [gain, hz] : critical) {
    if (gain > 1.0 && (!m.gain_margin_up_dB || to_dB(gain) < *m.gain_margin_up_dB)) {
      m.gain_margin_up_dB = to_dB(gain);
      m.gain_margin_up_Hz = hz;
    }
    if (gain < 1.0 && (!m.gain_margin_down_dB || -to_dB(gain) < *m.gain_margin_down_dB)) {
      m.gain_margin_down_dB = -to_dB(gain);
      m.gain_margin_down_Hz = hz;
    }
  }

  // Gain crossovers: |L| = 1.
  for (std::size_t i = 1; i < f.size(); ++i) {
    if ((std::abs(l[i - 1]) > 1.0) == (std::abs(l[i]) > 1.0)) continue;
    const double hz = bisect(magnitude_minus_one, f[i - 1], f[i]);
    m.gain_crossovers_Hz.push_back(hz);
    const double angle = std::arg(loop_response(loop, hz));
    const double margin = wrap_pi(angle + kPi) * 180.0 / kPi;
    if (!m.phase_margin_deg || std::fabs(margin) < std::fabs(*m.phase_margin_deg)) {
      m.phase_margin_deg = margin;
      m.phase_margin_Hz = hz;
    }
    // The lag that takes L to −1 here: in [0, 2π).
    double lag = std::fmod(angle + kPi, 2.0 * kPi);
    if (lag < 0.0) lag += 2.0 * kPi;
    const double delay = lag / (2.0 * kPi * hz);
    if (!m.delay_margin_s || delay < *m.delay_margin_s) {
      m.delay_margin_s = delay;
      m.delay_margin_Hz = hz;
    }
  }

  // The balanced disk margin: the peak of |(1 − L)/(1 + L)|, refined by golden section.
  const auto balanced = [&](double hz) {
    const std::complex<double> x = loop_response(loop, hz);
    return std::abs((1.0 - x) / (1.0 + x));
  };
  std::size_t peak = 0;
  double peak_value = -1.0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double v = std::abs((1.0 - l[i]) / (1.0 + l[i]));
    if (v > peak_value) {
      peak_value = v;
      peak = i;
    }
  }
  double a = std::log(f[peak > 0 ? peak - 1 : 0]);
  double b = std::log(f[std::min(peak + 1, f.size() - 1)]);
  const double golden = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int i = 0; i < 100 && b - a > 1e-12; ++i) {
    const double c = b - golden * (b - a);
    const double d = a + golden * (b - a);
    if (balanced(std::exp(c)) > balanced(std::exp(d))) {
      b = d;
    } else {
      a = c;
    }
  }
  const double refined_hz = std::exp(0.5 * (a + b));
  const double refined = balanced(refined_hz);
  if (refined > peak_value) {
    peak_value = refined;
    m.disk_margin_Hz = refined_hz;
  } else {
    m.disk_margin_Hz = f[peak];
  }
  // The disk's guarantee starts from a stable loop: an unstable one tolerates no disk.
  m.disk_margin = m.stable ? 2.0 / peak_value : 0.0;
  if (m.disk_margin < 2.0) {
    m.disk_gain_margin_dB = to_dB((2.0 + m.disk_margin) / (2.0 - m.disk_margin));
  }
  m.disk_phase_margin_deg = 2.0 * std::atan(0.5 * m.disk_margin) * 180.0 / kPi;
  if (!m.stable) {
    // A margin is how far a stable loop is from instability: an unstable loop has none.
    // Its crossovers stay listed, for a diagnosis.
    m.gain_margin_up_dB.reset();
    m.gain_margin_up_Hz.reset();
    m.gain_margin_down_dB.reset();
    m.gain_margin_down_Hz.reset();
    m.phase_margin_deg.reset();
    m.phase_margin_Hz.reset();
    m.delay_margin_s.reset();
    m.delay_margin_Hz.reset();
  }
  return m;
}

MarginsReport margins_report(const sim::RunSetup& setup) {
  MarginsReport r;
  r.design_fingerprint = setup.design_fingerprint;
  r.charging_loop = linearise_loop(setup, ValveSide::kCharging);
  r.venting_loop = linearise_loop(setup, ValveSide::kVenting);
  r.controller = setup.controller.type;
  r.charging = loop_margins(r.charging_loop);
  r.venting = loop_margins(r.venting_loop);
  // The worse of the two sides, figure by figure.
  const LoopMargins& c = r.charging;
  const LoopMargins& v = r.venting;
  LoopMargins w = c.spectral_radius >= v.spectral_radius ? c : v;
  auto smaller = [](const std::optional<double>& x, const std::optional<double>& y,
                    const std::optional<double>& hx, const std::optional<double>& hy,
                    std::optional<double>& out, std::optional<double>& hz) {
    if (!x) {
      out = y;
      hz = hy;
    } else if (!y || *x <= *y) {
      out = x;
      hz = hx;
    } else {
      out = y;
      hz = hy;
    }
  };
  smaller(c.gain_margin_up_dB, v.gain_margin_up_dB, c.gain_margin_up_Hz, v.gain_margin_up_Hz,
          w.gain_margin_up_dB, w.gain_margin_up_Hz);
  smaller(c.gain_margin_down_dB, v.gain_margin_down_dB, c.gain_margin_down_Hz,
          v.gain_margin_down_Hz, w.gain_margin_down_dB, w.gain_margin_down_Hz);
  smaller(c.delay_margin_s, v.delay_margin_s, c.delay_margin_Hz, v.delay_margin_Hz,
          w.delay_margin_s, w.delay_margin_Hz);
  // The phase margin nearest zero.
  if (c.phase_margin_deg && v.phase_margin_deg) {
    const bool charging = std::fabs(*c.phase_margin_deg) <= std::fabs(*v.phase_margin_deg);
    w.phase_margin_deg = charging ? c.phase_margin_deg : v.phase_margin_deg;
    w.phase_margin_Hz = charging ? c.phase_margin_Hz : v.phase_margin_Hz;
  } else {
    w.phase_margin_deg = c.phase_margin_deg ? c.phase_margin_deg : v.phase_margin_deg;
    w.phase_margin_Hz = c.phase_margin_deg ? c.phase_margin_Hz : v.phase_margin_Hz;
  }
  const bool charging_disk = c.disk_margin <= v.disk_margin;
  const LoopMargins& d = charging_disk ? c : v;
  w.disk_margin = d.disk_margin;
  w.disk_gain_margin_dB = d.disk_gain_margin_dB;
  w.disk_phase_margin_deg = d.disk_phase_margin_deg;
  w.disk_margin_Hz = d.disk_margin_Hz;
  w.stable = c.stable && v.stable;
  r.worst = w;
  return r;
}

}  // namespace airsusp::analysis
