#include "cvode_integrator.hpp"

#include <cvode/cvode.h>
#include <fmt/format.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "dense_lu_solver.hpp"
#include "fast_nvector.hpp"

namespace airsusp::sim {

namespace {

int rhs_callback(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
  const auto* system = static_cast<const OdeSystem*>(user_data);
  return system->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
}

int jacobian_callback(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* user_data,
                      N_Vector /*tmp1*/, N_Vector /*tmp2*/, N_Vector /*tmp3*/) {
  const auto* system = static_cast<const OdeSystem*>(user_data);
  // A dense SUNMatrix stores its columns contiguously: entry (i, j) at data[i + j n].
  return system->jacobian(t, N_VGetArrayPointer(y), N_VGetArrayPointer(fy), SUNDenseMatrix_Data(J));
}

int root_callback(sunrealtype t, N_Vector y, sunrealtype* g, void* user_data) {
  const auto* system = static_cast<const OdeSystem*>(user_data);
  return system->roots(t, N_VGetArrayPointer(y), g);
}

void error_callback(int /*code*/, const char* module, const char* function, char* msg, void* data) {
  auto* message = static_cast<std::string*>(data);
  *message = std::string(module) + "/" + function + ": " + msg;
}

void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("CVODE set-up failed in ") + what);
}

/// The order limit of `options` for CVODE's method: BDF 1..5, Adams 1..12, 0 the largest.
int cvode_max_order(const IntegratorOptions& options) {
  const bool adams = options.method == IntegrationMethod::kCvodeAdams;
  const int largest = adams ? 12 : 5;
  if (options.max_order == 0) return largest;
  if (options.max_order < 1 || options.max_order > largest) {
    throw std::invalid_argument(fmt::format(
        "IntegratorOptions.max_order: value {} is out of range for {}; accepted [1, {}]",
        options.max_order, to_string(options.method), largest));
  }
  return options.max_order;
}

}  // namespace

struct CvodeIntegrator::Impl {
  const OdeSystem& system;
  IntegratorOptions options;
  SUNContext context = nullptr;
  void* memory = nullptr;
  N_Vector y = nullptr;
  N_Vector abs_tol = nullptr;
  SUNMatrix matrix = nullptr;                // BDF: the Newton matrix
  SUNLinearSolver solver = nullptr;          // BDF: its dense LU
  SUNNonlinearSolver fixed_point = nullptr;  // Adams: the functional iteration
  bool adams = false;
  int max_order = 5;
  bool initialised = false;
  bool stepped = false;       // a step was taken since the last (re)start
  bool roots_checked = true;  // every root up to the end of the last step is known
  // A root found beyond the output returned instead; roots_found still holds its
  // information (nothing calls CVode until it is returned).
  std::optional<double> deferred_root_t;
  double t_returned = 0.0;  // the time of the state last returned
  bool analytic_jacobian = false;
  std::vector<int> roots_found;
  std::string message;
  IntegratorStats accumulated;  // counters of finished segments

  Impl(const OdeSystem& s, IntegratorOptions o) : system(s), options(std::move(o)) {}

  IntegratorStats segment_stats() const {
    IntegratorStats s;
    if (!initialised) return s;
    // A counter CVODE cannot give (the linear solver's, with Adams) counts 0.
    const auto count = [&](int (*get)(void*, long*)) {
      long value = 0;
      return get(memory, &value) < 0 ? 0L : value;
    };
    s.steps = count(CVodeGetNumSteps);
    s.rhs_evaluations = count(CVodeGetNumRhsEvals);
    s.error_test_failures = count(CVodeGetNumErrTestFails);
    s.nonlinear_failures = count(CVodeGetNumNonlinSolvConvFails);
    if (!adams) {
      s.jacobian_evaluations = count(CVodeGetNumJacEvals);
      s.jacobian_rhs_evaluations = count(CVodeGetNumLinRhsEvals);
      s.linear_setups = count(CVodeGetNumLinSolvSetups);
    }
    sunrealtype h = 0.0;
    CVodeGetLastStep(memory, &h);
    s.last_step_s = h;
    return s;
  }
};

