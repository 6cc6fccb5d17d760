#include "scenario_inputs.hpp"

#include <fmt/format.h>

#include <set>

namespace airsusp::cli {

std::vector<io::Override> parse_overrides(const std::vector<std::string>& sets) {
  std::vector<io::Override> overrides;
  for (const auto& s : sets) overrides.push_back(io::parse_override(s));
  return overrides;
}

std::vector<io::Scenario> load_all(const std::vector<std::string>& files,
                                    const std::vector<std::string>& sets) {
  const auto overrides = parse_overrides(sets);
  std::vector<io::Scenario> scenarios;
  std::set<std::string> names;
  for (const auto& file : files) {
    scenarios.push_back(io::load_scenario_file(file, overrides));
    if (!names.insert(scenarios.back().name).second) {
      throw io::ScenarioError(
          fmt::format("{}: name: value '{}' is already the name of another scenario given; "
                      "outputs would overwrite each other",
                      file, scenarios.back().name));
    }
  }
  return scenarios;
}

void write_resolved(const std::filesystem::path& folder, const std::string& file,
                    const std::vector<std::string>& sets, const io::Provenance& provenance) {
  const auto scenario = io::load_scenario_file(file, parse_overrides(sets));
  io::write_resolved_scenario(folder / "scenario.resolved.yaml", scenario,
                              io::resolved_header(provenance));
}

}  // namespace airsusp::cli
