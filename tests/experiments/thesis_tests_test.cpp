// The thesis' tests end to end: Table 5.2, the roll test, the diagnosed limits of test 3a
// and the road adaptation of test 3b (SPEC §3, §4, §5).

#include "airsusp/experiments/thesis_tests.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

#include "airsusp/metrics/run_metrics.hpp"

namespace airsusp {
namespace {

using sim::RunStatus;
using sim::SuspensionSystem;

/// Every run of the thesis' tests, simulated once for the whole suite.
class ThesisTests : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    runs_ = new std::map<std::string, sim::RunResult>();
    for (const auto& test : experiments::thesis_tests()) {
      for (auto system : {SuspensionSystem::kPassive, SuspensionSystem::kActive}) {
        (*runs_)[test.name + "/" + sim::to_string(system)] =
            sim::simulate(experiments::setup_for(test, system));
      }
    }
  }
  static void TearDownTestSuite() { delete runs_; }
  static const sim::RunResult& run(const std::string& key) { return runs_->at(key); }
  static metrics::RunMetrics metrics_of(const std::string& key) {
    return metrics::compute_metrics(run(key));
  }
  static std::map<std::string, sim::RunResult>* runs_;
};
std::map<std::string, sim::RunResult>* ThesisTests::runs_ = nullptr;

double relative_error(double value, double target) { return std::fabs(value / target - 1.0); }

TEST_F(ThesisTests, Table52PassiveWithinTwoPercentOfTheAccurateSolution) {
  const auto m = metrics_of("test2_bump_5cm/passive");
  EXPECT_EQ(m.status, "ok");
  EXPECT_LT(relative_error(m.max_abs_body_accel_m_s2, 4.07), 0.02) << m.max_abs_body_accel_m_s2;
  EXPECT_LT(relative_error(m.max_travel_m, 0.0388), 0.02) << m.max_travel_m;
}

TEST_F(ThesisTests, Table52ActiveWithinFivePercentOfTheThesis) {
  const auto m = metrics_of("test2_bump_5cm/active");
  EXPECT_EQ(m.status, "ok");
  EXPECT_LT(relative_error(m.max_abs_body_accel_m_s2, 1.39), 0.05) << m.max_abs_body_accel_m_s2;
  EXPECT_LT(relative_error(m.max_travel_m, 0.0139), 0.05) << m.max_travel_m;
  // The active suspension uses more stroke in compression (SPEC §4: about −5.5 cm).
  EXPECT_NEAR(m.min_travel_m, -0.0555, 0.001);
  // Command and pressure ranges of SPEC §5 and the reference.
  EXPECT_NEAR(*m.u_min_V, -10.58, 0.05);
  EXPECT_NEAR(*m.u_max_V, 3.05, 0.05);
  EXPECT_NEAR(*m.p_min_bar, 3.018, 0.005);
  EXPECT_NEAR(*m.p_max_bar, 5.338, 0.005);
  EXPECT_TRUE(m.mode_switches.empty()) << "a 5 cm bump is no rough road";
}

TEST_F(ThesisTests, ActiveRollFarBelowPassiveRoll) {
  const auto passive = metrics_of("test1_roll/passive");
  const auto active = metrics_of("test1_roll/active");
  EXPECT_EQ(passive.status, "ok");
  EXPECT_EQ(active.status, "ok");
  // Passive: overshoot to about 14°, settling near the static −9.4° (SPEC §3).
  EXPECT_NEAR(passive.max_abs_roll_deg, 14.2, 0.3);
  const auto& roll = run("test1_roll/passive").trace.column("roll_deg");
  EXPECT_NEAR(roll[3900], -9.4, 0.3);  // t = 3.9 s, before the force ends
  EXPECT_LT(active.max_abs_roll_deg, 0.1 * passive.max_abs_roll_deg);
}

TEST_F(ThesisTests, RollTestPressurePeaksNearEightBarAndTheRunGoesOn) {
  const auto& r = run("test1_roll/active");
  const auto m = metrics::compute_metrics(r);
  EXPECT_NEAR(*m.p_max_bar, 8.0, 0.1);
  // Leaving the working range is recorded, and the run continues to its end.
  ASSERT_TRUE(r.pressure_range.first_above_s.has_value());
  EXPECT_GT(*r.pressure_range.first_above_s, 1.0);
  EXPECT_GT(r.pressure_range.time_above_s, 0.0);
  EXPECT_LT(r.pressure_range.time_above_s, 3.0);
  EXPECT_DOUBLE_EQ(r.t_end_s, 6.0);
}

