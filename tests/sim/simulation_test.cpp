// The simulator's contract: restarts at discontinuities, budgets that end a run with a
// diagnosis, the same result for the same set-up, convergence at a tighter tolerance.

#include "airsusp/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "airsusp/experiments/thesis_tests.hpp"
#include "airsusp/metrics/run_metrics.hpp"

namespace airsusp {
namespace {

sim::RunSetup test2(sim::SuspensionSystem system) {
  for (const auto& t : experiments::thesis_tests()) {
    if (t.name == "test2_bump_5cm") return experiments::setup_for(t, system);
  }
  throw std::runtime_error("missing test 2");
}

TEST(Simulation, RestartAtTheBumpStartSeesTheBumpFromRest) {
  // An adaptive solver started from rest can step straight over a short bump (SPEC §5).
  // With the restart at its start the passive body must feel it.
  auto setup = test2(sim::SuspensionSystem::kPassive);
  setup.sample_rate_Hz = 10.0;  // a coarse grid that would not force small steps
  const auto r = sim::simulate(setup);
  ASSERT_EQ(r.status, sim::RunStatus::kOk);
  EXPECT_GT(metrics::compute_metrics(r).max_abs_body_accel_m_s2, 1.0);
  EXPECT_LT(std::fabs(r.final_state[0]), 0.01);
}

TEST(Simulation, ExhaustedStepBudgetEndsAsSolverFailureWithTimeAndStep) {
  auto setup = test2(sim::SuspensionSystem::kActive);
  setup.solver.max_steps = 300;
  const auto r = sim::simulate(setup);
  EXPECT_EQ(r.status, sim::RunStatus::kSolverFailure);
  EXPECT_LT(r.t_end_s, setup.duration_s);
  EXPECT_NE(r.reason.find("step budget of 300 steps exhausted at t = "), std::string::npos)
      << r.reason;
  EXPECT_NE(r.reason.find("(step "), std::string::npos) << r.reason;
  ASSERT_GT(r.trace.rows(), 0u);
  EXPECT_DOUBLE_EQ(r.trace.column("t_s").back(), r.t_end_s);
  for (std::size_t c = 0; c < r.trace.column_count(); ++c) {
    for (double v : r.trace.column(c)) ASSERT_TRUE(std::isfinite(v));
  }
}

TEST(Simulation, ThesisB3InPascalUnitsIsDiagnosedNotCrashed) {
  // Table B.1's b3 = 0.01 read in Pa makes b3 h3² ≈ 6e14 1/s (SPEC §2): the run must end
  // with a status and reason, whatever it is, and the trace must stay finite.
  auto setup = test2(sim::SuspensionSystem::kActive);
  setup.gains.b3 = 0.01;
  setup.solver.max_steps = 20000;
  const auto r = sim::simulate(setup);
  if (r.status != sim::RunStatus::kOk) {
    EXPECT_FALSE(r.reason.empty());
  }
  std::printf("b3 = 0.01 in Pa: %s at t = %.4f s %s\n", sim::to_string(r.status), r.t_end_s,
              r.reason.c_str());
  for (std::size_t c = 0; c < r.trace.column_count(); ++c) {
    for (double v : r.trace.column(c)) ASSERT_TRUE(std::isfinite(v));
  }
}

TEST(Simulation, SameSetupSameResultToTheBit) {
  const auto a = sim::simulate(test2(sim::SuspensionSystem::kActive));
  const auto b = sim::simulate(test2(sim::SuspensionSystem::kActive));
  ASSERT_EQ(a.trace.rows(), b.trace.rows());
  for (std::size_t c = 0; c < a.trace.column_count(); ++c) {
    EXPECT_EQ(a.trace.column(c), b.trace.column(c)) << a.trace.names()[c];
  }
}

TEST(Simulation, TighterToleranceConvergesOnTheTable52Peaks) {
  auto loose = test2(sim::SuspensionSystem::kActive);
  loose.solver.rel_tol = 1e-6;
  auto tight = test2(sim::SuspensionSystem::kActive);
  tight.solver.rel_tol = 1e-10;
  const auto a = metrics::compute_metrics(sim::simulate(loose));
  const auto b = metrics::compute_metrics(sim::simulate(tight));
  const auto d = metrics::compute_metrics(sim::simulate(test2(sim::SuspensionSystem::kActive)));
  EXPECT_NEAR(a.max_abs_body_accel_m_s2, b.max_abs_body_accel_m_s2, 1e-3);
  EXPECT_NEAR(d.max_abs_body_accel_m_s2, b.max_abs_body_accel_m_s2, 1e-5);
  EXPECT_NEAR(d.max_travel_m, b.max_travel_m, 1e-7);
}

}  // namespace
}  // namespace airsusp
