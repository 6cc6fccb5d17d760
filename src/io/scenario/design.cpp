#include "design.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "airsusp/control/controller_registry.hpp"
#include "airsusp/io/fingerprint.hpp"
#include "schema.hpp"
#include "writer.hpp"

namespace airsusp::io::scenario_detail {

/// The keys a design model takes, per section: those of the plant's sections that a
/// controller's design uses. Bump stops, the supply, the valve driver's saturation and dead
/// band, the ECU's noise and the metrics' strokes are the plant's alone.
const std::vector<std::pair<std::string, std::vector<std::string>>>& design_keys() {
  static const std::vector<std::pair<std::string, std::vector<std::string>>> keys = [] {
    const std::map<std::string, std::vector<std::string>> excluded = {
        {"vehicle", {"track_width_m", "stroke_extension_m", "stroke_compression_m"}},
        {"valve", {"saturate", "dead_band_V"}},
        {"ecu",
         {"sampled", "noise_position_m", "noise_velocity_m_s", "noise_pressure_bar", "noise_seed"}},
    };
    std::vector<std::pair<std::string, std::vector<std::string>>> out;
    const Section<Scenario> schema = scenario_schema();
    for (const char* name : {"vehicle", "air_spring", "gas", "valve", "ecu"}) {
      const auto section = std::find_if(schema.children.begin(), schema.children.end(),
                                        [&](const auto& c) { return c.key == name; });
      std::vector<std::string> fields;
      const auto skip = excluded.find(name);
      for (const auto& f : section->fields) {
        if (skip != excluded.end() &&
            std::find(skip->second.begin(), skip->second.end(), f.key) != skip->second.end()) {
          continue;
        }
        fields.push_back(f.key);
      }
      out.emplace_back(name, std::move(fields));
    }
    return out;
  }();
  return keys;
}

const std::vector<std::string>* design_section_keys(const std::string& section) {
  for (const auto& [name, keys] : design_keys()) {
    if (name == section) return &keys;
  }
  return nullptr;
}

std::vector<std::string> design_section_names() {
  std::vector<std::string> names;
  for (const auto& [name, keys] : design_keys()) names.push_back(name);
  return names;
}

namespace {

/// Whether an override of `path` reaches the design model as well as the plant: the
/// defaults (preset), the controller's own sections, and the keys of the plant's sections
/// that the design model does not take (ecu.sampled, valve.saturate, ...). An override of
/// a key the design model takes perturbs the plant alone.
bool shared_with_design(const std::string& path) {
  const std::string head = path.substr(0, path.find_first_of(".["));
  if (head == "preset" || head == "controller" || head == "road_adaptation") return true;
  const std::vector<std::string>* keys = design_section_keys(head);
  if (!keys || path.size() <= head.size() + 1) return false;
  const std::string key = path.substr(head.size() + 1);
  return std::find(keys->begin(), keys->end(), key) == keys->end();
}

/// What a key path of the design model is not, or nothing when it is one.
std::optional<std::string> design_key_problem(const std::string& section, const std::string& key) {
  const std::vector<std::string>* keys = design_section_keys(section);
  if (!keys) {
    const auto near = closest(section, design_section_names());
    return fmt::format("unknown section of the design model{}; it has {}",
                       near ? fmt::format(" (did you mean '{}'?)", *near) : "",
                       join(design_section_names()));
  }
  if (std::find(keys->begin(), keys->end(), key) != keys->end()) return std::nullopt;
  const auto near = closest(key, *keys);
  return fmt::format("not a key of the design model{}; design.{} takes {}",
                     near ? fmt::format(" (did you mean '{}'?)", *near) : "", section, join(*keys));
}

/// The canonical text of a design (its model and the controller's type and parameters),
/// key=value a line, that its fingerprint hashes.
std::string design_text(const Scenario& design) {
  const Section<Scenario> schema = scenario_schema();
  std::string out = "airsusp controller design v1\n";
  auto section_of = [&](const std::string& key) -> const Section<Scenario>& {
    return *std::find_if(schema.children.begin(), schema.children.end(),
                         [&](const auto& c) { return c.key == key; });
  };
  auto fields = [&](const Section<Scenario>& section, const std::string& prefix,
                    const std::vector<std::string>* only) {
    for (const auto& f : section.fields) {
      if (only && std::find(only->begin(), only->end(), f.key) == only->end()) continue;
      out += prefix + f.key + "=" + value_text(f, design) + "\n";
    }
  };
  out += "preset=" + design.preset + "\n";
  for (const auto& [name, keys] : design_keys()) fields(section_of(name), name + ".", &keys);
  if (design.setup.active.spring_table) {
    // A datasheet's table: its points, not its file name.
    const physics::AirSpringTable& t = design.setup.active.spring_table->table();
    for (std::size_t i = 0; i < t.travel_m.size(); ++i) {
      out += fmt::format("air_spring.table[{}]={},{},{}\n", i, t.travel_m[i],
                         t.effective_area_m2[i], t.volume_m3[i]);
    }
  }
  const Section<Scenario>& controller = section_of("controller");
  const control::ControllerEntry& entry = control::controller_entry(design.setup.controller.type);
  const std::vector<std::string> type_only = {"type", "levelling_time_s"};
  if (entry.thesis_gains) {
    std::vector<std::string> own;
    for (const auto& f : controller.fields) {
      if (f.key != "levelling_time_s") own.push_back(f.key);
    }
    fields(controller, "controller.", &own);
    const Section<Scenario>& adaptation = section_of("road_adaptation");
    fields(adaptation, "road_adaptation.", nullptr);
    for (const auto& band : adaptation.children) {
      fields(band, "road_adaptation." + band.key + ".", nullptr);
    }
  } else {
    fields(controller, "controller.", &type_only);
    for (const auto& child : controller.children) {
      if (child.key == entry.name) fields(child, "controller." + entry.name + ".", nullptr);
    }
  }
  return out;
}

}  // namespace

OverridesByTree split_overrides(const std::vector<Override>& overrides) {
  OverridesByTree out;
  for (const Override& o : overrides) {
    const std::string text = o.path + "=" + o.value;
    if (const auto problem = key_path_problem(o.path)) {
      throw ScenarioError(fmt::format("--set {}: {}", text, *problem));
    }
    const std::string head = o.path.substr(0, o.path.find_first_of(".["));
    if (head != "design") {
      out.plant.push_back({o, text});
      if (shared_with_design(o.path)) out.design.push_back({o, text});
      continue;
    }
    const std::string rest = o.path.size() > 7 && o.path[6] == '.' ? o.path.substr(7) : "";
    const auto dot = rest.find('.');
    if (dot == std::string::npos || rest.find('.', dot + 1) != std::string::npos) {
      throw ScenarioError(
          fmt::format("--set {}: expected design.<section>.<key>=value, e.g. "
                      "design.vehicle.sprung_mass_kg=290; the design model has {}",
                      text, join(design_section_names())));
    }
    if (const auto problem = design_key_problem(rest.substr(0, dot), rest.substr(dot + 1))) {
      throw ScenarioError(fmt::format("--set {}: {}", text, *problem));
    }
    out.design.push_back({{rest, o.value}, text});
  }
  return out;
}

void check_design_section(const std::string& origin, const YAML::Node& design_section) {
  Reader reader(origin, {}, "");
  if (!design_section.IsMap()) {
    reader.fail("design", design_section,
                fmt::format("expects a mapping of sections ({}), not {}",
                            join(design_section_names()), scalar_text(design_section)));
  }
  for (const auto& item : design_section) {
    const std::string section = item.first.IsScalar() ? item.first.Scalar() : "";
    if (!design_section_keys(section)) {
      reader.fail("design." + section, item.first, *design_key_problem(section, ""));
    }
    if (item.second.IsNull()) continue;
    if (!item.second.IsMap()) {
      reader.fail("design." + section, item.second,
                  fmt::format("expects a mapping of keys, not {}", scalar_text(item.second)));
    }
    for (const auto& key : item.second) {
      const std::string name = key.first.IsScalar() ? key.first.Scalar() : "";
      if (const auto problem = design_key_problem(section, name)) {
        reader.fail("design." + section + "." + name, key.first, *problem);
      }
    }
  }
}

YAML::Node design_tree(const YAML::Node& design_root) {
  YAML::Node tree(YAML::NodeType::Map);
  if (design_root.IsMap()) {
    for (const char* key : {"preset", "controller", "road_adaptation"}) {
      if (design_root[key]) tree[key] = design_root[key];
    }
    for (const auto& [name, keys] : design_keys()) {
      if (design_root[name]) tree[name] = design_root[name];
    }
    const YAML::Node given = design_root["design"];
    if (given && given.IsMap()) {
      for (const auto& item : given) {
        if (!item.second.IsMap()) continue;
        const std::string name = item.first.Scalar();
        if (!tree[name]) tree[name] = YAML::Node(YAML::NodeType::Map);
        for (const auto& key : item.second) tree[name][key.first.Scalar()] = key.second;
      }
    }
  }
  return tree;
}

control::DesignModel design_model(const Scenario& design) {
  control::DesignModel model;
  model.plant = design.setup.active;
  if (design.setup.ecu.sampled && design.setup.spool_dynamics) {
    model.spool = design.setup.valve_drive;
  }
  model.sample_rate_Hz = design.setup.ecu.sample_rate_Hz;
  model.delay_samples = design.setup.ecu.delay_samples;
  return model;
}

std::string design_fingerprint(const Scenario& design) {
  Fnv1a hash;
  hash.add(design_text(design));
  return fmt::format("{:016x}", hash.value());
}

std::string design_differences_yaml(const Scenario& plant, const Scenario& design) {
  const Section<Scenario> schema = scenario_schema();
  std::string out;
  for (const auto& [section_name, keys] : design_keys()) {
    const std::string& name = section_name;  // a structured binding cannot be captured (Clang 14)
    const auto section = std::find_if(schema.children.begin(), schema.children.end(),
                                      [&](const auto& c) { return c.key == name; });
    std::string lines;
    for (const auto& f : section->fields) {
      if (std::find(keys.begin(), keys.end(), f.key) == keys.end()) continue;
      std::string theirs = value_text(f, design);
      std::string ours = value_text(f, plant);
      if (f.key == "table_file") {
        theirs = absolute_file(plant.base_dir, design.spring_table_file);
        ours = absolute_file(plant.base_dir, plant.spring_table_file);
      }
      if (theirs == ours) continue;
      lines +=
          fmt::format("{:<44} # {}\n", fmt::format("    {}: {}", f.key, theirs), field_comment(f));
    }
    if (!lines.empty()) out += "  " + name + ":\n" + lines;
  }
  if (out.empty()) return out;
  return fmt::format("\n{:<44} # the model the controller is designed from\n", "design:") + out;
}

}  // namespace airsusp::io::scenario_detail
