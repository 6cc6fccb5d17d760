#pragma once
/// Scenario files in YAML: every parameter of the model and the simulation, SI units with
/// the unit in each key's name (pressures in bar at this boundary), defaults of the thesis
/// (Tables A.1, B.1 and SPEC). Bad input gets one message naming file:line:column, the key
/// path, the value, the accepted range and unit.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "airsusp/io/scenario.hpp"

namespace airsusp::io {

/// A scenario that cannot be used; what() is the whole message for the user.
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One `--set key.path=value` from the command line; the value is read as YAML.
struct Override {
  std::string path;   ///< e.g. "vehicle.sprung_mass_kg" or "road.type"
  std::string value;  ///< e.g. "320"
};

/// Parses "key.path=value"; throws ScenarioError when there is no '=' or no key.
Override parse_override(const std::string& text);

/// Reads, overrides and validates a scenario file. Relative paths in it (road profiles,
/// force tables) are relative to the file's folder.
Scenario load_scenario_file(const std::filesystem::path& path,
                            const std::vector<Override>& overrides = {});

/// The same for YAML text; `origin` names it in messages, `base_dir` resolves paths.
Scenario load_scenario_text(const std::string& yaml, const std::string& origin,
                            const std::filesystem::path& base_dir = ".",
                            const std::vector<Override>& overrides = {});

/// A complete scenario with every key, its default, unit and accepted range as comments.
/// Run as it is, it is test 2 of the thesis (the 5 cm bump), active and passive; with
/// preset "realistic", on that preset's car, valve, ECU and controller (every value the
/// preset sets written out). Throws ScenarioError for another preset.
std::string default_scenario_yaml(const std::string& preset = "thesis");

/// The scenario as run: every key with its value (and the unit and range as comments),
/// the road's and the forces' keys of their types, file names absolute, and the design
/// section's keys that differ from the plant's. Loaded again, it is the same scenario
/// (same outputs, same design fingerprint); `header` lines are written first as comments.
std::string resolved_scenario_yaml(const Scenario& scenario,
                                   const std::vector<std::string>& header = {});

/// Writes resolved_scenario_yaml(...) to `file` atomically. Throws std::runtime_error.
void write_resolved_scenario(const std::filesystem::path& file, const Scenario& scenario,
                             const std::vector<std::string>& header = {});

/// Every key path the loader accepts (road and force keys per type as "road.<type>.key").
std::vector<std::string> scenario_key_paths();

}  // namespace airsusp::io
