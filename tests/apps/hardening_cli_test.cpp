// The command line under an adversary: interrupts, what a killed run left, text that is not
// UTF-8 and values that do not fit together. Each refusal exits 2 before anything runs;
// each interrupt removes its temporaries and keeps what was finished.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "../support/cli_runner.hpp"
#include "../support/scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;
using airsusp::test::cli;
using airsusp::test::slurp;

class Hardening : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = airsusp::test::scratch_root() /
           ("airsusp_hardening_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    ASSERT_EQ(cli("defaults > my.yaml", dir_).status, 0);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// Starts the CLI with `args` in the test's folder, its output into `log`.
  pid_t start(const std::vector<std::string>& args, const std::string& log) const {
    const pid_t pid = fork();
    if (pid == 0) {
      if (chdir(dir_.c_str()) != 0) _exit(126);
      const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, 1);
      dup2(fd, 2);
      std::vector<char*> argv{const_cast<char*>(AIRSUSP_CLI)};
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(AIRSUSP_CLI, argv.data());
      _exit(127);
    }
    return pid;
  }
  /// Waits up to two minutes for `ready`; false if it never was.
  template <class F>
  static bool wait_for(F ready) {
    for (int i = 0; i < 12000; ++i) {
      if (ready()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }
  static int exit_status(pid_t pid) {
    int status = 0;
    if (waitpid(pid, &status, 0) != pid) return -2;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  /// Every file under `folder` whose name holds ".tmp-".
  static std::vector<std::string> temporaries(const fs::path& folder) {
    std::vector<std::string> found;
    for (const auto& e : fs::recursive_directory_iterator(folder)) {
      if (e.path().filename().string().find(".tmp-") != std::string::npos) {
        found.push_back(e.path().string());
      }
    }
    return found;
  }
  static std::size_t lines_of(const fs::path& file) {
    const std::string text = slurp(file);
    return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  }
  fs::path dir_;
};

TEST_F(Hardening, AnInterruptedSweepExits130KeepingTheFinishedTableAndNoTemporary) {
  const fs::path out = dir_ / "sweep";
  // A finished sweep first: its table must survive the interrupted one.
  ASSERT_EQ(cli("sweep my.yaml --vary vehicle.sprung_mass_kg=280:300:2 --threads 1 --no-figures "
                "-q --out sweep",
                dir_)
                .status,
            0);
  const std::string finished = slurp(out / "sweep.csv");
  const pid_t pid = start({"sweep", "my.yaml", "--vary", "vehicle.sprung_mass_kg=250:350:400",
                           "--threads", "1", "--no-figures", "-q", "--out", "sweep"},
                          (dir_ / "log").string());
  const fs::path partial = out / ("sweep.csv.tmp-" + std::to_string(pid));
  // Interrupted with rows already in its temporary table.
  ASSERT_TRUE(wait_for([&] { return fs::exists(partial) && lines_of(partial) >= 4; }))
      << slurp(dir_ / "log");
  kill(pid, SIGINT);
  EXPECT_EQ(exit_status(pid), 130) << slurp(dir_ / "log");
  EXPECT_NE(slurp(dir_ / "log").find("interrupted by SIGINT"), std::string::npos)
      << slurp(dir_ / "log");
  EXPECT_TRUE(temporaries(out).empty()) << temporaries(out).front();
  EXPECT_EQ(slurp(out / "sweep.csv"), finished);
}

TEST_F(Hardening, ATerminatedRunExits143LeavingNoTemporary) {
  // Many runs with figures: SIGTERM comes while some files are being written.
  std::ofstream(dir_ / "long.yaml") << "name: long\nduration_s: 20\nroad: {type: iso8608}\n";
  const pid_t pid =
      start({"run", "long.yaml", "my.yaml", "--out", "runs"}, (dir_ / "log").string());
  ASSERT_TRUE(wait_for([&] {
    return fs::exists(dir_ / "runs") && !temporaries(dir_ / "runs").empty();
  })) << slurp(dir_ / "log");
  kill(pid, SIGTERM);
  EXPECT_EQ(exit_status(pid), 143) << slurp(dir_ / "log");
  EXPECT_TRUE(temporaries(dir_ / "runs").empty()) << temporaries(dir_ / "runs").front();
}

TEST_F(Hardening, WhatAKilledRunLeftIsRemovedByTheNextRunIntoTheFolder) {
  ASSERT_EQ(cli("run my.yaml --no-figures -q --out runs", dir_).status, 0);
  // A run killed outright (SIGKILL: nothing could clean up) by a process that has ended.
  const pid_t gone = fork();
  if (gone == 0) _exit(0);
  waitpid(gone, nullptr, 0);
  const fs::path stale = dir_ / "runs" / ("summary.json.tmp-" + std::to_string(gone));
  std::ofstream(stale) << "{ \"half";
  ASSERT_EQ(cli("run my.yaml --no-figures -q --out runs", dir_).status, 0);
  EXPECT_FALSE(fs::exists(stale));
}

TEST_F(Hardening, TextThatIsNotUtf8IsRefusedByCheckAndRunBeforeAnythingIsWritten) {
  std::ofstream(dir_ / "bad.yaml") << "name: bad\ndescription: \"caf\xff\"\n";
  const auto checked = cli("check bad.yaml", dir_);
  EXPECT_EQ(checked.status, 2) << checked.output;
  EXPECT_NE(checked.output.find("bad.yaml:2:18"), std::string::npos) << checked.output;
  const auto ran = cli("run bad.yaml --out runs", dir_);
  EXPECT_EQ(ran.status, 2) << ran.output;
  EXPECT_FALSE(fs::exists(dir_ / "runs"));
}

TEST_F(Hardening, AnOutFolderNamedInBytesThatAreNotUtf8StillGetsAWholeOutputSet) {
  // Names of files are bytes: the summary's command line carries them replaced, not as an
  // error after the CSV was written.
  const auto ran = cli("run my.yaml --no-figures -q --out \"$(printf 'r\\377')\"", dir_);
  EXPECT_EQ(ran.status, 0) << ran.output;
  EXPECT_TRUE(fs::exists(dir_ / "r\xff" / "summary.json"));
}

TEST_F(Hardening, AHeavyCarIsRefusedByRunWithItsKeysBeforeAnythingRuns) {
  const auto ran = cli("run my.yaml --set vehicle.sprung_mass_kg=5000 --out runs", dir_);
  EXPECT_EQ(ran.status, 2) << ran.output;
  EXPECT_NE(ran.output.find("--set vehicle.sprung_mass_kg=5000"), std::string::npos) << ran.output;
  EXPECT_NE(ran.output.find("air_spring.max_pressure_bar"), std::string::npos) << ran.output;
  EXPECT_FALSE(fs::exists(dir_ / "runs"));
}

TEST_F(Hardening, AnOutFolderThatCannotBeCreatedIsRefusedBeforeAnythingRuns) {
  for (const std::string folder : {"/proc/airsusp-out", "/sys/airsusp-out"}) {
    const auto ran = cli("run my.yaml -q --out " + folder, dir_);
    EXPECT_EQ(ran.status, 2) << ran.output;
    EXPECT_EQ(
        ran.output.rfind("airsusp: error: --out " + folder + ": cannot create the folder: ", 0), 0u)
        << ran.output;
  }
  // A default folder is checked as a given one: sweep's `sweep`, run's runs/<stem>.
  std::ofstream(dir_ / "sweep") << "a file";
  const auto swept = cli("sweep my.yaml --vary vehicle.damping_N_s_m=800,1000 -q", dir_);
  EXPECT_EQ(swept.status, 2) << swept.output;
  EXPECT_NE(swept.output.find("--out sweep: is a file, not a folder"), std::string::npos)
      << swept.output;
  std::ofstream(dir_ / "runs") << "a file";
  const auto ran = cli("run my.yaml -q", dir_);
  EXPECT_EQ(ran.status, 2) << ran.output;
  EXPECT_NE(ran.output.find("runs/my: runs is a file, not a folder"), std::string::npos)
      << ran.output;
}

TEST_F(Hardening, AFullDiskLeavesNoHalfOutputSetNorAnEmptyFolder) {
  // A 200 KiB file system: the first trace CSV does not fit. Mounting needs privileges.
  const fs::path small = dir_ / "small";
  fs::create_directories(small);
  if (airsusp::test::shell("mount -t tmpfs -o size=200k tmpfs '" + small.string() + "' 2>&1")
          .status != 0) {
    GTEST_SKIP() << "cannot mount a small file system here";
  }
  const auto ran = cli("run my.yaml --no-figures -q --out small/out", dir_);
  const auto files = std::distance(fs::directory_iterator(small), fs::directory_iterator());
  airsusp::test::shell("umount '" + small.string() + "'");
  EXPECT_EQ(ran.status, 1) << ran.output;
  EXPECT_NE(ran.output.find("No space left on device"), std::string::npos) << ran.output;
  EXPECT_EQ(files, 0) << "the output folder or a file of it was left behind";
}

TEST_F(Hardening, ARefusedOutLinkIsLeftAsItWas) {
  fs::create_symlink("/nonexistent/share", dir_ / "dangling");
  fs::create_symlink("loop_b", dir_ / "loop_a");
  fs::create_symlink("loop_a", dir_ / "loop_b");
  const auto dangling = cli("run my.yaml -q --no-figures --out dangling", dir_);
  EXPECT_EQ(dangling.status, 2) << dangling.output;
  EXPECT_NE(dangling.output.find("dangling is a link to /nonexistent/share, which does not exist"),
            std::string::npos)
      << dangling.output;
  const auto loop =
      cli("sweep my.yaml --vary vehicle.damping_N_s_m=800,1000 -q --out loop_a", dir_);
  EXPECT_EQ(loop.status, 2) << loop.output;
  EXPECT_NE(loop.output.find("leads round in a loop"), std::string::npos) << loop.output;
  EXPECT_TRUE(fs::is_symlink(dir_ / "dangling"));
  EXPECT_TRUE(fs::is_symlink(dir_ / "loop_a"));
}

TEST_F(Hardening, AReadOnlyOutFolderIsRefusedBeforeAnythingRuns) {
  const fs::path ro = dir_ / "ro";
  fs::create_directories(ro);
  if (airsusp::test::shell("mount -t tmpfs -o ro,size=16k tmpfs '" + ro.string() + "' 2>&1")
          .status != 0) {
    GTEST_SKIP() << "cannot mount a file system here";
  }
  const auto ran = cli("run my.yaml -q --out ro", dir_);
  airsusp::test::shell("umount '" + ro.string() + "'");
  EXPECT_EQ(ran.status, 2) << ran.output;
  EXPECT_NE(ran.output.find("--out ro: cannot write into the folder: Read-only file system"),
            std::string::npos)
      << ran.output;
}

TEST_F(Hardening, AStandardOutputThatCannotBeWrittenIsAnErrorNotExit0) {
  const auto o =
      airsusp::test::shell(std::string("'") + AIRSUSP_CLI + "' defaults 2>&1 >/dev/full");
  EXPECT_EQ(o.status, 1) << o.output;
  EXPECT_NE(o.output.find("cannot write the standard output: No space left on device"),
            std::string::npos)
      << o.output;
}

TEST_F(Hardening, AUserFileNamedLikeATemporaryStays) {
  ASSERT_EQ(cli("run my.yaml --no-figures -q --out runs", dir_).status, 0);
  const pid_t gone = fork();
  if (gone == 0) _exit(0);
  waitpid(gone, nullptr, 0);
  const fs::path mine = dir_ / "runs" / ("notes.txt.tmp-" + std::to_string(gone));
  std::ofstream(mine) << "mine";
  ASSERT_EQ(cli("run my.yaml --no-figures -q --out runs", dir_).status, 0);
  EXPECT_TRUE(fs::exists(mine));
}

TEST_F(Hardening, ARunEndingAtItsFirstSampleKeepsItsResultsAndDrawsNoEmptyFigure) {
  // A bump of 1e308 Hz starting at t = 0: every signal is not finite at the first sample.
  const auto ran =
      cli("run my.yaml --set road.start_s=0 --set road.frequency_Hz=1e308 --out z", dir_);
  EXPECT_EQ(ran.status, 1) << ran.output;
  EXPECT_EQ(ran.output.find("gnuplot"), std::string::npos) << ran.output;
  EXPECT_NE(slurp(dir_ / "z" / "summary.json").find("a signal is not finite at t = 0"),
            std::string::npos);
}

TEST_F(Hardening, SweepMergeRefusesAnOutHoldingOneOfItsTables) {
  for (int i = 0; i < 2; ++i) {
    ASSERT_EQ(cli("sweep my.yaml --vary vehicle.damping_N_s_m=800,1000 --shard " +
                      std::to_string(i) + "/2 --no-figures -q --out s" + std::to_string(i),
                  dir_)
                  .status,
              0);
  }
  const std::string before = slurp(dir_ / "s0" / "sweep.csv");
  const auto merged = cli("sweep-merge s0 s1 --no-figures -q --out s0", dir_);
  EXPECT_EQ(merged.status, 2) << merged.output;
  EXPECT_NE(merged.output.find("--out s0: holds s0/sweep.csv, one of the tables merged"),
            std::string::npos)
      << merged.output;
  EXPECT_EQ(slurp(dir_ / "s0" / "sweep.csv"), before);
}

TEST_F(Hardening, CommandLineErrorsAreOneAirsuspLineNamingTheCommand) {
  const auto bogus = cli("bogus", dir_);
  EXPECT_EQ(bogus.status, 2);
  EXPECT_EQ(bogus.output.rfind("airsusp: error: 'bogus' is not a command; the commands are "
                               "reproduce, run,",
                               0),
            0u)
      << bogus.output;
  const auto missing = cli("run", dir_);
  EXPECT_EQ(missing.status, 2);
  EXPECT_EQ(missing.output, "airsusp: error: files is required; see airsusp run --help\n");
  const auto threads =
      cli("sweep my.yaml --vary vehicle.damping_N_s_m=800,1000 --threads -1", dir_);
  EXPECT_EQ(threads.status, 2);
  EXPECT_EQ(
      threads.output,
      "airsusp: error: --threads: value -1 is out of range; accepted [0, 4096]\n");
  const auto factor = cli("valve-sizing --max-factor 1e308 --out v", dir_);
  EXPECT_EQ(factor.status, 2);
  EXPECT_NE(factor.output.find("accepted (1, 100] times Amax"), std::string::npos) << factor.output;
  const auto amplitude = cli("frequency my.yaml --amplitude-m 1e308 --out f", dir_);
  EXPECT_EQ(amplitude.status, 2);
  EXPECT_NE(amplitude.output.find("accepted (0, 0.5] m"), std::string::npos) << amplitude.output;
  const auto low = cli("frequency my.yaml --f-min 1e-300 --out f", dir_);
  EXPECT_EQ(low.status, 2);
  EXPECT_NE(low.output.find("accepted [0.01, 500) Hz"), std::string::npos) << low.output;
  EXPECT_FALSE(fs::exists(dir_ / "v"));
  EXPECT_FALSE(fs::exists(dir_ / "f"));
}

}  // namespace
