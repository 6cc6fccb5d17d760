#include "arkode_integrator.hpp"

#include <arkode/arkode.h>
#include <arkode/arkode_arkstep.h>
#include <fmt/format.h>
#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "dense_lu_solver.hpp"
#include "fast_nvector.hpp"

namespace airsusp::sim {

namespace {

/// What the callbacks reach through ARKODE's user data: the system, and what a recovery
/// from a failed explicit stage needs (the last right-hand side's verdict, the end of the
/// last accepted step).
struct CallbackData {
  const OdeSystem* system = nullptr;
  bool recoverable_failure = false;  ///< the last right-hand side returned > 0
  double step_end_t = 0.0;
  std::vector<double> step_end_y;
};

int rhs_callback(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
  auto* data = static_cast<CallbackData*>(user_data);
  const int flag = data->system->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  data->recoverable_failure = flag > 0;
  return flag;
}

int jacobian_callback(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* user_data,
                      N_Vector /*tmp1*/, N_Vector /*tmp2*/, N_Vector /*tmp3*/) {
  const auto* data = static_cast<const CallbackData*>(user_data);
  // A dense SUNMatrix stores its columns contiguously: entry (i, j) at data[i + j n].
  return data->system->jacobian(t, N_VGetArrayPointer(y), N_VGetArrayPointer(fy),
                                SUNDenseMatrix_Data(J));
}

int root_callback(sunrealtype t, N_Vector y, sunrealtype* g, void* user_data) {
  const auto* data = static_cast<const CallbackData*>(user_data);
  return data->system->roots(t, N_VGetArrayPointer(y), g);
}

/// After each accepted step (explicit method): where a failed stage can start again.
int step_end_callback(sunrealtype t, N_Vector y, void* user_data) {
  auto* data = static_cast<CallbackData*>(user_data);
  data->step_end_t = t;
  const sunrealtype* values = N_VGetArrayPointer(y);
  std::copy(values, values + data->step_end_y.size(), data->step_end_y.begin());
  return 0;
}

/// Keeps ARKODE's last error message (warnings, code > 0, are dropped: they are not the
/// cause of a failure).
void error_callback(int code, const char* module, const char* function, char* msg, void* data) {
  if (code > 0) return;
  auto* message = static_cast<std::string*>(data);
  *message = fmt::format("{}/{}: {}", module, function, msg);
}

void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(fmt::format("ARKODE set-up failed in {}", what));
}

/// Restarts after failed explicit stages within one `advance` before it fails (CVODE allows
/// 10 convergence failures per step).
constexpr int kMaxStageRecoveries = 10;

/// The order of `options`'s Runge–Kutta method: 0 gives 5; DIRK 2..5, ERK 2..8 (the orders
/// ARKStepSetOrder has a default table for).
int arkode_order(const IntegratorOptions& options) {
  const bool implicit = options.method == IntegrationMethod::kArkodeImplicit;
  const int largest = implicit ? 5 : 8;
  if (options.max_order == 0) return 5;
  if (options.max_order < 2 || options.max_order > largest) {
    throw std::invalid_argument(fmt::format(
        "IntegratorOptions.max_order: value {} is out of range for {}; accepted [2, {}]",
        options.max_order, to_string(options.method), largest));
  }
  return options.max_order;
}

}  // namespace

struct ArkodeIntegrator::Impl {
  const OdeSystem& system;
  IntegratorOptions options;
  bool implicit = true;
  int order = 5;
  SUNContext context = nullptr;
  void* memory = nullptr;
  N_Vector y = nullptr;
  N_Vector abs_tol = nullptr;
  SUNMatrix matrix = nullptr;        // implicit: the Newton matrix
  SUNLinearSolver solver = nullptr;  // implicit: its dense LU
  bool analytic_jacobian = false;
  long restarts = 0;
  double t_returned = 0.0;  // the time of the state last returned
  std::vector<int> roots_found;
  std::string message;
  CallbackData callback_data;

  Impl(const OdeSystem& s, IntegratorOptions o) : system(s), options(std::move(o)) {
    callback_data.system = &system;
    callback_data.step_end_y.assign(static_cast<std::size_t>(system.size()), 0.0);
  }

  /// ARKStepReset keeps ARKODE's counters, so they are the run's totals.
  IntegratorStats totals() const {
    IntegratorStats s;
    s.restarts = restarts;
    s.analytic_jacobian = analytic_jacobian;
    if (memory == nullptr) return s;
    // A counter ARKODE cannot give (the linear solver's, when explicit) counts 0.
    const auto count = [&](int (*get)(void*, long*)) {
      long value = 0;
      return get(memory, &value) < 0 ? 0L : value;
    };
    s.steps = count(ARKStepGetNumSteps);
    long explicit_rhs = 0;
    long implicit_rhs = 0;
    if (ARKStepGetNumRhsEvals(memory, &explicit_rhs, &implicit_rhs) >= 0) {
      s.rhs_evaluations = explicit_rhs + implicit_rhs;
    }
    s.error_test_failures = count(ARKStepGetNumErrTestFails);
    if (implicit) {
      s.nonlinear_failures = count(ARKStepGetNumNonlinSolvConvFails);
      s.jacobian_evaluations = count(ARKStepGetNumJacEvals);
      s.jacobian_rhs_evaluations = count(ARKStepGetNumLinRhsEvals);
      s.linear_setups = count(ARKStepGetNumLinSolvSetups);
    }
    sunrealtype h = 0.0;
    ARKStepGetLastStep(memory, &h);
    s.last_step_s = h;
    return s;
  }

