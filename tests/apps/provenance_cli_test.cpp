// What the outputs of `airsusp run` say of what produced them, where `run` writes without
// --out, and a re-run into a folder that removes the previous run's files and nothing else.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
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
using airsusp::test::slurp;

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

std::vector<std::string> first_lines(const fs::path& p, std::size_t n) {
  std::ifstream in(p);
  std::vector<std::string> lines;
  for (std::string line; lines.size() < n && std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// The names in `dir` (files and folders, not recursing).
std::set<std::string> names_in(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

class Provenance : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = airsusp::test::scratch_root() /
           ("airsusp_provenance_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    // The thesis' scenario files, under scenarios/ as in the repository.
    for (const char* name : {"test2_bump_5cm.yaml", "test3a_bump_10cm.yaml"}) {
      write(dir_ / "scenarios" / name, slurp(fs::path(AIRSUSP_SOURCE_DIR) / "scenarios" / name));
    }
  }
  /// "0.1.0": the version `airsusp --version` prints.
  std::string version() const {
    const Outcome o = cli("--version", dir_);
    const std::string prefix = "airsusp ";
    EXPECT_EQ(o.output.rfind(prefix, 0), 0u) << o.output;
    return o.output.substr(prefix.size(), o.output.find('\n') - prefix.size());
  }
  fs::path dir_;
};

TEST_F(Provenance, SummaryAndCsvSayTheVersionCommandPresetControllerAndOverride) {
  const std::string command =
      "run scenarios/test2_bump_5cm.yaml --set vehicle.sprung_mass_kg=320 --out X --no-figures "
      "--quiet";
  ASSERT_EQ(cli(command, dir_).status, 0);
  const std::string line = "airsusp " + command;
  const auto j = nlohmann::ordered_json::parse(slurp(dir_ / "X" / "summary.json"));
  EXPECT_EQ(j.at("provenance").at("airsusp_version"), version());
  EXPECT_EQ(j.at("provenance").at("command_line"), line);
  // The runs keep their keys, first; the provenance comes after them.
  EXPECT_EQ(j.begin().key(), "test2_bump_5cm/passive");
  EXPECT_EQ((--j.end()).key(), "provenance");
  const auto& active = j.at("test2_bump_5cm/active");
  EXPECT_EQ(active.at("preset"), "thesis");
  EXPECT_EQ(active.at("controller"), "backstepping");
  EXPECT_EQ(active.at("overrides"), nlohmann::ordered_json::array({"vehicle.sprung_mass_kg=320"}));
  EXPECT_EQ(active.at("complete"), true);
  EXPECT_EQ(j.at("test2_bump_5cm/passive").at("controller"), "passive");
  EXPECT_EQ(first_lines(dir_ / "X" / "test2_bump_5cm_active.csv", 5),
            (std::vector<std::string>{
                "# airsusp " + version(), "# command: " + line,
                "# scenario: test2_bump_5cm; preset: thesis; controller: backstepping; "
                "overrides: vehicle.sprung_mass_kg=320",
                "# airsusp active run of test2_bump_5cm: status ok, t_end 3.000000 s; SI units, "
                "pressure absolute",
                first_lines(dir_ / "X" / "test2_bump_5cm_active.csv", 5).back()}));
  EXPECT_EQ(first_lines(dir_ / "X" / "test2_bump_5cm_active.csv", 5).back().rfind("t_s,", 0), 0u);
  EXPECT_EQ(first_lines(dir_ / "X" / "test2_bump_5cm_passive.csv", 3).back(),
            "# scenario: test2_bump_5cm; preset: thesis; controller: passive; overrides: "
            "vehicle.sprung_mass_kg=320");
  const std::string md = slurp(dir_ / "X" / "summary.md");
  EXPECT_NE(md.find("Written by airsusp " + version() + ": `" + line + "`."), std::string::npos);
  EXPECT_NE(md.find("Preset thesis; controller backstepping (active run); overrides: "
                    "vehicle.sprung_mass_kg=320."),
            std::string::npos)
      << md;
  const std::string html = slurp(dir_ / "X" / "index.html");
  EXPECT_NE(html.find("<p class=\"note provenance\">Written by airsusp " + version() + ": <code>" +
                      line + "</code>.</p>"),
            std::string::npos);
  // The same command again: the same bytes, file for file.
  std::vector<std::string> before;
  for (const char* f : {"summary.json", "summary.md", "index.html", "test2_bump_5cm_active.csv",
                        ".airsusp-outputs"}) {
    before.push_back(slurp(dir_ / "X" / f));
  }
  ASSERT_EQ(cli(command, dir_).status, 0);
  std::size_t i = 0;
  for (const char* f : {"summary.json", "summary.md", "index.html", "test2_bump_5cm_active.csv",
                        ".airsusp-outputs"}) {
    EXPECT_EQ(slurp(dir_ / "X" / f), before[i++]) << f;
  }
}

TEST_F(Provenance, AnArgumentWithASpaceIsQuotedSoTheLineCanBePastedBack) {
  ASSERT_EQ(cli("run scenarios/test2_bump_5cm.yaml --set duration_s=0.2 --out 'my out' "
                "--no-figures -q",
                dir_)
                .status,
            0);
  const std::string line =
      "airsusp run scenarios/test2_bump_5cm.yaml --set duration_s=0.2 --out 'my out' "
      "--no-figures -q";
  const auto j = nlohmann::json::parse(slurp(dir_ / "my out" / "summary.json"));
  EXPECT_EQ(j.at("provenance").at("command_line"), line);
  // Pasted back, it writes the same summary.
  fs::remove_all(dir_ / "my out");
  ASSERT_EQ(cli(line.substr(std::string("airsusp ").size()), dir_).status, 0);
  EXPECT_EQ(nlohmann::json::parse(slurp(dir_ / "my out" / "summary.json")), j);
}

TEST_F(Provenance, RunWithoutOutWritesIntoRunsStemAndNothingIntoResults) {
  const Outcome o =
      cli("run scenarios/test2_bump_5cm.yaml --set duration_s=0.2 --no-figures", dir_);
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_NE(o.output.find("written to runs/test2_bump_5cm"), std::string::npos) << o.output;
  EXPECT_EQ(names_in(dir_), (std::set<std::string>{"runs", "scenarios"}));
  EXPECT_EQ(names_in(dir_ / "runs"), (std::set<std::string>{"test2_bump_5cm"}));
  EXPECT_EQ(names_in(dir_ / "runs" / "test2_bump_5cm"),
            (std::set<std::string>{".airsusp-outputs", "index.html", "scenario.resolved.yaml",
                                   "summary.json", "summary.md", "test2_bump_5cm_active.csv",
                                   "test2_bump_5cm_passive.csv"}));
  // Several files: their stems joined by '+'.
  std::string other = slurp(dir_ / "scenarios" / "test2_bump_5cm.yaml");
  other.replace(other.find("name: test2_bump_5cm"), 20, "name: other");
  write(dir_ / "other.yaml", other);
  ASSERT_EQ(cli("run scenarios/test2_bump_5cm.yaml other.yaml --set duration_s=0.2 "
                "--no-figures -q",
                dir_)
                .status,
            0);
  EXPECT_TRUE(fs::exists(dir_ / "runs" / "test2_bump_5cm+other" / "other_active.csv"));
  EXPECT_FALSE(fs::exists(dir_ / "results"));
  EXPECT_NE(cli("run --help", dir_).output.find("default runs/<file stem>"), std::string::npos);
}

TEST_F(Provenance, ASecondRunIntoTheFolderLeavesNoFiguresOfTheFirstAndKeepsTheUsersNotes) {
  std::string other = slurp(dir_ / "scenarios" / "test2_bump_5cm.yaml");
  other.replace(other.find("name: test2_bump_5cm"), 20, "name: other");
  write(dir_ / "other.yaml", other);
  ASSERT_EQ(
      cli("run scenarios/test2_bump_5cm.yaml other.yaml --set duration_s=0.2 --out X -q", dir_)
          .status,
      0);
  ASSERT_TRUE(fs::exists(dir_ / "X" / "figures" / "test2_bump_5cm_body_accel.svg"));
  ASSERT_TRUE(fs::exists(dir_ / "X" / "other_active.csv"));
  write(dir_ / "X" / "notes.txt", "what I tried");
  ASSERT_EQ(
      cli("run scenarios/test2_bump_5cm.yaml --set duration_s=0.2 --out X --no-figures -q", dir_)
          .status,
      0);
  EXPECT_FALSE(fs::exists(dir_ / "X" / "figures"));
  EXPECT_FALSE(fs::exists(dir_ / "X" / "other_active.csv"));
  EXPECT_FALSE(fs::exists(dir_ / "X" / "other_passive.csv"));
  EXPECT_EQ(slurp(dir_ / "X" / "notes.txt"), "what I tried");
  EXPECT_EQ(names_in(dir_ / "X"),
            (std::set<std::string>{".airsusp-outputs", "index.html", "notes.txt",
                                   "scenario.resolved.yaml", "summary.json", "summary.md",
                                   "test2_bump_5cm_active.csv", "test2_bump_5cm_passive.csv"}));
}

TEST_F(Provenance, Test3aWithTheLargeAreaHasNoComfortBand) {
  // The active car's spring collapses at 0.572 s (an end test 3a does not expect: exit 1).
  const Outcome o =
      cli("run scenarios/test3a_bump_10cm.yaml --set air_spring.effective_area_m2=0.021 --out big "
          "--no-figures -q",
          dir_);
  EXPECT_EQ(o.status, 1) << o.output;
  const auto j = nlohmann::json::parse(slurp(dir_ / "big" / "summary.json"));
  const auto& active = j.at("test3a_bump_10cm/active");
  EXPECT_EQ(active.at("status"), "non_physical_state");
  EXPECT_NEAR(active.at("t_end_s").get<double>(), 0.572, 5e-4);
  EXPECT_EQ(active.at("complete"), false);
  for (const char* key :
       {"comfort_band", "weighted_rms_body_accel_m_s2", "crest_factor", "vdv_m_s1_75"}) {
    EXPECT_TRUE(active.at(key).is_null()) << key;
  }
  // The passive car ran to the end: its verdict stands.
  const auto& passive = j.at("test3a_bump_10cm/passive");
  EXPECT_EQ(passive.at("complete"), true);
  EXPECT_EQ(passive.at("comfort_band"), "very uncomfortable");
  const std::string md = slurp(dir_ / "big" / "summary.md");
  EXPECT_NE(md.find("| comfort band (ISO 2631-1) | very uncomfortable | — (ended at 0.572 s: "
                    "non_physical_state) |"),
            std::string::npos)
      << md;
  EXPECT_EQ(md.find("not uncomfortable"), std::string::npos);
  const std::string html = slurp(dir_ / "big" / "index.html");
  EXPECT_NE(html.find("— (ended at 0.572 s: non_physical_state)"), std::string::npos);
}

}  // namespace
