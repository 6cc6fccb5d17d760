// The contract every integrator behind sim::Integrator keeps, run for each IntegrationMethod
// on small systems with closed-form solutions: accuracy at its tolerance, roots in the
// requested direction only and at the right time, no evaluation beyond the stop time,
// outputs at exactly the times asked for, restarts at a new state, a step budget and a
// recoverable right-hand-side failure handled, and the work counted.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "airsusp/sim/integrator.hpp"

namespace airsusp {
namespace {

using sim::AdvanceOutcome;
using sim::AdvanceResult;
using sim::IntegrationMethod;

/// y' = −λ y, y = y0 e^(−λ (t − t0)); records the latest time it is evaluated at. With
/// `fail_once_after_s` set, the first evaluation beyond that time returns 1 (recoverable).
class ExponentialDecay final : public sim::OdeSystem {
 public:
  static constexpr double kRate_1_s = 2.0;  ///< λ
  int size() const override { return 1; }
  int rhs(double t, const double* y, double* ydot) const override {
    latest_t = std::max(latest_t, t);
    ++evaluations;
    if (t > fail_once_after_s && !failed) {
      failed = true;
      return 1;
    }
    ydot[0] = -kRate_1_s * y[0];
    return 0;
  }
  bool has_jacobian() const override { return true; }
  int jacobian(double, const double*, const double*, double* J) const override {
    J[0] = -kRate_1_s;
    return 0;
  }
  mutable double latest_t = -HUGE_VAL;
  mutable long evaluations = 0;
  double fail_once_after_s = HUGE_VAL;
  mutable bool failed = false;
};

/// x' = v, v' = −ω² x with ω = 2π rad/s (period 1 s): from (1, 0), x = cos ωt. The root
/// function is x: falling through zero at t = 0.25 + k, rising at t = 0.75 + k.
class HarmonicOscillator final : public sim::OdeSystem {
 public:
  static constexpr double kOmega_rad_s = 2.0 * std::numbers::pi;
  int size() const override { return 2; }
  int root_count() const override { return 1; }
  int rhs(double, const double* y, double* ydot) const override {
    ydot[0] = y[1];
    ydot[1] = -kOmega_rad_s * kOmega_rad_s * y[0];
    return 0;
  }
  int roots(double, const double* y, double* g) const override {
    g[0] = y[0];
    return 0;
  }
  bool has_jacobian() const override { return true; }
  int jacobian(double, const double*, const double*, double* J) const override {
    J[0] = 0.0;                           // ∂x'/∂x
    J[1] = -kOmega_rad_s * kOmega_rad_s;  // ∂v'/∂x
    J[2] = 1.0;                           // ∂x'/∂v
    J[3] = 0.0;                           // ∂v'/∂v
    return 0;
  }
  static double position(double t) { return std::cos(kOmega_rad_s * t); }
  static double velocity(double t) { return -kOmega_rad_s * std::sin(kOmega_rad_s * t); }
};

sim::IntegratorOptions options_for(IntegrationMethod method, int states) {
  sim::IntegratorOptions o;
  o.method = method;
  o.rel_tol = 1e-8;
  o.abs_tol.assign(static_cast<std::size_t>(states), 1e-12);
  return o;
}

class IntegratorContract : public testing::TestWithParam<IntegrationMethod> {
 protected:
  std::unique_ptr<sim::Integrator> make(const sim::OdeSystem& system) const {
    return sim::make_integrator(system, options_for(GetParam(), system.size()));
  }
};

TEST_P(IntegratorContract, ReportsItsMethod) {
  ExponentialDecay system;
  EXPECT_EQ(make(system)->method(), GetParam());
}

TEST_P(IntegratorContract, ExponentialDecayMatchesTheClosedFormAtTheStops) {
  ExponentialDecay system;
  auto integrator = make(system);
  const double y0 = 1.0;
  integrator->start(0.0, {&y0, 1}, {});
  for (int k = 1; k <= 20; ++k) {
    const double t = 0.1 * k;
    const AdvanceResult r = integrator->advance(t, t);
    ASSERT_EQ(r.outcome, AdvanceOutcome::kReached) << r.message;
    const double exact = std::exp(-ExponentialDecay::kRate_1_s * t);
    // The global error of a method run at rel_tol 1e-8 stays within a hundred times it.
    EXPECT_NEAR(integrator->state()[0], exact, 1e-6 * exact) << "t = " << t;
  }
}

TEST_P(IntegratorContract, ExponentialDecayMatchesTheClosedFormBetweenSteps) {
  ExponentialDecay system;
  auto integrator = make(system);
  const double y0 = 1.0;
  integrator->start(0.0, {&y0, 1}, {});
  for (int k = 1; k <= 20; ++k) {
    const double t_out = 0.1 * k;
    const AdvanceResult r = integrator->advance(t_out, 2.0);
    ASSERT_EQ(r.outcome, AdvanceOutcome::kReached) << r.message;
    const double exact = std::exp(-ExponentialDecay::kRate_1_s * t_out);
    // Outputs within a step come from the method's interpolant, which may be of lower order
    // than the method (ARKODE's: degree q − 1, 1.5e-6 here with 0.14 s steps).
    EXPECT_NEAR(integrator->state()[0], exact, 5e-6 * exact) << "t = " << t_out;
  }
}

TEST_P(IntegratorContract, HarmonicOscillatorMatchesTheClosedFormOverTenPeriods) {
  HarmonicOscillator system;
  auto integrator = make(system);
  const double y0[2] = {1.0, 0.0};
  integrator->start(0.0, y0, {});
  double worst = 0.0;
  for (int k = 1; k <= 1000; ++k) {
    const double t_out = 0.01 * k;
    const AdvanceResult r = integrator->advance(t_out, 10.0);
    ASSERT_NE(r.outcome, AdvanceOutcome::kFailure) << r.message;
    if (r.outcome == AdvanceOutcome::kRoot) {
      --k;  // the same output next
      continue;
    }
    worst = std::max(worst, std::fabs(integrator->state()[0] - HarmonicOscillator::position(r.t)));
    worst = std::max(worst, std::fabs(integrator->state()[1] - HarmonicOscillator::velocity(r.t)) /
                                HarmonicOscillator::kOmega_rad_s);
  }
  EXPECT_LT(worst, 1e-5);
}

/// Every root return over [0, t_end], with the direction root_info reports.
struct Crossing {
  double t;
  int direction;
  double position;  ///< x returned with the root
};
std::vector<Crossing> crossings(sim::Integrator& integrator, double t_end) {
  std::vector<Crossing> found;
  for (int guard = 0; guard < 100; ++guard) {
    const AdvanceResult r = integrator.advance(t_end, t_end);
    EXPECT_NE(r.outcome, AdvanceOutcome::kFailure) << r.message;
    if (r.outcome != AdvanceOutcome::kRoot) break;
    found.push_back({r.t, integrator.root_info()[0], integrator.state()[0]});
  }
  return found;
}

TEST_P(IntegratorContract, AFallingOnlyRootIsNotReportedOnTheRise) {
  HarmonicOscillator system;
  auto integrator = make(system);
  const double y0[2] = {1.0, 0.0};
  const int falling = -1;
  integrator->start(0.0, y0, {&falling, 1});
  const auto found = crossings(*integrator, 1.6);
  ASSERT_EQ(found.size(), 2u);
  EXPECT_NEAR(found[0].t, 0.25, 1e-7);
  EXPECT_NEAR(found[1].t, 1.25, 1e-7);
  for (const auto& c : found) EXPECT_EQ(c.direction, -1) << "t = " << c.t;
}

TEST_P(IntegratorContract, ARisingOnlyRootIsNotReportedOnTheFall) {
  HarmonicOscillator system;
  auto integrator = make(system);
  const double y0[2] = {1.0, 0.0};
  const int rising = +1;
  integrator->start(0.0, y0, {&rising, 1});
  const auto found = crossings(*integrator, 1.6);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NEAR(found[0].t, 0.75, 1e-7);
  EXPECT_EQ(found[0].direction, +1);
}

TEST_P(IntegratorContract, RootsInBothDirectionsWhenNoneIsGiven) {
  HarmonicOscillator system;
  auto integrator = make(system);
  const double y0[2] = {1.0, 0.0};
  integrator->start(0.0, y0, {});
  const auto found = crossings(*integrator, 1.6);
  ASSERT_EQ(found.size(), 3u);
  EXPECT_EQ(found[0].direction, -1);
  EXPECT_EQ(found[1].direction, +1);
  EXPECT_EQ(found[2].direction, -1);
  EXPECT_NEAR(found[1].t, 0.75, 1e-7);
  // The state returned at a root is the state there: x = 0 to the tolerance.
  for (const auto& c : found) EXPECT_NEAR(c.position, 0.0, 1e-6) << "t = " << c.t;
}

TEST_P(IntegratorContract, NeverEvaluatesBeyondTheStopTime) {
  ExponentialDecay system;
  auto integrator = make(system);
  const double y0 = 1.0;
  integrator->start(0.0, {&y0, 1}, {});
  // Outputs before each stop, then the stop itself; then on to the next stop without a
  // restart, as across an ECU sample whose command does not change.
  double t_out = 0.0;
  for (const double t_stop : {0.3, 0.7001, 1.0}) {
    for (t_out += 0.05; t_out < t_stop; t_out += 0.05) {
      const AdvanceResult r = integrator->advance(t_out, t_stop);
      ASSERT_EQ(r.outcome, AdvanceOutcome::kReached) << r.message;
      EXPECT_LE(system.latest_t, t_stop) << "evaluated beyond the stop time " << t_stop;
    }
    const AdvanceResult r = integrator->advance(t_stop, t_stop);
    ASSERT_EQ(r.outcome, AdvanceOutcome::kReached) << r.message;
    EXPECT_EQ(r.t, t_stop);
    EXPECT_LE(system.latest_t, t_stop) << "evaluated beyond the stop time " << t_stop;
    const double exact = std::exp(-ExponentialDecay::kRate_1_s * t_stop);
    EXPECT_NEAR(integrator->state()[0], exact, 1e-6 * exact);
    t_out = t_stop;
  }
}

TEST_P(IntegratorContract, NeverEvaluatesBeyondTheStopTimeOnTheWayToAnOutputBeforeIt) {
  ExponentialDecay system;
  auto integrator = make(system);
  const double y0 = 1.0;
  integrator->start(0.0, {&y0, 1}, {});
  const double t_stop = 0.5;
  for (int k = 1; k <= 5; ++k) {
    const AdvanceResult r = integrator->advance(0.1 * k, t_stop);
    ASSERT_EQ(r.outcome, AdvanceOutcome::kReached) << r.message;
    EXPECT_LE(system.latest_t, t_stop);
  }
}

TEST_P(IntegratorContract, OutputsAreAtExactlyTheTimesAskedFor) {
  HarmonicOscillator system;
  auto integrator = make(system);
  const double y0[2] = {1.0, 0.0};
  integrator->start(0.0, y0, {});
  int outputs = 0;
  for (int k = 1; k <= 300; ++k) {
    const double t_out = static_cast<double>(k) / 1000.0;
    const AdvanceResult r = integrator->advance(t_out, 0.3);
    ASSERT_NE(r.outcome, AdvanceOutcome::kFailure) << r.message;
    if (r.outcome == AdvanceOutcome::kRoot) {
      --k;
      continue;
    }
    ASSERT_EQ(r.t, t_out);  // bit for bit
    EXPECT_NEAR(integrator->state()[0], HarmonicOscillator::position(t_out), 1e-6);
    ++outputs;
  }
  EXPECT_EQ(outputs, 300);
}

TEST_P(IntegratorContract, RestartsAtANewStateAndContinuesFromIt) {
  ExponentialDecay system;
  auto integrator = make(system);
  const double y0 = 1.0;
  integrator->start(0.0, {&y0, 1}, {});
  ASSERT_EQ(integrator->advance(0.5, 0.5).outcome, AdvanceOutcome::kReached);
  const long steps_before = integrator->steps();
  const double y_new = 3.0;  // a jump, as at a discontinuity
  integrator->start(0.5, {&y_new, 1}, {});
  const AdvanceResult r = integrator->advance(1.0, 1.0);
  ASSERT_EQ(r.outcome, AdvanceOutcome::kReached) << r.message;
  EXPECT_EQ(r.t, 1.0);
  const double exact = 3.0 * std::exp(-ExponentialDecay::kRate_1_s * 0.5);
  EXPECT_NEAR(integrator->state()[0], exact, 1e-6 * exact);
  EXPECT_GT(integrator->steps(), steps_before);  // counted over restarts
  EXPECT_EQ(integrator->stats().restarts, 1);
}

TEST_P(IntegratorContract, ARestartSetsTheRootDirectionsAnew) {
  HarmonicOscillator system;
  auto integrator = make(system);
  const double y0[2] = {1.0, 0.0};
  const int falling = -1;
  integrator->start(0.0, y0, {&falling, 1});
  AdvanceResult r = integrator->advance(0.5, 0.5);
  ASSERT_EQ(r.outcome, AdvanceOutcome::kRoot);
  EXPECT_NEAR(r.t, 0.25, 1e-7);
  ASSERT_EQ(integrator->advance(0.5, 0.5).outcome, AdvanceOutcome::kReached);
  // From the state at 0.5 on, rising only: the next root is 0.75's, the fall at 1.25 is not.
  const std::vector<double> y(integrator->state().begin(), integrator->state().end());
  const int rising = +1;
  integrator->start(0.5, y, {&rising, 1});
  const auto found = crossings(*integrator, 1.6);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NEAR(found[0].t, 0.75, 1e-7);
  EXPECT_EQ(found[0].direction, +1);
}

TEST_P(IntegratorContract, AStepBudgetEndsTheCallWithAFailureAndAMessage) {
  HarmonicOscillator system;
  sim::IntegratorOptions options = options_for(GetParam(), system.size());
  options.max_steps_per_advance = 10;
  auto integrator = sim::make_integrator(system, options);
  const double y0[2] = {1.0, 0.0};
  integrator->start(0.0, y0, {});
  AdvanceResult r;
  // Roots on the way come first; 100 periods need far more than 10 steps per call.
  for (int guard = 0; guard < 1000; ++guard) {
    r = integrator->advance(100.0, 100.0);
    if (r.outcome != AdvanceOutcome::kRoot) break;
  }
  ASSERT_EQ(r.outcome, AdvanceOutcome::kFailure);
  EXPECT_NE(r.message.find("mxstep"), std::string::npos) << r.message;
  EXPECT_GT(r.t, 0.0);
  EXPECT_LT(r.t, 100.0);
  // The state is the one of the time returned.
  EXPECT_NEAR(integrator->state()[0], HarmonicOscillator::position(r.t), 1e-5);
}

TEST_P(IntegratorContract, ARecoverableRightHandSideFailureIsRetriedWithASmallerStep) {
  ExponentialDecay system;
  system.fail_once_after_s = 0.4;
  auto integrator = make(system);
  const double y0 = 1.0;
  integrator->start(0.0, {&y0, 1}, {});
  const AdvanceResult r = integrator->advance(1.0, 1.0);
  ASSERT_EQ(r.outcome, AdvanceOutcome::kReached) << r.message;
  EXPECT_TRUE(system.failed);
  const double exact = std::exp(-ExponentialDecay::kRate_1_s);
  EXPECT_NEAR(integrator->state()[0], exact, 1e-6 * exact);
}

TEST_P(IntegratorContract, CountsItsWork) {
  HarmonicOscillator system;
  auto integrator = make(system);
  const double y0[2] = {1.0, 0.0};
  integrator->start(0.0, y0, {});
  EXPECT_EQ(integrator->advance(1.0, 1.0).outcome, AdvanceOutcome::kRoot);
  while (integrator->advance(1.0, 1.0).outcome == AdvanceOutcome::kRoot) {
  }
  const std::vector<double> y(integrator->state().begin(), integrator->state().end());
  integrator->start(1.0, y, {});
  while (integrator->advance(2.0, 2.0).outcome == AdvanceOutcome::kRoot) {
  }
  const sim::IntegratorStats s = integrator->stats();
  EXPECT_EQ(s.steps, integrator->steps());
  EXPECT_GT(s.steps, 20);
  EXPECT_GE(s.rhs_evaluations, s.steps);  // at least one per step
  EXPECT_EQ(s.restarts, 1);
  EXPECT_GT(s.last_step_s, 0.0);
  EXPECT_GE(s.error_test_failures, 0);
  EXPECT_GE(s.nonlinear_failures, 0);
  const bool newton = GetParam() == IntegrationMethod::kCvodeBdf ||
                      GetParam() == IntegrationMethod::kArkodeImplicit;
  if (newton) {
    EXPECT_TRUE(s.analytic_jacobian);
    EXPECT_GT(s.jacobian_evaluations, 0);
    EXPECT_GT(s.linear_setups, 0);
    EXPECT_EQ(s.jacobian_rhs_evaluations, 0);  // the analytic Jacobian
  } else {
    EXPECT_FALSE(s.analytic_jacobian);
    EXPECT_EQ(s.jacobian_evaluations, 0);
    EXPECT_EQ(s.linear_setups, 0);
  }
}

TEST_P(IntegratorContract, DifferenceQuotientsWhenTheAnalyticJacobianIsRefused) {
  HarmonicOscillator system;
  sim::IntegratorOptions options = options_for(GetParam(), system.size());
  options.analytic_jacobian = false;
  auto integrator = sim::make_integrator(system, options);
  const double y0[2] = {1.0, 0.0};
  integrator->start(0.0, y0, {});
  while (integrator->advance(1.0, 1.0).outcome == AdvanceOutcome::kRoot) {
  }
  EXPECT_NEAR(integrator->state()[0], 1.0, 1e-5);
  const sim::IntegratorStats s = integrator->stats();
  EXPECT_FALSE(s.analytic_jacobian);
  const bool newton = GetParam() == IntegrationMethod::kCvodeBdf ||
                      GetParam() == IntegrationMethod::kArkodeImplicit;
  if (newton) {
    EXPECT_EQ(s.jacobian_rhs_evaluations, 2 * s.jacobian_evaluations);
  }
}

TEST_P(IntegratorContract, RejectsAnOrderOutOfItsRange) {
  ExponentialDecay system;
  sim::IntegratorOptions options = options_for(GetParam(), 1);
  options.max_order = 13;
  EXPECT_THROW(sim::make_integrator(system, options), std::invalid_argument);
  options.max_order = 0;
  options.abs_tol = {1e-12, 1e-12};  // two tolerances for one state
  EXPECT_THROW(sim::make_integrator(system, options), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(EveryMethod, IntegratorContract,
                         testing::ValuesIn(sim::kIntegrationMethods),
                         [](const testing::TestParamInfo<IntegrationMethod>& method) {
                           return std::string(sim::to_string(method.param));
                         });

TEST(IntegrationMethodNames, RoundTripAndRejectUnknownNames) {
  for (const IntegrationMethod m : sim::kIntegrationMethods) {
    EXPECT_EQ(sim::parse_integration_method(sim::to_string(m)), m);
  }
  EXPECT_EQ(sim::parse_integration_method("cvode"), std::nullopt);
  EXPECT_EQ(sim::parse_integration_method("CVODE_BDF"), std::nullopt);
  EXPECT_EQ(sim::integration_method_names(), "cvode_bdf, cvode_adams, arkode_dirk, arkode_erk");
}

TEST(IntegratorOptionsDefaults, AreCvodeBdfAtItsLargestOrder) {
  const sim::IntegratorOptions o;
  EXPECT_EQ(o.method, IntegrationMethod::kCvodeBdf);
  EXPECT_EQ(o.max_order, 0);
}

}  // namespace
}  // namespace airsusp
