#pragma once
// The scenario files and --set overrides a command is given, loaded the one way every
// command loads them, and the scenario as run written beside its outputs.

#include <filesystem>
#include <string>
#include <vector>

#include "airsusp/io/provenance.hpp"
#include "airsusp/io/scenario.hpp"
#include "airsusp/io/scenario_file.hpp"

namespace airsusp::cli {

/// Each --set key.path=value; a malformed one throws io::ScenarioError naming it.
std::vector<io::Override> parse_overrides(const std::vector<std::string>& sets);

/// Loads every file with the overrides; all must be valid, and their names distinct (the
/// outputs are named after them), before anything runs.
std::vector<io::Scenario> load_all(const std::vector<std::string>& files,
                                    const std::vector<std::string>& sets);

/// `folder`/scenario.resolved.yaml: the scenario a command ran, every key as run, headed by
/// what wrote it.
void write_resolved(const std::filesystem::path& folder, const std::string& file,
                    const std::vector<std::string>& sets, const io::Provenance& provenance);

}  // namespace airsusp::cli
