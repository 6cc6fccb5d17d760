// `airsusp frequency` as a user meets it: bad options get one clear message and exit 2
// with nothing written; a good run writes its table and page, the same bytes twice.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "../support/cli_runner.hpp"
#include "../support/scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;

using airsusp::test::cli;
using airsusp::test::Outcome;
using airsusp::test::slurp;

const std::string kTest2 = std::string(AIRSUSP_SOURCE_DIR) + "/scenarios/test2_bump_5cm.yaml";

class FrequencyCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = airsusp::test::scratch_root() /
           ("airsusp_frequency_cli_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void expect_refused(const std::string& arguments, const std::string& expected) {
    const Outcome o = cli("frequency '" + kTest2 + "' --out out -q " + arguments, dir_);
    EXPECT_EQ(o.status, 2) << o.output;
    EXPECT_EQ(o.output.rfind("airsusp: error: ", 0), 0u) << o.output;
    EXPECT_NE(o.output.find(expected), std::string::npos) << "missing '" << expected << "' in "
                                                          << o.output;
    EXPECT_EQ(std::count(o.output.begin(), o.output.end(), '\n'), 1) << o.output;
    EXPECT_FALSE(fs::exists(dir_ / "out")) << "something was written for " << arguments;
  }
  fs::path dir_;
};

TEST_F(FrequencyCli, BadOptionsAreRefusedWithNothingWritten) {
  expect_refused("--f-min 0", "--f-min: value 0 Hz is out of range; accepted [0.01, 500) Hz");
  expect_refused("--f-min -1", "--f-min: value -1 Hz is out of range; accepted [0.01, 500) Hz");
  expect_refused("--f-min 5 --f-max 5", "--f-max: value 5 Hz is out of range; accepted (5, 500] Hz");
  expect_refused("--points 1", "--points: value 1 is out of range; accepted [2, 2000]");
  expect_refused("--points 2001", "--points: value 2001 is out of range; accepted [2, 2000]");
  expect_refused("--amplitude-m 0", "--amplitude-m: value 0 m is out of range; accepted (0, 0.5] m");
  expect_refused("--method bode", "--method: value 'bode' is not one of linear, simulation, both");
  expect_refused("--controllers lqr,foo",
                 "--controllers: value 'foo' is not a controller; accepted passive, backstepping, "
                 "limited_backstepping, skyhook, lqr");
  // The same checks as every command's --controllers (io::checked_controllers).
  expect_refused("--controllers lqr,,skyhook", "--controllers: an empty name (item 2 of 3)");
  expect_refused("--controllers LQR",
                 "--controllers: value 'LQR' is not a controller (did you mean 'lqr'?)");
  expect_refused("--controllers lqr,lqr", "--controllers: lqr is given twice");
  // A controller the scenario cannot run: the loader's own message, named by the option.
  expect_refused("--controllers lqr",
                 "--controllers lqr: --set controller.type=lqr: controller.type: value 'lqr' "
                 "needs ecu.sampled: true");
  expect_refused("--set vehicle.sprung_mass_kg=-1", "vehicle.sprung_mass_kg");
}

TEST_F(FrequencyCli, NonWholeAndNonFiniteNumbersGetTheirOptionAndRangeNotCli11s) {
  expect_refused("--points 1e9", "--points: value 1e9 is not a whole number in [2, 2000]");
  expect_refused("--points 2.5", "--points: value 2.5 is not a whole number in [2, 2000]");
  expect_refused("--points 99999999999",
                 "--points: value 99999999999 is out of range; accepted [2, 2000]");
  expect_refused("--threads 1.5",
                 "--threads: value 1.5 is not a whole number in [0, 4096], 0 = every core");
  expect_refused("--f-max inf",
                 "--f-max: value inf Hz is not a finite number; accepted (0.5, 500] Hz");
  expect_refused("--f-max nan",
                 "--f-max: value nan Hz is not a finite number; accepted (0.5, 500] Hz");
  expect_refused("--f-min nan", "--f-min: value nan Hz is not a finite number; accepted [0.01, 500) Hz");
  expect_refused("--f-min abc", "--f-min: value 'abc' is not a number; accepted [0.01, 500) Hz");
  expect_refused("--amplitude-m inf",
                 "--amplitude-m: value inf m is not a finite number; accepted (0, 0.5] m");
}

TEST_F(FrequencyCli, BdfOrderLimitIsCheckedForTheActiveLoopsWhateverTheFilesSystems) {
  // The study runs the controllers' sampled loops (arkode_erk) even where the file runs the
  // passive car only: max_order used to be ignored there without a word.
  expect_refused("--set preset=realistic --set systems=passive --set solver.max_order=3 "
                 "--controllers lqr --points 2",
                 "solver.max_order: value 3 applies to cvode_bdf only");
}