CvodeIntegrator::CvodeIntegrator(const OdeSystem& system, IntegratorOptions options)
    : impl_(std::make_unique<Impl>(system, std::move(options))) {
  Impl& m = *impl_;
  const auto n = static_cast<sunindextype>(system.size());
  if (static_cast<int>(m.options.abs_tol.size()) != system.size()) {
    throw std::invalid_argument("IntegratorOptions.abs_tol needs one tolerance per state");
  }
  if (m.options.method != IntegrationMethod::kCvodeBdf &&
      m.options.method != IntegrationMethod::kCvodeAdams) {
    throw std::invalid_argument(
        fmt::format("CvodeIntegrator: method {} is not CVODE's", to_string(m.options.method)));
  }
  m.adams = m.options.method == IntegrationMethod::kCvodeAdams;
  m.max_order = cvode_max_order(m.options);
  check(SUNContext_Create(nullptr, &m.context), "SUNContext_Create");
  // Serial vectors with kernels compiled here: Debian's SUNDIALS is built without
  // optimisation (fast_nvector.hpp). CVODE's internal vectors are clones of y.
  m.y = new_fast_serial_vector(n, m.context);
  m.abs_tol = new_fast_serial_vector(n, m.context);
  for (sunindextype i = 0; i < n; ++i) {
    NV_Ith_S(m.y, i) = 0.0;
    NV_Ith_S(m.abs_tol, i) = m.options.abs_tol[static_cast<std::size_t>(i)];
  }
  m.memory = CVodeCreate(m.adams ? CV_ADAMS : CV_BDF, m.context);
  if (m.memory == nullptr) throw std::runtime_error("CVodeCreate failed");
  check(CVodeSetErrHandlerFn(m.memory, error_callback, &m.message), "CVodeSetErrHandlerFn");
  if (m.adams) {
    // Adams for non-stiff systems: the corrector by fixed-point iteration, no Jacobian.
    m.fixed_point = SUNNonlinSol_FixedPoint(m.y, 0, m.context);
    if (m.fixed_point == nullptr) throw std::runtime_error("SUNNonlinSol_FixedPoint failed");
  } else {
    m.matrix = install_fast_dense_matrix_ops(SUNDenseMatrix(n, n, m.context));
    m.solver = new_dense_lu_solver(m.y, m.matrix, m.context);  // dense_lu_solver.hpp
  }
  m.roots_found.assign(static_cast<std::size_t>(system.root_count()), 0);
}

CvodeIntegrator::~CvodeIntegrator() {
  Impl& m = *impl_;
  if (m.memory != nullptr) CVodeFree(&m.memory);
  if (m.fixed_point != nullptr) SUNNonlinSolFree(m.fixed_point);
  if (m.solver != nullptr) SUNLinSolFree(m.solver);
  if (m.matrix != nullptr) SUNMatDestroy(m.matrix);
  if (m.abs_tol != nullptr) N_VDestroy(m.abs_tol);
  if (m.y != nullptr) N_VDestroy(m.y);
  if (m.context != nullptr) SUNContext_Free(&m.context);
}

