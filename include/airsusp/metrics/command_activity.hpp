#pragma once
/// What a valve command does that comfort figures do not show: how often it reverses, how
/// long it sits at its limit, and whether it oscillates in a limit cycle. Functions of the
/// sampled command alone (an observer of the trajectory), with the valve's limit umax [V].

#include <optional>
#include <span>

namespace airsusp::metrics {

/// Hysteresis of a reversal, as a fraction of umax: 1 %, so that chatter around 0 V from
/// noise or the dead band does not count.
inline constexpr double kReversalHysteresisFraction = 0.01;

/// Sign reversals of a command [V] with hysteresis h [V] ≥ 0: a reversal is counted each
/// time the command, having last been at or beyond +h, reaches −h or below, or back. A
/// command that never leaves (−h, h) has none.
int command_reversals(std::span<const double> command_V, double hysteresis_V);

/// Time the command spends at its limit [s], on the piecewise-linear interpolant of the
/// samples at times t_s: where the request (what the law asked for, before any clip) lies
/// beyond ±umax — the part of each interval beyond its crossing, as the interpolant gives it —
/// or where the command itself sits at ±umax (within 10⁻⁹ umax) at both ends of an
/// interval, a law that clips its own command (the LQR, the skyhook) being at the limit
/// although its request is not beyond it. An interval is counted once either way. Equal
/// lengths; the request may be the command itself.
double time_at_limit_s(std::span<const double> t_s, std::span<const double> request_V,
                       std::span<const double> command_V, double max_command_V);

/// What makes an oscillation of the command a limit cycle (sustained, periodic, large and
/// fast), see find_limit_cycle.
struct LimitCycleCriteria {
  /// Lowest frequency [Hz]: above the wheel hop (about 10 Hz), which ordinary control
  /// follows on a rough road.
  double min_frequency_Hz = 15.0;
  /// Least amplitude as a fraction of umax: swings of at least 2 · 0.2 umax peak to peak.
  double min_amplitude_fraction = 0.2;
  double min_duration_s = 0.5;  ///< least time from its first to its last extremum [s]
  /// Regularity: each period (extremum to the next of the same kind) lies within a factor
  /// 1/(1 − tolerance) of the mean of the run's periods before it. 0.25 allows the jitter of
  /// 1 kHz samples at 60 Hz (6 %) and a slow drift; the periods of random activity in the
  /// same band wander further.
  double period_tolerance = 0.25;
};

/// The longest limit cycle of a command.
struct LimitCycle {
  double start_s = 0.0;       ///< time of its first extremum [s]
  double duration_s = 0.0;    ///< from its first to its last extremum [s]
  double frequency_Hz = 0.0;  ///< periods / duration
  double amplitude_V = 0.0;   ///< mean half swing between successive extrema [V]
};

/// The longest limit cycle of a command sampled at times t_s, or none. The command's
/// extrema are taken with hysteresis (a maximum counts once the command has fallen 2 a from
/// it, a minimum once it has risen 2 a, a = min_amplitude_fraction · umax; a plateau's
/// extremum is its first sample), so they alternate and every swing between them is at
/// least 2 a. A limit cycle is a run of successive extrema whose half periods are all
/// shorter than 1 / (2 min_frequency_Hz) and whose periods are regular (period_tolerance),
/// lasting at least min_duration_s. Random control on a rough road swings as far but not
/// regularly, and not that fast for long.
std::optional<LimitCycle> find_limit_cycle(std::span<const double> t_s,
                                           std::span<const double> command_V, double max_command_V,
                                           const LimitCycleCriteria& criteria = {});

/// The frequency at which an input x (the road's height, a body force) oscillates over the
/// samples of [from_s, to_s] [Hz]: its reversals about its mean there, with a hysteresis of
/// a fifth of its half range, per twice the interval; none where it does not move (range at
/// most `still`, in x's unit). A command that cycles at the frequency of such an input
/// follows it: a forced response, not a limit cycle.
std::optional<double> input_oscillation_Hz(std::span<const double> t_s, std::span<const double> x,
                                           double from_s, double to_s, double still);

}  // namespace airsusp::metrics
