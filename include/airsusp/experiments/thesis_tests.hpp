#pragma once
/// The tests of the thesis' chapter 5 (SPEC §3), each run active and passive. They are the
/// scenario files in scenarios/, built into the library so any binary runs them.

#include <string>
#include <vector>

#include "airsusp/io/scenario.hpp"

namespace airsusp::experiments {

/// The text of one scenario file of scenarios/.
struct ScenarioText {
  const char* file_name;
  const char* text;
};

/// The thesis' scenario files as built in, in the order `reproduce` runs them.
const std::vector<ScenarioText>& thesis_scenario_texts();

/// The text of the built-in scenario file named file_name ("test2_bump_5cm.yaml"); throws
/// std::invalid_argument naming the built-in files when there is none of that name.
std::string thesis_scenario_text(const std::string& file_name);

/// Tests 1, 2, 3a (A = 0.0075 m², A = 0.021 m², A = 0.021 m² with V0 scaled) and 3b, read
/// from the built-in scenario files.
std::vector<io::Scenario> thesis_tests();

/// The set-up of one test for one system.
inline sim::RunSetup setup_for(const io::Scenario& test, sim::SuspensionSystem system) {
  return test.setup_for(system);
}

}  // namespace airsusp::experiments
