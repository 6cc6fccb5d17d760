#pragma once
/// Figures of merit of one run, computed from its sampled trace (an observer of the
/// trajectory; it knows nothing of how the run was integrated).

#include <optional>
#include <string>
#include <vector>

#include "airsusp/sim/simulation.hpp"

namespace airsusp::metrics {

struct RunMetrics {
  std::string status;                 ///< "ok" or the limit or failure reached
  std::string reason;                 ///< empty when ok
  double t_end_s = 0.0;
  double max_abs_body_accel_m_s2 = 0.0;
  double rms_body_accel_m_s2 = 0.0;   ///< over [0, t_end]
  double max_travel_m = 0.0;          ///< extension peak (largest ζ)
  double min_travel_m = 0.0;          ///< compression peak (smallest ζ)
  double max_abs_roll_deg = 0.0;
  double max_abs_tyre_force_N = 0.0;  ///< dynamic tyre load peak
  std::optional<double> u_min_V, u_max_V;          ///< active only
  std::optional<double> p_min_bar, p_max_bar;      ///< absolute; active only
  sim::PressureRangeRecord pressure_range;         ///< active only
  std::vector<sim::ModeSwitch> mode_switches;      ///< active only
};

RunMetrics compute_metrics(const sim::RunResult& result);

/// Relative improvement of active over passive, in percent: 100 (1 − |active| / |passive|).
double improvement_percent(double passive, double active);

}  // namespace airsusp::metrics
