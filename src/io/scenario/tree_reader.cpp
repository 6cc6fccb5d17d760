#include "tree_reader.hpp"

#include <fmt/format.h>

#include <map>
#include <memory>
#include <stdexcept>

#include "airsusp/physics/air_spring_table.hpp"
#include "airsusp/physics/iso6358.hpp"
#include "body_force.hpp"
#include "consistency.hpp"
#include "design.hpp"
#include "overrides.hpp"
#include "preset.hpp"
#include "reader.hpp"
#include "road.hpp"
#include "schema.hpp"
#include "writer.hpp"

namespace airsusp::io::scenario_detail {

using sim::SuspensionSystem;

namespace {

/// Reads one tree (the plant's, or the design model's) with its overrides; `prefix` goes
/// before every key path in messages. `active_runs`: whether the active system runs (for the design
/// model: in the plant), which is when the air spring must carry the body.
Scenario read_tree(YAML::Node root, const std::string& origin,
                   const std::filesystem::path& base_dir,
                   const std::vector<TreeOverride>& overrides, const std::string& prefix,
                   bool active_runs = true) {
  const std::map<std::string, std::string> overridden = apply_overrides(root, overrides);

  Reader reader(origin, overridden, prefix);
  Scenario scenario = default_scenario();
  // The preset sets the defaults every other key starts from, wherever it stands.
  if (root.IsMap() && root["preset"]) {
    const YAML::Node node = root["preset"];
    const Section<Scenario> schema = scenario_schema();
    read_field(reader, schema.fields.front(), node, "preset", scenario);
    apply_preset(scenario, scenario.preset);
  }
  scenario.source = origin;
  RoadSpec road = road_defaults("bump");
  std::vector<ForceSpec> forces;
  const Section<Scenario> schema = scenario_schema();
  read_section<Scenario>(
      reader, schema, root, "", scenario,
      [&](const std::string& key, const YAML::Node& node) {
        if (key == "road") {
          road = read_road(reader, node);
          return true;
        }
        if (key == "body_force") {
          if (node.IsNull()) return true;
          if (!node.IsSequence()) {
            reader.fail("body_force", node, "expects a list of forces, e.g. [{type: pulse, ...}]");
          }
          for (std::size_t i = 0; i < node.size(); ++i) {
            forces.push_back(read_force(reader, node[i], fmt::format("body_force[{}]", i)));
          }
          return true;
        }
        // The design model is read apart (read_scenario).
        return key == "design";
      },
      {"road", "body_force", "design"});

  // Checks that involve several keys.
  auto& a = scenario.setup.active;
  check_key_combinations(reader, scenario, prefix);

  if (scenario.spring_characteristic == "double_convoluted") {
    try {
      a.spring_table =
          std::make_shared<physics::TabulatedAirSpring>(physics::default_double_convoluted_table(
              a.spring.effective_area_m2, a.spring.static_volume_m3,
              scenario.spring_table_stroke_m));
    } catch (const std::invalid_argument& e) {
      reader.fail_at(
          "air_spring.static_volume_m3",
          fmt::format("the double_convoluted table of air_spring.effective_area_m2 = {} m^2, "
                      "static_volume_m3 = {} m^3 and table_stroke_m = {} m cannot be built: {}",
                      a.spring.effective_area_m2, a.spring.static_volume_m3,
                      scenario.spring_table_stroke_m, e.what()));
    }
  } else if (scenario.spring_characteristic == "table") {
    if (scenario.spring_table_file.empty()) {
      reader.fail_at("air_spring.characteristic",
                     "value 'table' needs air_spring.table_file, a CSV of travel_m, "
                     "effective_area_m2 and volume_m3");
    }
    const auto file = resolve(base_dir, scenario.spring_table_file);
    ProfileTable area =
        read_table(reader, "air_spring.table_file", file, "travel_m", "effective_area_m2");
    ProfileTable volume =
        read_table(reader, "air_spring.table_file", file, "travel_m", "volume_m3");
    try {
      a.spring_table = std::make_shared<physics::TabulatedAirSpring>(
          physics::AirSpringTable{area.x, area.y, volume.y});
    } catch (const std::exception& e) {
      reader.fail_at("air_spring.table_file", e.what());
    }
  }
  if (scenario.bump_stops_enabled) {
    try {
      physics::validate_bump_stop_params(scenario.bump_stops);
    } catch (const std::exception& e) {
      reader.fail_at("bump_stops", e.what());
    }
    a.bump_stops = scenario.bump_stops;
    scenario.setup.passive.bump_stops = scenario.bump_stops;
  }

  if (scenario.reservoir_enabled) {
    const auto& r = scenario.reservoir;
    if (!(r.cut_out_Pa > r.cut_in_Pa)) {
      reader.fail_at("supply.cut_out_bar",
                     fmt::format("value {} is not above supply.cut_in_bar = {}; accepted: "
                                 "cut_out_bar > cut_in_bar [bar]",
                                 r.cut_out_Pa / 1e5, r.cut_in_Pa / 1e5));
    }
    scenario.setup.reservoir = r;
  }

  if (a.valve.iso6358 && a.valve.iso.sonic_conductance_m3_sPa == 0.0) {
    // The ISO 6358 valve of the same size as the orifice: equal choked flow.
    const double b = a.valve.iso.critical_ratio;
    a.valve.iso = physics::iso6358_equivalent_to_orifice(a.valve.max_area_m2, a.gas);
    if (reader.was_set("valve.critical_ratio")) a.valve.iso.critical_ratio = b;
  }
  // The valve driver saturates at the valve's full-opening command.
  scenario.setup.valve_drive.max_command_V = a.valve.max_command_V;

  const bool active = prefix.empty() ? scenario.runs(SuspensionSystem::kActive) : active_runs;
  check_static_equilibrium(reader, scenario, active);
  if (prefix.empty()) check_trace_memory(reader, scenario);

  // The passive reference shares the vehicle.
  scenario.setup.passive.car = a.car;
  scenario.setup.road = build_road(reader, road, base_dir);
  if (scenario.description.empty()) {
    scenario.description = said_of(road);
    for (const ForceSpec& f : forces) scenario.description += said_of(f);
    scenario.description_given = false;
  }
  scenario.setup.body_force = build_forces(reader, forces, base_dir);
  scenario.base_dir =
      std::filesystem::absolute(base_dir.empty() ? std::filesystem::path(".") : base_dir)
          .lexically_normal()
          .string();
  scenario.resolved_road_yaml = road_and_forces_yaml(road, forces, scenario.base_dir);
  scenario.setup.name = scenario.name;
  return scenario;
}

}  // namespace

Scenario read_scenario(YAML::Node root, YAML::Node design_root, const std::string& origin,
                       const std::filesystem::path& base_dir,
                       const std::vector<Override>& overrides) {
  if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!design_root || design_root.IsNull()) design_root = YAML::Node(YAML::NodeType::Map);
  reject_duplicate_keys(Reader(origin, {}), root, "");
  const OverridesByTree by_tree = split_overrides(overrides);

