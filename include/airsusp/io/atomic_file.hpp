#pragma once
/// Files that appear whole or not at all: written under a temporary name beside the target,
/// flushed, then renamed over it (rename is atomic within one file system).

#include <filesystem>
#include <string_view>

namespace airsusp::io {

/// Writes `contents` to `path` atomically. Throws std::runtime_error naming the path on
/// failure; the target is then untouched and no temporary file is left.
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

/// A temporary name beside `path` (same folder, so a rename stays on one file system).
std::filesystem::path temporary_sibling(const std::filesystem::path& path);

}  // namespace airsusp::io
