#pragma once
/// Figures of merit of one run, computed from its sampled trace (an observer of the
/// trajectory; it knows nothing of how the run was integrated).
///
/// Integrals over the trace use the trapezoidal rule over its own time column, so a last
/// row off the sample grid (a run that ended early) counts with its true spacing. Times
/// spent beyond a level are measured on the trace's piecewise-linear interpolant.

#include <optional>
#include <string>
#include <vector>

#include "airsusp/metrics/command_activity.hpp"
#include "airsusp/sim/simulation.hpp"

namespace airsusp::metrics {

/// What the trace alone does not say: the vehicle's static load and the limits the figures
/// are measured against.
struct MetricsContext {
  /// Static wheel load (Mb + Mus) g [N], > 0: what the dynamic tyre load is measured against.
  double static_wheel_load_N = 0.0;
  double stroke_extension_m = 0.1;    ///< available travel in extension from static, > 0 [m]
  double stroke_compression_m = 0.1;  ///< available travel in compression from static, > 0 [m]
  double max_command_V = 5.0;         ///< umax of the valve, > 0: full opening [V]
};

/// The context of Table A.1: static wheel load (290 + 59) · 9.81 N, strokes of 0.1 m, a
/// valve of umax = 5 V.
MetricsContext table_a1_metrics_context();

/// The context of one run set-up: the static load from its car's masses and gravity (of the
/// system it runs), umax from its valve, the default strokes.
MetricsContext metrics_context_for(const sim::RunSetup& setup);

/// The final window of a run, where "settled" is judged: a run has settled when it ended ok
/// and lasted the whole window, the body's RMS acceleration there is below kSettledRms_m_s2,
/// and no command sample comes within 2 % of umax (kSettledCommandFraction).
inline constexpr double kFinalWindow_s = 1.5;
inline constexpr double kSettledRms_m_s2 = 0.02;
inline constexpr double kSettledCommandFraction = 0.98;

/// A warning is raised when the command sits at its limit for this long or longer [s].
inline constexpr double kSaturationWarning_s = 0.01;

struct FinalWindow {
  double window_s = 0.0;              ///< kFinalWindow_s, or the whole trace when shorter [s]
  double rms_body_accel_m_s2 = 0.0;   ///< RMS body acceleration over it [m/s²]
  std::optional<double> max_abs_u_V;  ///< largest |u_V| of its samples; active only [V]
  bool settled = false;               ///< see kFinalWindow_s
};

struct RunMetrics {
  std::string status;  ///< "ok" or the limit or failure reached
  std::string reason;  ///< empty when ok
  double t_end_s = 0.0;
  double max_abs_body_accel_m_s2 = 0.0;
  double rms_body_accel_m_s2 = 0.0;  ///< over [0, t_end]
  double max_travel_m = 0.0;         ///< extension peak (largest ζ)
  double min_travel_m = 0.0;         ///< compression peak (smallest ζ)
  double max_abs_roll_deg = 0.0;
  double max_abs_tyre_force_N = 0.0;           ///< dynamic tyre load peak
  std::optional<double> u_min_V, u_max_V;      ///< active only
  std::optional<double> p_min_bar, p_max_bar;  ///< absolute; active only
  sim::PressureRangeRecord pressure_range;     ///< active only
  std::vector<sim::ModeSwitch> mode_switches;  ///< active only

  /// The run reached its end time (status ok). A run that ended early saw only part of
  /// the road: it has no ISO 2631 figures (a_w, crest factor, VDV, comfort band), since
  /// an average over the stretch before a collapse says nothing of the ride.
  bool complete() const { return status == "ok"; }

  // Ride comfort, ISO 2631-1 (SPEC §6): body acceleration weighted by Wk on the trace's
  // uniform sample grid (an off-grid last row left out), the filter starting from rest.
  // Absent (null) when the run is not complete, or when the trace has no uniform grid of
  // at least two rows sampled at 250 Hz or more (kWkMinSampleRate_Hz), which the Wk
  // filter needs.
  std::optional<double> weighted_rms_body_accel_m_s2;  ///< a_w = [1/T ∫ a_w² dt]^½ [m/s²]
  std::optional<double> crest_factor;                  ///< max |a_w(t)| / a_w
  std::optional<double> vdv_m_s1_75;                   ///< VDV = [∫ a_w⁴ dt]^¼ [m/s^1.75]
  std::optional<std::string> comfort_band;             ///< ISO 2631-1 Annex C band of a_w

