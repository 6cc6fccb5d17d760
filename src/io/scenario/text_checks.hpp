#pragma once
/// What a scenario's text must be before it is parsed: a readable file of at most 16 MiB
/// (a regular file or a pipe), UTF-8 without control characters, one YAML document without
/// aliases.

#include <filesystem>
#include <string>
#include <string_view>

namespace airsusp::io::scenario_detail {

/// The largest scenario file read [bytes].
inline constexpr std::size_t kMaxScenarioBytes = std::size_t{16} << 20;

/// The bytes of a scenario file: a regular file, or a pipe or FIFO (`<(airsusp defaults)`),
/// never a folder or a device, and at most kMaxScenarioBytes. A FIFO without a writer reads
/// as empty rather than waiting for one.
std::string read_scenario_bytes(const std::filesystem::path& path);

/// Refuses text that is not UTF-8 (YAML's encoding, and that of every output): `where` and
/// the line and column of the first bad byte.
void require_utf8(std::string_view text, const std::string& where, bool lines);

/// Refuses aliases and more than one document in `yaml` (a file's text, or a --set value
/// when `set` names it). Malformed YAML is left to the loader's own message.
void check_shape(const std::string& yaml, const std::string& origin, const std::string& set);

}  // namespace airsusp::io::scenario_detail
