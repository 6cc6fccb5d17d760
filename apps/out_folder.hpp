#pragma once
// The output folders of the commands: refused before anything runs when they cannot be one,
// and taken back when a command fails after creating them.

#include <filesystem>
#include <string>

namespace airsusp::cli {

/// An output folder: refused (io::ScenarioError, exit 2) when it is empty, or it or a folder
/// above it is a file, or it cannot be created (a read-only place, /proc), before anything
/// runs. `option` names it in the error ("--out", "runs folder"). A folder it finds missing is
/// remembered for remove_new_out_folders.
void check_out_folder(const std::string& folder, const std::string& option = "--out");

/// The output folders this command created (the topmost folder of each that did not exist),
/// after it failed (a full disk): the files it wrote there and the folders left empty are
/// removed, so that a failure leaves no half output set behind.
void remove_new_out_folders();

/// Creates `dir` when missing; on failure afterwards, `undo` removes it again if it is still
/// empty, so bad input leaves nothing behind.
struct CreatedFolder {
  explicit CreatedFolder(const std::filesystem::path& dir)
      : path(dir), created(std::filesystem::create_directories(dir)) {}
  void undo() const {
    std::error_code ec;
    if (created) std::filesystem::remove(path, ec);  // removes an empty folder only
  }
  std::filesystem::path path;
  bool created;
};

}  // namespace airsusp::cli
