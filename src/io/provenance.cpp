#include "airsusp/io/provenance.hpp"

#include <filesystem>

namespace airsusp::io {

const char* library_version() { return AIRSUSP_VERSION; }

std::string shell_quoted(const std::string& word) {
  const auto safe = [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '@' || c == '%' || c == '+' || c == '=' || c == ':' || c == ',' || c == '.' ||
           c == '/' || c == '-';
  };
  bool bare = !word.empty();
  for (const char c : word) bare = bare && safe(c);
  if (bare) return word;
  std::string out(1, '\'');
  for (const char c : word) {
    if (c == '\'') {
      out.append("'\\''");
    } else {
      out.push_back(c);
    }
  }
  out.push_back('\'');
  return out;
}

std::string command_line_of(int argc, const char* const* argv) {
  std::string line =
      argc > 0 ? shell_quoted(std::filesystem::path(argv[0]).filename().string()) : "airsusp";
  for (int i = 1; i < argc; ++i) {
    line.push_back(' ');
    line.append(shell_quoted(argv[i]));
  }
  return line;
}

std::vector<std::string> resolved_header(const Provenance& provenance) {
  std::vector<std::string> lines = {"written by airsusp " + provenance.airsusp_version};
  if (!provenance.command_line.empty()) lines.push_back("command: " + provenance.command_line);
  return lines;
}

}  // namespace airsusp::io
