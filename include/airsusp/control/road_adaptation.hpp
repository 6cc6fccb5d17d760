#pragma once
/// Road adaptation of the comfort band (thesis §4.2.2, Figure 4.3; SPEC §2).
///
/// Five states: 1 smooth; 2 travel passed t_SR, waiting for the nonlinearity to go quiet
/// (|ζ| ≤ m1); 3 rough; 4 travel below t_RS, timing; 5 stayed below t_RS for T_dwell, which
/// restores the smooth band and returns to 1 at once. A travel above t_RS in 4 returns to 3.
/// States 1 and 2 use the smooth band, 3 and 4 the rough one.

#include <cstdint>

#include "airsusp/control/comfort_band.hpp"

namespace airsusp::control {

enum class RoadMode : std::uint8_t {
  kSmooth = 1,
  kLeavingSmooth = 2,
  kRough = 3,
  kCalming = 4,
  kBackToSmooth = 5,
};

struct RoadAdaptationParams {
  bool enabled = true;
  ComfortBand smooth{0.055, 0.005};  ///< (m1, m2) on smooth roads (Table B.1)
  ComfortBand rough{0.005, 0.055};   ///< (m1, m2) on rough roads (SPEC §2 default)
  /// t_SR. SPEC §2 proposes 0.055 m (= m1_smooth); we take m1 + m2 of the smooth band, where
  /// the travel weight φ_m reaches 1: test 2's compression peak (55.5 mm) grazes 55 mm, and
  /// a 5 cm bump, the thesis' smooth-road case, must not switch the road to rough (the
  /// reference of SPEC §4 stays smooth). See docs/model.md, "Road adaptation".
  double smooth_to_rough_travel_m = 0.060;
  double rough_to_smooth_travel_m = 0.01;  ///< t_RS
  double dwell_s = 1.0;                    ///< T_dwell below t_RS before smooth again
};

/// The state machine. It can be driven in two ways that agree: continuously, by an
/// integrator that locates `threshold_function` crossings and calls `on_threshold_crossed`,
/// and the dwell deadline by `on_deadline`; or in discrete time by `update` at each sample.
class RoadAdaptation {
 public:
  explicit RoadAdaptation(const RoadAdaptationParams& params) : params_(params) {}

  RoadMode mode() const noexcept { return mode_; }
  const RoadAdaptationParams& params() const noexcept { return params_; }

  /// The comfort band of the current mode.
  const ComfortBand& band() const noexcept {
    return (mode_ == RoadMode::kRough || mode_ == RoadMode::kCalming) ? params_.rough
                                                                      : params_.smooth;
  }

  /// g(ζ) = |ζ| − threshold of the current mode; the transition is due when g crosses zero
  /// in `threshold_direction()` (+1 rising, −1 falling; 0 when no threshold is watched).
  double threshold_function(double travel_m) const noexcept;
  int threshold_direction() const noexcept;

  /// The instant [s] at which the dwell ends in state 4, or +inf.
  double deadline_s() const noexcept;

  /// Transitions of a located crossing at time t. Returns true when the mode changed.
  bool on_threshold_crossed(double travel_m, double t_s) noexcept;
  /// Transition at the dwell deadline. Returns true when the mode changed.
  bool on_deadline(double travel_m, double t_s) noexcept;

  /// Discrete-time driver: applies every transition whose condition holds at (ζ, t).
  /// Returns true when the mode changed.
  bool update(double travel_m, double t_s) noexcept;

  void reset() noexcept {
    mode_ = RoadMode::kSmooth;
    calm_since_s_ = 0.0;
  }

 private:
  void enter(RoadMode mode, double t_s) noexcept;
  /// Applies the transitions that hold at once on entering a state (e.g. 5 → 1).
  void settle(double travel_m, double t_s) noexcept;

  RoadAdaptationParams params_;
  RoadMode mode_ = RoadMode::kSmooth;
  double calm_since_s_ = 0.0;
};

}  // namespace airsusp::control
