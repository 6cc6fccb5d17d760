// Fuzz target of `--set key.path=value`: each line of the input is one --set text, parsed
// by io::parse_override and applied to a scenario by io::load_scenario_text, as the command
// line does. Any input either loads or is refused with a ScenarioError; a scenario that
// loads is written out resolved (as every output folder holds it) and must load again.
// Anything else (another exception, a crash, a sanitizer report, a hang) is a bug.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "airsusp/io/scenario_file.hpp"
#include "fuzz_scratch.hpp"

namespace {

// Nested maps and a list, so that overrides replace, add and index.
constexpr const char* kBase = R"(name: fuzz_set
description: the scenario the --set texts apply to
duration_s: 2
road: {type: bump, start_s: 0.5, height_m: 0.05, frequency_Hz: 4}
body_force:
  - {type: ramp, start_s: 1, end_s: 1.5, from_N: 0, to_N: 300}
valve: {supply_pressure_bar: 12}
)";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream lines(airsusp::fuzz::as_text(data, size));
  try {
    std::vector<airsusp::io::Override> overrides;
    for (std::string line; std::getline(lines, line);) {
      if (!line.empty()) overrides.push_back(airsusp::io::parse_override(line));
    }
    // Paths resolve against a folder that does not exist.
    const auto scenario =
        airsusp::io::load_scenario_text(kBase, "fuzz.yaml", "/nonexistent-airsusp", overrides);
    if (scenario.name.empty()) std::abort();
    const std::string resolved = airsusp::io::resolved_scenario_yaml(scenario, {"fuzz"});
    try {
      (void)airsusp::io::load_scenario_text(resolved, "resolved.yaml", scenario.base_dir);
    } catch (const airsusp::io::ScenarioError& e) {
      // A scenario as run that does not load again.
      std::fprintf(stderr, "the resolved scenario does not load: %s\n%s", e.what(),
                   resolved.c_str());
      std::abort();
    }
  } catch (const airsusp::io::ScenarioError&) {
    // Refused with a message: fine.
  }
  return 0;
}
