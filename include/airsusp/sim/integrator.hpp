#pragma once
/// The integrator interface: start or restart an OdeSystem at a state, advance it to an
/// output time without stepping past a stop time, report roots (with their directions) and
/// failures, count the work. The methods behind it (IntegrationMethod) are SUNDIALS' CVODE
/// and ARKODE; the simulator holds an `Integrator` and knows nothing of which.

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "airsusp/sim/ode_system.hpp"

namespace airsusp::sim {

/// The integration methods, by the name files and the command line use (to_string).
enum class IntegrationMethod {
  /// "cvode_bdf": CVODE, variable-order (1..5) variable-step BDF, Newton iteration on the
  /// dense Newton matrix I − γJ (J analytic where the system has it). For stiff loops.
  kCvodeBdf,
  /// "cvode_adams": CVODE, variable-order (1..12) Adams–Moulton, fixed-point (functional)
  /// iteration: no Jacobian, no linear solve. For non-stiff loops.
  kCvodeAdams,
  /// "arkode_dirk": ARKODE's ARKStep, a diagonally implicit Runge–Kutta method of fixed
  /// order (5 by default: ARK5(4)8L[2]SA's implicit table), Newton iteration with the same
  /// dense solver and Jacobian as cvode_bdf. A restart keeps the step size (ARKStepReset).
  kArkodeImplicit,
  /// "arkode_erk": ARKODE's ARKStep, an explicit Runge–Kutta method of fixed order (5 by
  /// default: Cash–Karp 6-4-5). For non-stiff loops; a restart keeps the step size.
  kArkodeExplicit,
};

/// Every method, in declaration order (for tests, benchmarks and the lists of accepted names).
inline constexpr IntegrationMethod kIntegrationMethods[] = {
    IntegrationMethod::kCvodeBdf, IntegrationMethod::kCvodeAdams,
    IntegrationMethod::kArkodeImplicit, IntegrationMethod::kArkodeExplicit};

/// "cvode_bdf", "cvode_adams", "arkode_dirk" or "arkode_erk".
std::string_view to_string(IntegrationMethod method);
/// The method of that name (to_string's), or nothing.
std::optional<IntegrationMethod> parse_integration_method(std::string_view name);
/// The accepted names, comma-separated ("cvode_bdf, cvode_adams, ..."), for error messages.
std::string integration_method_names();

struct IntegratorOptions {
  IntegrationMethod method = IntegrationMethod::kCvodeBdf;
  double rel_tol = 1.0e-8;
  std::vector<double> abs_tol;         ///< one per state component
  long max_steps_per_advance = 20000;  ///< steps one `advance` call may take (mxstep)
  /// CVODE: the largest order it may use (BDF 1..5, Adams 1..12). ARKODE: the order of its
  /// fixed-order method (DIRK 2..5, ERK 2..8). 0: the method's default (BDF 5, Adams 12,
  /// ARKODE 5).
  int max_order = 0;
  double max_step_s = 0.0;  ///< 0: no limit
  /// Use the system's analytic Jacobian if it has one; false: difference quotients always.
  /// (Methods without a Jacobian ignore it.)
  bool analytic_jacobian = true;
};

/// Counters of one integrator, summed over restarts.
struct IntegratorStats {
  long steps = 0;
  /// Right-hand sides evaluated by the method (ARKODE: explicit and implicit parts).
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
  int flag = 0;         ///< the SUNDIALS integrator's return flag
  std::string message;  ///< its message on failure
};

/// An integrator of one OdeSystem (which must outlive it). Not copyable.
class Integrator {
 public:
  virtual ~Integrator() = default;
  Integrator() = default;
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  virtual IntegrationMethod method() const = 0;

  /// (Re)starts at (t0, y0) with the root directions given (+1 rising, −1 falling, 0 both;
  /// missing entries 0): the way across a known discontinuity (SPEC §5). CVODE forgets its
  /// step history (order 1 again); ARKODE keeps its step size.
  virtual void start(double t0, std::span<const double> y0,
                     std::span<const int> root_directions) = 0;

  /// Integrates towards `t_out` without passing `t_stop` (t_out ≤ t_stop) and without
  /// evaluating the system beyond it. Returns t = t_out exactly when reached, t = t_stop
  /// exactly when stopped there. Stops early at a root or a failure; the state is then that
  /// of the returned time.
  virtual AdvanceResult advance(double t_out, double t_stop) = 0;

  virtual std::span<const double> state() const = 0;
  /// Steps taken since construction (the cheap part of `stats`).
  virtual long steps() const = 0;
  /// For each root function, +1 or −1 when it crossed zero rising or falling at the last
  /// root return, else 0.
  virtual std::span<const int> root_info() = 0;
  virtual IntegratorStats stats() const = 0;
};

/// The integrator of `options.method` for `system`. Throws std::invalid_argument for
/// options it cannot use (abs_tol not one per state, an order out of the method's range).
std::unique_ptr<Integrator> make_integrator(const OdeSystem& system, IntegratorOptions options);

}  // namespace airsusp::sim
