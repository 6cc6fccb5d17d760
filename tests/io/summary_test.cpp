// summary.json and summary.md: the figures under their keys, the warnings of a run beside
// how it ended, what produced them, and no comfort verdict for a run that ended early.

#include "airsusp/io/summary.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace airsusp::io {
namespace {

SummaryEntry active_entry() {
  SummaryEntry e;
  e.test = "t";
  e.description = "d";
  e.system = "active";
  e.expected_status = "ok";
  metrics::RunMetrics& m = e.metrics;
  m.status = "ok";
  m.t_end_s = 3.0;
  m.time_lost_contact_s = 0.025;
  m.contact_losses = 3;
  m.first_contact_loss_s = 1.31;
  m.time_saturated_s = 0.31;
  m.command_reversals_per_s = 12.5;
  m.limit_cycle = metrics::LimitCycle{0.9, 2.1, 52.0, 4.5};
  m.air_mass_used_kg = 3e-3;
  m.air_mass_returned_kg = 1e-4;
  m.air_mass_vented_kg = 2e-3;
  m.air_mass_from_atmosphere_kg = 0.0;
  m.rms_body_accel_above_20Hz_m_s2 = 0.05;
  m.final_window = {1.5, 0.3, 5.0, false};
  m.u_min_V = -5.0;
  m.u_max_V = 5.0;
  m.p_min_bar = 3.0;
  m.p_max_bar = 5.0;
  m.warnings = {"limit cycle of the command at 52 Hz from 0.90 s (2.10 s, ±4.5 V)",
                "tyre off the road for 12 ms from 1.31 s (3 times, 25 ms in all)",
                "a | in a warning"};
  return e;
}

TEST(SummaryJson, CarriesTheNewFiguresUnderTheirKeys) {
  const auto j = summary_json({active_entry()})["t/active"];
  EXPECT_EQ(j["warnings"].size(), 3u);
  EXPECT_EQ(j["warnings"][0], "limit cycle of the command at 52 Hz from 0.90 s (2.10 s, ±4.5 V)");
  EXPECT_EQ(j["time_lost_contact_s"], 0.025);
  EXPECT_EQ(j["contact_losses"], 3);
  EXPECT_EQ(j["first_contact_loss_s"], 1.31);
  EXPECT_EQ(j["command_reversals_per_s"], 12.5);
  EXPECT_EQ(j["limit_cycle"]["frequency_Hz"], 52.0);
  EXPECT_EQ(j["limit_cycle"]["from_s"], 0.9);
  EXPECT_EQ(j["air_mass_returned_kg"], 1e-4);
  EXPECT_EQ(j["air_mass_vented_kg"], 2e-3);
  EXPECT_EQ(j["air_mass_from_atmosphere_kg"], 0.0);
  EXPECT_EQ(j["rms_body_accel_above_20Hz_m_s2"], 0.05);
  EXPECT_EQ(j["final_window"]["window_s"], 1.5);
  EXPECT_EQ(j["final_window"]["rms_body_accel_m_s2"], 0.3);
  EXPECT_EQ(j["final_window"]["max_abs_u_V"], 5.0);
  EXPECT_EQ(j["final_window"]["settled"], false);
  // A run without a limit cycle or a loss: null and empty, not absent.
  SummaryEntry calm = active_entry();
  calm.metrics.limit_cycle.reset();
  calm.metrics.first_contact_loss_s.reset();
  calm.metrics.warnings.clear();
  const auto c = summary_json({calm})["t/active"];
  EXPECT_TRUE(c["limit_cycle"].is_null());
  EXPECT_TRUE(c["first_contact_loss_s"].is_null());
  EXPECT_TRUE(c["warnings"].is_array());
  EXPECT_TRUE(c["warnings"].empty());
}

TEST(SummaryMarkdown, ShowsTheWarningsBesideHowTheRunEnded) {
  const std::string md = summary_markdown({active_entry()});
  EXPECT_NE(md.find("| end (active) | ok at t = 3.0000 s; warning: limit cycle of the command at "
                    "52 Hz from 0.90 s (2.10 s, ±4.5 V); tyre off the road for 12 ms from 1.31 s "
                    "(3 times, 25 ms in all); a \\| in a warning | | |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| tyre contact losses | – | 3 (first at 1.310 s) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| air mass returned to the supply | – | 0.100 g |"), std::string::npos);
  EXPECT_NE(md.find("| command reversals | – | 12.5 /s |"), std::string::npos);
  EXPECT_NE(md.find("| max \\|u\\| over the final 1.5 s | – | 5.00 V |"), std::string::npos) << md;
  SummaryEntry calm = active_entry();
  calm.metrics.warnings.clear();
  EXPECT_NE(summary_markdown({calm}).find("| end (active) | ok at t = 3.0000 s | | |"),
            std::string::npos);
}

SummaryEntry passive_entry() {
  SummaryEntry e;
  e.test = "t";
  e.description = "d";
  e.system = "passive";
  e.expected_status = "ok";
  e.metrics.status = "ok";
  e.metrics.t_end_s = 3.0;
  e.metrics.weighted_rms_body_accel_m_s2 = 1.322;
  e.metrics.vdv_m_s1_75 = 3.421;
  e.metrics.crest_factor = 4.94;
  e.metrics.comfort_band = "very uncomfortable";
  e.preset = "thesis";
  e.controller = "passive";
  e.overrides = {"air_spring.effective_area_m2=0.021"};
  return e;
}

/// The active run of test 3a with A = 0.021 m²: collapsed at 0.572 s.
SummaryEntry collapsed_entry() {
  SummaryEntry e = active_entry();
  e.metrics.status = "non_physical_state";
  e.metrics.reason = "air spring collapsed";
  e.metrics.t_end_s = 0.5719615872;
  e.metrics.warnings.clear();
  e.preset = "thesis";
  e.controller = "backstepping";
  e.overrides = {"air_spring.effective_area_m2=0.021"};
  return e;
}

TEST(SummaryJson, ProvenanceComesLastAndEveryRunKeepsItsPlace) {
  Provenance p;
  p.command_line = "airsusp run a.yaml --set 'x=it'\''s'";
  const auto runs = summary_json({passive_entry(), collapsed_entry()});
  const auto doc = summary_document({passive_entry(), collapsed_entry()}, p);
  std::vector<std::string> keys;
  for (const auto& [key, value] : doc.items()) keys.push_back(key);
  EXPECT_EQ(keys, (std::vector<std::string>{"t/passive", "t/active", "provenance"}));
  EXPECT_EQ(doc["t/passive"], runs["t/passive"]);
  EXPECT_EQ(doc["t/active"], runs["t/active"]);
  EXPECT_EQ(doc["provenance"]["airsusp_version"], library_version());
  EXPECT_EQ(doc["provenance"]["command_line"], p.command_line);
  EXPECT_TRUE(summary_document({}, Provenance{})["provenance"]["command_line"].is_null());
  // The new keys of a run come after every earlier one.
  const auto& a = doc["t/active"];
  std::vector<std::string> run_keys;
  for (const auto& [key, value] : a.items()) run_keys.push_back(key);
  const std::vector<std::string> last(run_keys.end() - 4, run_keys.end());
  EXPECT_EQ(last, (std::vector<std::string>{"complete", "preset", "controller", "overrides"}));
  EXPECT_EQ(run_keys.front(), "status");
  EXPECT_EQ(a["preset"], "thesis");
  EXPECT_EQ(a["controller"], "backstepping");
  EXPECT_EQ(a["overrides"], nlohmann::ordered_json::array({"air_spring.effective_area_m2=0.021"}));
}

TEST(SummaryJson, NoComfortBandForARunThatEndedEarly) {
  const auto j = summary_json({passive_entry(), collapsed_entry()});
  EXPECT_EQ(j["t/passive"]["complete"], true);
  EXPECT_EQ(j["t/passive"]["comfort_band"], "very uncomfortable");
  const auto& a = j["t/active"];
  EXPECT_EQ(a["complete"], false);
  for (const char* key :
       {"comfort_band", "weighted_rms_body_accel_m_s2", "crest_factor", "vdv_m_s1_75"}) {
    EXPECT_TRUE(a[key].is_null()) << key;
  }
}

TEST(SummaryMarkdown, NoComfortFiguresForARunThatEndedEarly) {
  const std::string md = summary_markdown({passive_entry(), collapsed_entry()});
  const std::string ended = "— (ended at 0.572 s: non_physical_state)";
  EXPECT_NE(md.find("| comfort band (ISO 2631-1) | very uncomfortable | " + ended + " |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| weighted RMS body acceleration a_w (ISO 2631-1 Wk) | 1.322 m/s² | " + ended +
                    " | n/a |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| vibration dose value VDV | 3.421 m/s^1.75 | " + ended + " | n/a |"),
            std::string::npos);
  EXPECT_NE(md.find("| crest factor of a_w | 4.94 | " + ended + " |  |"), std::string::npos);
  EXPECT_EQ(md.find("not uncomfortable"), std::string::npos);
}

TEST(SummaryMarkdown, SaysWhatProducedItOnlyWhenGivenAProvenance) {
  const std::vector<SummaryEntry> entries = {passive_entry(), collapsed_entry()};
  Provenance p;
  p.airsusp_version = "9.8.7";
  p.command_line = "airsusp run a.yaml --out 'my out'";
  const std::string md = summary_markdown(entries, &p);
  EXPECT_EQ(md.rfind("# airsusp results\n\nWritten by airsusp 9.8.7: `airsusp run a.yaml --out "
                     "'my out'`.\n\n",
                     0),
            0u)
      << md;
  const std::string plain = summary_markdown(entries);
  EXPECT_EQ(plain.find("Written by"), std::string::npos);
  // Apart from that line the two are the same text.
  const std::string line = "Written by airsusp 9.8.7: `airsusp run a.yaml --out 'my out'`.\n\n";
  std::string without = md;
  without.erase(without.find(line), line.size());
  EXPECT_EQ(without, plain);
  // The set-up of the test's runs, in words.
  EXPECT_NE(plain.find("\nPreset thesis; controller backstepping (active run); overrides: "
                       "air_spring.effective_area_m2=0.021.\n"),
            std::string::npos)
      << plain;
  Provenance code;
  code.airsusp_version = "1";
  code.command_line = "airsusp run `x`.yaml";
  EXPECT_EQ(provenance_sentence(code), "Written by airsusp 1: `` airsusp run `x`.yaml ``.");
}

}  // namespace
}  // namespace airsusp::io
