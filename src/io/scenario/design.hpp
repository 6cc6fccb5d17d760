#pragma once
/// The controller's design model: the plant's keys a design uses, with the file's `design:`
/// section and `--set design.*` over them, so that perturbing the plant (--set, --vary,
/// --distribution on its keys) leaves the controller as designed. Its canonical text and
/// fingerprint, and the block a resolved scenario writes of it.

#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "airsusp/control/controller_choice.hpp"
#include "airsusp/io/scenario.hpp"
#include "overrides.hpp"
#include "reader.hpp"

namespace airsusp::io::scenario_detail {

/// The keys a design model takes, per section: those of the plant's sections that a
/// controller's design uses. Bump stops, the supply, the valve driver's saturation and dead
/// band, the ECU's noise and the metrics' strokes are the plant's alone.
const std::vector<std::pair<std::string, std::vector<std::string>>>& design_keys();

/// The keys the design model takes of `section`, or nullptr when it takes none of it.
const std::vector<std::string>* design_section_keys(const std::string& section);

/// The sections of the design model, in order.
std::vector<std::string> design_section_names();

/// The overrides of the plant's tree and of the design model's: a key path checked, then
/// `design.<section>.<key>` to the design alone, the rest to the plant and, when
/// shared_with_design, to the design too. Throws ScenarioError naming the --set.
struct OverridesByTree {
  std::vector<TreeOverride> plant;
  std::vector<TreeOverride> design;
};
OverridesByTree split_overrides(const std::vector<Override>& overrides);

/// Refuses a `design:` section that is not a mapping of the design model's sections, each a
/// mapping of its keys, naming the key and suggesting the closest.
void check_design_section(const std::string& origin, const YAML::Node& design_section);

/// The design tree: the file's own controller and plant sections (their keys outside the
/// design model stay the plant's), the design section over them (its nodes keep their
/// place in the file for messages), then the overrides that reach the design.
YAML::Node design_tree(const YAML::Node& design_root);

/// The model a controller is designed from, of the design model's scenario.
control::DesignModel design_model(const Scenario& design);

/// 16 hex digits of FNV-1a over the design's canonical text (its model, the controller's
/// type and parameters).
std::string design_fingerprint(const Scenario& design);

/// The `design:` block of a resolved scenario: the design model's keys whose values differ
/// from the plant's (a key left out is the plant's), or nothing when the design is the plant.
std::string design_differences_yaml(const Scenario& plant, const Scenario& design);

}  // namespace airsusp::io::scenario_detail
