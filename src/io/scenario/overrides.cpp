#include "overrides.hpp"

#include <fmt/format.h>
#include <yaml-cpp/depthguard.h>

#include <cstdlib>
#include <sstream>

#include "reader.hpp"

namespace airsusp::io::scenario_detail {

bool is_type_key(const std::string& path) {
  if (path == "road.type") return true;
  return path.rfind("body_force[", 0) == 0 && path.size() > 5 &&
         path.compare(path.size() - 5, 5, ".type") == 0 && path.find('.') == path.size() - 5;
}

std::optional<std::string> key_path_problem(const std::string& path) {
  const std::string example = "; write section.key, e.g. vehicle.sprung_mass_kg";
  std::stringstream parts(path);
  std::string part;
  std::size_t count = 0;
  while (std::getline(parts, part, '.')) {
    ++count;
    if (part.empty()) return fmt::format("key path '{}' has an empty part{}", path, example);
    const auto open = part.find('[');
    if (open == std::string::npos) {
      if (part.find(']') != std::string::npos) {
        return fmt::format("key path '{}': ']' without '['", path);
      }
      continue;
    }
    const std::string index = part.substr(open + 1, part.size() - open - 2);
    if (open == 0 || part.back() != ']' || index.empty() ||
        index.find_first_not_of("0123456789") != std::string::npos || index.size() > 9) {
      return fmt::format(
          "key path '{}': '{}' is not list[index] with a whole index from 0, "
          "e.g. body_force[0]",
          path, part);
    }
  }
  if (count == 0 || path.back() == '.') {
    return fmt::format("key path '{}' has an empty part{}", path, example);
  }
  return std::nullopt;
}

std::map<std::string, std::string> apply_overrides(YAML::Node& root,
                                                   const std::vector<TreeOverride>& overrides) {
  std::map<std::string, std::string> overridden;
  if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  // A typed section (the road, a body force) switched to another type starts from that
  // type's defaults: its old keys are dropped, so the type's `--set` goes first and the
  // section's other `--set`s, in any order on the command line, apply to the new type.
  std::vector<TreeOverride> ordered;
  const TreeOverride* speed_m_s = nullptr;
  const TreeOverride* speed_km_h = nullptr;
  for (const TreeOverride& given : overrides) {
    if (is_type_key(given.set.path)) ordered.push_back(given);
    if (given.set.path == "road.speed_m_s") speed_m_s = &given;
    if (given.set.path == "road.speed_km_h") speed_km_h = &given;
  }
  if (speed_m_s != nullptr && speed_km_h != nullptr) {
    throw ScenarioError(
        fmt::format("--set {} and --set {}: give the road's speed once, in m/s "
                    "or in km/h",
                    speed_km_h->text, speed_m_s->text));
  }
  for (const TreeOverride& given : overrides) {
    if (!is_type_key(given.set.path)) ordered.push_back(given);
  }
  for (const TreeOverride& given : ordered) {
    const Override& o = given.set;
    const std::string& text = given.text;
    overridden[o.path] = text;
    YAML::Node value;
    try {
      value = YAML::Load(o.value);
    } catch (const YAML::DeepRecursion& e) {
      throw ScenarioError(
          fmt::format("--set {}: a value nested {} levels deep is more than the "
                      "parser takes; give a number, a word or a short list",
                      text.substr(0, text.find('=') + 1) + "...", e.depth()));
    } catch (const YAML::Exception& e) {
      throw ScenarioError(fmt::format("--set {}: malformed value: {}", text, e.msg));
    }
    reject_duplicate_keys(Reader("--set " + text, {}), value, o.path);
    if (!root.IsMap()) break;
    // Walk the key path; body_force[i] indexes the list of forces.
    YAML::Node node = root;
    std::stringstream segments(o.path);
    std::string segment;
    std::vector<std::string> parts;
    while (std::getline(segments, segment, '.')) parts.push_back(segment);
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
      const std::string& p = parts[i];
      const auto bracket = p.find('[');
      if (bracket != std::string::npos) {
        const std::string list = p.substr(0, bracket);
        const std::size_t index = std::strtoul(p.c_str() + bracket + 1, nullptr, 10);
        if (!node[list] || !node[list].IsSequence() || index >= node[list].size()) {
          throw ScenarioError(fmt::format("--set {}: {} has no element {}", text, list, index));
        }
        node.reset(node[list][index]);
        continue;
      }
      if (!node[p]) node[p] = YAML::Node(YAML::NodeType::Map);
      if (!node[p].IsMap()) {
        throw ScenarioError(fmt::format("--set {}: '{}' is a value, not a section", text, p));
      }
      node.reset(node[p]);
    }
    // The road's speed is given once, in m/s or km/h: a `--set` of one drops the other.
    if (node.IsMap() && (o.path == "road.speed_km_h" || o.path == "road.speed_m_s")) {
      node.remove(o.path == "road.speed_km_h" ? "speed_m_s" : "speed_km_h");
    }
    if (is_type_key(o.path) && node.IsMap()) {
      // The road's type defaults to bump; a force's has no default (the file gives it).
      const std::string old_type = node["type"] && node["type"].IsScalar()
                                       ? node["type"].Scalar()
                                       : (o.path == "road.type" ? "bump" : "");
      if (!value.IsScalar() || value.Scalar() != old_type) {
        std::vector<std::string> keys;
        for (const auto& item : node) {
          if (item.first.IsScalar()) keys.push_back(item.first.Scalar());
        }
        for (const std::string& key : keys) node.remove(key);
      }
    }
    node[parts.back()] = value;
  }
  return overridden;
}

}  // namespace airsusp::io::scenario_detail

namespace airsusp::io {

Override parse_override(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ScenarioError(
        fmt::format("--set {}: expected key.path=value, e.g. "
                    "vehicle.sprung_mass_kg=320",
                    text));
  }
  return {text.substr(0, eq), text.substr(eq + 1)};
}

}  // namespace airsusp::io
