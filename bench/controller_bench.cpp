// One step() of every sampled controller of control::make_controller (backstepping,
// limited_backstepping, skyhook, lqr) on the measured states of a test-2 run of the
// realistic preset, a different state at each iteration, through the Controller interface
// as the ECU calls it. Target: under 1 µs each, with no heap allocation (the latter is
// tested: tests/control/step_allocation_test.cpp).

#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "airsusp/control/controller_choice.hpp"
#include "airsusp/control/controller_registry.hpp"
#include "test2_traces.hpp"

namespace {

void controller_step(benchmark::State& state, const std::string& type, bool supply_measured) {
  static const airsusp::io::Scenario scenario =
      airsusp::bench::test2_scenario({{"preset", "realistic"}});
  static const airsusp::bench::TraceStates states = airsusp::bench::trace_states(
      airsusp::sim::simulate(scenario.setup_for(airsusp::sim::SuspensionSystem::kActive)));
  airsusp::control::ControllerChoice choice = scenario.setup.controller;
  choice.type = type;
  const double rate = scenario.setup.ecu.sample_rate_Hz;
  const std::unique_ptr<airsusp::control::Controller> controller =
      airsusp::control::make_controller(choice, airsusp::sim::design_model_of(scenario.setup),
                                        scenario.setup.gains, scenario.setup.adaptation);
  const std::size_t n = states.size();
  std::size_t k = 0;
  double t = 0.0;
  for (auto _ : state) {
    airsusp::control::Measurement measured{t, states.plant[k]};
    if (supply_measured) measured.supply_pressure_Pa = 9.0e5 + 100.0 * static_cast<double>(k);
    const airsusp::control::ControlDecision decision = controller->step(measured, 1.0 / rate);
    benchmark::DoNotOptimize(decision);
    t += 1.0 / rate;
    if (++k == n) {  // a new pass over the bump, from rest
      k = 0;
      t = 0.0;
      controller->reset();
    }
  }
}

const bool registered = [] {
  for (const std::string& type : airsusp::control::controller_type_names()) {
    const std::string name = "controller_step/" + type;
    benchmark::RegisterBenchmark(name.c_str(), controller_step, type, false);
    benchmark::RegisterBenchmark((name + "/supply_measured").c_str(), controller_step, type, true);
  }
  return true;
}();

}  // namespace