  void create(double t0) {
    // ARKStep's f = fe + fi: the whole right-hand side on the side the method treats.
    memory = implicit ? ARKStepCreate(nullptr, rhs_callback, t0, y, context)
                      : ARKStepCreate(rhs_callback, nullptr, t0, y, context);
    if (memory == nullptr) throw std::runtime_error("ARKStepCreate failed");
    check(ARKStepSetErrHandlerFn(memory, error_callback, &message), "ARKStepSetErrHandlerFn");
    check(ARKStepSVtolerances(memory, options.rel_tol, abs_tol), "ARKStepSVtolerances");
    check(ARKStepSetUserData(memory, &callback_data), "ARKStepSetUserData");
    check(ARKStepSetOrder(memory, order), "ARKStepSetOrder");
    if (implicit) {
      check(ARKStepSetLinearSolver(memory, solver, matrix), "ARKStepSetLinearSolver");
      analytic_jacobian = options.analytic_jacobian && system.has_jacobian();
      if (analytic_jacobian) check(ARKStepSetJacFn(memory, jacobian_callback), "ARKStepSetJacFn");
      // Outputs from ARKODE's default Hermite interpolant (of degree q − 1 = 4): on
      // y' = −2y at rel_tol 1e-8 its outputs within 0.14 s steps are off by 1.5e-6 (the step
      // ends by 3e-8); the Lagrange one, advised for stiff problems, by 6e-5.
      // A new Newton matrix whenever γ = h a_ii changes. ARKODE's default keeps the matrix
      // for changes up to 20 % but its convergence test still uses the rate measured with a
      // current one, and so accepts a first iterate that is far from converged: on the
      // undamped oscillator at rel_tol 1e-8 the error after 10 periods was 2.5e-2 by
      // default and 2.3e-6 so, for the same work (h changes seldom; the LU is small).
      check(ARKStepSetDeltaGammaMax(memory, 1e-9), "ARKStepSetDeltaGammaMax");
    } else {
      check(ARKStepSetPostprocessStepFn(memory, step_end_callback), "ARKStepSetPostprocessStepFn");
    }
    check(ARKStepSetMaxNumSteps(memory, options.max_steps_per_advance), "ARKStepSetMaxNumSteps");
    if (options.max_step_s > 0.0) check(ARKStepSetMaxStep(memory, options.max_step_s), "max step");
    if (system.root_count() > 0) {
      check(ARKStepRootInit(memory, system.root_count(), root_callback), "ARKStepRootInit");
      check(ARKStepSetNoInactiveRootWarn(memory), "ARKStepSetNoInactiveRootWarn");
    }
  }
};

ArkodeIntegrator::ArkodeIntegrator(const OdeSystem& system, IntegratorOptions options)
    : impl_(std::make_unique<Impl>(system, std::move(options))) {
  Impl& m = *impl_;
  const auto n = static_cast<sunindextype>(system.size());
  if (static_cast<int>(m.options.abs_tol.size()) != system.size()) {
    throw std::invalid_argument("IntegratorOptions.abs_tol needs one tolerance per state");
  }
  if (m.options.method != IntegrationMethod::kArkodeImplicit &&
      m.options.method != IntegrationMethod::kArkodeExplicit) {
    throw std::invalid_argument(
        fmt::format("ArkodeIntegrator: method {} is not ARKODE's", to_string(m.options.method)));
  }
  m.implicit = m.options.method == IntegrationMethod::kArkodeImplicit;
  m.order = arkode_order(m.options);
  check(SUNContext_Create(nullptr, &m.context), "SUNContext_Create");
  // Serial vectors with kernels compiled here (fast_nvector.hpp); ARKODE's internal
  // vectors are clones of y.
  m.y = new_fast_serial_vector(n, m.context);
  m.abs_tol = new_fast_serial_vector(n, m.context);
  if (m.y == nullptr || m.abs_tol == nullptr) throw std::runtime_error("N_VNew_Serial failed");
  for (sunindextype i = 0; i < n; ++i) {
    NV_Ith_S(m.y, i) = 0.0;
    NV_Ith_S(m.abs_tol, i) = m.options.abs_tol[static_cast<std::size_t>(i)];
  }
  if (m.implicit) {
    m.matrix = install_fast_dense_matrix_ops(SUNDenseMatrix(n, n, m.context));
    m.solver = new_dense_lu_solver(m.y, m.matrix, m.context);  // dense_lu_solver.hpp
    if (m.solver == nullptr) throw std::runtime_error("new_dense_lu_solver failed");
  }
  m.roots_found.assign(static_cast<std::size_t>(system.root_count()), 0);
}

