// Run metrics on hand-built traces with known answers, and on the thesis' test 2.

#include "airsusp/metrics/run_metrics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "airsusp/experiments/thesis_tests.hpp"
#include "airsusp/metrics/iso2631.hpp"

namespace airsusp::metrics {
namespace {

using sim::SuspensionSystem;

constexpr double kPi = std::numbers::pi;
constexpr double kTableA1WheelLoad_N = (290.0 + 59.0) * 9.81;

using Signals = std::map<std::string, double>;

/// A run whose trace holds the columns of `sim::trace_columns(system)` at the times given,
/// each column from `signals(t)` (zero where it names none).
sim::RunResult synthetic_run(SuspensionSystem system, const std::vector<double>& times,
                             const std::function<Signals(double)>& signals) {
  sim::RunResult r;
  r.system = system;
  r.t_end_s = times.back();
  const std::vector<std::string> names = sim::trace_columns(system);
  r.trace = sim::Trace(names);
  for (double t : times) {
    Signals s = signals(t);
    s["t_s"] = t;
    std::vector<double> row(names.size(), 0.0);
    for (std::size_t i = 0; i < names.size(); ++i) {
      const auto it = s.find(names[i]);
      if (it != s.end()) row[i] = it->second;
    }
    r.trace.append(row);
  }
  return r;
}

/// t = i / rate for i = 0 … duration · rate.
std::vector<double> grid(double duration_s, double rate_Hz = 1000.0) {
  std::vector<double> t;
  const auto n = static_cast<long>(std::llround(duration_s * rate_Hz));
  for (long i = 0; i <= n; ++i) t.push_back(static_cast<double>(i) / rate_Hz);
  return t;
}

TEST(RunMetrics, LoadRatioAndRmsOfARampOfTyreLoad) {
  // F falls linearly from 0 to −2 W over 1 s (a two-way tyre's load; the figures take the
  // trace as it is).
  const auto run = synthetic_run(SuspensionSystem::kPassive, grid(1.0), [](double t) {
    return Signals{{"tyre_force_N", -2.0 * kTableA1WheelLoad_N * t}};
  });
  const RunMetrics m = compute_metrics(run);  // Table A.1 context
  EXPECT_NEAR(m.max_dynamic_load_ratio, 2.0, 1e-12);
  EXPECT_NEAR(m.max_abs_tyre_force_N, 2.0 * kTableA1WheelLoad_N, 1e-9);
  // RMS of a ramp from 0 to F1: F1 / √3 (trapezoidal rule, error (dt)² / 6 relative).
  EXPECT_NEAR(m.rms_tyre_force_N / (2.0 * kTableA1WheelLoad_N / std::sqrt(3.0)), 1.0, 1e-6);
  // Contact is the run's events', not the trace's: none here.
  EXPECT_EQ(m.time_lost_contact_s, 0.0);
  EXPECT_EQ(m.contact_losses, 0);
  EXPECT_FALSE(m.first_contact_loss_s);
  MetricsContext heavy = table_a1_metrics_context();
  heavy.static_wheel_load_N = 2.0 * kTableA1WheelLoad_N;
  EXPECT_NEAR(compute_metrics(run, heavy).max_dynamic_load_ratio, 1.0, 1e-12);
}

/// The time off the road is the sum of the flights between the run's contact events, exact
/// (not on the 1 kHz grid), a flight still going at the end counted to t_end; the warning
/// gives the longest flight, the number of flights and their sum.
TEST(RunMetrics, LostContactIsTheRunsEventsExactly) {
  auto run = synthetic_run(SuspensionSystem::kPassive, grid(3.0), [](double) { return Signals{}; });
  run.contact_changes = {{1.31, false}, {1.322, true}, {2.0, false},
                         {2.008, true}, {2.5, false},  {2.505, true}};
  RunMetrics m = compute_metrics(run);
  EXPECT_NEAR(m.time_lost_contact_s, 0.025, 1e-15);
  EXPECT_EQ(m.contact_losses, 3);
  ASSERT_TRUE(m.first_contact_loss_s);
  EXPECT_EQ(*m.first_contact_loss_s, 1.31);
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_EQ(m.warnings[0], "tyre off the road for 12 ms from 1.31 s (3 times, 25 ms in all)");
  // Off the road at the end: counted to t_end = 3 s; one flight alone has no count.
  run.contact_changes = {{2.9, false}};
  m = compute_metrics(run);
  EXPECT_NEAR(m.time_lost_contact_s, 0.1, 1e-12);
  EXPECT_EQ(m.contact_losses, 1);
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_EQ(m.warnings[0], "tyre off the road for 100 ms from 2.90 s");
}

TEST(RunMetrics, StrokeUseIsThePeakOverTheAvailableStroke) {
  const auto run = synthetic_run(SuspensionSystem::kPassive, grid(1.0), [](double t) {
    return Signals{
        {"travel_m", t < 0.5 ? 0.02 * std::sin(2.0 * kPi * t) : 0.05 * std::sin(2.0 * kPi * t)}};
  });
  MetricsContext c = table_a1_metrics_context();
  c.stroke_extension_m = 0.08;
  c.stroke_compression_m = 0.1;
  const RunMetrics m = compute_metrics(run, c);
  EXPECT_NEAR(m.max_travel_m, 0.02, 1e-12);
  EXPECT_NEAR(m.min_travel_m, -0.05, 1e-12);
  EXPECT_NEAR(m.stroke_used_extension, 0.25, 1e-12);
  EXPECT_NEAR(m.stroke_used_compression, 0.5, 1e-12);
  // Travel that never extends uses no extension stroke.
  const auto down = synthetic_run(SuspensionSystem::kPassive, grid(0.1), [](double t) {
    return Signals{{"travel_m", -t}};
  });
  EXPECT_EQ(compute_metrics(down).stroke_used_extension, 0.0);
  EXPECT_NEAR(compute_metrics(down).stroke_used_compression, 1.0, 1e-12);
}

TEST(RunMetrics, AirMassUsedAndVentedIntegrateTheMassFlow) {
  // ṁ = Q sin 2πt over 3 s, the valve opening the supply while air flows in and the
  // atmosphere while it flows out: Q / π in and Q / π out in each period.
  const double q = 2.0e-3;
  const auto run = synthetic_run(SuspensionSystem::kActive, grid(3.0), [&](double t) {
    const double s = std::sin(2.0 * kPi * t);
    return Signals{{"mass_flow_kg_s", q * s}, {"valve_V", 2.0 * s}, {"pressure_Pa_abs", 5e5}};
  });
  const RunMetrics m = compute_metrics(run);
  ASSERT_TRUE(m.air_mass_used_kg && m.air_mass_vented_kg && m.air_mass_returned_kg);
  EXPECT_NEAR(*m.air_mass_used_kg, 3.0 * q / kPi, 1e-5 * q);
  EXPECT_NEAR(*m.air_mass_vented_kg, 3.0 * q / kPi, 1e-5 * q);
  EXPECT_EQ(*m.air_mass_returned_kg, 0.0);
  EXPECT_EQ(*m.air_mass_from_atmosphere_kg, 0.0);
  // A constant inflow: Q T exactly.
  const auto steady = synthetic_run(SuspensionSystem::kActive, grid(0.5), [&](double) {
    return Signals{{"mass_flow_kg_s", q}, {"pressure_Pa_abs", 5e5}};
  });
  EXPECT_NEAR(*compute_metrics(steady).air_mass_used_kg, 0.5 * q, 1e-15);
  EXPECT_EQ(*compute_metrics(steady).air_mass_vented_kg, 0.0);
}

/// With the spring above the supply's pressure (P > Ps) and the supply path open (u > 0),
/// the air flows back into the supply: it is returned, not vented. Over 2 s: charging at Q
/// for 0.5 s, returning at Q for 0.5 s (valve still > 0), venting at Q for 0.5 s (valve < 0),
/// and drawing air in through the vent (P < Patm) at Q for 0.5 s. The vented mass is the
/// same as without the return.
TEST(RunMetrics, AirReturnedToTheSupplyIsNotVented) {
  const double q = 1.0e-3;
  const auto phases = [&](bool with_return) {
    return [=](double t) {
      if (t < 0.5)
        return Signals{{"mass_flow_kg_s", q}, {"valve_V", 3.0}, {"pressure_Pa_abs", 5e5}};
      if (t < 1.0) {
        return Signals{{"mass_flow_kg_s", with_return ? -q : 0.0},
                       {"valve_V", 3.0},
                       {"pressure_Pa_abs", 10.5e5}};
      }
      if (t < 1.5)
        return Signals{{"mass_flow_kg_s", -q}, {"valve_V", -3.0}, {"pressure_Pa_abs", 5e5}};
      return Signals{{"mass_flow_kg_s", q}, {"valve_V", -3.0}, {"pressure_Pa_abs", 0.9e5}};
    };
  };
  // Samples off the phase boundaries (t = (i + ½) ms), so that each phase is a plateau.
  std::vector<double> t;
  for (int i = 0; i < 2000; ++i) t.push_back((i + 0.5) * 1e-3);
  const RunMetrics m = compute_metrics(synthetic_run(SuspensionSystem::kActive, t, phases(true)));
  const RunMetrics without =
      compute_metrics(synthetic_run(SuspensionSystem::kActive, t, phases(false)));
  // Each plateau ∫ over 0.5 s less the half interval at the trace's ends, and the boundary
  // intervals split at the flow's zero crossing or between the paths.
  EXPECT_NEAR(*m.air_mass_used_kg, 0.5 * q, 1e-3 * q);
  EXPECT_NEAR(*m.air_mass_returned_kg, 0.5 * q, 1e-3 * q);
  EXPECT_NEAR(*m.air_mass_vented_kg, 0.5 * q, 1e-3 * q);
  EXPECT_NEAR(*m.air_mass_from_atmosphere_kg, 0.5 * q, 1e-3 * q);
  EXPECT_EQ(*without.air_mass_returned_kg, 0.0);
  EXPECT_DOUBLE_EQ(*m.air_mass_vented_kg, *without.air_mass_vented_kg);
}

/// The time at the command limit counts a law that clips its own command (request and
/// command both at ±umax), which a count of the request beyond umax alone missed.
TEST(RunMetrics, TimeSaturatedCountsALawThatClipsItsOwnCommand) {
  const auto run = synthetic_run(SuspensionSystem::kActive, grid(2.0), [](double t) {
    const double u = std::clamp(10.0 * std::sin(2.0 * kPi * t), -5.0, 5.0);
    return Signals{{"u_V", u}, {"u_request_V", u}, {"pressure_Pa_abs", 5e5}};
  });
  const RunMetrics m = compute_metrics(run);
  ASSERT_TRUE(m.time_saturated_s);
  // Within two samples a stretch at the limit (its partial intervals at either end).
  EXPECT_NEAR(*m.time_saturated_s, 2.0 * 2.0 / 3.0, 4 * 2e-3);
  ASSERT_FALSE(m.warnings.empty());
  EXPECT_EQ(m.warnings.back().rfind("command at or beyond its limit ±5 V for 1.33 s", 0), 0u)
      << m.warnings.back();
}

TEST(RunMetrics, TimeSaturatedIsTheTimeWithTheCommandBeyondUmax) {
  // u = 10 sin 2πt V with umax = 5 V: |sin| > 1/2 for two thirds of each period.
  const auto run = synthetic_run(SuspensionSystem::kActive, grid(2.0), [](double t) {
    return Signals{{"u_V", 10.0 * std::sin(2.0 * kPi * t)},
                   {"u_request_V", 10.0 * std::sin(2.0 * kPi * t)},
                   {"pressure_Pa_abs", 5e5}};
  });
  const RunMetrics m = compute_metrics(run);
  ASSERT_TRUE(m.time_saturated_s);
  EXPECT_NEAR(*m.time_saturated_s, 2.0 * 2.0 / 3.0, 1e-5);
  MetricsContext wide = table_a1_metrics_context();
  wide.max_command_V = 10.0;
  EXPECT_EQ(*compute_metrics(run, wide).time_saturated_s, 0.0);
}

TEST(RunMetrics, CommandReversalsPerSecond) {
  // 7 Hz over 2 s: 27 reversals, 13.5 per second; ±0.04 V chatter (under 1 % of umax) none.
  const auto run = synthetic_run(SuspensionSystem::kActive, grid(2.0), [](double t) {
    return Signals{{"u_V", 3.0 * std::sin(2.0 * kPi * 7.0 * t)}, {"pressure_Pa_abs", 5e5}};
  });
  EXPECT_NEAR(*compute_metrics(run).command_reversals_per_s, 13.5, 1e-12);
  const auto chatter = synthetic_run(SuspensionSystem::kActive, grid(2.0), [](double t) {
    return Signals{{"u_V", 0.04 * std::sin(2.0 * kPi * 100.0 * t)}, {"pressure_Pa_abs", 5e5}};
  });
  EXPECT_EQ(*compute_metrics(chatter).command_reversals_per_s, 0.0);
}

/// The unweighted RMS above 20 Hz of a sum of two sines, 1 m/s² at 5 Hz and 0.3 m/s² at
/// 50 Hz: the 50 Hz sine's 0.3 / √2 through |H(50 Hz)| = 0.99967, the 5 Hz one's leak
/// through |H(5 Hz)| = 1/256, and the filter's start from rest (under 0.2 % over 20 s).
TEST(RunMetrics, RmsAbove20HzOfTwoSinesBelowAndAboveIt) {
  const auto run = synthetic_run(SuspensionSystem::kPassive, grid(20.0), [](double t) {
    return Signals{
        {"body_accel_m_s2", std::sin(2.0 * kPi * 5.0 * t) + 0.3 * std::sin(2.0 * kPi * 50.0 * t)}};
  });
  const RunMetrics m = compute_metrics(run);
  ASSERT_TRUE(m.rms_body_accel_above_20Hz_m_s2);
  const double h50 = 1.0 / std::sqrt(1.0 + std::pow(20.0 / 50.0, 8));
  const double h5 = 1.0 / std::sqrt(1.0 + std::pow(20.0 / 5.0, 8));
  const double expected = std::sqrt(std::pow(0.3 * h50, 2) + std::pow(h5, 2)) / std::sqrt(2.0);
  EXPECT_NEAR(*m.rms_body_accel_above_20Hz_m_s2 / expected, 1.0, 2e-3);
  // Wk hides most of it: the same acceleration weighted is dominated by the 5 Hz sine.
  EXPECT_GT(*m.weighted_rms_body_accel_m_s2, 2.0 * *m.rms_body_accel_above_20Hz_m_s2);
  // The 5 Hz sine alone: only its leak.
  const auto low = synthetic_run(SuspensionSystem::kPassive, grid(20.0), [](double t) {
    return Signals{{"body_accel_m_s2", std::sin(2.0 * kPi * 5.0 * t)}};
  });
  EXPECT_LT(*compute_metrics(low).rms_body_accel_above_20Hz_m_s2, 0.01);
}

/// The final 1.5 s: the RMS acceleration and the largest |u| of its samples, settled when the
/// RMS is below 0.02 m/s² and |u| stays below 98 % of umax.
TEST(RunMetrics, FinalWindowJudgesTheSettling) {
  const auto signals = [](double u_late) {
    return [=](double t) {
      const bool late = t >= 2.0;
      return Signals{{"body_accel_m_s2", (late ? 0.02 : 1.0) * std::sin(2.0 * kPi * 4.0 * t)},
                     {"u_V", late ? u_late * std::sin(2.0 * kPi * 4.0 * t) : 5.0},
                     {"pressure_Pa_abs", 5e5}};
    };
  };
  const RunMetrics quiet =
      compute_metrics(synthetic_run(SuspensionSystem::kActive, grid(3.5), signals(0.5)));
  EXPECT_EQ(quiet.final_window.window_s, 1.5);
  EXPECT_NEAR(quiet.final_window.rms_body_accel_m_s2, 0.02 / std::sqrt(2.0), 1e-6);
  ASSERT_TRUE(quiet.final_window.max_abs_u_V);
  EXPECT_NEAR(*quiet.final_window.max_abs_u_V, 0.5, 1e-4);  // the peak between samples
  EXPECT_TRUE(quiet.final_window.settled);
  // A command that comes within 2 % of umax in the window: not settled.
  const RunMetrics busy =
      compute_metrics(synthetic_run(SuspensionSystem::kActive, grid(3.5), signals(4.95)));
  EXPECT_FALSE(busy.final_window.settled);
  // A run shorter than the window: its whole trace; passive: no command.
  const auto short_run = synthetic_run(SuspensionSystem::kPassive, grid(1.0), [](double t) {
    return Signals{{"body_accel_m_s2", 0.1 * std::sin(2.0 * kPi * 4.0 * t)}};
  });
  const RunMetrics s = compute_metrics(short_run);
  EXPECT_EQ(s.final_window.window_s, 1.0);
  EXPECT_NEAR(s.final_window.rms_body_accel_m_s2, 0.1 / std::sqrt(2.0), 1e-6);
  EXPECT_FALSE(s.final_window.max_abs_u_V);
  EXPECT_FALSE(s.final_window.settled);
}

/// A limit cycle in the command becomes a figure and a warning; the same command without it
/// has neither.
TEST(RunMetrics, ALimitCycleOfTheCommandIsWarnedOf) {
  const auto run = synthetic_run(SuspensionSystem::kActive, grid(3.0), [](double t) {
    const double u =
        t >= 0.9 ? std::clamp(8.0 * std::sin(2.0 * kPi * 52.0 * (t - 0.9)), -5.0, 5.0) : 0.0;
    return Signals{{"u_V", u}, {"u_request_V", u}, {"pressure_Pa_abs", 5e5}};
  });
  const RunMetrics m = compute_metrics(run);
  ASSERT_TRUE(m.limit_cycle);
  EXPECT_NEAR(m.limit_cycle->frequency_Hz, 52.0, 0.5);
  ASSERT_FALSE(m.warnings.empty());
  EXPECT_EQ(m.warnings.front().rfind("limit cycle of the command at 52 Hz from 0.90 s", 0), 0u)
      << m.warnings.front();
  const auto calm = synthetic_run(SuspensionSystem::kActive, grid(3.0), [](double t) {
    return Signals{{"u_V", 1.5 * std::sin(2.0 * kPi * 1.5 * t)}, {"pressure_Pa_abs", 5e5}};
  });
  const RunMetrics c = compute_metrics(calm);
  EXPECT_FALSE(c.limit_cycle);
  EXPECT_TRUE(c.warnings.empty());
}

TEST(RunMetrics, ACommandThatFollowsAnOscillatingRoadIsNoLimitCycle) {
  // The same 20 Hz swing of the command, once on a flat road (a limit cycle of the loop) and
  // once on a road that oscillates at 20 Hz (a forced response: the law follows the road).
  auto with_road = [](double road_amplitude_m) {
    return synthetic_run(SuspensionSystem::kActive, grid(3.0), [=](double t) {
      const double u = 3.0 * std::sin(2.0 * kPi * 20.0 * t);
      return Signals{{"u_V", u},
                     {"u_request_V", u},
                     {"pressure_Pa_abs", 5e5},
                     {"road_m", road_amplitude_m * std::sin(2.0 * kPi * 20.0 * t + 0.3)}};
    });
  };
  const RunMetrics free = compute_metrics(with_road(0.0));
  ASSERT_TRUE(free.limit_cycle);
  EXPECT_NEAR(free.limit_cycle->frequency_Hz, 20.0, 0.5);
  const RunMetrics forced = compute_metrics(with_road(0.003));
  EXPECT_FALSE(forced.limit_cycle);
  for (const std::string& w : forced.warnings) {
    EXPECT_EQ(w.find("limit cycle"), std::string::npos) << w;
  }
  // A road at another frequency forces nothing at 20 Hz.
  const auto other = synthetic_run(SuspensionSystem::kActive, grid(3.0), [](double t) {
    const double u = 3.0 * std::sin(2.0 * kPi * 20.0 * t);
    return Signals{
        {"u_V", u}, {"pressure_Pa_abs", 5e5}, {"road_m", 0.003 * std::sin(2.0 * kPi * 3.0 * t)}};
  });
  EXPECT_TRUE(compute_metrics(other).limit_cycle);
}

TEST(RunMetrics, ARunShorterThanTheWindowOrEndedEarlyHasNotSettled) {
  const auto still = [](double duration_s, sim::RunStatus status) {
    sim::RunResult r = synthetic_run(SuspensionSystem::kActive, grid(duration_s), [](double) {
      return Signals{{"pressure_Pa_abs", 5e5}};
    });
    r.status = status;
    return compute_metrics(r);
  };
  EXPECT_TRUE(still(2.0, sim::RunStatus::kOk).final_window.settled);
  const RunMetrics short_run = still(0.3, sim::RunStatus::kOk);
  EXPECT_NEAR(short_run.final_window.window_s, 0.3, 1e-12);
  EXPECT_FALSE(short_run.final_window.settled) << "0.3 s say nothing of settling";
  EXPECT_FALSE(still(2.0, sim::RunStatus::kActuatorLimit).final_window.settled);
}

TEST(RunMetrics, PassiveRunsHaveNoActuatorFigures) {
  const auto run = synthetic_run(SuspensionSystem::kPassive, grid(0.2), [](double t) {
    return Signals{{"body_accel_m_s2", t}};
  });
  const RunMetrics m = compute_metrics(run);
  EXPECT_FALSE(m.time_saturated_s);
  EXPECT_FALSE(m.air_mass_used_kg);
  EXPECT_FALSE(m.air_mass_returned_kg);
  EXPECT_FALSE(m.air_mass_vented_kg);
  EXPECT_FALSE(m.command_reversals_per_s);
  EXPECT_FALSE(m.limit_cycle);
  EXPECT_FALSE(m.u_min_V);
}

TEST(RunMetrics, ComfortFiguresAreThoseOfTheBodyAcceleration) {
  const auto accel = [](double t) { return 1.2 * std::sin(2.0 * kPi * 5.0 * t); };
  const std::vector<double> t = grid(20.0);
  const auto run = synthetic_run(SuspensionSystem::kPassive, t, [&](double time) {
    return Signals{{"body_accel_m_s2", accel(time)}};
  });
  std::vector<double> a(t.size());
  std::transform(t.begin(), t.end(), a.begin(), accel);
  const ComfortFigures c = comfort_figures(a, 1000.0);
  const RunMetrics m = compute_metrics(run);
  ASSERT_TRUE(m.weighted_rms_body_accel_m_s2 && m.crest_factor && m.vdv_m_s1_75 && m.comfort_band);
  EXPECT_DOUBLE_EQ(*m.weighted_rms_body_accel_m_s2, c.weighted_rms_m_s2);
  EXPECT_DOUBLE_EQ(*m.crest_factor, c.crest_factor);
  EXPECT_DOUBLE_EQ(*m.vdv_m_s1_75, c.vdv_m_s1_75);
  EXPECT_EQ(*m.comfort_band, c.comfort_band);
  EXPECT_NEAR(*m.weighted_rms_body_accel_m_s2, std::abs(wk_response(5.0)) * 1.2 / std::sqrt(2.0),
              0.005);
}

TEST(RunMetrics, NoComfortVerdictForARunThatEndedEarly) {
  // The same 5 Hz trace as above, once as a run that reached its end and once as one cut
  // short by a limit: the second has no a_w, crest factor, VDV or band, the rest alike.
  const std::vector<double> t = grid(2.0);
  const auto signals = [](double time) {
    return Signals{{"body_accel_m_s2", 1.2 * std::sin(2.0 * kPi * 5.0 * time)}};
  };
  const auto whole = synthetic_run(SuspensionSystem::kPassive, t, signals);
  auto cut = whole;
  cut.status = sim::RunStatus::kActuatorLimit;
  cut.reason = "limit";
  const RunMetrics ok = compute_metrics(whole);
  const RunMetrics early = compute_metrics(cut);
  EXPECT_TRUE(ok.complete());
  EXPECT_FALSE(early.complete());
  EXPECT_TRUE(ok.weighted_rms_body_accel_m_s2 && ok.comfort_band);
  EXPECT_FALSE(early.weighted_rms_body_accel_m_s2);
  EXPECT_FALSE(early.crest_factor);
  EXPECT_FALSE(early.vdv_m_s1_75);
  EXPECT_FALSE(early.comfort_band);
  // What is no verdict on comfort stays: the unweighted figures of the stretch it ran.
  ASSERT_TRUE(early.rms_body_accel_above_20Hz_m_s2);
  EXPECT_EQ(*early.rms_body_accel_above_20Hz_m_s2, *ok.rms_body_accel_above_20Hz_m_s2);
  EXPECT_EQ(early.rms_body_accel_m_s2, ok.rms_body_accel_m_s2);
  EXPECT_NEAR(early.rms_body_accel_m_s2, 1.2 / std::sqrt(2.0), 1e-3);
}

TEST(RunMetrics, AnOffGridLastRowCountsWithItsTrueSpacingAndIsLeftOutOfTheWkFilter) {
  // A run that ended at 0.9995 s: grid rows up to 0.999 s, then the row where it ended.
  std::vector<double> t = grid(0.999);
  t.push_back(0.9995);
  const auto signals = [](double time) {
    return Signals{{"mass_flow_kg_s", 1e-3},
                   {"valve_V", 1.0},
                   {"pressure_Pa_abs", 5e5},
                   {"body_accel_m_s2", std::sin(2.0 * kPi * 3.0 * time)}};
  };
  const auto ended = synthetic_run(SuspensionSystem::kActive, t, signals);
  const auto on_grid = synthetic_run(SuspensionSystem::kActive, grid(0.999), signals);
  const RunMetrics m = compute_metrics(ended);
  EXPECT_NEAR(*m.air_mass_used_kg, 1e-3 * 0.9995, 1e-15);
  const RunMetrics g = compute_metrics(on_grid);
  ASSERT_TRUE(m.weighted_rms_body_accel_m_s2 && g.weighted_rms_body_accel_m_s2);
  EXPECT_EQ(*m.weighted_rms_body_accel_m_s2, *g.weighted_rms_body_accel_m_s2);
  EXPECT_EQ(*m.vdv_m_s1_75, *g.vdv_m_s1_75);
  EXPECT_GT(*m.weighted_rms_body_accel_m_s2, 0.0);
}

TEST(RunMetrics, AContextOutOfRangeIsAnErrorNamingTheField) {
  const auto run =
      synthetic_run(SuspensionSystem::kPassive, grid(0.1), [](double) { return Signals{}; });
  MetricsContext c;  // static_wheel_load_N left at 0
  try {
    compute_metrics(run, c);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("static_wheel_load_N"), std::string::npos) << e.what();
  }
  c = table_a1_metrics_context();
  c.stroke_compression_m = -0.1;
  EXPECT_THROW(compute_metrics(run, c), std::invalid_argument);
  c = table_a1_metrics_context();
  c.max_command_V = std::nan("");
  EXPECT_THROW(compute_metrics(run, c), std::invalid_argument);
}

TEST(RunMetrics, ComfortFiguresAreAbsentWhereTheWkFilterCannotWeightTheTrace) {
  const auto accel = [](double t) { return Signals{{"body_accel_m_s2", std::sin(20.0 * t)}}; };
  // Off the grid in the middle.
  std::vector<double> t = grid(0.1);
  t[50] += 2e-4;
  const RunMetrics bent = compute_metrics(synthetic_run(SuspensionSystem::kPassive, t, accel));
  EXPECT_FALSE(bent.weighted_rms_body_accel_m_s2);
  EXPECT_FALSE(bent.vdv_m_s1_75);
  EXPECT_FALSE(bent.crest_factor);
  EXPECT_FALSE(bent.comfort_band);
  EXPECT_GT(bent.rms_body_accel_m_s2, 0.0);  // the other figures are still there
  // Sampled below 250 Hz; 250 Hz itself is enough.
  const RunMetrics slow =
      compute_metrics(synthetic_run(SuspensionSystem::kPassive, grid(1.0, 100.0), accel));
  EXPECT_FALSE(slow.weighted_rms_body_accel_m_s2);
  const RunMetrics edge =
      compute_metrics(synthetic_run(SuspensionSystem::kPassive, grid(1.0, 250.0), accel));
  EXPECT_TRUE(edge.weighted_rms_body_accel_m_s2);
  // A single row.
  const RunMetrics single =
      compute_metrics(synthetic_run(SuspensionSystem::kPassive, {0.0}, accel));
  EXPECT_FALSE(single.weighted_rms_body_accel_m_s2);
}

TEST(RunMetrics, TableA1ContextAndTheContextOfASetUp) {
  const MetricsContext c = table_a1_metrics_context();
  EXPECT_NEAR(c.static_wheel_load_N, kTableA1WheelLoad_N, 1e-9);
  EXPECT_EQ(c.max_command_V, 5.0);
  const auto tests = experiments::thesis_tests();
  const MetricsContext s =
      metrics_context_for(experiments::setup_for(tests.front(), SuspensionSystem::kActive));
  EXPECT_NEAR(s.static_wheel_load_N, kTableA1WheelLoad_N, 1e-9);
  EXPECT_EQ(s.max_command_V, 5.0);
}

TEST(RunMetrics, ActiveSuspensionRidesMoreComfortablyOverThe5cmBump) {
  const auto tests = experiments::thesis_tests();
  const auto it = std::find_if(tests.begin(), tests.end(),
                               [](const auto& test) { return test.name == "test2_bump_5cm"; });
  ASSERT_NE(it, tests.end());
  const auto active_setup = experiments::setup_for(*it, SuspensionSystem::kActive);
  const auto passive_setup = experiments::setup_for(*it, SuspensionSystem::kPassive);
  const RunMetrics active =
      compute_metrics(sim::simulate(active_setup), metrics_context_for(active_setup));
  const RunMetrics passive =
      compute_metrics(sim::simulate(passive_setup), metrics_context_for(passive_setup));
  ASSERT_EQ(active.status, "ok");
  ASSERT_EQ(passive.status, "ok");
  ASSERT_TRUE(active.weighted_rms_body_accel_m_s2 && passive.weighted_rms_body_accel_m_s2);
  EXPECT_TRUE(std::isfinite(*active.weighted_rms_body_accel_m_s2));
  EXPECT_GT(*active.weighted_rms_body_accel_m_s2, 0.0);
  EXPECT_LT(*active.weighted_rms_body_accel_m_s2, *passive.weighted_rms_body_accel_m_s2);
  EXPECT_LT(*active.vdv_m_s1_75, *passive.vdv_m_s1_75);
  EXPECT_TRUE(std::isfinite(*active.crest_factor));
  EXPECT_GT(*active.crest_factor, std::sqrt(2.0));  // a bump is more peaked than a sine
  // Stroke use against the default 0.1 m: the active one uses about 5.5 cm in compression.
  EXPECT_NEAR(active.stroke_used_compression, -active.min_travel_m / 0.1, 1e-12);
  EXPECT_NEAR(active.stroke_used_compression, 0.555, 0.01);
  // The thesis' command reaches −10.6 V, beyond umax = 5 V, and the valve takes air in and out.
  ASSERT_TRUE(active.time_saturated_s && active.air_mass_used_kg && active.air_mass_vented_kg);
  EXPECT_GT(*active.time_saturated_s, 0.0);
  EXPECT_LT(*active.time_saturated_s, active.t_end_s);
  EXPECT_GT(*active.air_mass_used_kg, 0.0);
  EXPECT_GT(*active.air_mass_vented_kg, 0.0);
  // The spring stays between Patm and Ps: no air goes back to the supply or comes in
  // through the vent.
  EXPECT_EQ(*active.air_mass_returned_kg, 0.0);
  EXPECT_EQ(*active.air_mass_from_atmosphere_kg, 0.0);
  // The thesis' tyre stays on the road over the 5 cm bump.
  EXPECT_EQ(active.contact_losses, 0);
  EXPECT_EQ(passive.contact_losses, 0);
  EXPECT_FALSE(passive.air_mass_used_kg);
}

}  // namespace
}  // namespace airsusp::metrics
