#pragma once
/// SUNDIALS CVODE (variable-order BDF, Newton iteration, dense direct linear solver)
/// behind a small interface: start or restart at a state, advance to an output time
/// without stepping past a stop time, report roots and failures. The Newton matrix uses the
/// system's analytic Jacobian where it has one (OdeSystem::has_jacobian), else CVODE's
/// difference quotients.

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "airsusp/sim/ode_system.hpp"

namespace airsusp::sim {

struct IntegratorOptions {
  double rel_tol = 1.0e-8;
  std::vector<double> abs_tol;         ///< one per state component
  long max_steps_per_advance = 20000;  ///< CVODE's mxstep for one `advance` call
  int max_order = 5;                   ///< BDF order limit (1..5)
  double max_step_s = 0.0;             ///< 0: no limit
  /// Use the system's analytic Jacobian if it has one; false: difference quotients always.
  bool analytic_jacobian = true;
};

/// Counters of one integrator, summed over restarts.
struct IntegratorStats {
  long steps = 0;
  long rhs_evaluations = 0;
  long jacobian_evaluations = 0;
  /// Right-hand sides spent on difference-quotient Jacobians (n per Jacobian; 0 with an
  /// analytic one). Not counted in rhs_evaluations.
  long jacobian_rhs_evaluations = 0;
  long linear_setups = 0;  ///< factorisations of the Newton matrix I − γ J
  long error_test_failures = 0;
  long nonlinear_failures = 0;
  long restarts = 0;
  double last_step_s = 0.0;
  bool analytic_jacobian = false;  ///< the system's analytic Jacobian was used
};

enum class AdvanceOutcome { kReached, kRoot, kFailure };

struct AdvanceResult {
  AdvanceOutcome outcome = AdvanceOutcome::kReached;
  double t = 0.0;       ///< time reached
  int flag = 0;         ///< CVODE's return flag
  std::string message;  ///< CVODE's message on failure
};

class CvodeIntegrator {
 public:
  CvodeIntegrator(const OdeSystem& system, IntegratorOptions options);
  ~CvodeIntegrator();
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  /// (Re)starts at (t0, y0) with the root directions given (+1 rising, −1 falling, 0 both),
  /// forgetting the step history: the way across a known discontinuity (SPEC §5).
  void start(double t0, std::span<const double> y0, std::span<const int> root_directions);

  /// Integrates towards `t_out` without passing `t_stop` (t_out ≤ t_stop). Stops early at a
  /// root or a failure; the state is then that of the returned time.
  AdvanceResult advance(double t_out, double t_stop);

  std::span<const double> state() const;
  /// Steps taken since construction (the cheap part of `stats`).
  long steps() const;
  /// For each root function, +1 or −1 when it crossed zero rising or falling at the last
  /// root return, else 0.
  std::span<const int> root_info();
  IntegratorStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace airsusp::sim
