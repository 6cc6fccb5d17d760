// The command line in the outputs: every word quoted so that a POSIX shell reads it back as
// it was given.

#include "airsusp/io/provenance.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

namespace airsusp::io {
namespace {

/// What /bin/sh makes of `line`: each word it reads on a line of its own.
std::string words_as_the_shell_reads_them(const std::string& line) {
  const std::string script = "for w in " + line + "; do printf '%s\\n' \"$w\"; done";
  const std::string command = "/bin/sh -c " + shell_quoted(script);
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return out;
  char buffer[512];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, n);
  pclose(pipe);
  return out;
}

TEST(ShellQuoted, TheShellReadsEveryWordBackAsItWas) {
  const std::vector<std::string> words = {"run",       "scenarios/test2_bump_5cm.yaml",
                                          "--set",     "vehicle.sprung_mass_kg=320",
                                          "my out",    "it's",
                                          "",          "$HOME",
                                          "a;b|c&d",   "'quoted'",
                                          "*",         "normal(290,15)",
                                          "tab\there", "back\\slash",
                                          "~",         "new\nline"};
  std::string line;
  std::string expected;
  for (const std::string& w : words) {
    if (!line.empty()) line.push_back(' ');
    line.append(shell_quoted(w));
    expected.append(w).push_back('\n');
  }
  EXPECT_EQ(words_as_the_shell_reads_them(line), expected) << line;
}

TEST(ShellQuoted, PlainWordsStayBareOthersGetSingleQuotes) {
  EXPECT_EQ(shell_quoted("vehicle.sprung_mass_kg=320"), "vehicle.sprung_mass_kg=320");
  EXPECT_EQ(shell_quoted("--out"), "--out");
  EXPECT_EQ(shell_quoted("my out"), "'my out'");
  EXPECT_EQ(shell_quoted("it's"), "'it'\\''s'");
  EXPECT_EQ(shell_quoted(""), "''");
}

TEST(CommandLine, TheProgramByItsFileNameThenTheArgumentsQuoted) {
  const char* argv[] = {"/opt/build/apps/airsusp", "run", "a b.yaml", "--set", "road.type=iso8608"};
  EXPECT_EQ(command_line_of(5, argv), "airsusp run 'a b.yaml' --set road.type=iso8608");
  EXPECT_STREQ(library_version(), Provenance{}.airsusp_version.c_str());
  EXPECT_NE(std::string(library_version()), "");
}

}  // namespace
}  // namespace airsusp::io
