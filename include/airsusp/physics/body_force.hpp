#pragma once
/// External vertical forces on the body, e.g. the load transfer of a bend (thesis §5.1).

#include <optional>
#include <utility>
#include <vector>

#include "airsusp/physics/interpolation.hpp"

namespace airsusp::physics {

/// A force F [N], positive up, applied from `start_s` until `end_s`: F on [start, end), else 0.
struct ForcePulse {
  double start_s = 1.0;
  double end_s = 4.0;
  double force_N = -1920.0;
};

/// A linear force ramp [N], positive up, from t0 = `start_s` to t1 = `end_s` [s]:
///   F(t) = 0                                        for t < t0,
///   F(t) = F0 + (F1 − F0) (t − t0)/(t1 − t0)        for t0 ≤ t < t1,
///   F(t) = F1 if `hold`, else 0                     for t ≥ t1,
/// with F0 = `from_N`, F1 = `to_N`. t1 = t0 is a step to F1 (or nothing, without hold).
/// F jumps at t0 when F0 ≠ 0 and at t1 without hold; its slope jumps at both.
struct ForceRamp {
  double start_s = 0.0;
  double end_s = 1.0;
  double from_N = 0.0;
  double to_N = 0.0;
  bool hold = true;
};

/// The external force on the body F_d(t) [N], positive up: the sum of rectangular pulses,
/// linear ramps and an optional tabulated force F_tab(t), interpolated by the monotone C¹
/// cubic of MonotoneCubic (PCHIP) through its samples and holding the first/last sample
/// value outside them.
class BodyForce {
 public:
  BodyForce() = default;
  explicit BodyForce(std::vector<ForcePulse> pulses) : pulses_(std::move(pulses)) {}

  /// Adds a pulse. Throws std::invalid_argument for non-finite values or end_s < start_s.
  void add_pulse(const ForcePulse& pulse);
  /// Adds a ramp. Throws std::invalid_argument for non-finite values or end_s < start_s.
  void add_ramp(const ForceRamp& ramp);
  /// Sets (replaces) the tabulated force: t_s strictly increasing [s], force_N [N], same size
  /// ≥ 2, all finite; otherwise throws std::invalid_argument naming the index and the values.
  void set_table(std::vector<double> t_s, std::vector<double> force_N);
  void clear_table() { table_.reset(); }

  /// Force at time t [s], in N. Pulses hold on [start, end); ramps as in ForceRamp.
  double force_N(double t_s) const;
  /// Force at time t inside an integration segment that starts at `segment_start_s` and
  /// crosses no breakpoint: jumps take their right limit at the segment start, so the end
  /// point of a segment never sees the jump that opens the next one. Pulses take their on/off
  /// state at the segment start; a ramp takes its piece (before, ramping, after) at the
  /// segment start and evaluates that piece's formula at t; the table (continuous) is
  /// evaluated at t.
  double force_in_segment_N(double t_s, double segment_start_s) const;
  /// Instants [s] where the force or its slope jumps, ascending: pulse and ramp corners and
  /// the first and last table times.
  std::vector<double> breakpoints_s() const;
  bool empty() const { return pulses_.empty() && ramps_.empty() && !table_.has_value(); }
  const std::vector<ForcePulse>& pulses() const { return pulses_; }
  const std::vector<ForceRamp>& ramps() const { return ramps_; }
  const std::optional<MonotoneCubic>& table() const { return table_; }

 private:
  std::vector<ForcePulse> pulses_;
  std::vector<ForceRamp> ramps_;
  std::optional<MonotoneCubic> table_;
};

}  // namespace airsusp::physics