  /// RMS of the body acceleration above kHighFrequencyCorner_Hz = 20 Hz [m/s²], unweighted:
  /// the acceleration through a 4th-order Butterworth high-pass (high_pass.hpp) on the
  /// uniform grid, from rest. Absent where the trace has no such grid (of a complete run
  /// or not).
  std::optional<double> rms_body_accel_above_20Hz_m_s2;
  FinalWindow final_window;  ///< the last kFinalWindow_s of the trace

  // Road holding. The dynamic tyre load is F = F_c − F_static (Kt (r − x3) in contact),
  // positive when the tyre is compressed beyond its static deflection, −F_static in the air.
  double rms_tyre_force_N = 0.0;  ///< RMS dynamic tyre load over [0, t_end] [N]
  /// Time with the wheel off the road [s], exact: from the run's contact events
  /// (sim::RunResult::contact_changes), a flight still going at t_end counted to t_end.
  double time_lost_contact_s = 0.0;
  int contact_losses = 0;                      ///< lift-offs of the tyre
  std::optional<double> first_contact_loss_s;  ///< the first lift-off [s]; none without one
  double max_dynamic_load_ratio = 0.0;         ///< max |F| / static wheel load

  // Stroke use, as fractions of the available stroke (1 = at the limit; the model has no
  // bump stop, so more than 1 means the travel went past it).
  double stroke_used_extension = 0.0;    ///< max(ζ_max, 0) / stroke in extension
  double stroke_used_compression = 0.0;  ///< max(−ζ_min, 0) / stroke in compression

  // Actuator, active only.
  /// Time with the command at its limit [s] (time_at_limit_s): the law's request u_request_V
  /// beyond ±umax, or the command u_V itself at ±umax, so that laws that clip their own
  /// command count too.
  std::optional<double> time_saturated_s;
  /// Sign reversals of u_V per second of the trace, with a hysteresis of 1 % of umax
  /// (command_reversals) [1/s].
  std::optional<double> command_reversals_per_s;
  /// The longest limit cycle of u_V (find_limit_cycle with LimitCycleCriteria's defaults).
  std::optional<LimitCycle> limit_cycle;
  // The air through the valve, by the path its opening connects (the sign of valve_V: > 0
  // the supply, < 0 the atmosphere) and the direction of the flow ṁ into the spring, each
  // ∫ of the flow's part on the trace's piecewise-linear interpolant:
  std::optional<double> air_mass_used_kg;      ///< taken from the supply (ṁ > 0) [kg]
  std::optional<double> air_mass_returned_kg;  ///< back into the supply, P > Ps (ṁ < 0) [kg]
  std::optional<double> air_mass_vented_kg;    ///< let out to the atmosphere (ṁ < 0) [kg]
  /// Drawn in from the atmosphere, P < Patm on the venting path (ṁ > 0) [kg].
  std::optional<double> air_mass_from_atmosphere_kg;

  /// Short sentences for a user, beside the status: travel past the stroke (either way), a
  /// limit cycle of the command, the tyre off the road, the command at its limit for
  /// kSaturationWarning_s or longer. Empty when nothing calls for one.
  std::vector<std::string> warnings;

  /// 16 hex digits identifying the controller's design (sim::RunSetup::design_fingerprint);
  /// active only, and only where the set-up has one.
  std::optional<std::string> design_fingerprint;

  // Finite supply, active with a reservoir only.
  std::optional<double> supply_min_bar;   ///< lowest reservoir pressure, absolute [bar]
  std::optional<double> compressor_on_s;  ///< time the compressor ran [s]
};

/// The figures of one run. Throws std::invalid_argument when the context is out of range
/// (naming the field); a trace the Wk filter cannot weight leaves the comfort figures absent.
RunMetrics compute_metrics(const sim::RunResult& result, const MetricsContext& context);

/// The figures of one run in the context of Table A.1 (`table_a1_metrics_context`).
RunMetrics compute_metrics(const sim::RunResult& result);

/// Relative improvement of active over passive, in percent: 100 (1 − |active| / |passive|).
double improvement_percent(double passive, double active);

}  // namespace airsusp::metrics