void CvodeIntegrator::start(double t0, std::span<const double> y0,
                            std::span<const int> root_directions) {
  Impl& m = *impl_;
  for (std::size_t i = 0; i < y0.size(); ++i) NV_Ith_S(m.y, static_cast<sunindextype>(i)) = y0[i];
  if (!m.initialised) {
    check(CVodeInit(m.memory, rhs_callback, t0, m.y), "CVodeInit");
    check(CVodeSVtolerances(m.memory, m.options.rel_tol, m.abs_tol), "CVodeSVtolerances");
    check(CVodeSetUserData(m.memory, const_cast<OdeSystem*>(&m.system)), "CVodeSetUserData");
    if (m.adams) {
      check(CVodeSetNonlinearSolver(m.memory, m.fixed_point), "CVodeSetNonlinearSolver");
    } else {
      check(CVodeSetLinearSolver(m.memory, m.solver, m.matrix), "CVodeSetLinearSolver");
      m.analytic_jacobian = m.options.analytic_jacobian && m.system.has_jacobian();
      if (m.analytic_jacobian) check(CVodeSetJacFn(m.memory, jacobian_callback), "CVodeSetJacFn");
    }
    check(CVodeSetMaxNumSteps(m.memory, m.options.max_steps_per_advance), "CVodeSetMaxNumSteps");
    check(CVodeSetMaxOrd(m.memory, m.max_order), "CVodeSetMaxOrd");
    if (m.options.max_step_s > 0.0)
      check(CVodeSetMaxStep(m.memory, m.options.max_step_s), "max step");
    if (m.system.root_count() > 0) {
      check(CVodeRootInit(m.memory, m.system.root_count(), root_callback), "CVodeRootInit");
      check(CVodeSetNoInactiveRootWarn(m.memory), "CVodeSetNoInactiveRootWarn");
    }
    m.initialised = true;
  } else {
    const IntegratorStats s = m.segment_stats();
    m.accumulated.steps += s.steps;
    m.accumulated.rhs_evaluations += s.rhs_evaluations;
    m.accumulated.jacobian_evaluations += s.jacobian_evaluations;
    m.accumulated.error_test_failures += s.error_test_failures;
    m.accumulated.nonlinear_failures += s.nonlinear_failures;
    m.accumulated.jacobian_rhs_evaluations += s.jacobian_rhs_evaluations;
    m.accumulated.linear_setups += s.linear_setups;
    m.accumulated.restarts += 1;
    check(CVodeReInit(m.memory, t0, m.y), "CVodeReInit");
  }
  m.stepped = false;
  m.roots_checked = true;
  m.deferred_root_t.reset();
  m.t_returned = t0;
  if (m.system.root_count() > 0) {
    std::vector<int> directions(root_directions.begin(), root_directions.end());
    directions.resize(static_cast<std::size_t>(m.system.root_count()), 0);
    check(CVodeSetRootDirection(m.memory, directions.data()), "CVodeSetRootDirection");
  }
}

