// `airsusp sweep` and `airsusp sweep-merge` as a user (or a cluster's array job) runs them:
// the same table on one thread, on two, and from four shards merged; bad input refused
// with one message, exit status 2 and nothing written.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "../support/cli_runner.hpp"
#include "airsusp/io/provenance.hpp"
#include "../support/scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;

using airsusp::test::cli;
using airsusp::test::Outcome;
using airsusp::test::slurp;

/// Test 2 active, 1 s simulated, 4 spring stiffnesses × 3 dampers: 12 runs.
const std::string kSweep =
    "sweep '" + std::string(AIRSUSP_SOURCE_DIR) +
    "/scenarios/test2_bump_5cm.yaml' --set systems=active --set duration_s=1 "
    "--vary air_spring.stiffness_N_m=15000:30000:4 --vary vehicle.damping_N_s_m=800,1000,1200";

class SweepCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = airsusp::test::scratch_root() /
           ("airsusp_sweep_cli_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  /// A command that must be refused: exit 2, one line holding every part of `expected`,
  /// and the output folder `out` not even created.
  void expect_refused(const std::string& arguments, std::initializer_list<std::string> expected) {
    const Outcome o = cli(arguments + " --out out", dir_);
    EXPECT_EQ(o.status, 2) << o.output;
    for (const auto& part : expected) {
      EXPECT_NE(o.output.find(part), std::string::npos)
          << "missing '" << part << "' in: " << o.output;
    }
    EXPECT_EQ(std::count(o.output.begin(), o.output.end(), '\n'), 1) << "one message: " << o.output;
    EXPECT_FALSE(fs::exists(dir_ / "out")) << "something was written for: " << arguments;
  }
  fs::path dir_;
};

TEST_F(SweepCli, OneThreadTwoThreadsAndFourMergedShardsWriteTheSameTable) {
  ASSERT_EQ(cli(kSweep + " --threads 1 --no-figures --quiet --out one", dir_).status, 0);
  ASSERT_EQ(cli(kSweep + " --threads 2 --no-figures --quiet --out two", dir_).status, 0);
  for (int i = 0; i < 4; ++i) {
    const std::string n = std::to_string(i);
    ASSERT_EQ(
        cli(kSweep + " --shard " + n + "/4 --no-figures --quiet --out shard" + n, dir_).status, 0);
  }
  const Outcome merged =
      cli("sweep-merge shard3/sweep.csv shard0/sweep.csv shard2/sweep.csv shard1/sweep.csv "
          "--no-figures --out merged",
          dir_);
  ASSERT_EQ(merged.status, 0) << merged.output;
  EXPECT_NE(merged.output.find("4 tables merged; written to merged"), std::string::npos)
      << merged.output;

  const std::string table = slurp(dir_ / "one" / "sweep.csv");
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 2 + 12);  // comment, header, rows
  EXPECT_EQ(table.rfind("# airsusp sweep fingerprint=", 0), 0u);
  EXPECT_NE(table.find(" runs=12 range=0:12\n"), std::string::npos);
  EXPECT_NE(table.find("\n11,active,30000,1200,ok,1,"), std::string::npos) << table;
  EXPECT_EQ(slurp(dir_ / "two" / "sweep.csv"), table);
  EXPECT_EQ(slurp(dir_ / "merged" / "sweep.csv"), table);
  EXPECT_NE(slurp(dir_ / "shard1" / "sweep.csv").find(" runs=12 range=3:6\n"), std::string::npos);
}

TEST_F(SweepCli, WritesTheSummaryAndTheFigures) {
  const Outcome o = cli(kSweep + " --out out", dir_);
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_NE(o.output.find("runs 0 to 11 (12 rows)"), std::string::npos) << o.output;
  const std::string md = slurp(dir_ / "out" / "sweep.md");
  EXPECT_NE(md.find("Ends: 12 ok."), std::string::npos) << md;
  EXPECT_NE(md.find("Pareto front"), std::string::npos) << md;
  for (const char* svg :
       {"comfort_vs_travel.svg", "air_spring_stiffness_N_m_peak_accel.svg",
        "air_spring_stiffness_N_m_a_w.svg", "vehicle_damping_N_s_m_max_travel.svg"}) {
    EXPECT_NE(slurp(dir_ / "out" / "figures" / svg).find("<svg"), std::string::npos) << svg;
  }
  // The front's data: no run in it beaten by another in both a_w and travel.
  const std::string front = slurp(dir_ / "out" / "figures" / "pareto_front.csv");
  EXPECT_EQ(front.rfind("max_abs_travel_m,a_w_m_s2,run\n", 0), 0u) << front;
}

