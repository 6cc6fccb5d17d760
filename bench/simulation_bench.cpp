// Time of each run of the thesis' tests, and of all of them together.
// Counter "wall_per_sim_s" is wall seconds per simulated second.

#include <benchmark/benchmark.h>

#include "airsusp/experiments/reproduce.hpp"
#include "airsusp/experiments/thesis_tests.hpp"
#include "test2_traces.hpp"

namespace {

using airsusp::sim::SuspensionSystem;

void run_one(benchmark::State& state, airsusp::sim::RunSetup setup) {
  double simulated = 0.0;
  for (auto _ : state) {
    auto result = airsusp::sim::simulate(setup);
    simulated = result.t_end_s;
    benchmark::DoNotOptimize(result);
  }
  state.counters["simulated_s"] = simulated;
  state.counters["wall_per_sim_s"] =
      benchmark::Counter(simulated * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void all_simulations(benchmark::State& state) {
  for (auto _ : state) {
    auto report = airsusp::experiments::run_thesis_tests();
    benchmark::DoNotOptimize(report);
  }
}

const bool registered = [] {
  for (const auto& test : airsusp::experiments::thesis_tests()) {
    for (auto system : {SuspensionSystem::kPassive, SuspensionSystem::kActive}) {
      const std::string name = "run/" + test.name + "/" + airsusp::sim::to_string(system);
      benchmark::RegisterBenchmark(name.c_str(), run_one,
                                   airsusp::experiments::setup_for(test, system))
          ->Unit(benchmark::kMillisecond);
    }
  }
  // Test 2 on the realistic preset (1 kHz ECU, spool, LQR), with the default integrator of
  // each loop.
  const airsusp::io::Scenario realistic = airsusp::bench::test2_scenario({{"preset", "realistic"}});
  for (auto system : {SuspensionSystem::kPassive, SuspensionSystem::kActive}) {
    const std::string name = std::string("run/realistic_test2/") + airsusp::sim::to_string(system);
    benchmark::RegisterBenchmark(name.c_str(), run_one, realistic.setup_for(system))
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::RegisterBenchmark("all_thesis_simulations", all_simulations)
      ->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
