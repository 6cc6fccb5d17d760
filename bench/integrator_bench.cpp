// The integration methods on the project's own loops (detail::make_loop_system), the same
// interval and tolerances for each, to choose a method per loop:
//
//   integrator/sampled_realistic/<method>[/order<q>]
//       the realistic preset's sampled active loop (7 states, spool dynamics) over test 2
//       (3 s), driven by the commands the ECU held in a real run (its u_V column), restarted
//       at every 1 ms sample as the simulator does where the command changes;
//   integrator/passive_realistic/<method>
//       the passive car over test 2, 1 kHz outputs, restarted at the road's breakpoints.
//
// Counters: steps, rhs (right-hand sides, all parts), jac, jac_rhs (difference quotients),
// lin_setups, restarts, and max_dev: the largest deviation of the body position [m] from
// the run `simulate` made (CVODE BDF with its restarts and events), as a check that every
// method computed the same trajectory.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "airsusp/sim/detail/loop_system.hpp"
#include "airsusp/sim/integrator.hpp"
#include "test2_traces.hpp"

namespace {

using airsusp::sim::AdvanceOutcome;
using airsusp::sim::IntegrationMethod;
using airsusp::sim::SuspensionSystem;

/// A run of test 2 on the realistic preset: its set-up and trace.
struct Reference {
  airsusp::sim::RunSetup setup;
  airsusp::sim::RunResult run;
};

const Reference& reference(SuspensionSystem system) {
  static const auto make = [](SuspensionSystem s) {
    const auto scenario = airsusp::bench::test2_scenario({{"preset", "realistic"}});
    Reference r{scenario.setup_for(s), {}};
    r.run = airsusp::sim::simulate(r.setup);
    return r;
  };
  static const Reference active = make(SuspensionSystem::kActive);
  static const Reference passive = make(SuspensionSystem::kPassive);
  return system == SuspensionSystem::kActive ? active : passive;
}

/// The loop of `setup` with the ECU's held command switched from outside: one loop system
/// per distinct command (make_loop_system fixes it), the current one answering.
class ReplayedCommandLoop final : public airsusp::sim::OdeSystem {
 public:
  explicit ReplayedCommandLoop(const airsusp::sim::RunSetup& setup) : setup_(setup) { hold(0.0); }
  void hold(double command_V) {
    auto& system = systems_[command_V];
    if (!system)
      system = airsusp::sim::detail::make_loop_system(setup_, {.held_command_V = command_V});
    current_ = system.get();
  }
  int size() const override { return current_->size(); }
  int root_count() const override { return current_->root_count(); }
  int rhs(double t, const double* y, double* ydot) const override {
    return current_->rhs(t, y, ydot);
  }
  int roots(double t, const double* y, double* g) const override {
    return current_->roots(t, y, g);
  }
  bool has_jacobian() const override { return current_->has_jacobian(); }
  int jacobian(double t, const double* y, const double* f, double* J) const override {
    return current_->jacobian(t, y, f, J);
  }