TEST_F(FrequencyCli, FrequencyOptionsAreReadAsTypedAndBlamedOnTheirOwnOption) {
  expect_refused("--f-min 99999999999999999999999",
                 "--f-min: value 99999999999999999999999 Hz is out of range; accepted [0.01, 500) Hz");
  expect_refused("--f-min 1e-320", "--f-min: value 1e-320 Hz is out of range; accepted [0.01, 500) Hz");
  expect_refused("--f-max 600", "--f-max: value 600 Hz is out of range; accepted (0.5, 500] Hz");
  expect_refused("--f-min 1e400", "--f-min: value 1e400 Hz is not a finite number");
  expect_refused("--f-min 0x10", "--f-min: value '0x10' is not a number; accepted [0.01, 500) Hz");
  expect_refused("--amplitude-m 0x10", "--amplitude-m: value '0x10' is not a number");
}

TEST_F(FrequencyCli, BodyPeakAtTheGridsLowerEndIsNotPrintedAsAResonance) {
  // Skyhook's body displacement falls from the grid's first point on: its largest value on
  // the grid is at f_min = 0.5 Hz, a bound, not a resonance; the passive car peaks inside.
  const Outcome o = cli("frequency '" + kTest2 +
                            "' --set preset=realistic --controllers skyhook --method linear "
                            "--no-figures --out out",
                        dir_);
  ASSERT_EQ(o.status, 0) << o.output;
  const std::string md = slurp(dir_ / "out" / "frequency.md");
  EXPECT_NE(md.find("| skyhook | linear | ≤ 0.50 (at the grid's lower end) |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| passive | linear | 1.17 |"), std::string::npos) << md;
  EXPECT_NE(o.output.find("| skyhook | linear | ≤ 0.50 (at the grid's lower end) |"),
            std::string::npos)
      << o.output;
  // A grid starting at 1.2 Hz, past the passive body peak: its largest body displacement is
  // the grid's first point too.
  const Outcome high = cli("frequency '" + kTest2 +
                               "' --method linear --f-min 1.2 --no-figures -q --out high",
                           dir_);
  ASSERT_EQ(high.status, 0) << high.output;
  EXPECT_NE(slurp(dir_ / "high" / "frequency.md")
                .find("| passive | linear | ≤ 1.20 (at the grid's lower end) |"),
            std::string::npos)
      << slurp(dir_ / "high" / "frequency.md");
}

TEST_F(FrequencyCli, LinearRunWritesTableAndPageWithTheSameBytesTwice) {
  // The same command (its line is in the outputs) in two folders, writing a/ and b/.
  const std::string args =
      "frequency '" + kTest2 + "' --method linear --points 5 --no-figures -q --out out";
  fs::create_directories(dir_ / "one");
  fs::create_directories(dir_ / "two");
  const Outcome a = cli(args, dir_ / "one");
  ASSERT_EQ(a.status, 0) << a.output;
  const Outcome b = cli(args, dir_ / "two");
  ASSERT_EQ(b.status, 0) << b.output;
  fs::rename(dir_ / "one" / "out", dir_ / "a");
  fs::rename(dir_ / "two" / "out", dir_ / "b");
  for (const char* file : {"frequency.csv", "frequency.md", "index.html"}) {
    ASSERT_TRUE(fs::exists(dir_ / "a" / file)) << file;
    EXPECT_EQ(slurp(dir_ / "a" / file), slurp(dir_ / "b" / file)) << file;
  }
  const std::string csv = slurp(dir_ / "a" / "frequency.csv");
  EXPECT_EQ(csv.rfind("system,method,frequency_Hz,body_accel_gain_m_s2_per_m,body_accel_phase_deg,"
                      "travel_gain_m_per_m,travel_phase_deg,tyre_load_gain_N_per_m,"
                      "tyre_load_phase_deg,status\n",
                      0),
            0u);
  // 5 grid points and 1, 2, 5, 10 Hz, the passive car only (the thesis' law is continuous).
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 9);
  // The passive car at 1 Hz, as docs/frequency.md quotes it.
  EXPECT_NE(csv.find("passive,linear,1,97.9597563,146.81603,1.58283506,"), std::string::npos)
      << csv;
  const std::string md = slurp(dir_ / "a" / "frequency.md");
  EXPECT_NE(md.find("backstepping: no linear curve: the loop is continuous"), std::string::npos);
}

}  // namespace
