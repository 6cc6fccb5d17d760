// Runs one system of a scenario file once, for an instruction count of `simulate()` alone
// (bench/instructions runs it under callgrind). Usage:
//   airsusp_simulate_once FILE active|passive [key=value ...]
// Prints the run's status, its end and the integrator's counters.

#include <fmt/format.h>

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "airsusp/io/scenario_file.hpp"
#include "airsusp/sim/simulation.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: airsusp_simulate_once FILE active|passive [key=value ...]\n");
    return 2;
  }
  try {
    std::vector<airsusp::io::Override> overrides;
    for (int i = 3; i < argc; ++i) overrides.push_back(airsusp::io::parse_override(argv[i]));
    const auto scenario = airsusp::io::load_scenario_file(argv[1], overrides);
    const std::string system = argv[2];
    if (system != "active" && system != "passive") {
      std::fprintf(stderr, "airsusp_simulate_once: system '%s' is not active or passive\n",
                   argv[2]);
      return 2;
    }
    const auto setup = scenario.setup_for(system == "active"
                                              ? airsusp::sim::SuspensionSystem::kActive
                                              : airsusp::sim::SuspensionSystem::kPassive);
    const airsusp::sim::RunResult result = airsusp::sim::simulate(setup);
    const auto& s = result.solver_stats;
    fmt::print("{} {}: {} at t = {} s; {} steps, {} rhs, {} Jacobians, {} setups, {} restarts\n",
               setup.name, system, airsusp::sim::to_string(result.status), result.t_end_s, s.steps,
               s.rhs_evaluations, s.jacobian_evaluations, s.linear_setups, s.restarts);
    return result.status == airsusp::sim::RunStatus::kOk ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "airsusp_simulate_once: %s\n", e.what());
    return 2;
  }
}
