#include "writer.hpp"

#include <sstream>

#include "airsusp/io/atomic_file.hpp"
#include "design.hpp"
#include "preset.hpp"
#include "schema.hpp"

namespace airsusp::io::scenario_detail {

std::string absolute_file(const std::string& base_dir, const std::string& file) {
  if (file.empty()) return file;
  return resolve(base_dir, file).lexically_normal().string();
}

std::string road_and_forces_yaml(RoadSpec road, std::vector<ForceSpec> forces,
                                 const std::string& base_dir) {
  std::string out = fmt::format("\n{:<44} # one of {}\n", "road:", join(road_types()));
  out += "  type: " + road.type + "\n";
  road.file = absolute_file(base_dir, road.file);
  write_fields(out, written_road_fields(road.type), road, "  ");
  if (forces.empty()) {
    out += fmt::format("\n{:<44} # list of forces on the body, summed\n", "body_force: []");
    return out;
  }
  out += fmt::format("\n{:<44} # list of forces on the body, summed\n", "body_force:");
  for (ForceSpec& f : forces) {
    f.file = absolute_file(base_dir, f.file);
    out += "  - type: " + f.type + "\n";
    write_fields(out, force_fields(f.type), f, "    ");
  }
  return out;
}

namespace {

/// Every section of the schema with its keys, a blank line and the section's comment before
/// each.
void write_schema(std::string& out, const Section<Scenario>& schema, const Scenario& s) {
  write_fields(out, schema.fields, s, "");
  for (const auto& c : schema.children) {
    out += fmt::format("\n{:<44} # {}\n", c.key + ":", c.doc);
    write_section(out, c, s, "  ");
  }
}

}  // namespace

}  // namespace airsusp::io::scenario_detail

namespace airsusp::io {

using namespace scenario_detail;

std::string default_scenario_yaml(const std::string& preset) {
  if (preset != "thesis" && preset != "realistic") {
    throw ScenarioError(
        fmt::format("--preset: value '{}' is not one of thesis, realistic", preset));
  }
  Scenario s = default_scenario();
  apply_preset(s, preset);
  const Section<Scenario> schema = scenario_schema();
  std::string out;
  out += "# airsusp scenario: every key with its default, unit and accepted range.\n";
  out += "# Units are in the key names; pressures in bar, absolute. As it stands this is\n";
  if (preset == "realistic") {
    out += "# test 2 of the thesis (the 5 cm bump), active and passive, on the realistic preset:\n";
    out += "# a real valve (+-5 V, 60 Hz spool), a 1 kHz ECU, a height-dependent spring, bump\n";
    out += "# stops and the LQR. The preset's values are written out below; keep `preset`.\n";
    out += "#   airsusp defaults --preset realistic > my.yaml && airsusp run my.yaml\n\n";
  } else {
    out += "# test 2 of the thesis (the 5 cm bump), active and passive:\n";
    out += "#   airsusp defaults > my.yaml && airsusp run my.yaml\n\n";
  }
  write_schema(out, schema, s);
  out +=
      "\n# design:                                    # the model the controller is designed "
      "from\n";
  out += "#   A key left out is the plant's own value; --set, --vary and --distribution on the\n";
  out += "#   plant's keys perturb the plant alone and leave the controller as designed\n";
  out += "#   (--set design.<section>.<key>=value changes the design). Its sections and keys:\n";
  for (const auto& [name, keys] : design_keys()) {
    std::string line = "#   " + name + ": ";
    for (std::size_t i = 0; i < keys.size(); ++i) {
      const std::string item = keys[i] + (i + 1 < keys.size() ? ", " : "");
      if (line.size() + item.size() > 92) {
        out += line + "\n";
        line = "#     ";
      }
      line += item;
    }
    out += line + "\n";
  }
  const RoadSpec road = road_defaults("bump");
  out += fmt::format("\n{:<44} # one of {}\n", "road:", join(road_types()));
  out += "  type: bump\n";
  write_fields(out, written_road_fields("bump"), road, "  ");
  out += "# The other road types and their keys, with their defaults:\n";
  for (const auto& type : road_types()) {
    if (type == "bump") continue;
    out += fmt::format("# road:\n#   type: {}\n", type);
    write_fields(out, road_fields(type), road_defaults(type), "   ", "#");
  }
  out += fmt::format("\n{:<44} # list of forces on the body, summed\n", "body_force: []");
  out += "# Each item is one of these (test 1 of the thesis is the pulse):\n";
  for (const auto& type : force_types()) {
    ForceSpec f;
    f.type = type;
    out += fmt::format("#   - type: {}\n", type);
    write_fields(out, force_fields(type), f, "     ", "#");
  }
  return out;
}

std::string resolved_scenario_yaml(const Scenario& scenario,
                                   const std::vector<std::string>& header) {
  Scenario s = scenario;
  s.spring_table_file = absolute_file(s.base_dir, s.spring_table_file);
  // A description said of the road stays so: the file's road may be edited.
  if (!s.description_given) s.description.clear();
  const Section<Scenario> schema = scenario_schema();
  std::string out;
  for (const std::string& line : header) {
    // Every line of a header line a comment (a --set value can hold a newline).
    std::istringstream pieces(line);
    for (std::string piece; std::getline(pieces, piece);) out += "# " + piece + "\n";
  }
  out += "# airsusp scenario as run: every key with its value, unit and accepted range.\n";
  out += "# Run it again with: airsusp run <this file>\n\n";
  write_schema(out, schema, s);
  out += scenario.resolved_road_yaml;
  out += scenario.resolved_design_yaml;
  return out;
}

void write_resolved_scenario(const std::filesystem::path& file, const Scenario& scenario,
                             const std::vector<std::string>& header) {
  write_file_atomically(file, resolved_scenario_yaml(scenario, header));
}

}  // namespace airsusp::io
