#pragma once
/// SUNDIALS ARKODE's ARKStep behind the Integrator interface (integrator.hpp): a
/// diagonally implicit Runge–Kutta method with Newton iteration on the dense direct solver
/// and the system's analytic Jacobian where it has one (IntegrationMethod::kArkodeImplicit),
/// or an explicit one (kArkodeExplicit). Outputs in ARK_NORMAL mode, at t_out exactly; a
/// restart (`start` after the first) is ARKStepReset, which keeps the step size, so a loop
/// restarted at every ECU sample does not begin each sample with a tiny first step.
///
/// Private to the library: construct it through make_integrator.

#include <memory>
#include <span>

#include "airsusp/sim/integrator.hpp"

namespace airsusp::sim {

class ArkodeIntegrator final : public Integrator {
 public:
  /// `options.method` must be kArkodeImplicit or kArkodeExplicit (std::invalid_argument
  /// otherwise, and for an order without a default table: DIRK 2..5, ERK 2..8).
  ArkodeIntegrator(const OdeSystem& system, IntegratorOptions options);
  ~ArkodeIntegrator() override;

  IntegrationMethod method() const override;
  void start(double t0, std::span<const double> y0, std::span<const int> root_directions) override;
  AdvanceResult advance(double t_out, double t_stop) override;
  std::span<const double> state() const override;
  long steps() const override;
  std::span<const int> root_info() override;
  IntegratorStats stats() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace airsusp::sim
