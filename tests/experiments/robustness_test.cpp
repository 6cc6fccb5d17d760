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
#include "../support/scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;
using namespace airsusp::experiments;

const std::string kTest2 = std::string(AIRSUSP_SOURCE_DIR) + "/scenarios/test2_bump_5cm.yaml";

fs::path fresh_folder(const std::string& name) {
  const fs::path p =
      airsusp::test::scratch_root() / ("airsusp_robustness_" + name + "_" + std::to_string(::getpid()));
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

TEST(Robustness, TheDefaultCasesFollowTheScenariosOwnCar) {
  // The thesis' car: 200 and 450 kg, a valve of 0.7 and 1.5 times 3e-5 m^2.
  RobustnessOptions options;
  options.scenario_file = kTest2;
  options.overrides = {"preset=realistic"};
  const SweepPlan thesis = robustness_plan(options);
  const SweepAxis& cases = thesis.axes.front();
  ASSERT_EQ(cases.key, "case");
  const auto value_of = [&](const std::string& name, const std::string& key) -> std::string {
    for (std::size_t i = 0; i < cases.values.size(); ++i) {
      if (std::get<std::string>(cases.values[i]) != name) continue;
      for (const auto& o : cases.cases[i]) {
        if (o.path == key) return o.value;
      }
    }
    return "(none)";
  };
  EXPECT_EQ(value_of("body_200kg", "vehicle.sprung_mass_kg"), "200");
  EXPECT_EQ(value_of("body_450kg", "vehicle.sprung_mass_kg"), "450");
  EXPECT_NEAR(std::stod(value_of("valve_x0.7", "valve.max_area_m2")), 2.1e-5, 1e-18);
  // A car with a larger valve and body gets cases relative to its own.
  // (A spring of 0.015 m^2 and 2.5 l carries 580 kg, and the 900 kg of its heavy case,
  // within 8 bar.)
  options.overrides = {"preset=realistic", "valve.max_area_m2=6e-5", "vehicle.sprung_mass_kg=580",
                       "air_spring.effective_area_m2=0.015", "air_spring.static_volume_m3=0.0025"};
  const SweepPlan own = robustness_plan(options);
  const SweepAxis& own_cases = own.axes.front();
  bool light = false;
  for (std::size_t i = 0; i < own_cases.values.size(); ++i) {
    const std::string name = std::get<std::string>(own_cases.values[i]);
    if (name == "body_400kg") light = true;
    if (name == "valve_x1.5") {
      EXPECT_NEAR(std::stod(own_cases.cases[i].front().value), 9e-5, 1e-17);
    }
  }
  EXPECT_TRUE(light) << "200/290 of 580 kg";
}

TEST(Robustness, RefusesWhatAStudyOfOneDesignCannotMean) {
  RobustnessOptions options;
  options.scenario_file = kTest2;
  options.overrides = {"preset=realistic"};
  auto message = [&](RobustnessOptions o) {
    try {
      robustness_plan(o);
    } catch (const airsusp::io::ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  RobustnessOptions twice = options;
  twice.controllers = {"lqr", "lqr"};
  EXPECT_EQ(message(twice), "--controllers: lqr is given twice; give each controller once");
  RobustnessOptions typo = options;
  typo.controllers = {"lqr", "skyhok"};
  EXPECT_EQ(message(typo).rfind("--controllers: value 'skyhok' is not a controller (did you mean "
                                "'skyhook'?); accepted backstepping,",
                                0),
            0u)
      << message(typo);
  RobustnessOptions design = options;
  design.cases = {"b:design.vehicle.sprung_mass_kg=200"};
  EXPECT_EQ(message(design).rfind("--case b:design.vehicle.sprung_mass_kg=200: "
                                  "design.vehicle.sprung_mass_kg is a key of the design model",
                                  0),
            0u)
      << message(design);
}

TEST(Robustness, AStudyLeavesOnlyItsOwnFiguresInItsFolder) {
  RobustnessOptions options;
  options.scenario_file = kTest2;
  options.overrides = {"preset=realistic", "duration_s=0.5"};
  options.cases = {"nominal:"};
  options.out_dir = fresh_folder("stale");
  options.figures = std::system("gnuplot --version >/dev/null 2>&1") == 0;
  options.controllers = {"lqr", "skyhook"};
  run_robustness(options);
  options.controllers = {"lqr"};
  options.figures = false;
  run_robustness(options);
  EXPECT_FALSE(fs::exists(options.out_dir / "figures" / "robustness_skyhook.csv"));
  EXPECT_FALSE(fs::exists(options.out_dir / "figures" / "robustness_a_w.svg"));
  EXPECT_TRUE(fs::exists(options.out_dir / "robustness.csv"));
  fs::remove_all(options.out_dir);
}

}  // namespace
