#pragma once
// The folder a test program writes its scratch files under: one per process
// (<tmp>/airsusp_tests_<pid>), so that the same test run at once by two build trees or two
// checkouts never shares a folder with itself. Removed, with what the tests left in it, when
// the process exits.

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace airsusp::test {

inline const std::filesystem::path& scratch_root() {
  struct Root {
    std::filesystem::path path = std::filesystem::temp_directory_path() /
                                 ("airsusp_tests_" + std::to_string(::getpid()));
    Root() { std::filesystem::create_directories(path); }
    ~Root() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  };
  static const Root root;
  return root.path;
}

}  // namespace airsusp::test
