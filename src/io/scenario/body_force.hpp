#pragma once
/// The forces on the body a scenario lists (`body_force:`): their keys per type, how each is
/// read and checked, built into a physics::BodyForce, and said in a line's tail.

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <string>
#include <vector>

#include "airsusp/physics/body_force.hpp"
#include "field.hpp"
#include "reader.hpp"

namespace airsusp::io::scenario_detail {

struct ForceSpec {
  std::string type = "pulse";
  double start_s = 1.0;
  double end_s = 4.0;
  double force_N = -1920.0;
  double from_N = 0.0;
  double to_N = -1920.0;
  bool hold = true;
  std::string file;
  std::string time_column = "t_s";
  std::string force_column = "force_N";
};

/// The force types (function-local, as road_types()).
const std::vector<std::string>& force_types();

/// The keys of each force type.
std::vector<Field<ForceSpec>> force_fields(const std::string& type);

/// Reads one item of `body_force:` at `path` ("body_force[i]").
ForceSpec read_force(Reader& reader, const YAML::Node& node, const std::string& path);

/// The sum of the forces; a table's CSV relative to `base`.
physics::BodyForce build_forces(Reader& reader, const std::vector<ForceSpec>& specs,
                                const std::filesystem::path& base);

/// The force as a description's tail: "; body force -1920 N from 1 to 4 s".
std::string said_of(const ForceSpec& f);

}  // namespace airsusp::io::scenario_detail
