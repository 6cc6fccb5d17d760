#pragma once
/// SUNDIALS CVODE behind the Integrator interface (integrator.hpp): variable-order BDF with
/// Newton iteration on a dense direct linear solver (IntegrationMethod::kCvodeBdf), or
/// Adams–Moulton with fixed-point iteration (kCvodeAdams). The Newton matrix uses the
/// system's analytic Jacobian where it has one (OdeSystem::has_jacobian), else CVODE's
/// difference quotients.
///
/// Construct it through make_integrator; this header is public only while the simulator
/// names the class itself.

#include <memory>
#include <span>

#include "airsusp/sim/integrator.hpp"
#include "airsusp/sim/ode_system.hpp"

namespace airsusp::sim {

class CvodeIntegrator final : public Integrator {
 public:
  /// `options.method` must be kCvodeBdf or kCvodeAdams (std::invalid_argument otherwise).
  CvodeIntegrator(const OdeSystem& system, IntegratorOptions options);
  ~CvodeIntegrator() override;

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
