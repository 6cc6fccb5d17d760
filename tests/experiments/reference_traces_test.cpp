// Whole test-2 traces against the independent reference solutions of
// ../shared/reference (SPEC §4): every 1 kHz sample, not only the peaks.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "airsusp/experiments/thesis_tests.hpp"

namespace airsusp {
namespace {

using Columns = std::map<std::string, std::vector<double>>;

/// Reads a CSV whose '#' lines are comments and whose first other line names the columns.
Columns read_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path.string());
  std::string line;
  std::vector<std::string> names;
  Columns columns;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream row(line);
    std::string cell;
    if (names.empty()) {
      while (std::getline(row, cell, ',')) names.push_back(cell);
      continue;
    }
    std::size_t i = 0;
    while (std::getline(row, cell, ',')) columns[names.at(i++)].push_back(std::stod(cell));
  }
  return columns;
}

std::filesystem::path reference_dir() {
  return std::filesystem::path(AIRSUSP_SHARED_DIR) / "reference";
}

sim::RunResult run_test2(sim::SuspensionSystem system) {
  for (const auto& test : experiments::thesis_tests()) {
    if (test.name == "test2_bump_5cm") return sim::simulate(experiments::setup_for(test, system));
  }
  throw std::runtime_error("test2_bump_5cm missing");
}

struct Deviation {
  double max_abs = 0.0;
  double at_t = 0.0;
};

Deviation compare(const std::vector<double>& t, const std::vector<double>& ours,
                  const std::vector<double>& reference, double scale = 1.0) {
  Deviation d;
  EXPECT_EQ(ours.size(), reference.size());
  for (std::size_t i = 0; i < std::min(ours.size(), reference.size()); ++i) {
    const double e = std::fabs(ours[i] * scale - reference[i]);
    if (e > d.max_abs) d = {e, t[i]};
  }
  return d;
}

class ReferenceTraces : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(reference_dir())) {
      GTEST_SKIP() << "no reference traces at " << reference_dir();
    }
  }
};

TEST_F(ReferenceTraces, PassiveTest2MatchesAtEverySample) {
  const Columns ref = read_csv(reference_dir() / "test2_bump_5cm_passive.csv");
  const sim::RunResult run = run_test2(sim::SuspensionSystem::kPassive);
  ASSERT_EQ(run.status, sim::RunStatus::kOk);
  const auto& t = run.trace.column("t_s");
  ASSERT_EQ(t.size(), ref.at("t_s").size());
  for (std::size_t i = 0; i < t.size(); ++i) ASSERT_NEAR(t[i], ref.at("t_s")[i], 1e-12);
  const Deviation accel =
      compare(t, run.trace.column("body_accel_m_s2"), ref.at("body_accel_m_s2"));
  const Deviation travel = compare(t, run.trace.column("travel_m"), ref.at("travel_m"));
  EXPECT_LT(accel.max_abs, 0.05) << "at t = " << accel.at_t;
  EXPECT_LT(travel.max_abs, 0.5e-3) << "at t = " << travel.at_t;
  // Two accurate solutions of a linear system agree far better than the SPEC's tolerance.
  EXPECT_LT(accel.max_abs, 1e-4) << "at t = " << accel.at_t;
  EXPECT_LT(travel.max_abs, 1e-7) << "at t = " << travel.at_t;
}

TEST_F(ReferenceTraces, ActiveTest2MatchesAtEverySample) {
  const Columns ref = read_csv(reference_dir() / "test2_bump_5cm_active.csv");
  const sim::RunResult run = run_test2(sim::SuspensionSystem::kActive);
  ASSERT_EQ(run.status, sim::RunStatus::kOk);
  const auto& t = run.trace.column("t_s");
  ASSERT_EQ(t.size(), ref.at("t_s").size());
  const Deviation accel =
      compare(t, run.trace.column("body_accel_m_s2"), ref.at("body_accel_m_s2"));
  const Deviation travel = compare(t, run.trace.column("travel_m"), ref.at("travel_m"));
  const Deviation pressure =
      compare(t, run.trace.column("pressure_Pa_abs"), ref.at("pressure_bar_abs"), 1e-5);
  const Deviation command = compare(t, run.trace.column("u_V"), ref.at("u_V"));
  const Deviation filter = compare(t, run.trace.column("filter_m"), ref.at("filter_m"));
  EXPECT_LT(accel.max_abs, 0.05) << "at t = " << accel.at_t;
  EXPECT_LT(travel.max_abs, 0.5e-3) << "at t = " << travel.at_t;
  RecordProperty("max_accel_deviation_m_s2", std::to_string(accel.max_abs));
  RecordProperty("max_travel_deviation_m", std::to_string(travel.max_abs));
  std::printf(
      "deviation from the reference: accel %.3g m/s2 (t=%.3f), travel %.3g m (t=%.3f), "
      "pressure %.3g bar (t=%.3f), u %.3g V (t=%.3f), filter %.3g m\n",
      accel.max_abs, accel.at_t, travel.max_abs, travel.at_t, pressure.max_abs, pressure.at_t,
      command.max_abs, command.at_t, filter.max_abs);
  // The same law integrated independently agrees far inside the SPEC's tolerance; these
  // bounds catch a changed derivative or event that the SPEC's would let through.
  EXPECT_LT(accel.max_abs, 1e-4) << "at t = " << accel.at_t;
  EXPECT_LT(travel.max_abs, 1e-6) << "at t = " << travel.at_t;
  EXPECT_LT(pressure.max_abs, 1e-4);  // bar
  EXPECT_LT(command.max_abs, 0.01);   // V
  EXPECT_LT(filter.max_abs, 1e-7);    // m
}

}  // namespace
}  // namespace airsusp