TEST_F(ThesisTests, Test3aWithTheOriginalAreaEndsInADiagnosedActuatorLimitDuringTheBump) {
  const auto& r = run("test3a_bump_10cm/active");
  EXPECT_EQ(r.status, RunStatus::kActuatorLimit);
  EXPECT_GT(r.t_end_s, 0.5);
  EXPECT_LT(r.t_end_s, 0.75);
  EXPECT_NE(r.reason.find("valve inversion singular"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("t = 0.58"), std::string::npos) << r.reason;
  // The trace stops where the run stopped, and its last row is the state there.
  EXPECT_DOUBLE_EQ(r.trace.column("t_s").back(), r.t_end_s);
}

TEST_F(ThesisTests, Test3aWithTheLargeAreaAndTheTableVolumeEndsInACollapsedSpring) {
  const auto& r = run("test3a_bump_10cm_area_0.021/active");
  EXPECT_EQ(r.status, RunStatus::kNonPhysicalState);
  EXPECT_NE(r.reason.find("air spring collapsed"), std::string::npos) << r.reason;
  // V = V0 + A ζ vanishes at ζ = −5.24 cm (erratum 4).
  EXPECT_NEAR(r.trace.column("travel_m").back(), -0.0524 * 0.99, 1e-3);
}

TEST_F(ThesisTests, EveryRunEndsAsExpectedWithFiniteSignals) {
  for (const auto& test : experiments::thesis_tests()) {
    for (auto system : {SuspensionSystem::kPassive, SuspensionSystem::kActive}) {
      const std::string key = test.name + "/" + sim::to_string(system);
      const auto& r = run(key);
      const RunStatus expected = test.expected_status(system);
      EXPECT_EQ(r.status, expected) << key << ": " << r.reason;
      EXPECT_EQ(r.reason.empty(), r.status == RunStatus::kOk) << key;
      for (std::size_t c = 0; c < r.trace.column_count(); ++c) {
        for (double v : r.trace.column(c)) ASSERT_TRUE(std::isfinite(v)) << key;
      }
      for (double v : r.final_state) ASSERT_TRUE(std::isfinite(v)) << key;
    }
  }
}

TEST_F(ThesisTests, RoughRoadSwitchesToRoughAtTheFirstBumpAndBackAfterTheDwell) {
  const auto& r = run("test3b_rough_road/active");
  ASSERT_EQ(r.status, RunStatus::kOk) << r.reason;
  ASSERT_GE(r.mode_switches.size(), 3u);
  EXPECT_EQ(r.mode_switches[0].mode, 2);
  EXPECT_EQ(r.mode_switches[1].mode, 3);
  EXPECT_GT(r.mode_switches[1].t_s, 0.5);
  EXPECT_LT(r.mode_switches[1].t_s, 0.75);  // during the first bump
  EXPECT_EQ(r.mode_switches.back().mode, 1);
  // Back to smooth exactly T_dwell after the last entry into state 4.
  const auto& last_calm = r.mode_switches[r.mode_switches.size() - 2];
  EXPECT_EQ(last_calm.mode, 4);
  EXPECT_NEAR(r.mode_switches.back().t_s - last_calm.t_s, 1.0, 1e-12);
  // The m1 signal steps to the rough value and back (Figure 5.14).
  const auto& m1 = r.trace.column("m1_m");
  EXPECT_DOUBLE_EQ(m1.front(), 0.055);
  EXPECT_DOUBLE_EQ(m1[1000], 0.005);  // t = 1 s
  EXPECT_DOUBLE_EQ(m1.back(), 0.055);
}

TEST_F(ThesisTests, TracesLieOnTheFixedOutputGrid) {
  const auto& t = run("test2_bump_5cm/active").trace.column("t_s");
  ASSERT_EQ(t.size(), 3001u);
  for (std::size_t k = 0; k < t.size(); ++k) ASSERT_EQ(t[k], static_cast<double>(k) / 1000.0);
}

TEST(ThesisScenarioText, GivesTheBuiltInFileAndRefusesAnUnknownNameListingTheFiles) {
  EXPECT_NE(experiments::thesis_scenario_text("test2_bump_5cm.yaml").find("bump"), std::string::npos);
  try {
    experiments::thesis_scenario_text("test9.yaml");
    FAIL() << "an unknown name was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("'test9.yaml'"), std::string::npos) << message;
    EXPECT_NE(message.find("test3b_rough_road.yaml"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace airsusp
