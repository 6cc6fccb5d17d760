// The engineer's first hour on the command line: the README's examples on the defaults'
// file, the speed in km/h, the last line of run and reproduce, the realistic starting point
// and `make install`'s rule.

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "../support/cli_runner.hpp"
#include "airsusp/io/provenance.hpp"
#include "../support/scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;
using airsusp::test::cli;
using airsusp::test::Outcome;
using airsusp::test::slurp;

class Workflow : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = airsusp::test::scratch_root() /
           ("airsusp_workflow_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string last_line(const std::string& output) const {
    std::string text = output;
    while (!text.empty() && text.back() == '\n') text.pop_back();
    return text.substr(text.rfind('\n') + 1);
  }
  nlohmann::json summary(const std::string& folder) const {
    return nlohmann::json::parse(slurp(dir_ / folder / "summary.json"));
  }
  /// A bash script run in the test's folder: its exit status and output.
  Outcome bash(const std::string& script) const {
    return airsusp::test::shell("cd '" + dir_.string() + "' && bash -c " +
                                airsusp::io::shell_quoted(script + " 2>&1"));
  }
  /// A CSV without its comment lines (which name the command that wrote it).
  static std::string data_rows(const fs::path& file) {
    std::istringstream in(slurp(file));
    std::string rows;
    for (std::string line; std::getline(in, line);) {
      if (!line.empty() && line[0] != '#') rows += line + "\n";
    }
    return rows;
  }
  fs::path dir_;
};

// The README's rough-road example exited 2 (`road.height_m: unknown key`) and its run kept
// the bump's description.
TEST_F(Workflow, RoughRoadExampleOnTheDefaultsRunsAnIso8608DRoadThatSaysSo) {
  ASSERT_EQ(cli("defaults > my.yaml", dir_).status, 0);
  const Outcome o =
      cli("run my.yaml --set road.type=iso8608 --set road.road_class=D --set road.speed_m_s=25 "
          "--out rough --no-figures",
          dir_);
  // The thesis' unbounded law meets its valve's limit on this road (exit 1, a diagnosed end);
  // what matters here is that the scenario is accepted and says what it is.
  ASSERT_NE(o.status, 2) << o.output;
  const auto s = summary("rough");
  EXPECT_NE(slurp(dir_ / "rough" / "summary.md").find("ISO 8608 class D road at 25 m/s (90 km/h)"),
            std::string::npos);
  bool found = false;
  for (const auto& [key, value] : s.items()) {
    if (value.is_object() && value.contains("description")) {
      EXPECT_EQ(value["description"], "ISO 8608 class D road at 25 m/s (90 km/h), seed 1") << key;
      found = true;
    }
  }
  EXPECT_TRUE(found) << s.dump(1).substr(0, 400);
  // The same road by its speed in km/h: the same bytes of the active run's trace.
  ASSERT_EQ(cli("run my.yaml --set road.type=iso8608 --set road.road_class=D "
                "--set road.speed_km_h=90 --out km_h --no-figures",
                dir_)
                .status,
            o.status);
  EXPECT_EQ(data_rows(dir_ / "km_h" / "test2_bump_5cm_active.csv"),
            data_rows(dir_ / "rough" / "test2_bump_5cm_active.csv"));
}

TEST_F(Workflow, ReproduceEndsWithOneLineOnTheOutcomeAndTheReport) {
  const Outcome o = cli("reproduce --out res --no-figures", dir_);
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_EQ(last_line(o.output),
            "airsusp: every run ended as expected (12 of 12); report: res/index.html");
  EXPECT_TRUE(fs::exists(dir_ / "res" / "index.html"));
}

TEST_F(Workflow, ARunThatDidNotEndAsExpectedIsNamedOnTheLastLine) {
  // Test 3a ends at the actuator's limit, as expected; said to end ok, it is unexpected.
  const Outcome o = cli(std::string("run '") + AIRSUSP_SOURCE_DIR +
                            "/scenarios/test3a_bump_10cm.yaml' --set expected_status.active=ok "
                            "--set systems=active --out out --no-figures",
                        dir_);
  EXPECT_EQ(o.status, 1) << o.output;
  EXPECT_EQ(last_line(o.output),
            "airsusp: 1 of 1 runs did not end as expected (test3a_bump_10cm/active: "
            "actuator_limit at t = 0.5810 s); report: out/index.html");
}

