// summary.json and summary.md: the figures of issue items 5–7 under their keys, and the
// warnings of a run beside how it ended.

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

}  // namespace
}  // namespace airsusp::io
