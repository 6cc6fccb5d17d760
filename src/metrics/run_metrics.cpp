#include "airsusp/metrics/run_metrics.hpp"

#include <algorithm>
#include <cmath>

namespace airsusp::metrics {

namespace {

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}

/// RMS of a sampled signal over its time span, by the trapezoidal rule on x².
double rms(const std::vector<double>& t, const std::vector<double>& x) {
  if (t.size() < 2) return x.empty() ? 0.0 : std::fabs(x.front());
  double integral = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    integral += 0.5 * (x[i] * x[i] + x[i - 1] * x[i - 1]) * (t[i] - t[i - 1]);
  }
  const double span = t.back() - t.front();
  return span > 0.0 ? std::sqrt(integral / span) : 0.0;
}

}  // namespace

RunMetrics compute_metrics(const sim::RunResult& result) {
  RunMetrics m;
  m.status = sim::to_string(result.status);
  m.reason = result.reason;
  m.t_end_s = result.t_end_s;
  const sim::Trace& trace = result.trace;
  if (trace.rows() == 0) return m;
  const auto& t = trace.column("t_s");
  const auto& accel = trace.column("body_accel_m_s2");
  const auto& travel = trace.column("travel_m");
  m.max_abs_body_accel_m_s2 = max_abs(accel);
  m.rms_body_accel_m_s2 = rms(t, accel);
  m.max_travel_m = *std::max_element(travel.begin(), travel.end());
  m.min_travel_m = *std::min_element(travel.begin(), travel.end());
  m.max_abs_roll_deg = max_abs(trace.column("roll_deg"));
  m.max_abs_tyre_force_N = max_abs(trace.column("tyre_force_N"));
  if (result.system == sim::SuspensionSystem::kActive) {
    const auto& u = trace.column("u_V");
    const auto& p = trace.column("pressure_Pa_abs");
    m.u_min_V = *std::min_element(u.begin(), u.end());
    m.u_max_V = *std::max_element(u.begin(), u.end());
    m.p_min_bar = *std::min_element(p.begin(), p.end()) / 1e5;
    m.p_max_bar = *std::max_element(p.begin(), p.end()) / 1e5;
    m.pressure_range = result.pressure_range;
    m.mode_switches = result.mode_switches;
  }
  return m;
}

double improvement_percent(double passive, double active) {
  if (passive == 0.0) return 0.0;
  return 100.0 * (1.0 - std::fabs(active) / std::fabs(passive));
}

}  // namespace airsusp::metrics
