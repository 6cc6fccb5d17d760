// Issue 4's promises under the `realistic` preset: a real valve (±5 V, 60 Hz spool), a
// 1 kHz ECU, a tabulated spring and bump stops, and controllers that still beat passive.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "airsusp/experiments/compare.hpp"
#include "airsusp/experiments/valve_sizing.hpp"
#include "airsusp/experiments/thesis_tests.hpp"
#include "airsusp/io/scenario_file.hpp"
#include "airsusp/metrics/run_metrics.hpp"
#include "../support/scratch_dir.hpp"

namespace airsusp {
namespace {

using sim::SuspensionSystem;

std::string thesis_text(const std::string& file) {
  for (const auto& t : experiments::thesis_scenario_texts()) {
    if (file == t.file_name) return t.text;
  }
  return "";
}

sim::RunResult run(const std::string& file, SuspensionSystem system,
                   std::vector<io::Override> overrides) {
  overrides.insert(overrides.begin(), {"preset", "realistic"});
  const auto s = io::load_scenario_text(thesis_text(file), file, ".", overrides);
  return sim::simulate(s.setup_for(system));
}

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}

double max_abs_travel(const metrics::RunMetrics& m) {
  return std::max(m.max_travel_m, -m.min_travel_m);
}

TEST(Realistic, TheBestControllerBeatsPassiveOnTest2WithinTheCommandAndStrokeLimits) {
  const auto passive =
      metrics::compute_metrics(run("test2_bump_5cm.yaml", SuspensionSystem::kPassive, {}));
  for (const char* controller : {"lqr", "limited_backstepping"}) {
    SCOPED_TRACE(controller);
    const auto r =
        run("test2_bump_5cm.yaml", SuspensionSystem::kActive, {{"controller.type", controller}});
    ASSERT_EQ(r.status, sim::RunStatus::kOk) << r.reason;
    // The command never leaves ±5 V: neither what the ECU sends nor what opens the valve.
    EXPECT_LE(max_abs(r.trace.column("u_V")), 5.0 + 1e-12);
    EXPECT_LE(max_abs(r.trace.column("valve_V")), 5.0 + 1e-12);
    const auto a = metrics::compute_metrics(r);
    EXPECT_LT(a.max_abs_body_accel_m_s2, passive.max_abs_body_accel_m_s2);
    EXPECT_LT(*a.weighted_rms_body_accel_m_s2, *passive.weighted_rms_body_accel_m_s2);
    EXPECT_LE(max_abs_travel(a), 1.10 * max_abs_travel(passive));
    std::printf("%s: peak %.3f (passive %.3f) m/s2, a_w %.3f (%.3f), travel %.1f %% of passive\n",
                controller, a.max_abs_body_accel_m_s2, passive.max_abs_body_accel_m_s2,
                *a.weighted_rms_body_accel_m_s2, *passive.weighted_rms_body_accel_m_s2,
                100.0 * max_abs_travel(a) / max_abs_travel(passive));
  }
}

TEST(Realistic, Test3aWithTheThesisSpringRunsToTheEndInsideItsPressureRange) {
  for (const char* controller : {"lqr", "limited_backstepping", "skyhook"}) {
    SCOPED_TRACE(controller);
    const auto r = run("test3a_bump_10cm.yaml", SuspensionSystem::kActive,
                       {{"controller.type", controller}, {"expected_status.active", "ok"}});
    ASSERT_EQ(r.status, sim::RunStatus::kOk) << r.reason;
    EXPECT_DOUBLE_EQ(r.t_end_s, 3.0);
    EXPECT_FALSE(r.pressure_range.first_below_s.has_value());
    EXPECT_FALSE(r.pressure_range.first_above_s.has_value());
    const auto& p = r.trace.column("pressure_Pa_abs");
    EXPECT_GT(*std::min_element(p.begin(), p.end()), 1e5);
    EXPECT_LT(*std::max_element(p.begin(), p.end()), 8e5);
  }
}

TEST(Realistic, TheEcuHoldsItsCommandBetweenSamplesAndTheSpoolLagsIt) {
  const auto r = run("test2_bump_5cm.yaml", SuspensionSystem::kActive,
                     {{"controller.type", "lqr"}, {"output.sample_rate_Hz", "4000"}});
  ASSERT_EQ(r.status, sim::RunStatus::kOk);
  const auto& t = r.trace.column("t_s");
  const auto& u = r.trace.column("u_V");
  const auto& valve = r.trace.column("valve_V");
  int changes_inside = 0, changes_at_samples = 0;
  double lag = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (u[i] == u[i - 1]) continue;
    // Output samples k/4000 s; the ECU's are every fourth of them.
    (i % 4 == 0 ? changes_at_samples : changes_inside) += 1;
  }
  for (std::size_t i = 0; i < t.size(); ++i) lag = std::max(lag, std::fabs(u[i] - valve[i]));
  EXPECT_EQ(changes_inside, 0) << "the command changed between ECU samples";
  EXPECT_GT(changes_at_samples, 100);
  EXPECT_GT(lag, 0.1) << "a 60 Hz spool cannot follow a 1 kHz command exactly";
}

