#pragma once
/// What produced a set of outputs: the airsusp version and the command line, written into
/// summary.json, summary.md, the CSVs and index.html so that each file says how to make it
/// again. No time and no host name: the same command gives the same bytes.

#include <string>
#include <vector>

namespace airsusp::io {

/// The version of this build of airsusp, e.g. "0.1.0" (the project's version).
const char* library_version();

struct Provenance {
  std::string airsusp_version = library_version();
  /// The command, quoted for a POSIX shell so it can be pasted back (see shell_quoted);
  /// empty for outputs not written from the command line.
  std::string command_line;
};

/// `word` as a POSIX shell reads it back: as it is when it holds only letters, digits and
/// `_ @ % + = : , . / -`, otherwise in single quotes with each ' written '\''.
std::string shell_quoted(const std::string& word);

/// The command line of `argv`: the program by its file name ("airsusp", wherever it was
/// run from), then every argument as given, each shell_quoted, spaces between.
std::string command_line_of(int argc, const char* const* argv);

/// The comment lines that head a scenario.resolved.yaml: "written by airsusp <version>" and,
/// when known, the command.
std::vector<std::string> resolved_header(const Provenance& provenance);

}  // namespace airsusp::io
