#include "airsusp/experiments/thesis_tests.hpp"

#include "airsusp/io/scenario_file.hpp"

namespace airsusp::experiments {

std::vector<sim::Scenario> thesis_tests() {
  std::vector<sim::Scenario> tests;
  for (const ScenarioText& file : thesis_scenario_texts()) {
    tests.push_back(io::load_scenario_text(file.text, std::string("scenarios/") + file.file_name));
  }
  return tests;
}

}  // namespace airsusp::experiments
