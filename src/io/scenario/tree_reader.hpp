#pragma once
/// A scenario read from its YAML: the plant from the file and every override, and the
/// controller's design model from the file's plant sections with its `design:` section over
/// them, each checked key by key and as a whole.

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <string>
#include <vector>

#include "airsusp/io/scenario.hpp"
#include "airsusp/io/scenario_file.hpp"

namespace airsusp::io::scenario_detail {

/// Reads the scenario: the plant from the file and every override, the controller's design
/// model from the file's plant sections with its `design:` section on top and only the
/// overrides of the design (`design.*`) and of what both share (preset, controller). `root`
/// and `design_root` are two parses of the same text.
Scenario read_scenario(YAML::Node root, YAML::Node design_root, const std::string& origin,
                       const std::filesystem::path& base_dir,
                       const std::vector<Override>& overrides);

}  // namespace airsusp::io::scenario_detail
