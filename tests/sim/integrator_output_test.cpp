// The integrator's output contract with CVODE stepping one step at a time: outputs come in
// time order, a root within a step is returned after the outputs before it and before
// those after it, every root of a step is reported, roots are checked once per step (not
// once per output), and a step budget per call still ends the call with a message.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "airsusp/experiments/thesis_tests.hpp"
#include "airsusp/sim/integrator.hpp"
#include "airsusp/sim/simulation.hpp"

namespace airsusp {
namespace {

/// y' = 1 from y(0) = 0 (CVODE takes steps far longer than the output spacing on it), with
/// roots at y = a and y = b; counts its root evaluations.
class RampWithTwoRoots final : public sim::OdeSystem {
 public:
  RampWithTwoRoots(double a, double b) : a_(a), b_(b) {}
  int size() const override { return 1; }
  int root_count() const override { return 2; }
  int rhs(double, const double*, double* ydot) const override {
    ydot[0] = 1.0;
    return 0;
  }
  int roots(double, const double* y, double* g) const override {
    ++root_evaluations;
    g[0] = y[0] - a_;
    g[1] = y[0] - b_;
    return 0;
  }
  mutable long root_evaluations = 0;

 private:
  double a_;
  double b_;
};

struct Event {
  double t;
  bool root;
  double y;
};

/// Advances over the grid k·dt up to t_end as the simulator does, recording every return.
std::vector<Event> run_grid(sim::Integrator& integrator, double dt, double t_end) {
  std::vector<Event> events;
  long next = 1;
  double t = 0.0;
  while (t < t_end) {
    const double t_out = std::min(static_cast<double>(next) * dt, t_end);
    const sim::AdvanceResult r = integrator.advance(t_out, t_end);
    EXPECT_NE(r.outcome, sim::AdvanceOutcome::kFailure) << r.message;
    if (r.outcome == sim::AdvanceOutcome::kFailure) break;
    t = r.t;
    events.push_back({r.t, r.outcome == sim::AdvanceOutcome::kRoot, integrator.state()[0]});
    if (r.outcome == sim::AdvanceOutcome::kReached) ++next;
  }
  return events;
}

sim::IntegratorOptions tight() {
  sim::IntegratorOptions options;
  options.rel_tol = 1e-10;
  options.abs_tol = {1e-12};
  return options;
}

TEST(IntegratorOutput, OutputsAndRootsComeInTimeOrderWithExactValues) {
  // Both roots fall inside one long step, between outputs.
  RampWithTwoRoots system(0.30004, 0.30007);
  const auto integrator_owner = sim::make_integrator(system, tight());
  sim::Integrator& integrator = *integrator_owner;
  const double y0 = 0.0;
  integrator.start(0.0, {&y0, 1}, {});
  const std::vector<Event> events = run_grid(integrator, 1e-3, 1.0);

  std::vector<double> roots;
  long outputs = 0;
  for (std::size_t i = 0; i < events.size(); ++i) {
    if (i > 0) {
      EXPECT_LE(events[i - 1].t, events[i].t) << "return " << i;
    }
    // y = t exactly on this ramp, at outputs and roots alike.
    EXPECT_NEAR(events[i].y, events[i].t, 1e-11) << "t = " << events[i].t;
    if (events[i].root) {
      roots.push_back(events[i].t);
    } else {
      ++outputs;
      EXPECT_NEAR(events[i].t, static_cast<double>(outputs) * 1e-3, 1e-15);
    }
  }
  EXPECT_EQ(outputs, 1000);
  ASSERT_EQ(roots.size(), 2u);
  EXPECT_NEAR(roots[0], 0.30004, 1e-9);
  EXPECT_NEAR(roots[1], 0.30007, 1e-9);
}

TEST(IntegratorOutput, RootsAreCheckedOncePerStepNotOncePerOutput) {
  RampWithTwoRoots system(2.0, 3.0);  // never crossed
  const auto integrator_owner = sim::make_integrator(system, tight());
  sim::Integrator& integrator = *integrator_owner;
  const double y0 = 0.0;
  integrator.start(0.0, {&y0, 1}, {});
  const std::vector<Event> events = run_grid(integrator, 1e-3, 1.0);
  ASSERT_EQ(events.size(), 1000u);
  const long steps = integrator.stats().steps;
  ASSERT_LT(steps, 100) << "the ramp should be integrated in long steps";
  // CVODE evaluates the roots at the start and at the end of each step (and a few times to
  // set up); checking at every output as well would take over 1000.
  EXPECT_LE(system.root_evaluations, 2 * steps + 5);
}

/// The ramp with a root at y = 0.3 whose root function fails once `broken` is set (as a
/// root function does whose state has left its domain).
class RampWhoseRootsFail final : public sim::OdeSystem {
 public:
  int size() const override { return 1; }
  int root_count() const override { return 1; }
  int rhs(double, const double*, double* ydot) const override {
    ydot[0] = 1.0;
    return 0;
  }
  int roots(double, const double* y, double* g) const override {
    g[0] = y[0] - 0.3;
    return broken ? -1 : 0;
  }
  bool broken = false;
};

// After a root, CVODE checks the roots again at the start of the next call (cvRcheck2)
// and, when the root function fails there, returns before it sets the time reached: the
// failure was then reported at t = 0 although the run had reached the root.
TEST(IntegratorOutput, AFailedRootCheckReportsTheTimeReachedNotZero) {
  RampWhoseRootsFail system;
  const auto integrator_owner = sim::make_integrator(system, tight());
  sim::Integrator& integrator = *integrator_owner;
  const double y0 = 0.0;
  integrator.start(0.0, {&y0, 1}, {});
  sim::AdvanceResult r;
  for (int k = 1; k <= 1000; ++k) {
    r = integrator.advance(k * 1e-3, 1.0);
    ASSERT_NE(r.outcome, sim::AdvanceOutcome::kFailure) << r.message;
    if (r.outcome == sim::AdvanceOutcome::kRoot) break;
  }
  ASSERT_EQ(r.outcome, sim::AdvanceOutcome::kRoot);
  const double t_root = r.t;
  EXPECT_NEAR(t_root, 0.3, 1e-9);
  system.broken = true;
  r = integrator.advance(0.301, 1.0);
  ASSERT_EQ(r.outcome, sim::AdvanceOutcome::kFailure);
  EXPECT_NE(r.message.find("cvRcheck2"), std::string::npos) << r.message;
  // The time of the state it holds: the root's.
  EXPECT_EQ(r.t, t_root);
  EXPECT_NEAR(integrator.state()[0], r.t, 1e-9);
}

/// y' = −λ (y − cos 50 t) − 50 sin 50 t: oscillating and stiff; needs many steps.
class Oscillating final : public sim::OdeSystem {
 public:
  int size() const override { return 1; }
  int rhs(double t, const double* y, double* ydot) const override {
    ydot[0] = -1e4 * (y[0] - std::cos(50.0 * t)) - 50.0 * std::sin(50.0 * t);
    return 0;
  }
};

TEST(IntegratorOutput, AStepBudgetPerCallEndsTheCallWithAMessage) {
  Oscillating system;
  sim::IntegratorOptions options = tight();
  options.max_steps_per_advance = 25;
  const auto integrator_owner = sim::make_integrator(system, options);
  sim::Integrator& integrator = *integrator_owner;
  const double y0 = 1.0;
  integrator.start(0.0, {&y0, 1}, {});
  const sim::AdvanceResult r = integrator.advance(10.0, 10.0);
  ASSERT_EQ(r.outcome, sim::AdvanceOutcome::kFailure);
  EXPECT_GT(r.t, 0.0);
  EXPECT_LT(r.t, 10.0);
  EXPECT_NE(r.message.find("mxstep steps taken before reaching tout"), std::string::npos)
      << r.message;
  EXPECT_EQ(integrator.stats().steps, 25);
  // The state is the one of the time returned: y = cos 50 t to the tolerance.
  EXPECT_NEAR(integrator.state()[0], std::cos(50.0 * r.t), 1e-6);
}

TEST(IntegratorOutput, ATestTwoRunReturnsEverySampleOnce) {
  for (const auto& test : experiments::thesis_tests()) {
    if (test.name != "test2_bump_5cm") continue;
    const sim::RunResult r =
        sim::simulate(experiments::setup_for(test, sim::SuspensionSystem::kActive));
    ASSERT_EQ(r.status, sim::RunStatus::kOk) << r.reason;
    const auto& t = r.trace.column("t_s");
    ASSERT_EQ(t.size(), 3001u);
    for (std::size_t i = 0; i < t.size(); ++i) {
      ASSERT_EQ(t[i], static_cast<double>(i) / 1000.0) << "sample " << i;
    }
  }
}

}  // namespace
}  // namespace airsusp