TEST_F(SweepCli, APhysicalLimitIsARowNotAFailure) {
  // Test 3a with the thesis' spring ends at the actuator limit during the bump.
  const Outcome o = cli("sweep '" + std::string(AIRSUSP_SOURCE_DIR) +
                            "/scenarios/test3a_bump_10cm.yaml' --set systems=active "
                            "--set duration_s=1 --vary vehicle.damping_N_s_m=1000,1100 "
                            "--no-figures --out out",
                        dir_);
  EXPECT_EQ(o.status, 0) << o.output;
  EXPECT_NE(o.output.find("Ends: 2 actuator_limit."), std::string::npos) << o.output;
  EXPECT_NE(slurp(dir_ / "out" / "sweep.csv").find(",actuator_limit,0.58"), std::string::npos);
}

TEST_F(SweepCli, CheckValidatesEveryRunAndWritesNothing) {
  const Outcome o = cli(kSweep + " --shard 1/4 --check --out out", dir_);
  EXPECT_EQ(o.status, 0) << o.output;
  EXPECT_NE(o.output.find("ok (12 runs: 12 grid points x 1 sample; fingerprint "),
            std::string::npos)
      << o.output;
  EXPECT_NE(o.output.find(", shard 1/4: runs 3 to 5)"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

// CLI11 took -1 as 18446744073709551615, "" as 0, 0x10 as 16 threads, and --shard "" ran
// every run.
TEST_F(SweepCli, NumberOptionsAreReadAsTyped) {
  const std::string scenario =
      "sweep '" + std::string(AIRSUSP_SOURCE_DIR) + "/scenarios/test2_bump_5cm.yaml' --check";
  expect_refused(scenario + " --seed -1",
                 {"airsusp: error: --seed: value -1 is out of range; accepted [0, 18446744073709551615]"});
  expect_refused(scenario + " --seed ''", {"airsusp: error: --seed: value '' is not a whole number"});
  expect_refused(scenario + " --samples 99999999999999999999",
                 {"airsusp: error: --samples: value 99999999999999999999 is out of range"});
  expect_refused(scenario + " --max-runs 1.5", {"airsusp: error: --max-runs: value '1.5' is not a whole number"});
  expect_refused(scenario + " --threads 0x10",
                 {"airsusp: error: --threads: value '0x10' is not a whole number in [0, 4096]"});
  expect_refused(scenario + " --threads 4097",
                 {"airsusp: error: --threads: value 4097 is out of range; accepted [0, 4096]"});
  expect_refused(scenario + " --shard ''", {"airsusp: error: --shard : expected I/N with 0 <= I < N"});
}

TEST_F(SweepCli, BadArgumentsAreRefusedWithOneMessage) {
  const std::string scenario =
      "sweep '" + std::string(AIRSUSP_SOURCE_DIR) + "/scenarios/test2_bump_5cm.yaml'";
  expect_refused(scenario + " --vary vehicle.sprung_mass=280,300",
                 {"airsusp: error: --vary vehicle.sprung_mass=280,300 (value 280): "
                  "vehicle.sprung_mass: unknown key; did you mean 'sprung_mass_kg'?"});
  expect_refused(scenario + " --vary vehicle.sprung_mass_kg=300,-1,250",
                 {"--vary vehicle.sprung_mass_kg=300,-1,250 (value -1)",
                  "value -1 is out of range; accepted (0, inf) kg"});
  expect_refused(scenario + " --vary air_spring.stiffness_N_m=1:2",
                 {"--vary air_spring.stiffness_N_m=1:2:", "key.path=START:STOP:N"});
  expect_refused(scenario + " --distribution 'vehicle.sprung_mass_kg=normal(1)'",
                 {"--distribution vehicle.sprung_mass_kg=normal(1):", "normal takes 2 numbers",
                  "key.path=normal(mu,sigma)"});
  expect_refused(scenario + " --vary vehicle.damping_N_s_m=800,1000 --shard 4/4",
                 {"--shard 4/4: expected I/N with 0 <= I < N"});
  expect_refused(scenario + " --samples 3", {"--samples 3: needs a --distribution"});
  expect_refused(scenario + " --set vehicle.sprung_mas_kg=300",
                 {"--set vehicle.sprung_mas_kg=300", "did you mean 'sprung_mass_kg'?"});
  expect_refused("sweep missing.yaml --vary vehicle.damping_N_s_m=800,1000",
                 {"missing.yaml: cannot read the scenario file: no such file"});
  // A combination no single value shows: 500 kg on 0.005 m² needs 10.8 bar, beyond 8 bar;
  // 500 kg alone (7.5 bar) and 0.005 m² alone (6.7 bar) fit.
  expect_refused(scenario +
                     " --vary vehicle.sprung_mass_kg=290,500 "
                     "--vary air_spring.effective_area_m2=0.0075,0.005",
                 {"run 3 (vehicle.sprung_mass_kg=500, air_spring.effective_area_m2=0.005)",
                  "static pressure"});
}

TEST_F(SweepCli, MergeRefusesAMissingADuplicateAndAForeignShard) {
  for (int i = 0; i < 4; ++i) {
    const std::string n = std::to_string(i);
    ASSERT_EQ(cli(kSweep + " --shard " + n + "/4 --no-figures --quiet --out s" + n, dir_).status,
              0);
  }
  ASSERT_EQ(
      cli(kSweep + " --set road.height_m=0.04 --shard 2/4 --no-figures --quiet --out other", dir_)
          .status,
      0);
  expect_refused("sweep-merge s0/sweep.csv s1/sweep.csv s3/sweep.csv",
                 {"runs 6 to 8 of the 12 are missing"});
  expect_refused("sweep-merge s0/sweep.csv s1/sweep.csv s1/sweep.csv s2/sweep.csv s3/sweep.csv",
                 {"s1/sweep.csv and s1/sweep.csv both hold runs 3 to 5"});
  expect_refused("sweep-merge s0/sweep.csv s1/sweep.csv other/sweep.csv s3/sweep.csv",
                 {"other/sweep.csv: from another sweep (fingerprint "});
  expect_refused("sweep-merge s0/sweep.csv nothing.csv", {"nothing.csv: cannot read the table"});
}

TEST_F(SweepCli, HelpShowsTheSyntaxAndExamples) {
  const Outcome o = cli("sweep --help", dir_);
  EXPECT_EQ(o.status, 0);
  for (const char* part : {"--vary", "START:STOP:N", "--distribution", "--shard", "--threads",
                           "Examples:", "sweep-merge shard_*/sweep.csv"}) {
    EXPECT_NE(o.output.find(part), std::string::npos) << part;
  }
  EXPECT_EQ(cli("sweep-merge --help", dir_).status, 0);
}

// `--threads` beyond what the system lets the command start ended in std::terminate: the
// sweep now runs on the threads it could start and writes the same table. The limit is a
// process limit (ulimit -u) of an unprivileged user, which root does not have.
TEST_F(SweepCli, MoreThreadsThanTheSystemStartsRunOnFewerAndWriteTheSameTable) {
  if (::geteuid() != 0 || !fs::exists("/usr/bin/setpriv")) {
    GTEST_SKIP() << "needs root and setpriv to run the sweep as a user with a process limit";
  }
  const std::string sweep = "sweep '" + std::string(AIRSUSP_SOURCE_DIR) +
                            "/scenarios/test2_bump_5cm.yaml' --set systems=active "
                            "--set duration_s=0.2 --vary vehicle.damping_N_s_m=400:2800:300 "
                            "--no-figures -q";
  const std::string as_nobody = "setpriv --reuid=nobody --regid=nogroup --clear-groups ";
  const std::string reach = as_nobody + "test -x '" + std::string(AIRSUSP_CLI) + "' -a -r '" +
                            std::string(AIRSUSP_SOURCE_DIR) + "/scenarios/test2_bump_5cm.yaml'";
  if (std::system(reach.c_str()) != 0) GTEST_SKIP() << "nobody cannot reach the build";
  ASSERT_EQ(cli(sweep + " --threads 2 --out two", dir_).status, 0);
  fs::permissions(dir_, fs::perms::all);
  const std::string limited = "cd '" + dir_.string() + "' && ulimit -u 12 && '" +
                              std::string(AIRSUSP_CLI) + "' " + sweep +
                              " --threads 200 --out many 2>&1";
  const std::string command = as_nobody + "bash -c " + airsusp::io::shell_quoted(limited);
  const Outcome o = airsusp::test::shell(command);
  ASSERT_EQ(o.status, 0) << "exit status (-1: killed by a signal): " << o.output;
  EXPECT_EQ(slurp(dir_ / "many" / "sweep.csv"), slurp(dir_ / "two" / "sweep.csv"));
}

// `sweep-merge DIR` said "not an airsusp sweep table" of a sweep's folder: the folder now
// stands for its sweep.csv, and a folder without one is named as such.
TEST_F(SweepCli, MergeTakesASweepsFolderForItsTable) {
  ASSERT_EQ(cli(kSweep + " --no-figures --quiet --out whole", dir_).status, 0);
  const Outcome o = cli("sweep-merge whole --out merged --no-figures -q", dir_);
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_EQ(slurp(dir_ / "merged" / "sweep.csv"), slurp(dir_ / "whole" / "sweep.csv"));
  fs::create_directories(dir_ / "nothing");
  const Outcome bad = cli("sweep-merge nothing --out merged2", dir_);
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_EQ(bad.output,
            "airsusp: error: nothing: is a folder without a sweep.csv; give the sweep's table or "
            "its folder\n");
  EXPECT_FALSE(fs::exists(dir_ / "merged2"));
}

/// `file` with line `number` (1-based) changed by `edit`.
void edit_line(const fs::path& file, std::size_t number,
               const std::function<std::string(const std::string&)>& edit) {
  std::istringstream in(slurp(file));
  std::string out;
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) out += (++n == number ? edit(line) : line) + "\n";
  std::ofstream(file, std::ios::binary) << out;
}

TEST_F(SweepCli, MergeRefusesATamperedValueAndADuplicatedRow) {
  for (int i = 0; i < 2; ++i) {
    const std::string n = std::to_string(i);
    ASSERT_EQ(cli(kSweep + " --shard " + n + "/2 --no-figures --quiet --out s" + n, dir_).status,
              0);
  }
  ASSERT_EQ(cli("sweep-merge s0 s1 --no-figures -q --out whole", dir_).status, 0);
  fs::remove_all(dir_ / "whole");
  // A metric edited by hand: the peak body acceleration of run 1 (line 4) made 999.0.
  fs::copy_file(dir_ / "s0" / "sweep.csv", dir_ / "edited.csv");
  edit_line(dir_ / "edited.csv", 4, [](const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream in(line);
    for (std::string c; std::getline(in, c, ',');) cells.push_back(c);
    cells[6] = "999.0";  // run, system, two keys, status, t_end_s, then the peak
    std::string out;
    for (const auto& c : cells) out += (out.empty() ? "" : ",") + c;
    return out;
  });
  expect_refused("sweep-merge edited.csv s1/sweep.csv",
                 {"edited.csv:4: run 1's row does not match its check"});
  // A row given twice, its check intact.
  fs::copy_file(dir_ / "s0" / "sweep.csv", dir_ / "twice.csv");
  const std::string row = [&] {
    std::istringstream in(slurp(dir_ / "twice.csv"));
    std::string line;
    for (int i = 0; i < 4; ++i) std::getline(in, line);
    return line;
  }();
  edit_line(dir_ / "twice.csv", 4, [&](const std::string& line) { return line + "\n" + row; });
  expect_refused("sweep-merge twice.csv s1/sweep.csv",
                 {"twice.csv:5: run 1 has a second row of system active"});
  // A table of an older airsusp, without the check column.
  fs::copy_file(dir_ / "s0" / "sweep.csv", dir_ / "old.csv");
  edit_line(dir_ / "old.csv", 2,
            [](const std::string& line) { return line.substr(0, line.rfind(',')); });
  expect_refused("sweep-merge old.csv s1/sweep.csv",
                 {"old.csv:2: the header does not end with the row check column 'check'"});
}

TEST_F(SweepCli, AHugePlanIsRefusedAtOnceWithTheRunsItWouldHave) {
  const std::string scenario =
      "sweep '" + std::string(AIRSUSP_SOURCE_DIR) + "/scenarios/test2_bump_5cm.yaml'";
  // One axis beyond the points a range may have.
  expect_refused(scenario + " --vary vehicle.sprung_mass_kg=200:300:10000000 --check",
                 {"N '10000000' is not a whole number of points in [1, 1000000]"});
  // Two axes of a million: 10^12 runs, refused before a single value is checked.
  expect_refused(scenario +
                     " --vary vehicle.sprung_mass_kg=200:300:1000000"
                     " --vary vehicle.damping_N_s_m=500:1500:1000000 --check",
                 {"the plan has 1e+12 runs (1000000 values of --vary vehicle.sprung_mass_kg="
                  "200:300:1000000 x 1000000 values of --vary vehicle.damping_N_s_m="
                  "500:1500:1000000), more than --max-runs 1000000"});
  expect_refused(scenario +
                     " --distribution 'vehicle.sprung_mass_kg=normal(290,10)'"
                     " --samples 1000000000000 --check",
                 {"the plan has 1e+12 runs (--samples 1000000000000), more than --max-runs"});
  expect_refused(scenario + " --vary vehicle.damping_N_s_m=800,1000 --max-runs 1 --check",
                 {"the plan has 2 runs", "more than --max-runs 1"});
  // Within the limit, a range of many points is checked at its ends and between.
  const Outcome ok = cli(scenario + " --vary vehicle.damping_N_s_m=500:1500:2000 --check", dir_);
  EXPECT_EQ(ok.status, 0) << ok.output;
  EXPECT_NE(ok.output.find("2000"), std::string::npos) << ok.output;
  expect_refused(scenario + " --vary vehicle.sprung_mass_kg=200:900:100000 --check",
                 {"--vary vehicle.sprung_mass_kg=200:900:100000 (value ", "static pressure"});
}

}  // namespace
