#include "airsusp/metrics/command_activity.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace airsusp::metrics {

namespace {

/// Time within [0, dt] during which the linear interpolant from a to b lies above 0.
double interval_above(double a, double b, double dt) {
  if (a > 0.0 && b > 0.0) return dt;
  if (a > 0.0 || b > 0.0) {
    const double above = std::max(a, b);  // > 0
    const double below = std::min(a, b);  // ≤ 0
    return dt * above / (above - below);
  }
  return 0.0;
}

struct Extremum {
  double t_s;
  double value_V;
};

/// The command's extrema with hysteresis `swing` [V]: alternate maxima and minima, each
/// swing between them at least `swing`.
std::vector<Extremum> extrema_with_hysteresis(std::span<const double> t, std::span<const double> u,
                                              double swing) {
  std::vector<Extremum> extrema;
  if (u.empty()) return extrema;
  int direction = 0;  // +1: the last extremum was a minimum (rising), −1: a maximum
  std::size_t high = 0;
  std::size_t low = 0;
  for (std::size_t i = 1; i < u.size(); ++i) {
    if (u[i] > u[high]) high = i;
    if (u[i] < u[low]) low = i;
    if (direction >= 0 && u[high] - u[i] >= swing) {
      extrema.push_back({t[high], u[high]});
      direction = -1;
      low = i;
    } else if (direction <= 0 && u[i] - u[low] >= swing) {
      extrema.push_back({t[low], u[low]});
      direction = 1;
      high = i;
    }
  }
  return extrema;
}

}  // namespace

int command_reversals(std::span<const double> command_V, double hysteresis_V) {
  int reversals = 0;
  int side = 0;  // +1: last at or beyond +h, −1: at or beyond −h
  for (double u : command_V) {
    if (u >= hysteresis_V && u > 0.0) {
      if (side < 0) ++reversals;
      side = 1;
    } else if (u <= -hysteresis_V && u < 0.0) {
      if (side > 0) ++reversals;
      side = -1;
    }
  }
  return reversals;
}

std::optional<double> input_oscillation_Hz(std::span<const double> t_s, std::span<const double> x,
                                           double from_s, double to_s, double still) {
  const auto first =
      static_cast<std::size_t>(std::lower_bound(t_s.begin(), t_s.end(), from_s) - t_s.begin());
  const auto last =
      static_cast<std::size_t>(std::upper_bound(t_s.begin(), t_s.end(), to_s) - t_s.begin());
  if (last <= first + 1 || !(to_s > from_s)) return std::nullopt;
  const auto [lo, hi] = std::minmax_element(x.begin() + static_cast<long>(first),
                                            x.begin() + static_cast<long>(last));
  if (!(*hi - *lo > still)) return std::nullopt;
  double mean = 0.0;
  for (std::size_t i = first; i < last; ++i) mean += x[i];
  mean /= static_cast<double>(last - first);
  std::vector<double> centred(x.begin() + static_cast<long>(first),
                              x.begin() + static_cast<long>(last));
  for (double& v : centred) v -= mean;
  const int reversals = command_reversals(centred, 0.1 * (*hi - *lo));
  return reversals / (2.0 * (to_s - from_s));
}

double time_at_limit_s(std::span<const double> t_s, std::span<const double> request_V,
                       std::span<const double> command_V, double max_command_V) {
  const double at_limit = max_command_V * (1.0 - 1e-9);
  const auto held = [&](double a, double b) {
    return (a >= at_limit && b >= at_limit) || (a <= -at_limit && b <= -at_limit);
  };
  double beyond_high = 0.0;
  double beyond_low = 0.0;
  double held_only = 0.0;
  for (std::size_t i = 1; i < t_s.size(); ++i) {
    const double dt = t_s[i] - t_s[i - 1];
    const double high =
        interval_above(request_V[i - 1] - max_command_V, request_V[i] - max_command_V, dt);
    const double low =
        interval_above(-request_V[i - 1] - max_command_V, -request_V[i] - max_command_V, dt);
    beyond_high += high;
    beyond_low += low;
    if (held(command_V[i - 1], command_V[i])) held_only += std::max(dt - (high + low), 0.0);
  }
  return beyond_high + beyond_low + held_only;
}

std::optional<LimitCycle> find_limit_cycle(std::span<const double> t_s,
                                           std::span<const double> command_V, double max_command_V,
                                           const LimitCycleCriteria& criteria) {
  const double swing = 2.0 * criteria.min_amplitude_fraction * max_command_V;
  const std::vector<Extremum> e = extrema_with_hysteresis(t_s, command_V, swing);
  const double longest_half_period_s = 0.5 / criteria.min_frequency_Hz;
  const double keep = 1.0 - criteria.period_tolerance;
  std::optional<LimitCycle> best;
  // A run of extrema e[first..last]: closes it, keeping the longest that qualifies.
  const auto close = [&](std::size_t first, std::size_t last) {
    if (last < first + 2) return;  // not one whole period
    const double duration = e[last].t_s - e[first].t_s;
    if (duration < criteria.min_duration_s) return;
    if (best && duration <= best->duration_s) return;
    double swings = 0.0;
    for (std::size_t k = first + 1; k <= last; ++k)
      swings += std::fabs(e[k].value_V - e[k - 1].value_V);
    const auto halves = static_cast<double>(last - first);
    best = LimitCycle{e[first].t_s, duration, 0.5 * halves / duration, 0.5 * swings / halves};
  };
  std::size_t first = 0;
  double period_sum = 0.0;  // of the current run's periods so far
  int periods = 0;
  for (std::size_t k = 1; k < e.size(); ++k) {
    const bool fast = e[k].t_s - e[k - 1].t_s < longest_half_period_s;
    bool regular = true;
    double period = 0.0;
    if (fast && k >= first + 2) {
      period = e[k].t_s - e[k - 2].t_s;
      if (periods > 0) {
        const double mean = period_sum / periods;
        regular = keep * mean <= period && keep * period <= mean;
      }
    }
    if (!fast || !regular) {
      close(first, k - 1);
      first = fast ? k - 1 : k;
      period_sum = 0.0;
      periods = 0;
    } else if (k >= first + 2) {
      period_sum += period;
      ++periods;
    }
  }
  if (!e.empty()) close(first, e.size() - 1);
  return best;
}

}  // namespace airsusp::metrics