TEST(Realistic, NoiseAndDelayAreDeterministic) {
  const std::vector<io::Override> noisy = {{"controller.type", "lqr"},
                                           {"ecu.noise_position_m", "1e-4"},
                                           {"ecu.noise_velocity_m_s", "1e-3"},
                                           {"ecu.noise_pressure_bar", "0.005"},
                                           {"ecu.delay_samples", "2"}};
  const auto a = run("test2_bump_5cm.yaml", SuspensionSystem::kActive, noisy);
  const auto b = run("test2_bump_5cm.yaml", SuspensionSystem::kActive, noisy);
  auto other = noisy;
  other.push_back({"ecu.noise_seed", "2"});
  const auto c = run("test2_bump_5cm.yaml", SuspensionSystem::kActive, other);
  const auto clean =
      run("test2_bump_5cm.yaml", SuspensionSystem::kActive, {{"controller.type", "lqr"}});
  ASSERT_EQ(a.status, sim::RunStatus::kOk);
  EXPECT_EQ(a.trace.column("u_V"), b.trace.column("u_V"));
  EXPECT_NE(a.trace.column("u_V"), c.trace.column("u_V"));
  EXPECT_NE(a.trace.column("u_V"), clean.trace.column("u_V"));
}

TEST(Realistic, TheThesisPresetIsUnchanged) {
  // The preset only changes the defaults the file starts from.
  const auto s = io::load_scenario_text(thesis_text("test2_bump_5cm.yaml"), "t2");
  EXPECT_FALSE(s.setup.ecu.sampled);
  EXPECT_FALSE(s.setup.valve_drive.saturate);
  EXPECT_EQ(s.setup.active.spring_table, nullptr);
  const auto r = io::load_scenario_text(thesis_text("test2_bump_5cm.yaml"), "t2", ".",
                                        {{"preset", "realistic"}});
  EXPECT_TRUE(r.setup.ecu.sampled);
  EXPECT_TRUE(r.setup.valve_drive.saturate);
  EXPECT_TRUE(r.setup.spool_dynamics);
  EXPECT_NE(r.setup.active.spring_table, nullptr);
  EXPECT_TRUE(r.setup.active.bump_stops.has_value());
  EXPECT_EQ(r.setup.controller.type, "lqr");
}

TEST(Compare, TheBuiltInRoadsGiveOneTableWithImprovementsAndOneNamedScatter) {
  experiments::CompareOptions options;
  options.out_dir = airsusp::test::scratch_root() / "airsusp_compare_test";
  std::filesystem::remove_all(options.out_dir);
  options.controllers = {"lqr"};
  options.iso_duration_s = 1.0;
  options.figures = std::system("gnuplot --version >/dev/null 2>&1") == 0;
  const auto report = experiments::compare(options);
  EXPECT_EQ(report.runs.runs.size(), 16u);  // 8 roads: the passive car and the LQR
  EXPECT_TRUE(report.ended_early.empty());
  EXPECT_NE(report.table_markdown.find("| iso8608_D_90kmh | lqr | ok |"), std::string::npos)
      << report.table_markdown;
  EXPECT_TRUE(std::filesystem::exists(options.out_dir / "compare.csv"));
  // Each improvement is the passive row's figure against the controller's on the same road.
  ASSERT_EQ(report.rows.size(), 16u);
  const auto& passive = report.rows[0];
  const auto& lqr = report.rows[1];
  ASSERT_EQ(passive.road, "test2_bump_5cm");
  ASSERT_EQ(lqr.controller, "lqr");
  EXPECT_NEAR(
      *lqr.weighted_rms_body_accel_improvement_pct,
      100.0 * (1.0 - *lqr.weighted_rms_body_accel_m_s2 / *passive.weighted_rms_body_accel_m_s2),
      1e-12);
  const auto scatter = options.out_dir / "figures" / "comfort_vs_travel.svg";
  EXPECT_EQ(std::filesystem::exists(scatter), options.figures);
  if (options.figures) {
    std::ifstream in(scatter);
    std::stringstream svg;
    svg << in.rdbuf();
    for (const auto& road :
         {"test2_bump_5cm", "test3a_bump_10cm", "iso8608_B_50kmh", "iso8608_D_90kmh"}) {
      EXPECT_NE(svg.str().find(std::string("<text>") + road + "</text>"), std::string::npos)
          << road;
    }
  }
  // The second table: what a_w does not show, with the warnings; the LQR's ordinary activity
  // on these roads is no limit cycle.
  EXPECT_NE(report.table_markdown.find("What a_w does not show"), std::string::npos);
  EXPECT_EQ(report.table_markdown.find("limit cycle of the command"), std::string::npos)
      << report.table_markdown;
  // The third table: the margins of each sampled loop at the nominal car, the preset's
  // default LQR with at least the 6 dB, 40° and 2 ms the robustness issue asks.
  const auto margins = report.table_markdown.find("Stability margins of each sampled loop");
  ASSERT_NE(margins, std::string::npos);
  EXPECT_NE(report.table_markdown.find(
                "| test2_bump_5cm | lqr | stable | 11.1 | unbounded | 65.0 | 6.48 |", margins),
            std::string::npos)
      << report.table_markdown.substr(margins);
  EXPECT_TRUE(std::filesystem::exists(options.out_dir / "compare_margins.csv"));
}