 private:
  const airsusp::sim::RunSetup& setup_;
  std::map<double, std::unique_ptr<airsusp::sim::OdeSystem>> systems_;
  const airsusp::sim::OdeSystem* current_ = nullptr;
};

/// The simulator's tolerances for a loop of n states (integrator_options in simulation.cpp):
/// x1..x4, then P, the spool's position [V] and rate [V/s], a reservoir's pressure.
airsusp::sim::IntegratorOptions options_for(const airsusp::sim::RunSetup& setup, int n,
                                            IntegrationMethod method, int order) {
  const auto& s = setup.solver;
  airsusp::sim::IntegratorOptions o;
  o.method = method;
  o.rel_tol = s.rel_tol;
  o.max_order = order;
  o.analytic_jacobian = s.analytic_jacobian;
  o.abs_tol = {s.abs_tol_position_m,
               s.abs_tol_velocity_m_s,
               s.abs_tol_position_m,
               s.abs_tol_velocity_m_s,
               s.abs_tol_pressure_Pa,
               1e-6,
               1e-3,
               s.abs_tol_pressure_Pa};
  o.abs_tol.resize(static_cast<std::size_t>(n));
  return o;
}

/// The state of the reference run at sample k (plant and, where the loop has them, the spool's
/// position and rate, the reservoir's pressure: what the trace records of them).
std::vector<double> state_at(const Reference& r, std::size_t k, int n) {
  const auto& trace = r.run.trace;
  std::vector<double> y;
  for (const char* c : {"body_m", "body_vel_m_s", "wheel_m", "wheel_vel_m_s"}) {
    y.push_back(trace.column(c)[k]);
  }
  if (n > 4) y.push_back(trace.column("pressure_Pa_abs")[k]);
  if (n > 5) y.push_back(trace.column("valve_V")[k]);
  if (n > 6) y.push_back(0.0);  // the spool at rest at the start
  y.resize(static_cast<std::size_t>(n), 0.0);
  return y;
}

void count(benchmark::State& state, const airsusp::sim::IntegratorStats& s, double deviation) {
  state.counters["steps"] = static_cast<double>(s.steps);
  state.counters["rhs"] = static_cast<double>(s.rhs_evaluations);
  state.counters["jac"] = static_cast<double>(s.jacobian_evaluations);
  state.counters["jac_rhs"] = static_cast<double>(s.jacobian_rhs_evaluations);
  state.counters["lin_setups"] = static_cast<double>(s.linear_setups);
  state.counters["restarts"] = static_cast<double>(s.restarts);
  state.counters["max_dev"] = deviation;
}

void sampled_loop(benchmark::State& state, IntegrationMethod method, int order) {
  const Reference& r = reference(SuspensionSystem::kActive);
  const auto& u = r.run.trace.column("u_V");
  const auto& body = r.run.trace.column("body_m");
  const std::size_t samples = u.size();
  const double period_s = 1.0 / r.setup.ecu.sample_rate_Hz;
  ReplayedCommandLoop loop(r.setup);
  for (const double command : u) loop.hold(command);  // every system made before timing
  const int n = loop.size();
  airsusp::sim::IntegratorStats stats;
  double deviation = 0.0;
  for (auto _ : state) {
    auto integrator = airsusp::sim::make_integrator(loop, options_for(r.setup, n, method, order));
    std::vector<double> y = state_at(r, 0, n);
    deviation = 0.0;
    for (std::size_t k = 0; k + 1 < samples; ++k) {
      const double t = static_cast<double>(k) * period_s;
      const double t_next = static_cast<double>(k + 1) * period_s;
      loop.hold(u[k]);
      integrator->start(t, y, {});
      airsusp::sim::AdvanceResult step;
      do {
        step = integrator->advance(t_next, t_next);
      } while (step.outcome == AdvanceOutcome::kRoot);
      if (step.outcome == AdvanceOutcome::kFailure) {
        state.SkipWithError(step.message.c_str());
        return;
      }
      y.assign(integrator->state().begin(), integrator->state().end());
      deviation = std::max(deviation, std::fabs(y[0] - body[k + 1]));
    }
    stats = integrator->stats();
    benchmark::DoNotOptimize(y.data());
  }
  count(state, stats, deviation);
}

void passive_loop(benchmark::State& state, IntegrationMethod method) {
  const Reference& r = reference(SuspensionSystem::kPassive);
  const auto& body = r.run.trace.column("body_m");
  const std::size_t samples = body.size();
  const double duration = r.setup.duration_s;
  const auto system = airsusp::sim::detail::make_loop_system(r.setup);
  const int n = system->size();
  // The inputs' breakpoints are stops (the integrator would otherwise step over the bump
  // from the rest before it).
  std::vector<double> stops = r.setup.road->breakpoints_s();
  for (const double t : r.setup.body_force.breakpoints_s()) stops.push_back(t);
  std::sort(stops.begin(), stops.end());
  std::erase_if(stops, [&](double t) { return t <= 0.0 || t >= duration; });
  airsusp::sim::IntegratorStats stats;
  double deviation = 0.0;
  for (auto _ : state) {
    auto integrator = airsusp::sim::make_integrator(*system, options_for(r.setup, n, method, 0));
    const std::vector<double> y0 = state_at(r, 0, n);
    integrator->start(0.0, y0, {});
    deviation = 0.0;
    std::size_t next_stop = 0;
    for (std::size_t k = 1; k < samples; ++k) {
      const double t_out = static_cast<double>(k) / r.setup.sample_rate_Hz;
      for (;;) {
        const double t_stop = next_stop < stops.size() ? stops[next_stop] : duration;
        const airsusp::sim::AdvanceResult step =
            integrator->advance(std::min(t_out, t_stop), t_stop);
        if (step.outcome == AdvanceOutcome::kFailure) {
          state.SkipWithError(step.message.c_str());
          return;
        }
        if (step.outcome == AdvanceOutcome::kRoot) continue;
        if (step.t == t_stop && next_stop < stops.size()) {
          // Across the road's breakpoint as the simulator goes: a restart there.
          ++next_stop;
          const std::vector<double> y(integrator->state().begin(), integrator->state().end());
          integrator->start(step.t, y, {});
        }
        if (step.t == t_out) break;
      }
      deviation = std::max(deviation, std::fabs(integrator->state()[0] - body[k]));
    }
    stats = integrator->stats();
  }
  count(state, stats, deviation);
}

const bool registered = [] {
  for (const IntegrationMethod m : airsusp::sim::kIntegrationMethods) {
    const std::string name(airsusp::sim::to_string(m));
    benchmark::RegisterBenchmark(("integrator/sampled_realistic/" + name).c_str(), sampled_loop, m,
                                 0)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("integrator/passive_realistic/" + name).c_str(), passive_loop, m)
        ->Unit(benchmark::kMillisecond);
  }
  for (const int order : {3, 4}) {
    benchmark::RegisterBenchmark(
        ("integrator/sampled_realistic/arkode_dirk/order" + std::to_string(order)).c_str(),
        sampled_loop, IntegrationMethod::kArkodeImplicit, order)
        ->Unit(benchmark::kMillisecond);
  }
  return true;
}();

}  // namespace