TEST_F(Workflow, RealisticDefaultsAreTheStartingPointForYourOwnCar) {
  ASSERT_EQ(cli("defaults --preset realistic > car.yaml", dir_).status, 0);
  const std::string text = slurp(dir_ / "car.yaml");
  EXPECT_NE(text.find("preset: realistic"), std::string::npos);
  EXPECT_NE(text.find("type: lqr"), std::string::npos);
  const Outcome o = cli("run car.yaml --out car --no-figures", dir_);
  ASSERT_EQ(o.status, 0) << o.output;
  // Its law stays inside the valve's ±5 V, where the thesis' unbounded law asks −10.6 V.
  const auto s = summary("car");
  EXPECT_GE(s["test2_bump_5cm/active"]["u_min_V"].get<double>(), -5.0);
  EXPECT_LE(s["test2_bump_5cm/active"]["u_max_V"].get<double>(), 5.0);
  const Outcome bad = cli("defaults --preset sporty", dir_);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("--preset: value 'sporty' is not one of thesis, realistic"),
            std::string::npos)
      << bad.output;
}

// Every output folder says what ran: scenario.resolved.yaml, every key as run, runs again to
// the same traces.
TEST_F(Workflow, EveryOutputFolderHoldsTheScenarioAsRunAndItRunsAgainTheSame) {
  const std::string test2 =
      std::string("'") + AIRSUSP_SOURCE_DIR + "/scenarios/test2_bump_5cm.yaml'";
  ASSERT_EQ(cli("run " + test2 +
                    " --set preset=realistic --set vehicle.sprung_mass_kg=450 "
                    "--set duration_s=1.5 --out first --no-figures -q",
                dir_)
                .status,
            0);
  const std::string resolved = slurp(dir_ / "first" / "scenario.resolved.yaml");
  EXPECT_EQ(resolved.rfind("# written by airsusp ", 0), 0u) << resolved.substr(0, 200);
  EXPECT_NE(resolved.find("# command: airsusp run "), std::string::npos);
  EXPECT_NE(resolved.find("sprung_mass_kg: 450"), std::string::npos);
  EXPECT_NE(resolved.find("preset: realistic"), std::string::npos);
  ASSERT_EQ(cli("run first/scenario.resolved.yaml --out again --no-figures -q", dir_).status, 0);
  for (const char* csv : {"test2_bump_5cm_active.csv", "test2_bump_5cm_passive.csv"}) {
    EXPECT_EQ(data_rows(dir_ / "again" / csv), data_rows(dir_ / "first" / csv)) << csv;
  }
  EXPECT_EQ(summary("again")["test2_bump_5cm/active"]["design_fingerprint"],
            summary("first")["test2_bump_5cm/active"]["design_fingerprint"]);
  // Several scenarios: one file each, by name.
  ASSERT_EQ(cli(std::string("reproduce --out res --no-figures -q"), dir_).status, 0);
  EXPECT_TRUE(fs::exists(dir_ / "res" / "test3b_rough_road.resolved.yaml"));
  EXPECT_FALSE(fs::exists(dir_ / "res" / "scenario.resolved.yaml"));
  // The commands that run one scenario many times hold it too.
  ASSERT_EQ(cli("sweep " + test2 +
                    " --set systems=active --set duration_s=0.5 "
                    "--vary vehicle.damping_N_s_m=800,1200 --out sw --no-figures -q",
                dir_)
                .status,
            0);
  EXPECT_NE(slurp(dir_ / "sw" / "scenario.resolved.yaml").find("duration_s: 0.5"),
            std::string::npos);
}

