// The controller's design model apart from the plant: the `design:` section of a scenario
// file and `--set design.*`, the rule that overrides of the plant's keys perturb the plant
// alone, and the fingerprint of the design.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "airsusp/io/scenario_file.hpp"

namespace airsusp {
namespace {

io::Scenario load(const std::string& yaml, const std::vector<io::Override>& overrides = {}) {
  return io::load_scenario_text(yaml, "s.yaml", ".", overrides);
}

std::string error_of(const std::string& yaml, const std::vector<io::Override>& overrides = {}) {
  try {
    load(yaml, overrides);
  } catch (const io::ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

const char* kRealistic = "name: t\npreset: realistic\n";

TEST(DesignSection, WithoutOneTheDesignIsThePlant) {
  const io::Scenario s = load(kRealistic);
  ASSERT_TRUE(s.setup.design.has_value());
  const control::DesignModel& d = *s.setup.design;
  EXPECT_EQ(d.plant.car.sprung_mass_kg, s.setup.active.car.sprung_mass_kg);
  EXPECT_EQ(d.plant.valve.max_area_m2, s.setup.active.valve.max_area_m2);
  ASSERT_TRUE(d.spool.has_value());
  EXPECT_EQ(d.spool->natural_frequency_Hz, 60.0);
  EXPECT_EQ(d.sample_rate_Hz, 1000.0);
  EXPECT_EQ(d.delay_samples, 0);
  ASSERT_NE(d.plant.spring_table, nullptr);
  EXPECT_EQ(d.plant.spring_table->table().volume_m3,
            s.setup.active.spring_table->table().volume_m3);
  EXPECT_EQ(s.setup.design_fingerprint.size(), 16u);
}

TEST(DesignSection, PlantOverridesLeaveTheDesignAsItWas) {
  const io::Scenario nominal = load(kRealistic);
  const io::Scenario loaded = load(kRealistic, {{"vehicle.sprung_mass_kg", "450"},
                                                 {"ecu.delay_samples", "2"},
                                                 {"valve.spool_natural_frequency_Hz", "45"},
                                                 {"valve.max_area_m2", "2e-5"}});
  EXPECT_EQ(loaded.setup.active.car.sprung_mass_kg, 450.0);
  EXPECT_EQ(loaded.setup.ecu.delay_samples, 2);
  EXPECT_EQ(loaded.setup.valve_drive.natural_frequency_Hz, 45.0);
  const control::DesignModel& d = *loaded.setup.design;
  EXPECT_EQ(d.plant.car.sprung_mass_kg, 290.0);
  EXPECT_EQ(d.delay_samples, 0);
  EXPECT_EQ(d.spool->natural_frequency_Hz, 60.0);
  EXPECT_EQ(d.plant.valve.max_area_m2, 3e-5);
  EXPECT_EQ(loaded.setup.design_fingerprint, nominal.setup.design_fingerprint);
}

TEST(DesignSection, DesignOverridesChangeTheDesignAlone) {
  const io::Scenario nominal = load(kRealistic);
  const io::Scenario s = load(
      kRealistic, {{"design.vehicle.sprung_mass_kg", "450"}, {"design.ecu.delay_samples", "1"}});
  EXPECT_EQ(s.setup.active.car.sprung_mass_kg, 290.0);
  EXPECT_EQ(s.setup.ecu.delay_samples, 0);
  EXPECT_EQ(s.setup.design->plant.car.sprung_mass_kg, 450.0);
  EXPECT_EQ(s.setup.design->delay_samples, 1);
  EXPECT_NE(s.setup.design_fingerprint, nominal.setup.design_fingerprint);
}

TEST(DesignSection, TheSectionOfTheFileSitsOnThePlantsKeys) {
  const io::Scenario s = load(std::string(kRealistic) +
                               "vehicle: {sprung_mass_kg: 320, unsprung_mass_kg: 50}\n"
                               "design:\n  vehicle:\n    sprung_mass_kg: 300\n"
                               "  valve:\n    spool_dynamics: false\n");
  EXPECT_EQ(s.setup.active.car.sprung_mass_kg, 320.0);
  EXPECT_EQ(s.setup.design->plant.car.sprung_mass_kg, 300.0);
  EXPECT_EQ(s.setup.design->plant.car.unsprung_mass_kg, 50.0);  // the plant's, left out
  EXPECT_FALSE(s.setup.design->spool.has_value());
  EXPECT_TRUE(s.setup.spool_dynamics);
}

TEST(DesignSection, SharedKeysReachBoth) {
  // The preset, the controller and the plant's keys outside the design model.
  const io::Scenario s =
      load("name: t\n",
           {{"preset", "realistic"}, {"controller.type", "skyhook"}, {"valve.dead_band_V", "0.2"}});
  EXPECT_TRUE(s.setup.design->spool.has_value());
  EXPECT_EQ(s.setup.controller.type, "skyhook");
  EXPECT_EQ(s.setup.valve_drive.dead_band_V, 0.2);
  const io::Scenario sampled = load("name: t\n", {{"ecu.sampled", "true"}});
  EXPECT_TRUE(sampled.setup.ecu.sampled);
}

TEST(DesignSection, FingerprintFollowsTheControllersOwnParametersOnly) {
  const std::string lqr = std::string(kRealistic);
  const std::string base = load(lqr).setup.design_fingerprint;
  EXPECT_NE(load(lqr, {{"controller.lqr.travel", "5000"}}).setup.design_fingerprint, base);
  // Another controller's parameters do not change the LQR's design.
  EXPECT_EQ(load(lqr, {{"controller.skyhook.sky_damping_N_s_m", "5000"}}).setup.design_fingerprint,
            base);
  EXPECT_NE(load(lqr, {{"controller.type", "skyhook"}}).setup.design_fingerprint, base);
  // Nor do the plant's alone: the road, the run, the plant's own keys.
  EXPECT_EQ(
      load(lqr, {{"road.type", "flat"}, {"duration_s", "1"}, {"vehicle.damping_N_s_m", "900"}})
          .setup.design_fingerprint,
      base);
}

TEST(DesignSection, BadDesignKeysAreRefusedNamingThem) {
  const std::string realistic(kRealistic);
  EXPECT_EQ(error_of(realistic + "design:\n  vehicle:\n    sprung_mass_kg: -1\n"),
            "s.yaml:5:21: design.vehicle.sprung_mass_kg: value -1 is out of range; accepted "
            "(0, inf) kg");
  EXPECT_EQ(error_of(realistic + "design:\n  vehicel: {sprung_mass_kg: 1}\n"),
            "s.yaml:4:3: design.vehicel: unknown section of the design model (did you mean "
            "'vehicle'?); it has vehicle, air_spring, gas, valve, ecu");
  EXPECT_EQ(error_of(realistic + "design:\n  ecu: {noise_seed: 2}\n"),
            "s.yaml:4:9: design.ecu.noise_seed: not a key of the design model; design.ecu "
            "takes sample_rate_Hz, delay_samples");
  EXPECT_EQ(error_of(realistic + "design: 3\n"),
            "s.yaml:3:9: design: expects a mapping of sections (vehicle, air_spring, gas, "
            "valve, ecu), not 3");
  EXPECT_EQ(error_of(realistic, {{"design.vehicle.sprung_mas", "3"}}),
            "--set design.vehicle.sprung_mas=3: not a key of the design model (did you mean "
            "'sprung_mass_kg'?); design.vehicle takes sprung_mass_kg, unsprung_mass_kg, "
            "damping_N_s_m, tyre_stiffness_N_m, gravity_m_s2");
  EXPECT_EQ(error_of(realistic, {{"design.valve.max_area_m2", "0"}}),
            "--set design.valve.max_area_m2=0: design.valve.max_area_m2: value 0 is out of "
            "range; accepted (0, inf) m^2");
  EXPECT_EQ(error_of(realistic, {{"design", "3"}}).rfind("--set design=3: expected design.", 0),
            0u);
  EXPECT_EQ(error_of(realistic + "design:\n  ecu: {delay_samples: 65}\n"),
            "s.yaml:4:24: design.ecu.delay_samples: value 65 is out of range for a design model; "
            "accepted [0, 64] (the memory of the predictor a designed delay needs)");
}

TEST(DesignSection, AControllerThatCannotBeDesignedIsRefusedAtLoad) {
  // 2000 kg on the 0.0075 m^2 spring: a static pressure of 27 bar, outside the spring's
  // working range, so the design model is refused under its own keys.
  const std::string message = error_of(std::string(kRealistic) + "controller: {type: skyhook}\n",
                                       {{"design.vehicle.sprung_mass_kg", "2000"}});
  EXPECT_NE(message.find("--set design.vehicle.sprung_mass_kg=2000: design.vehicle.sprung_mass_kg: "
                         "value 2000 kg with"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("P0 = Patm + Mb g / A(0) = 27.16 bar"), std::string::npos) << message;
  // The same car as the plant alone is a perturbation the loader accepts.
  EXPECT_NO_THROW(load(std::string(kRealistic) + "controller: {type: skyhook}\n",
                       {{"vehicle.sprung_mass_kg", "450"}}));
}

TEST(DesignSection, ASpringTableThatCannotBeBuiltIsABadValueNamingItsKeys) {
  // The realistic preset's double_convoluted table needs the volume to stay positive over
  // its stroke: a small V0 is bad input (file, line and key), not a failure of the program.
  const std::string realistic(kRealistic);
  const std::string plant = error_of(realistic + "air_spring: {static_volume_m3: 0.0007}\n");
  EXPECT_EQ(plant.rfind("s.yaml:3:32: air_spring.static_volume_m3: the double_convoluted table of "
                        "air_spring.effective_area_m2 = 0.0075 m^2, static_volume_m3 = 0.0007 m^3 "
                        "and table_stroke_m = 0.1 m cannot be built",
                        0),
            0u)
      << plant;
  const std::string design =
      error_of(realistic + "design: {air_spring: {static_volume_m3: 0.0007}}\n");
  EXPECT_NE(design.find("design.air_spring.static_volume_m3: the double_convoluted table"),
            std::string::npos)
      << design;
}

TEST(DesignSection, AnUnknownSectionAnOverrideMadeIsBlamedOnThatOverride) {
  // --set foo.bar=1 makes a section foo the file never had: the message names the --set, not
  // the file.
  EXPECT_EQ(error_of(kRealistic, {{"foo.bar", "1"}}).rfind("--set foo.bar=1: foo: unknown key", 0),
            0u)
      << error_of(kRealistic, {{"foo.bar", "1"}});
}

TEST(DesignSection, LevellingCanBeSwitchedOffWithAnInfiniteTime) {
  for (const char* value : {"inf", ".inf"}) {
    const io::Scenario s = load(kRealistic, {{"controller.levelling_time_s", value}});
    EXPECT_TRUE(std::isinf(s.setup.controller.levelling_time_s)) << value;
  }
  EXPECT_NE(
      error_of(kRealistic, {{"controller.levelling_time_s", "0"}}).find("accepted (0, inf] s"),
      std::string::npos);
}

TEST(DesignSection, AKeyGivenTwiceIsRefusedWhereverItStands) {
  // YAML leaves the copy that counts to the reader: the plant and the design model read one
  // each, so a second section would have perturbed the plant against the design silently.
  const std::string realistic(kRealistic);
  EXPECT_EQ(error_of(realistic + "valve: {max_area_m2: 3e-5}\nvalve: {max_area_m2: 6e-5}\n"),
            "s.yaml:4:1: valve: key given twice in one mapping (first at line 3); give each key "
            "once");
  EXPECT_EQ(error_of(realistic + "vehicle:\n  sprung_mass_kg: 290\n  sprung_mass_kg: 300\n"),
            "s.yaml:5:3: vehicle.sprung_mass_kg: key given twice in one mapping (first at line "
            "4); give each key once");
  EXPECT_EQ(error_of("name: t\npreset: realistic\npreset: thesis\n"),
            "s.yaml:3:1: preset: key given twice in one mapping (first at line 2); give each key "
            "once");
  EXPECT_EQ(error_of(realistic +
                     "design: {ecu: {delay_samples: 1}}\ndesign: {ecu: {delay_samples: 2}}\n"),
            "s.yaml:4:1: design: key given twice in one mapping (first at line 3); give each key "
            "once");
  EXPECT_NE(error_of(realistic, {{"vehicle", "{sprung_mass_kg: 1, sprung_mass_kg: 2}"}})
                .find("vehicle.sprung_mass_kg: key given twice"),
            std::string::npos);
}

}  // namespace
}  // namespace airsusp
