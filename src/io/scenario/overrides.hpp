#pragma once
/// `--set key.path=value`: the key path checked, and the overrides written into a scenario's
/// YAML tree before it is read (a typed section's type first; body_force[i] indexes the
/// list of forces).

#include <yaml-cpp/yaml.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "airsusp/io/scenario_file.hpp"

namespace airsusp::io::scenario_detail {

/// A `--set` to write into a tree, and the text that names it in messages.
struct TreeOverride {
  Override set;
  std::string text;  ///< as the user gave it: "design.vehicle.sprung_mass_kg=450"
};

/// The type key of a typed section: `road.type` or `body_force[i].type`.
bool is_type_key(const std::string& path);

/// What is wrong with the key path of a `--set`, if anything: an empty part
/// ("vehicle..sprung_mass_kg", "."), or an index that is not a whole number
/// ("body_force[abc]", "body_force[-1]").
std::optional<std::string> key_path_problem(const std::string& path);

/// Writes `overrides` into `root` (an empty tree becomes a mapping): a typed section's type
/// first (switched to another type, the section starts from that type's defaults), then the
/// rest in the order given; the road's speed once, in m/s or km/h. Returns, per key path, the
/// override's text, for messages ("--set vehicle.sprung_mass_kg=320").
std::map<std::string, std::string> apply_overrides(YAML::Node& root,
                                                   const std::vector<TreeOverride>& overrides);

}  // namespace airsusp::io::scenario_detail
