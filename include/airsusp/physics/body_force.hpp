#pragma once
/// External vertical forces on the body, e.g. the load transfer of a bend (thesis §5.1).

#include <vector>

namespace airsusp::physics {

/// A force F [N], positive up, applied from `start_s` until `end_s`.
struct ForcePulse {
  double start_s = 1.0;
  double end_s = 4.0;
  double force_N = -1920.0;
};

/// A sum of rectangular force pulses F_d(t) [N] on the body, positive up.
class BodyForce {
 public:
  BodyForce() = default;
  explicit BodyForce(std::vector<ForcePulse> pulses) : pulses_(std::move(pulses)) {}
  /// Force at time t [s], in N. A pulse holds on [start, end).
  double force_N(double t_s) const;
  /// Force at time t inside an integration segment that starts at `segment_start_s` and
  /// crosses no breakpoint: jumps take their right limit at the segment start, so the end
  /// point of a segment never sees the jump that opens the next one.
  double force_in_segment_N(double /*t_s*/, double segment_start_s) const {
    return force_N(segment_start_s);
  }
  /// Instants [s] where the force jumps, ascending.
  std::vector<double> breakpoints_s() const;
  bool empty() const { return pulses_.empty(); }
  const std::vector<ForcePulse>& pulses() const { return pulses_; }

 private:
  std::vector<ForcePulse> pulses_;
};

}  // namespace airsusp::physics
