#pragma once
/// A scenario as the Python module holds it: the validated io::Scenario and where it came
/// from, so that further overrides are applied by the same loader (and validated by it).

#include <filesystem>
#include <string>
#include <vector>

#include "airsusp/io/scenario.hpp"
#include "airsusp/io/scenario_file.hpp"

namespace airsusp::python {

struct LoadedScenario {
  enum class Origin { kFile, kText };

  io::Scenario scenario;
  Origin origin = Origin::kText;
  std::string file_or_text;              ///< the file's path, or the YAML text itself
  std::string origin_name;               ///< what messages call the text ("<text>", "<dict>")
  std::filesystem::path base_dir = ".";  ///< where relative paths of the text start
  std::vector<io::Override> overrides;   ///< applied in order after the file or text
};

/// io::load_scenario_file; throws io::ScenarioError with the command line's message.
LoadedScenario load_file(const std::filesystem::path& path, std::vector<io::Override> overrides);

/// io::load_scenario_text; throws io::ScenarioError with the command line's message.
LoadedScenario load_text(const std::string& text, const std::string& origin_name,
                         const std::filesystem::path& base_dir,
                         std::vector<io::Override> overrides);

/// The same source loaded again with `extra` after the overrides it already has.
LoadedScenario with_overrides(const LoadedScenario& loaded, const std::vector<io::Override>& extra);

/// The scenarios of `airsusp reproduce`, loaded as experiments::thesis_tests loads them.
std::vector<LoadedScenario> thesis_scenarios();

/// The same scenario restricted to one system (for a single run).
io::Scenario only_system(const io::Scenario& scenario, sim::SuspensionSystem system);

/// "active" or "passive"; throws pybind11::value_error otherwise.
sim::SuspensionSystem system_from(const std::string& name);

}  // namespace airsusp::python