  // The plant.
  YAML::Node design_section;
  if (root.IsMap() && root["design"]) {
    design_section = root["design"];
    root.remove("design");
  }
  Scenario scenario = read_tree(root, origin, base_dir, by_tree.plant, "");

  // The design section: each of its sections a mapping of the design model's keys.
  if (design_section && !design_section.IsNull()) check_design_section(origin, design_section);

  // The design tree: the file's own controller and plant sections (their keys outside the
  // design model stay the plant's), the design section over them (its nodes keep their
  // place in the file for messages), then the overrides that reach the design.
  const Scenario design = read_tree(design_tree(design_root), origin, base_dir, by_tree.design,
                                    "design.", scenario.runs(SuspensionSystem::kActive));

  const control::DesignModel model = design_model(design);
  scenario.setup.design = model;
  scenario.setup.design_fingerprint = design_fingerprint(design);
  scenario.resolved_design_yaml = design_differences_yaml(scenario, design);

  // A controller that cannot be designed for its model is refused here, not at t = 0.
  if (scenario.setup.ecu.sampled) {
    try {
      (void)control::make_controller(scenario.setup.controller, model, scenario.setup.gains,
                                     scenario.setup.adaptation);
    } catch (const std::exception& e) {
      throw ScenarioError(fmt::format(
          "{}: controller.type: the {} controller cannot be designed for its design model "
          "(the plant's keys with design.* over them): {}",
          origin, scenario.setup.controller.type, e.what()));
    }
  }
  return scenario;
}

}  // namespace airsusp::io::scenario_detail
