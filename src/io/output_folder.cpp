#include "airsusp/io/output_folder.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <fstream>
#include <set>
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

namespace {

/// Whether `name` (a file's name in `folder`, its temporary suffix taken off) is a file
/// airsusp writes there: listed in the manifest, or one of its own temporaries.
bool written_by_airsusp(const std::string& relative, const std::set<std::string>& manifest) {
  if (manifest.count(relative) != 0) return true;
  const std::string name = std::filesystem::path(relative).filename().string();
  static const char* const kOwn[] = {kOutputManifest, "sweep.csv", "sweep.md"};
  for (const char* own : kOwn) {
    if (name == own) return true;
  }
  // figures<N>.gp, gnuplot<N>.err, gnuplot<N>.out, axes<N>.txt.
  for (const auto& [stem, ext] : {std::pair{"figures", ".gp"}, std::pair{"gnuplot", ".err"},
                                  std::pair{"gnuplot", ".out"}, std::pair{"axes", ".txt"}}) {
    const std::string s(stem), e(ext);
    if (name.size() > s.size() + e.size() && name.rfind(s, 0) == 0 &&
        name.compare(name.size() - e.size(), e.size(), e) == 0 &&
        name.find_first_not_of("0123456789", s.size()) == name.size() - e.size()) {
      return true;
    }
  }
  return false;
}

}  // namespace

std::size_t remove_stale_temporaries(const std::filesystem::path& folder) {
  std::size_t removed = 0;
  std::error_code ec;
  std::set<std::string> manifest;
  {
    std::ifstream in(folder / kOutputManifest, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    for (std::string& p : manifest_paths(text.str())) manifest.insert(std::move(p));
  }
  auto it = std::filesystem::recursive_directory_iterator(
      folder, std::filesystem::directory_options::skip_permission_denied, ec);
  if (ec) return 0;
  const pid_t self = ::getpid();
  for (; it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    if (ec) break;
    if (it.depth() > 4) it.disable_recursion_pending();
    const std::filesystem::file_status st = it->symlink_status(ec);
    if (ec || !std::filesystem::is_regular_file(st)) continue;
    const std::string name = it->path().filename().string();
    const std::size_t at = name.rfind(".tmp-");
    if (at == std::string::npos || at == 0) continue;
    const std::string digits = name.substr(at + 5);
    if (digits.empty() || digits.size() > 9 ||
        digits.find_first_not_of("0123456789") != std::string::npos) {
      continue;
    }
    const auto pid = static_cast<pid_t>(std::stol(digits));
    if (pid <= 0 || pid == self) continue;
    const std::string relative =
        it->path().parent_path().lexically_relative(folder).generic_string();
    const std::string target =
        (relative.empty() || relative == "." ? "" : relative + "/") + name.substr(0, at);
    if (!written_by_airsusp(target, manifest)) continue;
    // A process of that number still runs: perhaps another airsusp writing here.
    if (::kill(pid, 0) == 0 || errno != ESRCH) continue;
    if (std::filesystem::remove(it->path(), ec)) ++removed;
  }
  return removed;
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
