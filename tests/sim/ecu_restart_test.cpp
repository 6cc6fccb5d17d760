// The sampled ECU's zero-order hold restarts the integrator only where the command that
// reaches the valve changes: an ECU sample that holds the same effective command (at rest,
// or saturated) is no discontinuity of the right-hand side.

#include <gtest/gtest.h>

#include <string>

#include "airsusp/io/scenario_file.hpp"
#include "airsusp/sim/simulation.hpp"

namespace airsusp {
namespace {

sim::RunResult realistic_run(const std::string& extra) {
  const io::Scenario s = io::load_scenario_text(
      "name: restarts\npreset: realistic\nsystems: active\n" + extra, "<test>");
  return sim::simulate(s.setup_for(sim::SuspensionSystem::kActive));
}

TEST(EcuRestarts, AtRestTheHeldCommandNeverChangesAndNothingRestarts) {
  // Flat road, no force: the LQR sees the static state at every sample and holds 0 V.
  const sim::RunResult r = realistic_run("duration_s: 1\nroad: {type: flat}\n");
  ASSERT_EQ(r.status, sim::RunStatus::kOk) << r.reason;
  EXPECT_EQ(r.solver_stats.restarts, 0);
  for (double value : r.trace.column("u_V")) EXPECT_EQ(value, 0.0);
  for (double value : r.trace.column("body_m")) EXPECT_EQ(value, 0.0);
}

TEST(EcuRestarts, OnTheBumpOnlyTheSamplesThatChangeTheCommandRestart) {
  const sim::RunResult r = realistic_run(
      "duration_s: 3\nroad: {type: bump, start_s: 0.5, height_m: 0.05, frequency_Hz: 4}\n");
  ASSERT_EQ(r.status, sim::RunStatus::kOk) << r.reason;
  // The ECU decides at k = 1 … 2999 ms (the trace's u_V is the command that reaches the
  // valve); a restart follows each change, and each of the bump's two ends (0.5, 0.75 s).
  const auto& u = r.trace.column("u_V");
  long unchanged = 0;
  long expected = 0;
  for (std::size_t k = 1; k < 3000; ++k) {
    const bool changed = u[k] != u[k - 1];
    unchanged += changed ? 0 : 1;
    expected += changed || k == 500 || k == 750 ? 1 : 0;
  }
  EXPECT_GT(unchanged, 300);  // held at ±5 V for a fifth of the samples
  EXPECT_EQ(r.solver_stats.restarts, expected);
}

}  // namespace
}  // namespace airsusp
