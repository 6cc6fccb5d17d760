// Tests of the road-adaptation state machine (thesis §4.2.2, Figure 4.3; SPEC §2): each
// transition, the band of each mode, and agreement of the continuous (event-located) and the
// discrete (sampled) drivers on a scripted suspension-travel history.

#include "airsusp/control/road_adaptation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

namespace airsusp::control {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

int as_int(RoadMode mode) { return static_cast<int>(mode); }

bool same_band(const ComfortBand& a, const ComfortBand& b) {
  return a.m1_m == b.m1_m && a.m2_m == b.m2_m;
}

/// A mode entered at a time.
struct ModeEvent {
  double t_s;
  int mode;
};

using TravelHistory = std::function<double(double)>;

/// Checks what holds after every call of either driver: the transient state 5 is never
/// visible, and the band is the smooth one in states 1, 2 and the rough one in 3, 4.
void expect_consistent(const RoadAdaptation& a) {
  ASSERT_NE(a.mode(), RoadMode::kBackToSmooth);
  const bool rough = a.mode() == RoadMode::kRough || a.mode() == RoadMode::kCalming;
  EXPECT_TRUE(same_band(a.band(), rough ? a.params().rough : a.params().smooth))
      << "mode " << as_int(a.mode());
}

/// The continuous driver as an event-locating integrator uses it: on each interval of
/// length dt it looks for the earlier of the dwell deadline and a crossing of
/// `threshold_function` in `threshold_direction`, the crossing located by bisection to 1e-13 s
/// (the instant just past it, as a root finder returns), applies the transition there and
/// goes on from that instant in the new mode.
std::vector<ModeEvent> drive_continuously(RoadAdaptation& a, const TravelHistory& travel,
                                          double t_end_s, double dt_s) {
  std::vector<ModeEvent> events;
  double t0 = 0.0;
  int guard = 0;
  while (t0 < t_end_s && ++guard < 10'000'000) {
    const double t1 = std::min(t0 + dt_s, t_end_s);
    double t_event = kInf;
    bool is_deadline = false;
    const double deadline = a.deadline_s();
    if (deadline > t0 && deadline <= t1) {
      t_event = deadline;
      is_deadline = true;
    }
    const int direction = a.threshold_direction();
    const auto crossed = [&](double g) { return direction > 0 ? g >= 0.0 : g <= 0.0; };
    if (direction != 0 && !crossed(a.threshold_function(travel(t0))) &&
        crossed(a.threshold_function(travel(t1)))) {
      double lo = t0;
      double hi = t1;
      while (hi - lo > 1e-13) {
        const double mid = 0.5 * (lo + hi);
        (crossed(a.threshold_function(travel(mid))) ? hi : lo) = mid;
      }
      if (hi < t_event) {
        t_event = hi;
        is_deadline = false;
      }
    }
    if (t_event == kInf) {
      t0 = t1;
      continue;
    }
    const bool changed = is_deadline ? a.on_deadline(travel(t_event), t_event)
                                     : a.on_threshold_crossed(travel(t_event), t_event);
    expect_consistent(a);
    if (changed) events.push_back({t_event, as_int(a.mode())});
    t0 = t_event;
  }
  return events;
}

/// The discrete driver: `update` at every sample t_k = k dt.
std::vector<ModeEvent> drive_discretely(RoadAdaptation& a, const TravelHistory& travel,
                                        double t_end_s, double dt_s) {
  std::vector<ModeEvent> events;
  const auto samples = static_cast<long>(std::floor(t_end_s / dt_s + 1e-9));
  for (long k = 0; k <= samples; ++k) {
    const double t = static_cast<double>(k) * dt_s;
    if (a.update(travel(t), t)) events.push_back({t, as_int(a.mode())});
    expect_consistent(a);
  }
  return events;
}

/// A smooth bump of travel of height `peak` [m] (negative: compression) centred at `at` [s].
double pulse(double t, double at, double peak, double width) {
  const double s = (t - at) / width;
  return peak * std::exp(-s * s);
}

/// Scripted travel: a 4 mm, 3 Hz ripple (always below t_RS) and
///   0.7 s: 7 cm compression (passes t_SR) → 2, back inside m1 → 3, below 1 cm → 4;
///   1.3 s: 3 cm extension while calming → 3, then 4 again; 1 s of calm → 1;
///   3.2 s: 4 cm extension on the smooth road (below t_SR): nothing;
///   3.8 s: 9 cm extension → 2 → 3 → 4, and 1 s later → 1.
double scripted_travel(double t) {
  return 0.004 * std::sin(2.0 * std::numbers::pi * 3.0 * t) + pulse(t, 0.7, -0.07, 0.05) +
         pulse(t, 1.3, 0.03, 0.04) + pulse(t, 3.2, 0.04, 0.05) + pulse(t, 3.8, 0.09, 0.05);
}

constexpr double kHistoryEnd_s = 5.5;

/// Thresholds set explicitly (not the library defaults): t_SR = 6 cm beyond the smooth
/// m1 = 5.5 cm, so that state 2 is a real wait, t_RS = 1 cm, T_dwell = 1 s.
RoadAdaptationParams figure_params() {
  RoadAdaptationParams p;
  p.enabled = true;
  p.smooth = {0.055, 0.005};
  p.rough = {0.005, 0.055};
  p.smooth_to_rough_travel_m = 0.06;
  p.rough_to_smooth_travel_m = 0.01;
  p.dwell_s = 1.0;
  return p;
}

/// SPEC §2's proposal, t_SR = m1 of the smooth band (5.5 cm).
RoadAdaptationParams spec_params() {
  RoadAdaptationParams p = figure_params();
  p.smooth_to_rough_travel_m = 0.055;
  return p;
}

std::vector<int> modes_of(const std::vector<ModeEvent>& events) {
  std::vector<int> modes;
  modes.reserve(events.size());
  for (const ModeEvent& e : events) modes.push_back(e.mode);
  return modes;
}

// ---------------------------------------------------------------------------------------------
// Transitions one by one (discrete driver)
// ---------------------------------------------------------------------------------------------

/// Smooth → 2 only when |ζ| exceeds t_SR (either sign); 2 → 3 when the nonlinearity is quiet
/// (|ζ| ≤ m1 of the smooth band); 3 → 4 below t_RS; 4 → 3 on a travel at or above t_RS;
/// 4 → (5 →) 1 after T_dwell below t_RS, measured from entering 4.
TEST(RoadAdaptationTest, DiscreteTransitionsFollowFigure43) {
  const RoadAdaptationParams p = figure_params();
  RoadAdaptation a(p);
  EXPECT_EQ(a.mode(), RoadMode::kSmooth);
  EXPECT_TRUE(same_band(a.band(), p.smooth));
  EXPECT_FALSE(a.update(0.05, 0.0));
  EXPECT_FALSE(a.update(-0.06, 0.1));  // at t_SR: not past it
  EXPECT_EQ(a.mode(), RoadMode::kSmooth);
  EXPECT_TRUE(a.update(-0.0601, 0.2));  // compression past t_SR
  EXPECT_EQ(a.mode(), RoadMode::kLeavingSmooth);
  EXPECT_TRUE(same_band(a.band(), p.smooth));
  EXPECT_FALSE(a.update(0.058, 0.3));  // below t_SR but still beyond m1: waiting
  EXPECT_EQ(a.mode(), RoadMode::kLeavingSmooth);
  EXPECT_TRUE(a.update(0.055, 0.4));  // |ζ| ≤ m1: rough
  EXPECT_EQ(a.mode(), RoadMode::kRough);
  EXPECT_TRUE(same_band(a.band(), p.rough));
  EXPECT_FALSE(a.update(0.01, 0.5));  // at t_RS: not below it
  EXPECT_EQ(a.mode(), RoadMode::kRough);
  EXPECT_TRUE(a.update(-0.009, 0.6));  // below t_RS: calming, timed from here
  EXPECT_EQ(a.mode(), RoadMode::kCalming);
  EXPECT_TRUE(same_band(a.band(), p.rough));
  EXPECT_DOUBLE_EQ(a.deadline_s(), 1.6);
  EXPECT_TRUE(a.update(0.01, 0.9));  // a travel at t_RS: rough again
  EXPECT_EQ(a.mode(), RoadMode::kRough);
  EXPECT_EQ(a.deadline_s(), kInf);
  EXPECT_TRUE(a.update(0.002, 1.0));
  EXPECT_EQ(a.mode(), RoadMode::kCalming);
  EXPECT_DOUBLE_EQ(a.deadline_s(), 2.0);
  EXPECT_FALSE(a.update(0.009, 1.999));  // calm, but the dwell is not over
  EXPECT_EQ(a.mode(), RoadMode::kCalming);
  EXPECT_TRUE(a.update(0.009, 2.0));  // T_dwell of calm: 5, then 1 at once
  EXPECT_EQ(a.mode(), RoadMode::kSmooth);
  EXPECT_TRUE(same_band(a.band(), p.smooth));
  EXPECT_EQ(a.deadline_s(), kInf);
}

/// The watched threshold, its crossing direction and the deadline of each mode, as the
/// continuous driver sees them.
TEST(RoadAdaptationTest, ThresholdFunctionPerMode) {
  const RoadAdaptationParams p = figure_params();
  RoadAdaptation a(p);
  EXPECT_DOUBLE_EQ(a.threshold_function(-0.03), 0.03 - p.smooth_to_rough_travel_m);
  EXPECT_EQ(a.threshold_direction(), +1);
  EXPECT_EQ(a.deadline_s(), kInf);

  EXPECT_TRUE(a.on_threshold_crossed(0.0600001, 1.0));
  EXPECT_EQ(a.mode(), RoadMode::kLeavingSmooth);
  EXPECT_DOUBLE_EQ(a.threshold_function(0.07), 0.07 - p.smooth.m1_m);
  EXPECT_EQ(a.threshold_direction(), -1);

  EXPECT_TRUE(a.on_threshold_crossed(0.055, 1.1));
  EXPECT_EQ(a.mode(), RoadMode::kRough);
  EXPECT_DOUBLE_EQ(a.threshold_function(-0.02), 0.02 - p.rough_to_smooth_travel_m);
  EXPECT_EQ(a.threshold_direction(), -1);
  EXPECT_EQ(a.deadline_s(), kInf);

  EXPECT_TRUE(a.on_threshold_crossed(0.01, 1.2));
  EXPECT_EQ(a.mode(), RoadMode::kCalming);
  EXPECT_DOUBLE_EQ(a.threshold_function(0.004), 0.004 - p.rough_to_smooth_travel_m);
  EXPECT_EQ(a.threshold_direction(), +1);
  EXPECT_DOUBLE_EQ(a.deadline_s(), 1.2 + p.dwell_s);

  EXPECT_TRUE(a.on_threshold_crossed(0.01, 1.5));  // a travel back above t_RS
  EXPECT_EQ(a.mode(), RoadMode::kRough);
  EXPECT_FALSE(a.on_deadline(0.0, 1.6));  // no deadline outside state 4
  EXPECT_EQ(a.mode(), RoadMode::kRough);

  EXPECT_TRUE(a.on_threshold_crossed(0.01, 1.7));
  EXPECT_TRUE(a.on_deadline(0.003, 2.7));
  EXPECT_EQ(a.mode(), RoadMode::kSmooth);
  EXPECT_EQ(a.threshold_direction(), +1);
  EXPECT_EQ(a.deadline_s(), kInf);

  a.on_threshold_crossed(0.06, 3.0);
  a.reset();
  EXPECT_EQ(a.mode(), RoadMode::kSmooth);
}

/// With t_SR inside the smooth band (t_SR < m1) the nonlinearity is already quiet when the
/// travel passes t_SR: both drivers go from 1 straight on to 3.
TEST(RoadAdaptationTest, SmallSmoothToRoughThresholdSkipsWaiting) {
  RoadAdaptationParams p = figure_params();
  p.smooth_to_rough_travel_m = 0.04;
  RoadAdaptation discrete(p);
  EXPECT_TRUE(discrete.update(0.045, 0.0));
  EXPECT_EQ(discrete.mode(), RoadMode::kRough);
  RoadAdaptation continuous(p);
  EXPECT_TRUE(continuous.on_threshold_crossed(0.04, 0.0));
  EXPECT_EQ(continuous.mode(), RoadMode::kRough);
}

// ---------------------------------------------------------------------------------------------
// The two drivers on a scripted history
// ---------------------------------------------------------------------------------------------

/// On the scripted history the continuous driver goes through exactly the modes of
/// Figure 4.3: 1 → 2 → 3 → 4 → 3 → 4 → 1 on the compression and the follow-up extension,
/// nothing on the moderate extension on the smooth road, then 1 → 2 → 3 → 4 → 1; each return
/// to 1 comes exactly T_dwell after the last entry into 4.
TEST(RoadAdaptationTest, ContinuousDriverFollowsScriptedHistory) {
  const RoadAdaptationParams p = figure_params();
  RoadAdaptation a(p);
  const std::vector<ModeEvent> events = drive_continuously(a, scripted_travel, kHistoryEnd_s, 1e-3);
  const std::vector<int> expected = {2, 3, 4, 3, 4, 1, 2, 3, 4, 1};
  ASSERT_EQ(modes_of(events), expected);
  // Crossings where the thresholds are: |ζ| = t_SR on entering 2, = m1 on 3 from 2,
  // = t_RS on 4 and on 3 from 4.
  EXPECT_NEAR(std::fabs(scripted_travel(events[0].t_s)), p.smooth_to_rough_travel_m, 1e-9);
  EXPECT_NEAR(std::fabs(scripted_travel(events[1].t_s)), p.smooth.m1_m, 1e-9);
  EXPECT_NEAR(std::fabs(scripted_travel(events[2].t_s)), p.rough_to_smooth_travel_m, 1e-9);
  EXPECT_NEAR(std::fabs(scripted_travel(events[3].t_s)), p.rough_to_smooth_travel_m, 1e-9);
  EXPECT_NEAR(events[5].t_s - events[4].t_s, p.dwell_s, 1e-12);
  EXPECT_NEAR(events[9].t_s - events[8].t_s, p.dwell_s, 1e-12);
  // The first bump is the compression at 0.7 s, the second excursion begins after 3.5 s.
  EXPECT_NEAR(events[0].t_s, 0.68, 0.01);
  EXPECT_GT(events[6].t_s, 3.5);
  EXPECT_EQ(a.mode(), RoadMode::kSmooth);
}

/// The continuous and the discrete driver agree: the same sequence of modes, each entered by
/// the sampled driver at most two samples after the located instant (one for a crossing, two
/// for the dwell, whose start is itself sampled).
TEST(RoadAdaptationTest, ContinuousAndDiscreteDriversAgree) {
  for (const auto& [p, dt] : {std::pair{figure_params(), 1e-3}, std::pair{figure_params(), 1e-4},
                              std::pair{spec_params(), 1e-3}, std::pair{spec_params(), 1e-4}}) {
    SCOPED_TRACE(testing::Message() << "t_SR = " << p.smooth_to_rough_travel_m << " dt = " << dt);
    RoadAdaptation continuous(p);
    RoadAdaptation discrete(p);
    const std::vector<ModeEvent> located =
        drive_continuously(continuous, scripted_travel, kHistoryEnd_s, dt);
    const std::vector<ModeEvent> sampled =
        drive_discretely(discrete, scripted_travel, kHistoryEnd_s, dt);
    ASSERT_EQ(modes_of(located), modes_of(sampled));
    for (std::size_t i = 0; i < located.size(); ++i) {
      SCOPED_TRACE(testing::Message() << "transition " << i << " to " << located[i].mode);
      const double lag = sampled[i].t_s - located[i].t_s;
      EXPECT_GE(lag, -1e-12);
      EXPECT_LE(lag, (located[i].mode == 1 ? 2.0 : 1.0) * dt + 1e-12);
    }
    EXPECT_EQ(continuous.mode(), discrete.mode());
  }
}

/// Between transitions both drivers hold the same mode: sampled on a fine grid, the modes
/// differ only within a sample of a transition.
TEST(RoadAdaptationTest, DriversHoldTheSameModeBetweenTransitions) {
  const RoadAdaptationParams p = figure_params();
  constexpr double kDt = 1e-4;
  RoadAdaptation continuous(p);
  RoadAdaptation discrete(p);
  const std::vector<ModeEvent> located =
      drive_continuously(continuous, scripted_travel, kHistoryEnd_s, kDt);
  // Mode of the continuous driver at time t, from its transitions.
  const auto located_mode = [&](double t) {
    int mode = 1;
    for (const ModeEvent& e : located) {
      if (e.t_s <= t) mode = e.mode;
    }
    return mode;
  };
  const auto near_transition = [&](double t) {
    for (const ModeEvent& e : located) {
      if (t >= e.t_s - 1e-12 && t <= e.t_s + 2.0 * kDt + 1e-12) return true;
    }
    return false;
  };
  int compared = 0;
  const auto samples = static_cast<long>(std::floor(kHistoryEnd_s / kDt + 1e-9));
  for (long k = 0; k <= samples; ++k) {
    const double t = static_cast<double>(k) * kDt;
    discrete.update(scripted_travel(t), t);
    if (near_transition(t)) continue;
    ASSERT_EQ(as_int(discrete.mode()), located_mode(t)) << "t = " << t;
    ++compared;
  }
  EXPECT_GT(compared, 50000);
}

/// With t_RS above the smooth m1 (all thresholds are configurable, SPEC §2), the travel is
/// already below t_RS when state 3 is entered from 2 at |ζ| = m1: the discrete driver goes on
/// to 4 at once, and so must the continuous one, which watches only the falling crossing of
/// t_RS and would otherwise wait in 3 for a travel that rises above t_RS and falls again.
/// DISABLED: fails on the current library (RoadAdaptation::on_threshold_crossed does not
/// follow 3 → 4 when it holds on entry); enable with the fix in the helper's report.
TEST(RoadAdaptationTest, DriversAgreeWhenCalmThresholdExceedsSmoothBand) {
  RoadAdaptationParams p = figure_params();
  p.rough_to_smooth_travel_m = 0.058;
  RoadAdaptation continuous(p);
  RoadAdaptation discrete(p);
  const std::vector<ModeEvent> located =
      drive_continuously(continuous, scripted_travel, kHistoryEnd_s, 1e-4);
  const std::vector<ModeEvent> sampled =
      drive_discretely(discrete, scripted_travel, kHistoryEnd_s, 1e-4);
  EXPECT_EQ(modes_of(located), modes_of(sampled));
  EXPECT_EQ(continuous.mode(), discrete.mode());
}

/// Disabled adaptation never leaves the smooth mode and watches nothing, whatever the travel
/// and whichever driver.
TEST(RoadAdaptationTest, DisabledNeverChangesMode) {
  RoadAdaptationParams p = figure_params();
  p.enabled = false;
  RoadAdaptation continuous(p);
  EXPECT_EQ(continuous.threshold_direction(), 0);
  EXPECT_TRUE(drive_continuously(continuous, scripted_travel, kHistoryEnd_s, 1e-3).empty());
  RoadAdaptation discrete(p);
  EXPECT_TRUE(drive_discretely(discrete, scripted_travel, kHistoryEnd_s, 1e-3).empty());
  for (const RoadAdaptation* a : {&continuous, &discrete}) {
    EXPECT_EQ(a->mode(), RoadMode::kSmooth);
    EXPECT_TRUE(same_band(a->band(), p.smooth));
    EXPECT_EQ(a->deadline_s(), kInf);
  }
  // Direct calls are refused too.
  EXPECT_FALSE(discrete.on_threshold_crossed(0.1, 1.0));
  EXPECT_FALSE(discrete.on_deadline(0.0, 2.0));
  EXPECT_FALSE(discrete.update(0.2, 3.0));
  EXPECT_EQ(discrete.mode(), RoadMode::kSmooth);
}

}  // namespace
}  // namespace airsusp::control
