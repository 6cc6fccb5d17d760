// Each command of airsusp keeps its options to itself: its --out is where it writes and its
// default folder stays untouched, its help lists its own options only, and an option of
// another command is refused.

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "../support/cli_runner.hpp"
#include "../support/scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;

using airsusp::test::cli;
using airsusp::test::Outcome;

class Commands : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = airsusp::test::scratch_root() /
           ("airsusp_commands_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  /// The names in the test's folder, sorted.
  std::set<std::string> entries() const {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.insert(e.path().filename().string());
    return names;
  }
  fs::path dir_;
};

/// The long options an `airsusp <command> --help` lists ("  -q,--quiet  ..." gives --quiet).
std::set<std::string> long_options_in_help(const std::string& help) {
  std::set<std::string> options;
  std::istringstream lines(help);
  for (std::string line; std::getline(lines, line);) {
    const auto start = line.find_first_not_of(' ');
    if (start != 2 || line[start] != '-') continue;
    std::istringstream names(line.substr(start, line.find(' ', start) - start));
    for (std::string name; std::getline(names, name, ',');) {
      if (name.rfind("--", 0) == 0) options.insert(name);
    }
  }
  return options;
}

// The issue: `airsusp compare --out results` wrote to compare/, valve-sizing likewise to
// valve_sizing/, as long as the commands shared their option variables.
TEST_F(Commands, CompareWritesIntoItsOutAndNothingUnderItsDefaultFolder) {
  const Outcome o =
      cli("compare --out results --controllers lqr --iso-duration 0.5 --no-figures -q", dir_);
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_TRUE(fs::is_regular_file(dir_ / "results" / "compare.csv"));
  EXPECT_TRUE(fs::is_regular_file(dir_ / "results" / "compare.md"));
  EXPECT_FALSE(fs::exists(dir_ / "compare"));
  EXPECT_EQ(entries(), std::set<std::string>{"results"});
}

TEST_F(Commands, ValveSizingWritesIntoItsOutAndNothingUnderItsDefaultFolder) {
  const Outcome o = cli(
      "valve-sizing --out sized --points 2 --max-factor 2 --controllers lqr --no-figures -q", dir_);
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_TRUE(fs::is_regular_file(dir_ / "sized" / "sizing.md"));
  EXPECT_TRUE(fs::is_regular_file(dir_ / "sized" / "sizing.csv"));
  EXPECT_FALSE(fs::exists(dir_ / "valve_sizing"));
  EXPECT_EQ(entries(), std::set<std::string>{"sized"});
}

TEST_F(Commands, EachCommandsHelpListsItsOwnOptionsOnly) {
  const std::map<std::string, std::set<std::string>> own = {
      {"reproduce", {"--help", "--out", "--no-figures", "--quiet"}},
      {"run", {"--help", "--out", "--set", "--no-figures", "--quiet"}},
      {"check", {"--help", "--set", "--json"}},
      {"compare",
       {"--help", "--out", "--controllers", "--preset", "--iso-duration", "--set", "--no-figures",
        "--quiet"}},
      {"valve-sizing",
       {"--help", "--out", "--controllers", "--points", "--max-factor", "--set", "--no-figures",
        "--quiet"}},
      {"sweep",
       {"--help", "--vary", "--distribution", "--case", "--samples", "--seed", "--max-runs",
        "--set", "--threads", "--shard", "--out", "--check", "--no-figures", "--quiet"}},
      {"sweep-merge", {"--help", "--out", "--no-figures", "--quiet"}},
      {"margins", {"--help", "--set", "--json"}},
      {"robustness",
       {"--help", "--set", "--controllers", "--case", "--vary", "--threads", "--out",
        "--no-figures", "--quiet"}},
      {"frequency",
       {"--help", "--set", "--controllers", "--f-min", "--f-max", "--points", "--method",
        "--amplitude-m", "--threads", "--out", "--no-figures", "--quiet"}},
      {"defaults", {"--help", "--preset"}},
  };
  for (const auto& [command, options] : own) {
    const Outcome help = cli(command + " --help", dir_);
    ASSERT_EQ(help.status, 0) << command << ": " << help.output;
    EXPECT_EQ(long_options_in_help(help.output), options) << command << ":\n" << help.output;
  }
  const std::string run_help = cli("run --help", dir_).output;
  EXPECT_EQ(run_help.find("--controllers"), std::string::npos) << run_help;
  EXPECT_TRUE(entries().empty());
}

TEST_F(Commands, AnOptionOfAnotherCommandIsRefusedNamingTheCommandsHelp) {
  ASSERT_EQ(cli("defaults > my.yaml", dir_).status, 0);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"run my.yaml --controllers lqr", "--controllers; see airsusp run --help"},
      {"check my.yaml --out checked", "--out; see airsusp check --help"},
      {"compare --threads 2", "--threads; see airsusp compare --help"},
      {"margins my.yaml --out margins", "--out; see airsusp margins --help"},
      {"sweep my.yaml --controllers lqr --check", "--controllers; see airsusp sweep --help"},
  };
  for (const auto& [arguments, message] : cases) {
    const Outcome o = cli(arguments, dir_);
    EXPECT_EQ(o.status, 2) << arguments << ": " << o.output;
    EXPECT_EQ(o.output.rfind("airsusp: error: The following argument", 0), 0u)
        << arguments << ": " << o.output;
    EXPECT_NE(o.output.find(message), std::string::npos) << arguments << ": " << o.output;
  }
  EXPECT_EQ(entries(), std::set<std::string>{"my.yaml"});
}

}  // namespace
