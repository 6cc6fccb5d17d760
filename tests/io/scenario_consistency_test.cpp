// Values each valid alone that do not fit together: refused when the scenario loads, the
// message naming every key involved with its value and what would be accepted (issue of the
// hardening: 5000 kg on the thesis spring, a supply below the static pressure, 1e308 m², a
// trace that would not fit in memory, text that is not UTF-8).

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "airsusp/io/scenario_file.hpp"

namespace airsusp {
namespace {

std::string error_of(const std::string& yaml, const std::vector<io::Override>& overrides = {}) {
  try {
    io::load_scenario_text(yaml, "x.yaml", ".", overrides);
  } catch (const io::ScenarioError& e) {
    return e.what();
  }
  return "";
}

void expect_all(const std::string& message, const std::vector<std::string>& parts) {
  ASSERT_FALSE(message.empty()) << "the scenario loaded";
  for (const std::string& p : parts)
    EXPECT_NE(message.find(p), std::string::npos) << p << "\n" << message;
}

TEST(ScenarioConsistency, AHeavyCarOnTheThesisSpringIsRefusedNamingMassAreaAndRange) {
  // 5000 kg on 0.0075 m²: P0 = 1 + 5000 · 9.81 / 0.0075 Pa = 66.4 bar, above the 8 bar range.
  const std::string e = error_of("vehicle: {sprung_mass_kg: 5000}\n");
  expect_all(e, {"x.yaml:1:", "vehicle.sprung_mass_kg: value 5000 kg with",
                 "air_spring.effective_area_m2 = 0.0075 m^2", "66.4 bar",
                 "air_spring.max_pressure_bar = 8 bar", "above", "accepted"});
  // The accepted mass follows from the range: Mb < (8 − 1) bar · 0.0075 m² / 9.81 = 535.17 kg.
  EXPECT_NE(e.find("vehicle.sprung_mass_kg in (0, 535.2) kg"), std::string::npos) << e;
}

TEST(ScenarioConsistency, TheRealisticPresetRefusesTheHeavyCarToo) {
  const std::string e = error_of("preset: realistic\nvehicle: {sprung_mass_kg: 5000}\n");
  expect_all(e, {"vehicle.sprung_mass_kg", "static pressure", "working range"});
}

TEST(ScenarioConsistency, ASupplyBelowTheStaticPressureIsRefusedNamingBoth) {
  // The thesis car's P0 = 1 + 290 · 9.81 / 0.0075 Pa = 4.793 bar.
  const std::string e = error_of("name: x\n", {{"valve.supply_pressure_bar", "1.5"}});
  expect_all(
      e, {"--set valve.supply_pressure_bar=1.5: valve.supply_pressure_bar: value 1.5 bar", "4.793",
          "vehicle.sprung_mass_kg = 290 kg", "accepted valve.supply_pressure_bar > 4.793 bar"});
}

TEST(ScenarioConsistency, AReservoirThatStopsBelowTheStaticPressureIsRefused) {
  const std::string e = error_of(
      "supply: {reservoir: true, cut_in_bar: 3, cut_out_bar: 4, initial_pressure_bar: 4}\n");
  expect_all(e, {"supply.cut_out_bar: value 4 bar", "4.793", "compressor"});
}

TEST(ScenarioConsistency, AHugeAreaGivesNoStaticPressureAndIsRefusedBeforeAnyNaN) {
  // Mb g / A vanishes beside Patm: the spring would carry nothing (and the law divides by
  // P0 − Patm, which gave "venting needs -nan g/s").
  const std::string e = error_of("air_spring: {effective_area_m2: 1e308}\n");
  expect_all(
      e, {"air_spring.effective_area_m2", "1e+308", "not above", "air_spring.min_pressure_bar"});
  EXPECT_EQ(e.find("nan"), std::string::npos) << e;
}

TEST(ScenarioConsistency, AHugeMassIsRefusedAtLoadNamingTheKey) {
  const std::string e = error_of("name: x\n", {{"vehicle.sprung_mass_kg", "1e308"}});
  expect_all(e, {"--set vehicle.sprung_mass_kg=1e308", "vehicle.sprung_mass_kg", "accepted"});
  EXPECT_EQ(e.find("MetricsContext"), std::string::npos) << e;
}

TEST(ScenarioConsistency, APassiveOnlyRunOfAHeavyCarIsNotJudgedByTheAirSpring) {
  EXPECT_EQ(error_of("systems: passive\nvehicle: {sprung_mass_kg: 5000}\n"), "");
}

TEST(ScenarioConsistency, TheDesignModelIsCheckedUnderItsOwnPrefix) {
  const std::string e = error_of("design: {vehicle: {sprung_mass_kg: 5000}}\n");
  expect_all(e, {"design.vehicle.sprung_mass_kg", "static pressure"});
}

TEST(ScenarioConsistency, ATraceThatWouldNotFitInMemoryIsRefusedWithItsSize) {
  // 1e6 s at 1 MHz: 1e12 rows per system, far beyond the default 2048 MiB.
  const std::string e = error_of("duration_s: 1e6\noutput: {sample_rate_Hz: 1e6}\n");
  expect_all(e, {"duration_s: value 1000000 s with output.sample_rate_Hz = 1000000 Hz and "
                 "output.max_trace_MiB = 2048 MiB",
                 "1e+12 trace rows", "accepted"});
  // The limit is a key: raised, the same scenario is allowed as far as the memory goes.
  EXPECT_EQ(error_of("duration_s: 100\noutput: {sample_rate_Hz: 1000}\n"), "");
  EXPECT_NE(error_of("duration_s: 100\noutput: {sample_rate_Hz: 1000, max_trace_MiB: 1}\n"), "");
}

TEST(ScenarioConsistency, TextThatIsNotUtf8IsRefusedAtItsLineAndColumn) {
  const std::string e = error_of("name: x\ndescription: \"caf\xff\"\n");
  expect_all(e, {"x.yaml:2:18", "0xFF", "UTF-8"});
  // Overlong forms and surrogates are not UTF-8 either; proper multi-byte text is.
  EXPECT_NE(error_of("description: \"\xc0\xaf\"\n"), "");
  EXPECT_NE(error_of("description: \"\xed\xa0\x80\"\n"), "");
  EXPECT_EQ(error_of("description: \"Fahrbahn \xc3\xbc \xe2\x82\xac \xf0\x9f\x9a\x97\"\n"), "");
}

TEST(ScenarioConsistency, AnOverrideThatIsNotUtf8IsBlamedOnTheSetWithoutItsBadBytes) {
  const std::string e = error_of("name: x\n", {{"description", "ab\xfe"}});
  expect_all(e, {"--set description=ab...", "0xFE", "UTF-8"});
  EXPECT_EQ(e.find('\xfe'), std::string::npos);
}

TEST(ScenarioConsistency, NestingDeeperThanTheParserTakesIsSaidSoNotBadFile) {
  const std::string deep = "vehicle: " + std::string(10000, '[') + std::string(10000, ']') + "\n";
  const std::string e = error_of(deep);
  EXPECT_NE(e.find("levels deep is more than the parser takes"), std::string::npos) << e;
  EXPECT_EQ(e.find("bad file"), std::string::npos) << e;
  EXPECT_EQ(e.rfind("x.yaml:1:", 0), 0u) << e;
}

TEST(ScenarioConsistency, AliasesAreRefusedBeforeTheirExpansionCanCostAnything) {
  // Nine levels of ten aliases each stand for 10^9 nodes: walking them took minutes.
  std::string yaml;
  std::string previous;
  for (char level = 'a'; level <= 'i'; ++level) {
    std::string items;
    for (int k = 0; k < 10; ++k)
      items += (k ? ", " : "") + (previous.empty() ? "x" : "*" + previous);
    yaml += std::string(1, level) + ": &" + level + " [" + items + "]\n";
    previous = std::string(1, level);
  }
  const std::string e = error_of(yaml);
  EXPECT_EQ(e.rfind("x.yaml:2:8: a YAML alias (*name) is not accepted", 0), 0u) << e;
  const std::string set = error_of("name: x\n", {{"description", "[&a [x], *a]"}});
  EXPECT_EQ(set.rfind("--set description=...: a YAML alias", 0), 0u) << set;
}

TEST(ScenarioConsistency, ASecondDocumentIsRefusedNotIgnored) {
  const std::string e = error_of("---\n---\nname: b\nduration_s: -1\n");
  EXPECT_NE(e.find("holds more than one YAML document"), std::string::npos) << e;
}

TEST(ScenarioConsistency, ControlCharactersAreRefusedAtTheirPlace) {
  EXPECT_EQ(
      error_of(std::string("name: a\0b\n", 10)).rfind("x.yaml:1:8: control character 0x00", 0), 0u);
  EXPECT_NE(error_of("description: \"\x1b[31mred\"\n").find("control character 0x1B"),
            std::string::npos);
  EXPECT_EQ(error_of("description: \"tab\there\"\n"), "");
}

TEST(ScenarioConsistency, ANameMustBeShortAndVisibleAsTheFilesItNames) {
  for (const std::string& name :
       {std::string(".hidden"), std::string("-rf"), std::string(101, 'a')}) {
    EXPECT_NE(
        error_of("name: x\n", {{"name", name}}).find("is not a plain name; accepted 1 to 100"),
        std::string::npos)
        << name;
  }
  EXPECT_EQ(error_of("name: x\n", {{"name", std::string(100, 'a')}}), "");
}

TEST(ScenarioConsistency, ADurationWithoutAnOutputSampleIsRefused) {
  const std::string e = error_of("name: x\n", {{"duration_s", "1e-300"}});
  EXPECT_NE(e.find("gives no output sample after t = 0; accepted duration_s >= 1 / "
                   "sample_rate_Hz = 0.001 s"),
            std::string::npos)
      << e;
}

}  // namespace
}  // namespace airsusp
