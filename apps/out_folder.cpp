#include "out_folder.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <system_error>
#include <vector>

#include "airsusp/io/atomic_file.hpp"
#include "airsusp/io/output_folder.hpp"
#include "airsusp/io/scenario_file.hpp"

namespace airsusp::cli {
namespace {

/// The output folders this command creates (the topmost folder of each that did not exist).
std::vector<std::filesystem::path>& new_out_folders() {
  static std::vector<std::filesystem::path> folders;
  return folders;
}

}  // namespace

void remove_new_out_folders() {
  std::error_code ec;
  for (const auto& top : new_out_folders()) {
    const auto root = std::filesystem::weakly_canonical(top, ec);
    for (const auto& file : io::committed_files()) {
      const auto f = std::filesystem::weakly_canonical(file, ec);
      const auto rel = f.lexically_relative(root);
      if (!rel.empty() && *rel.begin() != "..") std::filesystem::remove(f, ec);
    }
    // The folders left empty, deepest first; a folder holding anything else stays.
    std::vector<std::filesystem::path> dirs;
    for (auto it = std::filesystem::recursive_directory_iterator(top, ec);
         !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
      if (it->is_directory(ec) && !it->is_symlink(ec)) dirs.push_back(it->path());
    }
    std::sort(dirs.begin(), dirs.end(),
              [](const auto& a, const auto& b) { return a.string().size() > b.string().size(); });
    for (const auto& d : dirs) std::filesystem::remove(d, ec);  // only if empty
    std::filesystem::remove(top, ec);
  }
}

void check_out_folder(const std::string& folder, const std::string& option) {
  if (folder.empty()) {
    throw io::ScenarioError(
        fmt::format("{}: an empty folder name; give the folder to write to", option));
  }
  std::error_code ec;
  std::filesystem::path missing;  // the topmost folder that does not exist yet
  for (std::filesystem::path p = folder; !p.empty(); p = p.parent_path()) {
    const auto link = std::filesystem::symlink_status(p, ec);
    std::error_code followed;
    const auto status = std::filesystem::status(p, followed);
    if (std::filesystem::is_symlink(link) && !std::filesystem::exists(status)) {
      // A link to nowhere (an unmounted share) or a loop: never removed, never followed.
      std::error_code read;
      const std::string target = std::filesystem::read_symlink(p, read).string();
      throw io::ScenarioError(fmt::format(
          "{} {}: {} is a link to {}, which {}; mount or create it, or give another folder", option,
          folder, p.string(), target,
          followed.value() == ELOOP ? "leads round in a loop" : "does not exist"));
    }
    if (std::filesystem::exists(status) && !std::filesystem::is_directory(status)) {
      throw io::ScenarioError(
          p == std::filesystem::path(folder)
              ? fmt::format("{} {}: is a file, not a folder", option, folder)
              : fmt::format("{} {}: {} is a file, not a folder", option, folder, p.string()));
    }
    if (!std::filesystem::exists(status)) missing = p;
    if (p == p.parent_path()) break;
  }
  if (missing.empty()) {
    // A folder that is there must take new files (a read-only mount, no permission).
    if (::access(folder.c_str(), W_OK | X_OK) != 0) {
      throw io::ScenarioError(fmt::format("{} {}: cannot write into the folder: {}", option, folder,
                                          std::strerror(errno)));
    }
    // What an earlier command killed outright (SIGKILL, a power cut) left half-written.
    io::remove_stale_temporaries(folder);
    return;
  }
  // Created now to know that it can be, and removed again until the outputs are written:
  // each folder this made, deepest first, and only while empty.
  std::filesystem::create_directories(folder, ec);
  const std::string why = ec ? ec.message() : "";
  for (std::filesystem::path p = folder;; p = p.parent_path()) {
    std::error_code ignored;
    if (std::filesystem::is_directory(std::filesystem::symlink_status(p, ignored))) {
      std::filesystem::remove(p, ignored);
    }
    if (p == missing || p.empty() || p == p.parent_path()) break;
  }
  if (!why.empty()) {
    throw io::ScenarioError(
        fmt::format("{} {}: cannot create the folder: {}", option, folder, why));
  }
  new_out_folders().push_back(missing);
}

}  // namespace airsusp::cli
