#include "body_force.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <optional>

namespace airsusp::io::scenario_detail {

const std::vector<std::string>& force_types() {
  static const std::vector<std::string> types = {"pulse", "ramp", "table"};
  return types;
}

std::vector<Field<ForceSpec>> force_fields(const std::string& type) {
  std::vector<Field<ForceSpec>> f;
  auto at = [](std::string key, std::string doc, double ForceSpec::*m, Range r = non_negative()) {
    return number<ForceSpec>(std::move(key), "s", std::move(doc), r,
                             [m](ForceSpec& s) -> double& { return s.*m; });
  };
  if (type == "pulse") {
    f.push_back(at("start_s", "time the force starts", &ForceSpec::start_s));
    f.push_back(at("end_s", "time it ends", &ForceSpec::end_s));
    f.push_back(number<ForceSpec>("force_N", "N", "force on the body, positive up", Range{},
                                  [](ForceSpec& s) -> double& { return s.force_N; }));
  } else if (type == "ramp") {
    f.push_back(at("start_s", "time the ramp starts", &ForceSpec::start_s));
    f.push_back(at("end_s", "time it reaches to_N", &ForceSpec::end_s));
    f.push_back(number<ForceSpec>("from_N", "N", "force at start_s, positive up", Range{},
                                  [](ForceSpec& s) -> double& { return s.from_N; }));
    f.push_back(number<ForceSpec>("to_N", "N", "force at end_s, positive up", Range{},
                                  [](ForceSpec& s) -> double& { return s.to_N; }));
    f.push_back(flag<ForceSpec>("hold", "keep to_N after end_s (false: drop to 0)",
                                [](ForceSpec& s) -> bool& { return s.hold; }));
  } else if (type == "table") {
    f.push_back(text<ForceSpec>("file", "CSV file, relative to this scenario's folder",
                                [](ForceSpec& s) -> std::string& { return s.file; }));
    f.push_back(text<ForceSpec>("time_column", "column of time [s]",
                                [](ForceSpec& s) -> std::string& { return s.time_column; }));
    f.push_back(text<ForceSpec>("force_column", "column of force [N], positive up",
                                [](ForceSpec& s) -> std::string& { return s.force_column; }));
  }
  return f;
}

ForceSpec read_force(Reader& reader, const YAML::Node& node, const std::string& path) {
  if (!node.IsMap()) reader.fail(path, node, "expects a mapping with a 'type' key");
  std::string type = "pulse";
  if (node["type"]) {
    const YAML::Node t = node["type"];
    require_one_of(reader, path + ".type", t, force_types());
    type = t.Scalar();
  }
  ForceSpec force;
  force.type = type;
  Section<ForceSpec> section{path, "", force_fields(type), {}};
  read_section<ForceSpec>(reader, section, node, path, force,
                          [](const std::string& key, const YAML::Node&) { return key == "type"; },
                          {"type"});
  if (type != "table" && force.end_s < force.start_s) {
    reader.fail_at(path + ".end_s", fmt::format("value {} is before start_s = {}; accepted "
                                                "[start_s, inf) s",
                                                force.end_s, force.start_s));
  }
  return force;
}

physics::BodyForce build_forces(Reader& reader, const std::vector<ForceSpec>& specs,
                                const std::filesystem::path& base) {
  std::vector<physics::ForcePulse> pulses;
  for (const ForceSpec& f : specs) {
    if (f.type == "pulse") pulses.push_back({f.start_s, f.end_s, f.force_N});
  }
  physics::BodyForce force(pulses);
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const ForceSpec& f = specs[i];
    const std::string path = fmt::format("body_force[{}]", i);
    if (f.type == "ramp") force.add_ramp({f.start_s, f.end_s, f.from_N, f.to_N, f.hold});
    if (f.type == "table") {
      if (f.file.empty()) reader.fail_at(path, "a table force needs 'file', a CSV of the force");
      ProfileTable table =
          read_table(reader, path + ".file", resolve(base, f.file), f.time_column, f.force_column);
      force.set_table(std::move(table.x), std::move(table.y));
    }
  }
  return force;
}

std::string said_of(const ForceSpec& f) {
  if (f.type == "pulse") {
    return fmt::format("; body force {:g} N from {:g} to {:g} s", f.force_N, f.start_s, f.end_s);
  }
  if (f.type == "ramp") {
    return fmt::format("; body force ramp {:g} to {:g} N from {:g} to {:g} s", f.from_N, f.to_N,
                       f.start_s, f.end_s);
  }
  return "; body force from " + std::filesystem::path(f.file).filename().string();
}

}  // namespace airsusp::io::scenario_detail
