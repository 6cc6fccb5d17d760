#include "airsusp/experiments/thesis_tests.hpp"

#include "airsusp/io/scenario_file.hpp"

namespace airsusp::experiments {

std::vector<io::Scenario> thesis_tests() {
  std::vector<io::Scenario> tests;
  for (const ScenarioText& file : thesis_scenario_texts()) {
    tests.push_back(io::load_scenario_text(file.text, std::string("scenarios/") + file.file_name));
  }
  return tests;
}

}  // namespace airsusp::experiments
