// `airsusp robustness` and the robustness of the realistic preset's controllers: each
// controller, designed once at the nominal car, settles on test 2 for every perturbed plant
// the robustness issue lists (SPEC §3's 5 cm bump, 5 s); the table carries one design
// fingerprint per controller; the files appear whole.

#include "airsusp/experiments/robustness.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using namespace airsusp::experiments;

const std::string kTest2 = std::string(AIRSUSP_SOURCE_DIR) + "/scenarios/test2_bump_5cm.yaml";

fs::path fresh_folder(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("airsusp_robustness_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

TEST(Robustness, EveryControllerDesignedAtTheNominalCarSettlesOnEveryPerturbedPlant) {
  RobustnessOptions options;
  options.scenario_file = kTest2;
  options.overrides = {"preset=realistic", "duration_s=5"};
  options.controllers = {"lqr", "limited_backstepping", "skyhook"};
  // The perturbations of the acceptance: each alone, and three together.
  options.cases = {
      "nominal:",
      "delay_1:ecu.delay_samples=1",
      "delay_2:ecu.delay_samples=2",
      "spool_45Hz:valve.spool_natural_frequency_Hz=45",
      "spool_40Hz:valve.spool_natural_frequency_Hz=40",
      "spool_damping_0.5:valve.spool_damping_ratio=0.5",
      "body_200kg:vehicle.sprung_mass_kg=200",
      "body_450kg:vehicle.sprung_mass_kg=450",
      "together:ecu.delay_samples=1,valve.spool_natural_frequency_Hz=45,"
      "vehicle.sprung_mass_kg=450",
  };
  options.figures = false;
  options.out_dir = fresh_folder("acceptance");
  const RobustnessReport report = run_robustness(options);
  ASSERT_EQ(report.summary.size(), 3u);
  for (const RobustnessSummary& s : report.summary) {
    EXPECT_EQ(s.runs, 9u) << s.controller;
    EXPECT_EQ(s.settled, 9u) << s.controller << "\n" << report.markdown;
    EXPECT_EQ(s.fingerprints.size(), 1u) << s.controller << ": designed once";
  }
  // The table is a sweep table: one row per run, its header and fingerprint line.
  const SweepTable table = read_sweep_csv(options.out_dir / "robustness.csv");
  EXPECT_EQ(table.rows.size(), 27u);
  EXPECT_NE(report.markdown.find("Settled in 9 of 9 runs"), std::string::npos);
  fs::remove_all(options.out_dir);
}

TEST(Robustness, AVaryGridReplacesTheDefaultCasesAndBadInputWritesNothing) {
  RobustnessOptions options;
  options.scenario_file = kTest2;
  options.overrides = {"preset=realistic", "duration_s=1"};
  options.controllers = {"lqr"};
  options.vary = {"vehicle.sprung_mass_kg=250,350"};
  options.figures = false;
  options.out_dir = fresh_folder("grid");
  const SweepPlan plan = robustness_plan(options);
  EXPECT_EQ(plan.run_count, 2u);
  EXPECT_EQ(plan.axes.front().key, "controller.type");

  // A controller that needs no ECU, a bad case, an unknown controller: refused at planning.
  RobustnessOptions bad = options;
  bad.controllers = {"lqr", "skyhok"};
  EXPECT_THROW(robustness_plan(bad), airsusp::io::ScenarioError);
  bad = options;
  bad.cases = {"x:vehicle.sprung_mass_kg=-5"};
  try {
    robustness_plan(bad);
    FAIL() << "no error";
  } catch (const airsusp::io::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("--case x:vehicle.sprung_mass_kg=-5"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(options.out_dir));
}

}  // namespace
