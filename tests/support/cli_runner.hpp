#pragma once
// Runs the airsusp command line of the same build (AIRSUSP_CLI) as a user does, for the
// tests of tests/apps.

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace airsusp::test {

struct Outcome {
  int status = -1;
  std::string output;  // stdout and stderr together
};

/// Runs a shell command line (/bin/sh): its exit status (-1 if killed by a signal) and its
/// standard output.
inline Outcome shell(const std::string& command) {
  Outcome o;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return o;
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) o.output.append(buffer, n);
  const int raw = pclose(pipe);
  o.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return o;
}

/// Runs the CLI with `arguments` (already shell-quoted where needed) in `cwd`.
inline Outcome cli(const std::string& arguments,
                   const std::filesystem::path& cwd = std::filesystem::temp_directory_path()) {
  return shell("cd '" + cwd.string() + "' && '" + std::string(AIRSUSP_CLI) + "' " + arguments +
               " 2>&1");
}

/// A whole file's bytes.
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace airsusp::test
