#include "text_checks.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cstring>
#include <optional>
#include <sstream>

#include "airsusp/io/scenario_file.hpp"

namespace airsusp::io::scenario_detail {

/// The bytes of a scenario file: a regular file, or a pipe or FIFO (`<(airsusp defaults)`),
/// never a folder or a device, and at most kMaxScenarioBytes. A FIFO without a writer reads
/// as empty rather than waiting for one.
std::string read_scenario_bytes(const std::filesystem::path& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) {
    throw ScenarioError(
        fmt::format("{}: cannot read the scenario file: no such file", path.string()));
  }
  if (std::filesystem::is_directory(status)) {
    throw ScenarioError(fmt::format("{}: is a folder, not a scenario file", path.string()));
  }
  if (!std::filesystem::is_regular_file(status) && !std::filesystem::is_fifo(status)) {
    throw ScenarioError(
        fmt::format("{}: is not a regular file (a device or socket), not a "
                    "scenario file",
                    path.string()));
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    throw ScenarioError(
        fmt::format("{}: cannot read the scenario file: {}", path.string(), std::strerror(errno)));
  }
  // Blocking reads from here on: a pipe's writer is waited for, a FIFO without one is EOF.
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  std::string text;
  char buffer[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      ::close(fd);
      throw ScenarioError(fmt::format("{}: cannot read the scenario file: {}", path.string(),
                                      std::strerror(error)));
    }
    if (n == 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
    if (text.size() > kMaxScenarioBytes) {
      ::close(fd);
      throw ScenarioError(fmt::format("{}: more than {} MiB; a scenario file is a page of keys",
                                      path.string(), kMaxScenarioBytes >> 20));
    }
  }
  ::close(fd);
  return text;
}

namespace {

/// Offset of the first byte of `text` that is not part of well-formed UTF-8 (RFC 3629: no
/// overlong forms, no surrogates, nothing above U+10FFFF), or npos.
std::size_t first_invalid_utf8(std::string_view text) {
  const auto* b = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned c = b[i];
    std::size_t len = 0;
    unsigned lo = 0x80, hi = 0xBF;  // the second byte's range
    if (c < 0x80) {
      ++i;
      continue;
    } else if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return i;
    }
    if (i + len > n) return i;
    if (b[i + 1] < lo || b[i + 1] > hi) return i;
    for (std::size_t k = 2; k < len; ++k) {
      if (b[i + k] < 0x80 || b[i + k] > 0xBF) return i;
    }
    i += len;
  }
  return std::string_view::npos;
}

}  // namespace

/// Refuses text that is not UTF-8 (YAML's encoding, and that of every output): `where` and
/// the line and column of the first bad byte.
void require_utf8(std::string_view text, const std::string& where, bool lines) {
  std::size_t at = first_invalid_utf8(text);
  // Control characters other than tab, line feed and carriage return: a NUL cuts messages
  // short, an escape sequence rewrites the terminal.
  std::size_t control = std::string_view::npos;
  for (std::size_t i = 0; i < text.size() && i < at; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f) {
      control = i;
      break;
    }
  }
  if (control != std::string_view::npos) at = control;
  if (at == std::string_view::npos) return;
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < at; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  // Never the bad bytes themselves in the message: what comes before them.
  const std::string position =
      lines ? fmt::format("{}:{}:{}", where, line, column)
            : fmt::format("{} {}... (byte {})", where, text.substr(0, at), at + 1);
  if (control != std::string_view::npos) {
    throw ScenarioError(fmt::format(
        "{}: control character 0x{:02X} is not accepted; accepted: printable text, tabs and "
        "line breaks",
        position, static_cast<unsigned>(static_cast<unsigned char>(text[at]))));
  }
  throw ScenarioError(fmt::format(
      "{}: byte 0x{:02X} is not UTF-8; accepted: text in UTF-8 (re-save the file as UTF-8)",
      position, static_cast<unsigned>(static_cast<unsigned char>(text[at]))));
}

namespace {

/// What a scenario's YAML may not hold, found in one pass over its parse events (before any
/// tree is walked): an alias (`*name`), whose nesting can make a few lines stand for billions
/// of nodes, and a second document, which would be ignored.
class ShapeCheck final : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    if (!alias) alias = mark;
  }
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
  std::optional<YAML::Mark> alias;
};

}  // namespace

/// Refuses aliases and more than one document in `yaml` (a file's text, or a --set value
/// when `set` names it). Malformed YAML is left to the loader's own message.
void check_shape(const std::string& yaml, const std::string& origin, const std::string& set) {
  std::istringstream in(yaml);
  ShapeCheck check;
  int documents = 0;
  try {
    YAML::Parser parser(in);
    while (parser.HandleNextDocument(check)) {
      if (check.alias) break;
      if (++documents > 1) break;
    }
  } catch (const YAML::Exception&) {
    return;
  }
  if (check.alias) {
    const std::string where = set.empty() ? fmt::format("{}:{}:{}", origin, check.alias->line + 1,
                                                        check.alias->column + 1)
                                          : "--set " + set;
    throw ScenarioError(fmt::format(
        "{}: a YAML alias (*name) is not accepted in a scenario; write the value out where it "
        "is used",
        where));
  }
  if (documents > 1) {
    throw ScenarioError(fmt::format(
        "{}: holds more than one YAML document ('---' after the first); a scenario file holds "
        "one scenario: give each its own file",
        set.empty() ? origin : "--set " + set));
  }
}

}  // namespace airsusp::io::scenario_detail