ArkodeIntegrator::~ArkodeIntegrator() {
  Impl& m = *impl_;
  if (m.memory != nullptr) ARKStepFree(&m.memory);
  if (m.solver != nullptr) SUNLinSolFree(m.solver);
  if (m.matrix != nullptr) SUNMatDestroy(m.matrix);
  if (m.abs_tol != nullptr) N_VDestroy(m.abs_tol);
  if (m.y != nullptr) N_VDestroy(m.y);
  if (m.context != nullptr) SUNContext_Free(&m.context);
}

IntegrationMethod ArkodeIntegrator::method() const { return impl_->options.method; }

void ArkodeIntegrator::start(double t0, std::span<const double> y0,
                             std::span<const int> root_directions) {
  Impl& m = *impl_;
  for (std::size_t i = 0; i < y0.size(); ++i) NV_Ith_S(m.y, static_cast<sunindextype>(i)) = y0[i];
  if (m.memory == nullptr) {
    m.create(t0);
  } else {
    // The state and time anew; the step size, the counters and every option stay.
    check(ARKStepReset(m.memory, t0, m.y), "ARKStepReset");
    ++m.restarts;
  }
  m.t_returned = t0;
  m.callback_data.step_end_t = t0;
  std::copy(y0.begin(), y0.end(), m.callback_data.step_end_y.begin());
  std::fill(m.roots_found.begin(), m.roots_found.end(), 0);
  if (m.system.root_count() > 0) {
    std::vector<int> directions(root_directions.begin(), root_directions.end());
    directions.resize(static_cast<std::size_t>(m.system.root_count()), 0);
    check(ARKStepSetRootDirection(m.memory, directions.data()), "ARKStepSetRootDirection");
  }
}

AdvanceResult ArkodeIntegrator::advance(double t_out, double t_stop) {
  Impl& m = *impl_;
  AdvanceResult result;
  m.message.clear();
  check(ARKStepSetStopTime(m.memory, t_stop), "ARKStepSetStopTime");
  // ARK_NORMAL: steps until a step passes t_out (or stops at t_stop), the roots checked up
  // to t_out, and returns the interpolant at t_out; an output within the last step is
  // interpolated without stepping.
  sunrealtype t_reached = std::numeric_limits<double>::quiet_NaN();  // unset by some failures
  int flag = ARKStepEvolve(m.memory, t_out, m.y, &t_reached, ARK_NORMAL);
  // ARKODE's explicit stages cannot recover from a recoverable right-hand-side failure
  // (a trial state outside the model's domain): restart at the end of the last accepted
  // step with a quarter of the step that failed, as an implicit method would retry.
  for (int retry = 0; flag < 0 && !m.implicit && m.callback_data.recoverable_failure &&
                      retry < kMaxStageRecoveries;
       ++retry) {
    sunrealtype h_failed = 0.0;
    ARKStepGetCurrentStep(m.memory, &h_failed);
    const CallbackData& d = m.callback_data;
    const double t_restart = d.step_end_t;
    for (std::size_t i = 0; i < d.step_end_y.size(); ++i) {
      NV_Ith_S(m.y, static_cast<sunindextype>(i)) = d.step_end_y[i];
    }
    m.callback_data.recoverable_failure = false;
    m.message.clear();
    check(ARKStepReset(m.memory, t_restart, m.y), "ARKStepReset");
    check(ARKStepSetInitStep(m.memory, 0.25 * std::fabs(h_failed)), "ARKStepSetInitStep");
    check(ARKStepSetStopTime(m.memory, t_stop), "ARKStepSetStopTime");
    t_reached = std::numeric_limits<double>::quiet_NaN();
    flag = ARKStepEvolve(m.memory, t_out, m.y, &t_reached, ARK_NORMAL);
  }
  result.flag = flag;
  if (flag < 0) {
    result.outcome = AdvanceOutcome::kFailure;
    result.t = std::isnan(t_reached) ? m.t_returned : t_reached;
    m.t_returned = result.t;
    if (m.message.empty()) {
      char* name = ARKStepGetReturnFlagName(flag);  // allocated by ARKODE
      result.message = name;
      std::free(name);
    } else {
      result.message = m.message;
    }
    return result;
  }
  m.t_returned = t_reached;
  result.t = t_reached;
  if (flag == ARK_ROOT_RETURN) {
    ARKStepGetRootInfo(m.memory, m.roots_found.data());
    result.outcome = AdvanceOutcome::kRoot;
  }
  return result;
}

std::span<const double> ArkodeIntegrator::state() const {
  return {N_VGetArrayPointer(impl_->y), static_cast<std::size_t>(impl_->system.size())};
}

long ArkodeIntegrator::steps() const {
  long value = 0;
  if (impl_->memory != nullptr) ARKStepGetNumSteps(impl_->memory, &value);
  return value;
}

std::span<const int> ArkodeIntegrator::root_info() { return impl_->roots_found; }

IntegratorStats ArkodeIntegrator::stats() const { return impl_->totals(); }

}  // namespace airsusp::sim