/// The passive car on an ISO 8608 class D road at 90 km/h (3 s, seed 1) lifts its wheel off the
/// road: the contact force in the trace never goes below zero, the time off the road is
/// reported, and a warning says so. With either preset.
TEST(TyreContact, PassiveOnAClassDRoadAt90KmhLeavesTheRoadWithAWarning) {
  for (const char* preset : {"thesis", "realistic"}) {
    SCOPED_TRACE(preset);
    const auto s = io::load_scenario_text(
        "name: d90\nduration_s: 3\nroad: {type: iso8608, road_class: D, speed_m_s: 25, seed: 1}\n",
        "d90", ".", {{"preset", preset}});
    const auto r = sim::simulate(s.setup_for(SuspensionSystem::kPassive));
    ASSERT_EQ(r.status, sim::RunStatus::kOk) << r.reason;
    const auto& contact = r.trace.column("tyre_contact_force_N");
    EXPECT_GE(*std::min_element(contact.begin(), contact.end()), 0.0);
    const auto m = metrics::compute_metrics(
        r, metrics::metrics_context_for(s.setup_for(SuspensionSystem::kPassive)));
    EXPECT_GT(m.time_lost_contact_s, 0.0);
    EXPECT_GT(m.contact_losses, 0);
    ASSERT_FALSE(m.warnings.empty());
    EXPECT_NE(m.warnings.front().find("tyre off the road"), std::string::npos)
        << m.warnings.front();
    std::printf("%s: off the road %.1f ms in %d flights from %.3f s\n", preset,
                1e3 * m.time_lost_contact_s, m.contact_losses, *m.first_contact_loss_s);
  }
}

/// With the supply at 5 bar, below the spring's 5.3 bar peak over the bump, the air that flows
/// through the open supply path goes back into the supply: it is returned, and the vented
/// air is only what left through the venting path; together they are all the air that left
/// the spring. At the default 10 bar nothing returns.
TEST(Realistic, AirFlowsBackIntoASupplyBelowTheSpringsPressure) {
  const auto r = run("test2_bump_5cm.yaml", SuspensionSystem::kActive,
                     {{"controller.type", "lqr"}, {"valve.supply_pressure_bar", "5"}});
  ASSERT_EQ(r.status, sim::RunStatus::kOk) << r.reason;
  const auto m = metrics::compute_metrics(r);
  ASSERT_TRUE(m.air_mass_returned_kg && m.air_mass_vented_kg);
  EXPECT_GT(*m.air_mass_returned_kg, 0.0);
  // Every interval's outflow, by the trapezoid (the flow's sign changes split at its zero).
  const auto& t = r.trace.column("t_s");
  const auto& flow = r.trace.column("mass_flow_kg_s");
  double out = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double a = -flow[i - 1], b = -flow[i], dt = t[i] - t[i - 1];
    if (a >= 0.0 && b >= 0.0)
      out += 0.5 * (a + b) * dt;
    else if (a > 0.0 || b > 0.0)
      out += 0.5 * std::max(a, b) * std::max(a, b) / std::fabs(a - b) * dt;
  }
  EXPECT_NEAR(*m.air_mass_returned_kg + *m.air_mass_vented_kg, out, 1e-12 * out);
  const auto normal = metrics::compute_metrics(
      run("test2_bump_5cm.yaml", SuspensionSystem::kActive, {{"controller.type", "lqr"}}));
  EXPECT_EQ(*normal.air_mass_returned_kg, 0.0);
}

