#include "airsusp/io/output_folder.hpp"

#include <fstream>
#include <sstream>
#include <system_error>

#include "airsusp/io/atomic_file.hpp"

namespace airsusp::io {

namespace {

/// A relative path that stays within its folder and is not the manifest itself.
bool safe_relative(const std::string& text) {
  if (text.empty() || text == kOutputManifest) return false;
  const std::filesystem::path p(text);
  if (p.is_absolute() || p.has_root_name() || p.has_root_directory()) return false;
  for (const auto& part : p) {
    if (part == "..") return false;
  }
  return true;
}

/// Whether a folder on the way from `folder` to `relative` (not `folder` itself) is a link.
bool through_link(const std::filesystem::path& folder, const std::string& relative) {
  std::error_code ec;
  std::filesystem::path dir = folder;
  for (const auto& part : std::filesystem::path(relative).parent_path()) {
    dir /= part;
    if (std::filesystem::is_symlink(std::filesystem::symlink_status(dir, ec))) return true;
  }
  return false;
}

}  // namespace

std::vector<std::string> manifest_paths(const std::string& text) {
  std::vector<std::string> paths;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line.front() == '#') continue;
    if (safe_relative(line)) paths.push_back(line);
  }
  return paths;
}

OutputFolder::OutputFolder(std::filesystem::path folder) : folder_(std::move(folder)) {
  std::filesystem::create_directories(folder_);
  remove_stale_temporaries(folder_);
  std::ifstream in(folder_ / kOutputManifest, std::ios::binary);
  if (in) {
    std::ostringstream text;
    text << in.rdbuf();
    previous_ = manifest_paths(text.str());
  }
}

std::filesystem::path OutputFolder::file(const std::string& relative) {
  written_.insert(relative);
  return folder_ / relative;
}

void OutputFolder::commit() {
  std::error_code ec;
  for (const std::string& old : previous_) {
    if (written_.count(old) != 0) continue;
    const std::filesystem::path target = folder_ / old;
    // Regular files only, and never through a link (a linked figures/ is the user's folder):
    // the manifest lists files, never folders.
    if (through_link(folder_, old)) continue;
    if (!std::filesystem::is_regular_file(std::filesystem::symlink_status(target, ec))) continue;
    std::filesystem::remove(target, ec);
    // The folders the file was in, up to the output folder, while they are empty.
    for (std::filesystem::path dir = std::filesystem::path(old).parent_path(); !dir.empty();
         dir = dir.parent_path()) {
      if (!std::filesystem::is_empty(folder_ / dir, ec) || ec) break;
      std::filesystem::remove(folder_ / dir, ec);
    }
  }
  std::string text =
      "# Files the last airsusp command wrote here; the next one writing here removes those "
      "it does not write again.\n";
  for (const std::string& f : written_) text += f + "\n";
  write_file_atomically(folder_ / kOutputManifest, text);
  previous_.assign(written_.begin(), written_.end());
}

}  // namespace airsusp::io
