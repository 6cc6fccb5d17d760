// The implicit methods on a stiff problem (λ = 1e5, where an explicit method would need
// steps of 1e-5 s): their error follows the tolerance asked for. The contract every method
// meets is integrator_contract_test.cpp.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "airsusp/sim/integrator.hpp"

namespace airsusp {
namespace {

/// y' = −λ (y − cos t) − sin t has the solution y = cos t for y(0) = 1, stiff for large λ.
class StiffCosine final : public sim::OdeSystem {
 public:
  explicit StiffCosine(double lambda) : lambda_(lambda) {}
  int size() const override { return 1; }
  int rhs(double t, const double* y, double* ydot) const override {
    ydot[0] = -lambda_ * (y[0] - std::cos(t)) - std::sin(t);
    return 0;
  }

 private:
  double lambda_;
};

class StiffIntegrator : public ::testing::TestWithParam<sim::IntegrationMethod> {};

TEST_P(StiffIntegrator, ErrorFollowsTheToleranceOnAStiffProblem) {
  double previous = 1.0;
  for (double tol : {1e-4, 1e-6, 1e-8, 1e-10}) {
    StiffCosine system(1e5);
    sim::IntegratorOptions options;
    options.method = GetParam();
    options.rel_tol = tol;
    options.abs_tol = {tol};
    const auto integrator_owner = sim::make_integrator(system, options);
    sim::Integrator& integrator = *integrator_owner;
    const double y0 = 1.0;
    integrator.start(0.0, {&y0, 1}, {});
    const auto result = integrator.advance(2.0, 2.0);
    ASSERT_EQ(result.outcome, sim::AdvanceOutcome::kReached);
    const double error = std::fabs(integrator.state()[0] - std::cos(2.0));
    EXPECT_LT(error, 100.0 * tol) << "tol " << tol;
    EXPECT_LT(error, previous) << "tol " << tol;
    previous = error;
  }
}

INSTANTIATE_TEST_SUITE_P(Implicit, StiffIntegrator,
                         ::testing::Values(sim::IntegrationMethod::kCvodeBdf,
                                           sim::IntegrationMethod::kArkodeImplicit),
                         [](const auto& method) { return std::string(sim::to_string(method.param)); });

}  // namespace
}  // namespace airsusp
