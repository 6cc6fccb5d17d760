#include "airsusp/io/scenario_file.hpp"

#include <fmt/format.h>
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <sstream>

#include "scenario/text_checks.hpp"
#include "scenario/tree_reader.hpp"

namespace airsusp::io {

using namespace scenario_detail;

Scenario load_scenario_text(const std::string& yaml, const std::string& origin,
                            const std::filesystem::path& base_dir,
                            const std::vector<Override>& overrides) {
  require_utf8(yaml, origin, true);
  for (const Override& o : overrides) require_utf8(o.path + "=" + o.value, "--set", false);
  check_shape(yaml, origin, "");
  for (const Override& o : overrides) check_shape(o.value, origin, o.path + "=...");
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::DeepRecursion& e) {
    // yaml-cpp stops at 2000 levels and says only "bad file".
    throw ScenarioError(fmt::format(
        "{}:{}:{}: nesting {} levels deep is more than the parser takes; a scenario nests a "
        "few levels (section, key), e.g. 'vehicle: {{sprung_mass_kg: 290}}'",
        origin, e.mark.line + 1, e.mark.column + 1, e.depth()));
  } catch (const YAML::Exception& e) {
    throw ScenarioError(fmt::format("{}:{}:{}: malformed YAML: {}", origin, e.mark.line + 1,
                                    e.mark.column + 1, e.msg));
  }
  if (root && !root.IsNull() && !root.IsMap()) {
    throw ScenarioError(
        fmt::format("{}:1:1: (top level): expects a mapping of keys, e.g. "
                    "'vehicle: {{sprung_mass_kg: 290}}'",
                    origin));
  }
  // A second, independent parse of the same text for the controller's design model, so
  // that the plant's overrides never reach it.
  return read_scenario(root, YAML::Load(yaml), origin, base_dir, overrides);
}

Scenario load_scenario_file(const std::filesystem::path& path,
                            const std::vector<Override>& overrides) {
  const std::string text = read_scenario_bytes(path);
  // Only blanks and comments: nothing a scenario could start from.
  bool blank = true;
  std::istringstream lines(text);
  for (std::string line; blank && std::getline(lines, line);) {
    const auto first = line.find_first_not_of(" \t\r");
    blank = first == std::string::npos || line[first] == '#';
  }
  if (blank) {
    throw ScenarioError(
        fmt::format("{}: the scenario file is empty; start from `airsusp defaults > {}`",
                    path.string(), path.filename().string()));
  }
  return load_scenario_text(text, path.string(), path.parent_path(), overrides);
}

}  // namespace airsusp::io