/// A pressure loop far faster than the 60 Hz spool can follow (3000 1/s) turns the skyhook
/// into a relay: its command cycles between the limits at about 47 Hz from the bump on. The
/// detector finds it, and the run says so beside its status.
TEST(Realistic, AFastPressureLoopBehindTheSpoolLimitCycles) {
  const auto r =
      run("test2_bump_5cm.yaml", SuspensionSystem::kActive,
          {{"controller.type", "skyhook"}, {"controller.skyhook.pressure_loop_1_s", "3000"}});
  ASSERT_EQ(r.status, sim::RunStatus::kOk) << r.reason;
  const auto m = metrics::compute_metrics(r);
  ASSERT_TRUE(m.limit_cycle);
  EXPECT_GT(m.limit_cycle->frequency_Hz, 30.0);
  EXPECT_LT(m.limit_cycle->frequency_Hz, 70.0);
  EXPECT_GT(m.limit_cycle->duration_s, 1.5);
  EXPECT_GT(m.limit_cycle->amplitude_V, 4.0);
  ASSERT_FALSE(m.warnings.empty());
  EXPECT_EQ(m.warnings.front().rfind("limit cycle of the command at", 0), 0u);
  EXPECT_FALSE(m.final_window.settled);
  EXPECT_GT(*m.command_reversals_per_s, 50.0);
  // The default loop (60 1/s) does not cycle.
  const auto calm = metrics::compute_metrics(
      run("test2_bump_5cm.yaml", SuspensionSystem::kActive, {{"controller.type", "skyhook"}}));
  EXPECT_FALSE(calm.limit_cycle);
}

TEST(ValveSizing, FindsTheSmallestValveThatHalvesThePeak) {
  experiments::SizingOptions options;
  options.out_dir = airsusp::test::scratch_root() / "airsusp_sizing_test";
  std::filesystem::remove_all(options.out_dir);
  options.controllers = {"lqr"};
  options.points = 3;
  options.max_factor = 16.0;
  options.figures = false;
  const auto report = experiments::size_valve(options);
  ASSERT_EQ(report.results.size(), 1u);
  const auto& r = report.results[0];
  ASSERT_EQ(r.peak_accel_m_s2.size(), 3u);
  // A larger valve gives the law more authority: the peak falls with the area.
  EXPECT_GT(r.peak_accel_m_s2.front(), r.peak_accel_m_s2.back());
  if (r.smallest_area_m2 > 0.0) {
    EXPECT_GE(r.smallest_area_m2, r.area_m2.front());
    EXPECT_LE(r.smallest_area_m2, r.area_m2.back());
  }
  EXPECT_TRUE(std::filesystem::exists(options.out_dir / "sizing.md"));
}

}  // namespace
}  // namespace airsusp

namespace airsusp {
namespace {

TEST(Iso6358Valve, TheEquivalentValveMatchesTheOrificeWhereChokedAndRunsTest2) {
  const auto s = io::load_scenario_text(thesis_text("test2_bump_5cm.yaml"), "t2", ".",
                                        {{"preset", "realistic"}, {"valve.flow_model", "iso6358"}});
  const auto& iso = s.setup.active.valve;
  ASSERT_TRUE(iso.iso6358);
  EXPECT_GT(iso.iso.sonic_conductance_m3_sPa, 0.0);
  physics::ValveParams orifice = iso;
  orifice.iso6358 = false;
  const auto& gas = s.setup.active.gas;
  // Charging from 10 bar into 3 bar and venting 6 bar to 1 bar are both choked.
  for (double u : {2.0, -2.0, 5.0}) {
    const double p = u > 0 ? 3e5 : 6e5;
    EXPECT_NEAR(physics::valve_mass_flow_kg_s(iso, gas, u, p),
                physics::valve_mass_flow_kg_s(orifice, gas, u, p),
                1e-9 * std::fabs(physics::valve_mass_flow_kg_s(orifice, gas, u, p)));
  }
  const auto r = sim::simulate(s.setup_for(SuspensionSystem::kActive));
  EXPECT_EQ(r.status, sim::RunStatus::kOk) << r.reason;
  EXPECT_LE(max_abs(r.trace.column("u_V")), 5.0 + 1e-12);
}

}  // namespace
}  // namespace airsusp
