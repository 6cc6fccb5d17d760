#pragma once
/// A folder an airsusp command writes into, kept free of stale files: every file the
/// command writes is listed, last and atomically, in a manifest (`.airsusp-outputs`, one
/// path relative to the folder a line). The next command writing into the folder removes
/// the files of the old manifest that it did not write again, and the folders (such as
/// `figures/`) left empty by that; it never touches a file no manifest lists.

#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace airsusp::io {

/// The manifest's file name in the folder.
inline constexpr const char* kOutputManifest = ".airsusp-outputs";

class OutputFolder {
 public:
  /// Creates `folder` when missing and reads the manifest a previous command left there.
  explicit OutputFolder(std::filesystem::path folder);

  /// `folder`/`relative`, recorded as written by this command; `relative` uses '/'.
  std::filesystem::path file(const std::string& relative);

  /// Removes the files of the previous manifest that this command did not write (and the
  /// folders that leaves empty), then writes this command's manifest atomically. Call it
  /// once every output is written; a command that fails before leaves the old manifest.
  void commit();

  const std::filesystem::path& path() const { return folder_; }

 private:
  std::filesystem::path folder_;
  std::vector<std::string> previous_;  ///< the old manifest's paths, safe ones only
  std::set<std::string> written_;
};

/// The paths of a manifest's text: one a line, '#' lines and blank lines skipped; paths
/// that are absolute or step outside the folder ("..") are left out, so that a manifest
/// edited by hand can remove nothing outside its folder.
std::vector<std::string> manifest_paths(const std::string& text);

/// Removes, in `folder` and its sub-folders (not through links), the files named
/// `<name>.tmp-<pid>` whose process no longer runs and whose `<name>` is a file airsusp
/// writes there (listed in the folder's manifest, or one of its own temporaries such as
/// figures0.gp): what a command killed outright left. A file of the user's that happens to
/// be named so stays. Returns how many it removed.
std::size_t remove_stale_temporaries(const std::filesystem::path& folder);

}  // namespace airsusp::io
