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

TEST(RunMetrics, LostContactTimeAndLoadRatioOnARampOfTyreLoad) {
  // F falls linearly from 0 to −2 W over 1 s: below −W for exactly the second half.
  const auto run = synthetic_run(SuspensionSystem::kPassive, grid(1.0), [](double t) {
    return Signals{{"tyre_force_N", -2.0 * kTableA1WheelLoad_N * t}};
  });
  const RunMetrics m = compute_metrics(run);  // Table A.1 context
  EXPECT_NEAR(m.time_lost_contact_s, 0.5, 1e-9);
  EXPECT_NEAR(m.max_dynamic_load_ratio, 2.0, 1e-12);
  EXPECT_NEAR(m.max_abs_tyre_force_N, 2.0 * kTableA1WheelLoad_N, 1e-9);
  // RMS of a ramp from 0 to F1: F1 / √3 (trapezoidal rule, error (dt)² / 6 relative).
  EXPECT_NEAR(m.rms_tyre_force_N / (2.0 * kTableA1WheelLoad_N / std::sqrt(3.0)), 1.0, 1e-6);
  // With a wheel twice as heavy the tyre never lifts.
  MetricsContext heavy = table_a1_metrics_context();
  heavy.static_wheel_load_N = 2.0 * kTableA1WheelLoad_N;
  const RunMetrics h = compute_metrics(run, heavy);
  EXPECT_EQ(h.time_lost_contact_s, 0.0);
  EXPECT_NEAR(h.max_dynamic_load_ratio, 1.0, 1e-12);
}

TEST(RunMetrics, LostContactTimeOfAnOscillatingTyreLoad) {
  // F = −1.5 W sin 2πt: below −W while sin > 2/3, (π − 2 asin(2/3)) / 2π of each second.
  const auto run = synthetic_run(SuspensionSystem::kPassive, grid(2.0), [](double t) {
    return Signals{{"tyre_force_N", -1.5 * kTableA1WheelLoad_N * std::sin(2.0 * kPi * t)}};
  });
  const double expected = 2.0 * (kPi - 2.0 * std::asin(2.0 / 3.0)) / (2.0 * kPi);
  EXPECT_NEAR(compute_metrics(run).time_lost_contact_s, expected, 1e-5);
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
  // ṁ = Q sin 2πt over 3 s: Q / π in and Q / π out in each period.
  const double q = 2.0e-3;
  const auto run = synthetic_run(SuspensionSystem::kActive, grid(3.0), [&](double t) {
    return Signals{{"mass_flow_kg_s", q * std::sin(2.0 * kPi * t)}, {"pressure_Pa_abs", 5e5}};
  });
  const RunMetrics m = compute_metrics(run);
  ASSERT_TRUE(m.air_mass_used_kg && m.air_mass_vented_kg);
  EXPECT_NEAR(*m.air_mass_used_kg, 3.0 * q / kPi, 1e-5 * q);
  EXPECT_NEAR(*m.air_mass_vented_kg, 3.0 * q / kPi, 1e-5 * q);
  // A constant inflow: Q T exactly.
  const auto steady = synthetic_run(SuspensionSystem::kActive, grid(0.5), [&](double) {
    return Signals{{"mass_flow_kg_s", q}, {"pressure_Pa_abs", 5e5}};
  });
  EXPECT_NEAR(*compute_metrics(steady).air_mass_used_kg, 0.5 * q, 1e-15);
  EXPECT_EQ(*compute_metrics(steady).air_mass_vented_kg, 0.0);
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

TEST(RunMetrics, PassiveRunsHaveNoActuatorFigures) {
  const auto run = synthetic_run(SuspensionSystem::kPassive, grid(0.2), [](double t) {
    return Signals{{"body_accel_m_s2", t}};
  });
  const RunMetrics m = compute_metrics(run);
  EXPECT_FALSE(m.time_saturated_s);
  EXPECT_FALSE(m.air_mass_used_kg);
  EXPECT_FALSE(m.air_mass_vented_kg);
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

TEST(RunMetrics, AnOffGridLastRowCountsWithItsTrueSpacingAndIsLeftOutOfTheWkFilter) {
  // A run that ended at 0.9995 s: grid rows up to 0.999 s, then the row where it ended.
  std::vector<double> t = grid(0.999);
  t.push_back(0.9995);
  const auto signals = [](double time) {
    return Signals{{"mass_flow_kg_s", 1e-3},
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
  EXPECT_FALSE(passive.air_mass_used_kg);
}

}  // namespace
}  // namespace airsusp::metrics
