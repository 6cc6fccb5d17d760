#pragma once
// Scratch files of a fuzz target: the readers under test take a path, so each input is
// written to a file in a folder of this process (removed when the process exits normally).

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

namespace airsusp::fuzz {

inline std::filesystem::path& scratch_folder_path() {
  static std::filesystem::path path;
  return path;
}

/// The process's scratch folder, made on first use.
inline const std::filesystem::path& scratch_folder() {
  std::filesystem::path& path = scratch_folder_path();
  if (path.empty()) {
    path = std::filesystem::temp_directory_path() /
           ("airsusp-fuzz-" + std::to_string(static_cast<long>(::getpid())));
    std::filesystem::create_directories(path);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(scratch_folder_path(), ec);
    });
  }
  return path;
}

/// Writes `text` to the file `name` of the scratch folder; its path.
inline std::filesystem::path write_scratch(const std::string& name, const std::string& text) {
  const std::filesystem::path file = scratch_folder() / name;
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) std::abort();  // the machine, not the input: stop rather than test nothing
  return file;
}

inline std::string as_text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace airsusp::fuzz