AdvanceResult CvodeIntegrator::advance(double t_out, double t_stop) {
  // Two ways to reach t_out, with the same steps and the same interpolated output:
  // - CV_NORMAL, which steps until it passes t_out and checks the root functions up to
  //   t_out on the way, so it checks them once more at every output time;
  // - CV_ONE_STEP, one step at a time, the roots checked over each whole step, and outputs
  //   within the last step from its interpolant without calling CVode at all.
  // A dense output grid (1 kHz, about two outputs per step in the thesis tests) wants the
  // second; many steps to the next output (the sampled loop restarting at every ECU sample)
  // the first, whose per-call overhead is then paid once for all those steps. The choice is
  // made per call from the step size CVODE will try next.
  Impl& m = *impl_;
  AdvanceResult result;
  CVodeSetStopTime(m.memory, t_stop);
  // The interpolant of the last step at t_out, as CV_NORMAL returns an output within it.
  const auto interpolate = [&](double t) {
    const int flag = CVodeGetDky(m.memory, t, 0, m.y);
    if (flag < 0) {
      result.outcome = AdvanceOutcome::kFailure;
      result.flag = flag;
      result.t = m.t_returned;
      result.message = m.message.empty() ? "CVodeGetDky failed" : m.message;
      return result;
    }
    m.t_returned = t;
    result.t = t;
    return result;
  };
  const auto failure = [&](int flag, double t) {
    result.outcome = AdvanceOutcome::kFailure;
    result.flag = flag;
    // Some of CVODE's failures (a root function's at the start of a call, in cvRcheck2)
    // return before they set tret, and leave the state as last returned: the time reached
    // is then that state's.
    if (std::isnan(t)) t = m.t_returned;
    result.t = t;
    if (m.message.empty()) {
      char* name = CVodeGetReturnFlagName(flag);  // allocated by CVODE
      result.message = name;
      std::free(name);
    } else {
      result.message = m.message;
    }
    return result;
  };

  if (m.deferred_root_t) {
    // A root found beyond an output of its step: the outputs before it come first, then
    // the root with the state CVODE returned there (its interpolant at the root).
    const double t_root = *m.deferred_root_t;
    if (t_out < t_root) return interpolate(t_out);
    m.deferred_root_t.reset();
    result = interpolate(t_root);
    if (result.outcome == AdvanceOutcome::kFailure) return result;
    result.outcome = AdvanceOutcome::kRoot;
    result.flag = CV_ROOT_RETURN;
    return result;
  }

  sunrealtype t_now = 0.0;  // the end of the last step (tn)
  CVodeGetCurrentTime(m.memory, &t_now);
  // Every root of the last step is known unless the last return was a root (the rest of
  // its step is unchecked) or a CV_NORMAL output (checked only up to that output).
  if (m.stepped && m.roots_checked && t_now >= t_out) return interpolate(t_out);

  sunrealtype h_next = 0.0;
  if (m.stepped) CVodeGetCurrentStep(m.memory, &h_next);
  if (!m.stepped || t_now + h_next < t_out) {
    sunrealtype t_reached = std::numeric_limits<double>::quiet_NaN();  // unset by some failures
    const int flag = CVode(m.memory, t_out, m.y, &t_reached, CV_NORMAL);
    if (flag < 0) return failure(flag, t_reached);
    m.stepped = true;
    m.t_returned = t_reached;
    result.flag = flag;
    result.t = t_reached;
    if (flag == CV_ROOT_RETURN) {
      CVodeGetRootInfo(m.memory, m.roots_found.data());
      result.outcome = AdvanceOutcome::kRoot;
    }
    CVodeGetCurrentTime(m.memory, &t_now);
    m.roots_checked = flag != CV_ROOT_RETURN && t_now <= t_reached;
    return result;
  }

  // One step at a time. Where the last step's roots are not all checked, the first call
  // checks the rest of it and returns its end (or the next root) without stepping on.
  for (long steps_taken = 0;; ++steps_taken) {
    if (steps_taken == m.options.max_steps_per_advance) {
      result.outcome = AdvanceOutcome::kFailure;
      result.flag = CV_TOO_MUCH_WORK;
      result.t = m.t_returned;
      // CVODE's own message for its mxstep limit in CV_NORMAL.
      char text[128];
      std::snprintf(text, sizeof text,
                    "CVODE/CVode: At t = %lg, mxstep steps taken before reaching tout.",
                    m.t_returned);
      result.message = text;
      return result;
    }
    sunrealtype t_reached = std::numeric_limits<double>::quiet_NaN();  // unset by some failures
    const int flag = CVode(m.memory, t_out, m.y, &t_reached, CV_ONE_STEP);
    if (flag < 0) return failure(flag, t_reached);
    m.stepped = true;
    m.t_returned = t_reached;
    m.roots_checked = flag != CV_ROOT_RETURN;
    result.flag = flag;
    if (flag == CV_ROOT_RETURN) {
      CVodeGetRootInfo(m.memory, m.roots_found.data());
      if (t_reached > t_out) {
        // CV_NORMAL returns the output t_out of this step before the root beyond it.
        m.deferred_root_t = t_reached;
        return interpolate(t_out);
      }
      result.outcome = AdvanceOutcome::kRoot;
      result.t = t_reached;
      return result;
    }
    // CV_TSTOP_RETURN: at t_stop exactly, CVODE's state there; no further (CVODE forgets
    // the stop time once reached), even when t_out lies beyond it.
    if (flag == CV_TSTOP_RETURN && t_out >= t_reached) {
      result.t = t_reached;
      return result;
    }
    if (t_reached >= t_out) return interpolate(t_out);
  }
}

IntegrationMethod CvodeIntegrator::method() const { return impl_->options.method; }

long CvodeIntegrator::steps() const {
  const Impl& m = *impl_;
  long value = 0;
  if (m.initialised) CVodeGetNumSteps(m.memory, &value);
  return m.accumulated.steps + value;
}

std::span<const double> CvodeIntegrator::state() const {
  return {N_VGetArrayPointer(impl_->y), static_cast<std::size_t>(impl_->system.size())};
}

std::span<const int> CvodeIntegrator::root_info() { return impl_->roots_found; }

IntegratorStats CvodeIntegrator::stats() const {
  IntegratorStats s = impl_->segment_stats();
  const IntegratorStats& a = impl_->accumulated;
  s.steps += a.steps;
  s.rhs_evaluations += a.rhs_evaluations;
  s.jacobian_evaluations += a.jacobian_evaluations;
  s.error_test_failures += a.error_test_failures;
  s.nonlinear_failures += a.nonlinear_failures;
  s.jacobian_rhs_evaluations += a.jacobian_rhs_evaluations;
  s.linear_setups += a.linear_setups;
  s.restarts = a.restarts;
  s.analytic_jacobian = impl_->analytic_jacobian;
  return s;
}

}  // namespace airsusp::sim