// Found by review: compare and frequency kept the files of an earlier run in their folder
// (their own outputs were not in the manifest) and wrote no command line.
TEST_F(Workflow, CompareAndFrequencyRerunsLeaveNothingOfTheFirstAndSayWhatRan) {
  const std::string text = "name: test2_bump_5cm\npreset: realistic\nduration_s: 1\n";
  std::ofstream(dir_ / "a.yaml") << text;
  std::string other = text;
  other.replace(other.find("name: test2_bump_5cm"), 20, "name: other");
  std::ofstream(dir_ / "b.yaml") << other;
  ASSERT_EQ(cli("compare a.yaml b.yaml --controllers lqr,skyhook --out cmp -q", dir_).status, 0);
  ASSERT_TRUE(fs::exists(dir_ / "cmp" / "comfort_vs_travel_skyhook.csv"));
  ASSERT_EQ(cli("compare a.yaml --controllers lqr --out cmp -q", dir_).status, 0);
  EXPECT_FALSE(fs::exists(dir_ / "cmp" / "comfort_vs_travel_skyhook.csv"));
  for (const auto& e : fs::recursive_directory_iterator(dir_ / "cmp")) {
    EXPECT_EQ(e.path().filename().string().find("other"), std::string::npos) << e.path();
  }
  EXPECT_TRUE(fs::exists(dir_ / "cmp" / "compare.md"));
  EXPECT_TRUE(fs::exists(dir_ / "cmp" / "figures" / "comfort_vs_travel.svg"));
  EXPECT_EQ(summary("cmp")["provenance"]["command_line"],
            "airsusp compare a.yaml --controllers lqr --out cmp -q");
  EXPECT_NE(slurp(dir_ / "cmp" / "index.html").find("airsusp compare a.yaml"), std::string::npos);

  const std::string f = " --points 3 --method linear --out fr -q";
  ASSERT_EQ(cli("frequency a.yaml --controllers lqr,skyhook" + f, dir_).status, 0);
  ASSERT_TRUE(fs::exists(dir_ / "fr" / "figures" / "frequency_skyhook_linear.csv"));
  ASSERT_EQ(cli("frequency a.yaml --controllers lqr" + f, dir_).status, 0);
  EXPECT_FALSE(fs::exists(dir_ / "fr" / "figures" / "frequency_skyhook_linear.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "fr" / "figures" / "frequency_lqr_linear.csv"));
  EXPECT_NE(slurp(dir_ / "fr" / "frequency.md").find("airsusp frequency a.yaml"),
            std::string::npos);
  EXPECT_TRUE(fs::exists(dir_ / "fr" / "scenario.resolved.yaml"));
}

// Found by review: `--out` at a file failed after the runs with a raw filesystem error and
// exit 1; `--out ""` wrote to the default folder.
TEST_F(Workflow, AnOutputFolderThatCannotBeOneIsRefusedBeforeAnythingRuns) {
  std::ofstream(dir_ / "afile") << "mine";
  const std::string test2 =
      std::string("'") + AIRSUSP_SOURCE_DIR + "/scenarios/test2_bump_5cm.yaml'";
  for (const std::string& command :
       std::vector<std::string>{"run " + test2 + " --out afile",
                                "run " + test2 + " --out afile/sub", "run " + test2 + " --out ''",
                                "reproduce --out afile", "compare " + test2 + " --out afile",
                                "sweep " + test2 + " --vary duration_s=0.5,0.6 --out afile"}) {
    const Outcome o = cli(command, dir_);
    EXPECT_EQ(o.status, 2) << command << ": " << o.output;
    EXPECT_EQ(o.output.rfind("airsusp: error: --out", 0), 0u) << o.output;
    EXPECT_EQ(std::count(o.output.begin(), o.output.end(), '\n'), 1) << o.output;
  }
  EXPECT_EQ(slurp(dir_ / "afile"), "mine");
  EXPECT_FALSE(fs::exists(dir_ / "runs"));
}

// 1e6 s at 1 MHz reserved 10^12 trace rows before the first step (an abort, std::bad_alloc):
// the trace now grows as the run goes, and the run ends at its wall-time budget with a reason.
TEST_F(Workflow, AHugeTraceIsGrownNotReservedUpFront) {
  // Past output.max_trace_MiB the run is refused at load with the size it would need ...
  const std::string scenario =
      std::string("run '") + AIRSUSP_SOURCE_DIR +
      "/scenarios/test2_bump_5cm.yaml' --set duration_s=1e6 --set output.sample_rate_Hz=1e6 "
      "--set solver.max_wall_time_s=0.3 --set systems=passive --no-figures -q";
  const Outcome refused = cli(scenario + " --out refused", dir_);
  EXPECT_EQ(refused.status, 2) << refused.output;
  EXPECT_NE(refused.output.find("--set duration_s=1e6: duration_s: value 1000000 s with "
                                "output.sample_rate_Hz = 1000000 Hz and output.max_trace_MiB = "
                                "2048 MiB makes 1e+12 trace rows per system"),
            std::string::npos)
      << refused.output;
  EXPECT_FALSE(fs::exists(dir_ / "refused"));
  // ... and with the limit raised, the trace grows as the run goes instead of being reserved.
  const Outcome o = cli(scenario + " --set output.max_trace_MiB=1e12 --out big", dir_);
  EXPECT_EQ(o.status, 1) << o.output;  // a run that did not end as expected, not a crash
  const auto run = summary("big")["test2_bump_5cm/passive"];
  EXPECT_EQ(run["status"], "solver_failure");
  EXPECT_NE(run["reason"].get<std::string>().find("wall-time budget of 0.3 s exhausted"),
            std::string::npos)
      << run["reason"];
  EXPECT_GT(run["t_end_s"].get<double>(), 0.0);
}

// A folder as the scenario ran the defaults; /dev/zero read without bound; a FIFO without a
// writer hung; an empty file ran the defaults with exit 0. Each is now refused, saying what
// the file is; a pipe (`<(airsusp defaults)`) still works.
TEST_F(Workflow, FilesThatAreNotScenarioFilesAreRefusedSayingWhatTheyAre) {
  fs::create_directories(dir_ / "folder.yaml");
  std::ofstream(dir_ / "empty.yaml") << "";
  std::ofstream(dir_ / "comments.yaml") << "# nothing yet\n\n";
  ASSERT_EQ(::mkfifo((dir_ / "fifo.yaml").c_str(), 0600), 0);
  {
    std::ofstream big(dir_ / "big.yaml");
    big << "name: big\n" << std::string(std::size_t{17} << 20, '#') << "\n";
  }
  const std::pair<const char*, const char*> cases[] = {
      {"folder.yaml", "folder.yaml: is a folder, not a scenario file"},
      {"empty.yaml",
       "empty.yaml: the scenario file is empty; start from `airsusp defaults > "
       "empty.yaml`"},
      {"comments.yaml", "comments.yaml: the scenario file is empty"},
      {"/dev/zero", "/dev/zero: is not a regular file (a device or socket), not a scenario file"},
      {"fifo.yaml", "fifo.yaml: the scenario file is empty"},
      {"big.yaml", "big.yaml: more than 16 MiB; a scenario file is a page of keys"},
  };
  for (const auto& [file, message] : cases) {
    for (const std::string command : {"check", "run --out out"}) {
      const Outcome o =
          bash("timeout 20 '" + std::string(AIRSUSP_CLI) + "' " + command + " " + file);
      EXPECT_EQ(o.status, 2) << command << " " << file << ": " << o.output;
      EXPECT_NE(o.output.find("airsusp: error: " + std::string(message)), std::string::npos)
          << o.output;
    }
  }
  EXPECT_FALSE(fs::exists(dir_ / "out"));
  const std::string program = airsusp::io::shell_quoted(AIRSUSP_CLI);
  const Outcome piped = bash(program + " check <(" + program + " defaults)");
  EXPECT_EQ(piped.status, 0) << piped.output;
}

// `valve-sizing --points 0` became 2, and `--out results` wrote to valve_sizing/.
TEST_F(Workflow, ValveSizingTakesItsOptionsAsGiven) {
  for (const char* points : {"0", "1", "201"}) {
    const Outcome o = cli(std::string("valve-sizing --points ") + points, dir_);
    EXPECT_EQ(o.status, 2) << o.output;
    EXPECT_EQ(o.output, std::string("airsusp: error: --points: value ") + points +
                            " is out of range; accepted [2, 200] valve sizes\n");
  }
  const Outcome bad = cli("valve-sizing --max-factor 0.5", dir_);
  EXPECT_EQ(bad.output,
            "airsusp: error: --max-factor: value 0.5 is out of range; accepted (1, 100] times "
            "Amax\n");
  const Outcome o = cli(
      "valve-sizing --points 2 --max-factor 2 --controllers lqr --no-figures -q --out mine", dir_);
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_TRUE(fs::exists(dir_ / "mine" / "sizing.md"));
  EXPECT_FALSE(fs::exists(dir_ / "valve_sizing"));
  EXPECT_FALSE(fs::exists(dir_ / "runs"));
}

// `--controllers passive`, `""` and `lqr,lqr` were taken (passive "sized" as a controller, an
// empty table, every row twice), with exit status 0.
TEST_F(Workflow, ValveSizingRefusesAControllerListThatIsNotOne) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"passive", "--controllers: value 'passive' is the reference every controller is measured "
                  "against, not a controller"},
      {"''", "--controllers: an empty list; give at least one of"},
      {"lqr,lqr", "--controllers: lqr is given twice; give each controller once"},
      {"lqr,,skyhook", "--controllers: an empty name (item 2 of 3)"},
      {"LQR", "--controllers: value 'LQR' is not a controller (did you mean 'lqr'?)"},
  };
  for (const auto& [list, message] : cases) {
    const Outcome o = cli("valve-sizing --points 2 --max-factor 2 --no-figures -q --out v "
                          "--controllers " + list, dir_);
    EXPECT_EQ(o.status, 2) << list << ": " << o.output;
    EXPECT_NE(o.output.find("airsusp: error: " + message), std::string::npos)
        << list << ": " << o.output;
    EXPECT_FALSE(fs::exists(dir_ / "v")) << list;
  }
}

}  // namespace
