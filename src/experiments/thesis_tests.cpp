#include "airsusp/experiments/thesis_tests.hpp"

#include <stdexcept>

#include "airsusp/io/scenario_file.hpp"

namespace airsusp::experiments {

std::string thesis_scenario_text(const std::string& file_name) {
  std::string names;
  for (const ScenarioText& file : thesis_scenario_texts()) {
    if (file_name == file.file_name) return file.text;
    names += (names.empty() ? "" : ", ") + std::string(file.file_name);
  }
  throw std::invalid_argument("no built-in scenario file '" + file_name + "' (there are " +
                              names + ")");
}

std::vector<io::Scenario> thesis_tests() {
  std::vector<io::Scenario> tests;
  for (const ScenarioText& file : thesis_scenario_texts()) {
    tests.push_back(io::load_scenario_text(file.text, std::string("scenarios/") + file.file_name));
  }
  return tests;
}

}  // namespace airsusp::experiments
