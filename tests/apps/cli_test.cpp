// The airsusp command line as a user meets it: the defaults reproduce test 2, every bad
// input gets one clear message and exit status 2, and nothing is written then.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "../support/cli_runner.hpp"
#include "../support/scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;

using airsusp::test::cli;
using airsusp::test::Outcome;
using airsusp::test::slurp;

void write(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = airsusp::test::scratch_root() /
           ("airsusp_cli_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  /// Runs a scenario that must be refused: exit 2, the message holds every part in
  /// `expected`, and the output folder is not even created.
  void expect_refused(const std::string& yaml, std::initializer_list<std::string> expected,
                      const std::string& extra_arguments = "") {
    write(dir_ / "bad.yaml", yaml);
    const Outcome o = cli("run bad.yaml --out out --no-figures " + extra_arguments, dir_);
    EXPECT_EQ(o.status, 2) << o.output;
    for (const auto& part : expected) {
      EXPECT_NE(o.output.find(part), std::string::npos)
          << "missing '" << part << "' in: " << o.output;
    }
    EXPECT_EQ(std::count(o.output.begin(), o.output.end(), '\n'), 1) << "one message: " << o.output;
    EXPECT_FALSE(fs::exists(dir_ / "out")) << "something was written";
  }
  fs::path dir_;
};

TEST_F(Cli, DefaultsRunAsTheyArePrintedReproduceTest2) {
  const Outcome defaults = cli("defaults > my.yaml", dir_);
  ASSERT_EQ(defaults.status, 0) << defaults.output;
  const Outcome run = cli("run my.yaml --out mine --quiet", dir_);
  ASSERT_EQ(run.status, 0) << run.output;
  const auto j = nlohmann::json::parse(slurp(dir_ / "mine" / "summary.json"));
  EXPECT_NEAR(j.at("test2_bump_5cm/active").at("max_abs_body_accel_m_s2").get<double>(), 1.3964,
              1e-4);
  EXPECT_NEAR(j.at("test2_bump_5cm/passive").at("max_travel_m").get<double>(), 0.03883, 1e-5);
  // The same bytes as the thesis scenario file of test 2 gives, but for the command line.
  const fs::path thesis = fs::path(AIRSUSP_SOURCE_DIR) / "scenarios" / "test2_bump_5cm.yaml";
  ASSERT_EQ(cli("run '" + thesis.string() + "' --out thesis --quiet --no-figures", dir_).status, 0);
  const auto without_command = [](std::string csv) {
    const std::size_t from = csv.find("\n# command: ");
    return from == std::string::npos ? csv : csv.erase(from, csv.find('\n', from + 1) - from);
  };
  EXPECT_EQ(without_command(slurp(dir_ / "mine" / "test2_bump_5cm_active.csv")),
            without_command(slurp(dir_ / "thesis" / "test2_bump_5cm_active.csv")));
  EXPECT_TRUE(fs::exists(dir_ / "mine" / "index.html"));
  EXPECT_TRUE(fs::exists(dir_ / "mine" / "figures" / "test2_bump_5cm_body_accel.svg"));
}

TEST_F(Cli, UnexpectedOkEndHasNoDanglingReason) {
  // A run expected to reach a limit that ends ok has no reason: no ": " and nothing after it.
  const fs::path test3a = fs::path(AIRSUSP_SOURCE_DIR) / "scenarios" / "test3a_bump_10cm.yaml";
  const Outcome o = cli("run '" + test3a.string() +
                            "' --set preset=realistic --set systems=active --out r --no-figures",
                        dir_);
  const std::string line = "UNEXPECTED: test3a_bump_10cm/active ended ok (expected actuator_limit)\n";
  EXPECT_NE(o.output.find(line), std::string::npos) << o.output;
}

TEST_F(Cli, TravelPastTheStrokeIsWarned) {
  // In the roll test the passive car sinks 17 cm on a 10 cm stroke: it used to end ok in
  // silence.
  const fs::path test1 = fs::path(AIRSUSP_SOURCE_DIR) / "scenarios" / "test1_roll.yaml";
  ASSERT_EQ(cli("run '" + test1.string() + "' --set systems=passive --out p --quiet --no-figures",
                dir_)
                .status,
            0);
  const auto j = nlohmann::json::parse(slurp(dir_ / "p" / "summary.json"));
  const auto& passive = j.at("test1_roll/passive");
  EXPECT_EQ(passive.at("status"), "ok");
  EXPECT_EQ(passive.at("warnings"),
            nlohmann::json::array(
                {"travel past the stroke in compression: 0.17425 m, 174.3 % of the 0.1 m stroke"}));
}

TEST_F(Cli, SetOverridesAKeyOfTheFile) {
  ASSERT_EQ(cli("defaults > my.yaml", dir_).status, 0);
  ASSERT_EQ(cli("run my.yaml --out heavy --quiet --no-figures --set vehicle.sprung_mass_kg=400 "
                "--set systems=passive",
                dir_)
                .status,
            0);
  const auto j = nlohmann::json::parse(slurp(dir_ / "heavy" / "summary.json"));
  EXPECT_FALSE(j.contains("test2_bump_5cm/active"));
  const double heavy = j.at("test2_bump_5cm/passive").at("max_abs_body_accel_m_s2").get<double>();
  EXPECT_GT(std::fabs(heavy - 4.0747), 0.05) << "the override changed nothing";
}

TEST_F(Cli, MalformedYaml) { expect_refused("vehicle: [1, 2\n", {"bad.yaml:", "malformed YAML"}); }

TEST_F(Cli, UnknownKeyWithDidYouMean) {
  expect_refused(
      "vehicle:\n  sprung_mass: 300\n",
      {"bad.yaml:2:3:", "vehicle.sprung_mass", "unknown key", "did you mean 'sprung_mass_kg'"});
}

TEST_F(Cli, WrongType) {
  expect_refused("vehicle:\n  sprung_mass_kg: heavy\n", {"bad.yaml:2:19:", "vehicle.sprung_mass_kg",
                                                         "'heavy'", "not a number", "(0, inf) kg"});
  expect_refused("air_spring: 3\n", {"bad.yaml:1:13:", "air_spring", "expects a mapping"});
}

TEST_F(Cli, MassNotPositive) {
  expect_refused("vehicle:\n  sprung_mass_kg: 0\n", {"bad.yaml:2:19:", "vehicle.sprung_mass_kg",
                                                     "value 0", "out of range", "(0, inf) kg"});
}

TEST_F(Cli, VolumeNotPositive) {
  expect_refused("air_spring:\n  static_volume_m3: -0.001\n",
                 {"bad.yaml:2:21:", "air_spring.static_volume_m3", "-0.001", "(0, inf) m^3"});
}

TEST_F(Cli, SupplyNotAboveAtmosphere) {
  expect_refused("valve:\n  supply_pressure_bar: 1\n",
                 {"bad.yaml:2:24:", "valve.supply_pressure_bar", "value 1",
                  "gas.atmospheric_pressure_bar = 1", "bar"});
}

TEST_F(Cli, PolytropicExponentNotAboveOne) {
  expect_refused("gas:\n  polytropic_exponent: 0.9\n",
                 {"bad.yaml:2:24:", "gas.polytropic_exponent", "0.9", "(1, 2]"});
}

TEST_F(Cli, NegativeTolerance) {
  expect_refused("solver:\n  abs_tol_pressure_Pa: -1e-3\n",
                 {"bad.yaml:2:24:", "solver.abs_tol_pressure_Pa", "-1e-3", "(0, 1000] Pa"});
}

TEST_F(Cli, TolerancesThatWouldDisableTheErrorControlAreRefused) {
  // With 1e300 the passive car's travel reached 8.9e10 m and the run still ended "ok".
  expect_refused("solver:\n  abs_tol_position_m: 1e300\n",
                 {"bad.yaml:2:23:", "solver.abs_tol_position_m", "1e300", "(0, 0.001] m"});
  expect_refused("solver:\n  abs_tol_velocity_m_s: 1\n",
                 {"bad.yaml:2:25:", "solver.abs_tol_velocity_m_s", "(0, 0.01] m/s"});
  expect_refused("solver:\n  rel_tol: 0.9\n", {"bad.yaml:2:12:", "solver.rel_tol", "(0, 0.01]"});
}

TEST_F(Cli, BdfOrderLimitIsRefusedWhereARunIntegratesWithAnotherMethod) {
  // It used to be ignored silently: the traces of max_order 1 and 5 were byte-identical.
  expect_refused("ecu:\n  sampled: true\ncontroller:\n  type: lqr\nsolver:\n  max_order: 3\n",
                 {"bad.yaml:6:14:", "solver.max_order", "value 3 applies to cvode_bdf only",
                  "solver.method: auto", "the active run integrates with arkode_erk"});
  expect_refused("solver:\n  method: cvode_adams\n  max_order: 2\n",
                 {"bad.yaml:3:14:", "solver.max_order", "solver.method: cvode_adams",
                  "integrates with cvode_adams", "set solver.method: cvode_bdf, or leave max_order at 5"});
}

TEST_F(Cli, RoadFileMissing) {
  expect_refused("road:\n  type: profile\n  file: nowhere.csv\n",
                 {"bad.yaml:3:9:", "road.file", "nowhere.csv"});
}

TEST_F(Cli, RoadFileWithNonMonotonicTime) {
  write(dir_ / "road.csv", "t_s,height_m\n0,0\n0.2,0.01\n0.1,0.02\n");
  expect_refused("road:\n  type: profile\n  file: road.csv\n",
                 {"bad.yaml:3:9:", "road.file", "road.csv:4", "0.1", "0.2"});
}

TEST_F(Cli, BadOverride) {
  ASSERT_EQ(cli("defaults > ok.yaml", dir_).status, 0);
  write(dir_ / "bad.yaml", slurp(dir_ / "ok.yaml"));
  expect_refused(slurp(dir_ / "ok.yaml"),
                 {"--set vehicle.sprung_mass_kg=-5", "vehicle.sprung_mass_kg", "out of range"},
                 "--set vehicle.sprung_mass_kg=-5");
}

TEST_F(Cli, AFailedRunLeavesEarlierOutputsUntouched) {
  ASSERT_EQ(cli("defaults > ok.yaml", dir_).status, 0);
  ASSERT_EQ(cli("run ok.yaml --out out --quiet --no-figures", dir_).status, 0);
  const std::string before = slurp(dir_ / "out" / "summary.json");
  write(dir_ / "bad.yaml", "vehicle:\n  tyre_stiffness_N_m: -1\n");
  const Outcome o = cli("run bad.yaml --out out --no-figures", dir_);
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(slurp(dir_ / "out" / "summary.json"), before);
  for (const auto& e : fs::directory_iterator(dir_ / "out")) {
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
  }
}

TEST_F(Cli, CheckValidatesWithoutRunning) {
  ASSERT_EQ(cli("defaults > ok.yaml", dir_).status, 0);
  write(dir_ / "bad.yaml", "duration_s: -3\n");
  const Outcome good = cli("check ok.yaml", dir_);
  EXPECT_EQ(good.status, 0) << good.output;
  EXPECT_NE(good.output.find("ok.yaml: ok"), std::string::npos);
  const Outcome bad = cli("check ok.yaml bad.yaml", dir_);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("bad.yaml:1:13: duration_s: value -3 is out of range"),
            std::string::npos)
      << bad.output;
  EXPECT_FALSE(fs::exists(dir_ / "results"));
}

TEST_F(Cli, HelpAndVersion) {
  const Outcome help = cli("--help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.output.find("Examples:"), std::string::npos);
  for (const char* sub : {"run", "check", "defaults", "reproduce"}) {
    const Outcome h = cli(std::string(sub) + " --help");
    EXPECT_EQ(h.status, 0) << sub;
    EXPECT_NE(h.output.find("Example"), std::string::npos) << sub << ": " << h.output;
  }
  const Outcome version = cli("--version");
  EXPECT_EQ(version.status, 0);
  EXPECT_NE(version.output.find("airsusp "), std::string::npos);
  EXPECT_EQ(cli("frobnicate").status, 2);
  EXPECT_EQ(cli("run").status, 2);
}

TEST_F(Cli, MissingScenarioFile) {
  const Outcome o = cli("run no_such.yaml --out out", dir_);
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.output.find("no_such.yaml: cannot read the scenario file: no such file"),
            std::string::npos)
      << o.output;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

}  // namespace
