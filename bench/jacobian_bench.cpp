// Cost of one right-hand side and one Jacobian of the systems CVODE integrates, on the
// states of a test-2 run (a different state each iteration), and of one whole test-2 run of
// the realistic preset with the analytic and with the difference-quotient Jacobian.
//
//   rhs/plant/{thesis,realistic}        physics::ActivePlant::derivatives
//   rhs/loop/continuous_thesis          the thesis loop (law and filter inside the RHS, 6 states)
//   rhs/loop/sampled_realistic          the sampled loop (held command, spool: 7 states)
//   jacobian/plant/realistic            physics::ActivePlant::jacobian
//   jacobian/loop/sampled_realistic     the loop's analytic Jacobian (7 × 7)
//   jacobian/loop/*_difference_quotients  n + 1 right-hand sides: what a forward-difference
//                                       Jacobian costs at least (CVODE's adds vector work)
//   realistic/test2_bump_5cm/{active,passive}/{analytic,difference_quotients}
//                                       one run; counters: steps, RHS, Jacobian evaluations

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "airsusp/sim/detail/loop_system.hpp"
#include "test2_traces.hpp"

namespace {

using airsusp::bench::test2_scenario;
using airsusp::bench::trace_states;
using airsusp::bench::TraceStates;
using airsusp::sim::SuspensionSystem;

/// The realistic preset's test 2 and the states of its active run (computed once).
struct Workload {
  airsusp::sim::RunSetup setup;
  TraceStates states;
};

const Workload& workload(bool realistic) {
  static const auto make = [](bool r) {
    const auto scenario =
        test2_scenario(r ? std::vector<airsusp::io::Override>{{"preset", "realistic"}}
                         : std::vector<airsusp::io::Override>{});
    Workload w{scenario.setup_for(SuspensionSystem::kActive), {}};
    w.states = trace_states(airsusp::sim::simulate(w.setup));
    return w;
  };
  static const Workload thesis = make(false);
  static const Workload real = make(true);
  return realistic ? real : thesis;
}

/// The loop's state vector at sample k: x1..x4, P, then the filter (continuous) or the
/// spool's position and rate (sampled with spool dynamics).
std::vector<double> loop_state(const Workload& w, std::size_t k, int n) {
  const auto& x = w.states.plant[k];
  std::vector<double> y(x.begin(), x.end());
  if (!w.setup.ecu.sampled) {
    y.push_back(w.states.filter_m[k]);
  } else if (w.setup.spool_dynamics) {
    y.push_back(w.states.valve_V[k]);
    y.push_back(w.states.valve_rate_V_s[k]);
  }
  y.resize(static_cast<std::size_t>(n), 0.0);
  return y;
}

std::vector<std::vector<double>> loop_states(const Workload& w, int n) {
  std::vector<std::vector<double>> ys;
  for (std::size_t k = 0; k < w.states.size(); ++k) ys.push_back(loop_state(w, k, n));
  return ys;
}

void plant_rhs(benchmark::State& state, bool realistic) {
  const Workload& w = workload(realistic);
  const airsusp::physics::ActivePlant plant(w.setup.active);
  const std::size_t n = w.states.size();
  std::size_t k = 0;
  for (auto _ : state) {
    const airsusp::physics::PlantInputs in{0.01 * static_cast<double>(k % 7), 0.0};
    auto dx = plant.derivatives(w.states.plant[k], w.states.valve_V[k], in);
    benchmark::DoNotOptimize(dx);
    k = k + 1 == n ? 0 : k + 1;
  }
}

void plant_jacobian(benchmark::State& state) {
  const Workload& w = workload(true);
  const airsusp::physics::ActivePlant plant(w.setup.active);
  const std::size_t n = w.states.size();
  std::size_t k = 0;
  for (auto _ : state) {
    auto j = plant.jacobian(w.states.plant[k], w.states.valve_V[k], {});
    benchmark::DoNotOptimize(j);
    k = k + 1 == n ? 0 : k + 1;
  }
}

void loop_rhs(benchmark::State& state, bool realistic) {
  const Workload& w = workload(realistic);
  const auto system = airsusp::sim::detail::make_loop_system(w.setup, {.held_command_V = 2.0});
  const auto ys = loop_states(w, system->size());
  std::vector<double> ydot(static_cast<std::size_t>(system->size()));
  std::size_t k = 0;
  for (auto _ : state) {
    const int flag = system->rhs(0.5, ys[k].data(), ydot.data());
    benchmark::DoNotOptimize(flag);
    benchmark::DoNotOptimize(ydot.data());
    benchmark::ClobberMemory();
    k = k + 1 == ys.size() ? 0 : k + 1;
  }
}

void loop_jacobian(benchmark::State& state) {
  const Workload& w = workload(true);
  const auto system = airsusp::sim::detail::make_loop_system(w.setup, {.held_command_V = 2.0});
  const int n = system->size();
  const auto ys = loop_states(w, n);
  std::vector<double> f(static_cast<std::size_t>(n));
  std::vector<double> jacobian(static_cast<std::size_t>(n * n));
  std::size_t k = 0;
  for (auto _ : state) {
    const int flag = system->jacobian(0.5, ys[k].data(), f.data(), jacobian.data());
    benchmark::DoNotOptimize(flag);
    benchmark::DoNotOptimize(jacobian.data());
    benchmark::ClobberMemory();
    k = k + 1 == ys.size() ? 0 : k + 1;
  }
}

/// A forward-difference Jacobian: f(y) and f(y + h e_j) for each column.
void loop_difference_quotients(benchmark::State& state, bool realistic) {
  const Workload& w = workload(realistic);
  const auto system = airsusp::sim::detail::make_loop_system(w.setup, {.held_command_V = 2.0});
  const int n = system->size();
  const auto un = static_cast<std::size_t>(n);
  const auto ys = loop_states(w, n);
  std::vector<double> f(un), fj(un), jacobian(un * un), y(un);
  std::size_t k = 0;
  for (auto _ : state) {
    y = ys[k];
    system->rhs(0.5, y.data(), f.data());
    for (std::size_t j = 0; j < un; ++j) {
      const double h = 1e-8 * (1.0 + std::fabs(y[j]));
      const double saved = y[j];
      y[j] += h;
      system->rhs(0.5, y.data(), fj.data());
      y[j] = saved;
      for (std::size_t i = 0; i < un; ++i) jacobian[i + j * un] = (fj[i] - f[i]) / h;
    }
    benchmark::DoNotOptimize(jacobian.data());
    benchmark::ClobberMemory();
    k = k + 1 == ys.size() ? 0 : k + 1;
  }
}

void realistic_run(benchmark::State& state, SuspensionSystem system, bool analytic) {
  auto scenario = test2_scenario({{"preset", "realistic"}});
  scenario.setup.solver.analytic_jacobian = analytic;
  const airsusp::sim::RunSetup setup = scenario.setup_for(system);
  airsusp::sim::IntegratorStats stats;
  for (auto _ : state) {
    auto result = airsusp::sim::simulate(setup);
    stats = result.solver_stats;
    benchmark::DoNotOptimize(result);
  }
  state.counters["steps"] = static_cast<double>(stats.steps);
  state.counters["rhs"] = static_cast<double>(stats.rhs_evaluations);
  state.counters["jac"] = static_cast<double>(stats.jacobian_evaluations);
  state.counters["jac_rhs"] = static_cast<double>(stats.jacobian_rhs_evaluations);
  state.counters["lin_setups"] = static_cast<double>(stats.linear_setups);
}

const bool registered = [] {
  benchmark::RegisterBenchmark("rhs/plant/thesis", plant_rhs, false);
  benchmark::RegisterBenchmark("rhs/plant/realistic", plant_rhs, true);
  benchmark::RegisterBenchmark("rhs/loop/continuous_thesis", loop_rhs, false);
  benchmark::RegisterBenchmark("rhs/loop/sampled_realistic", loop_rhs, true);
  benchmark::RegisterBenchmark("jacobian/plant/realistic", plant_jacobian);
  benchmark::RegisterBenchmark("jacobian/loop/sampled_realistic", loop_jacobian);
  benchmark::RegisterBenchmark("jacobian/loop/sampled_realistic_difference_quotients",
                               loop_difference_quotients, true);
  benchmark::RegisterBenchmark("jacobian/loop/continuous_thesis_difference_quotients",
                               loop_difference_quotients, false);
  for (auto system : {SuspensionSystem::kActive, SuspensionSystem::kPassive}) {
    for (bool analytic : {true, false}) {
      const std::string name = std::string("realistic/test2_bump_5cm/") +
                               airsusp::sim::to_string(system) +
                               (analytic ? "/analytic" : "/difference_quotients");
      benchmark::RegisterBenchmark(name.c_str(), realistic_run, system, analytic)
          ->Unit(benchmark::kMillisecond);
    }
  }
  return true;
}();

}  // namespace
