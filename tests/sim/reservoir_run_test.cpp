// A finite supply reservoir in the loop: it reduces to the thesis' infinite supply when
// large, its pressure follows the air the valve draws, and its compressor switches at the
// pressures of its hysteresis.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "airsusp/io/scenario_file.hpp"
#include "airsusp/metrics/run_metrics.hpp"
#include "airsusp/sim/simulation.hpp"

namespace airsusp {
namespace {

/// Test 2 (the 5 cm bump), active only, with the given extra YAML lines.
io::Scenario test2(const std::string& extra) {
  return io::load_scenario_text("name: reservoir\nsystems: active\n" + extra, "<test>");
}

sim::RunResult run(const io::Scenario& s) {
  return sim::simulate(s.setup_for(sim::SuspensionSystem::kActive));
}

double max_abs_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    worst = std::max(worst, std::fabs(a[i] - b[i]));
  }
  return worst;
}

TEST(Reservoir, AVastReservoirIsTheThesisInfiniteSupply) {
  const sim::RunResult infinite = run(test2(""));
  const sim::RunResult vast = run(
      test2("supply: {reservoir: true, volume_m3: 1.0e4, initial_pressure_bar: 10, cut_in_bar: 1,"
            " cut_out_bar: 11, compressor_flow_g_s: 0}\n"));
  ASSERT_EQ(infinite.status, sim::RunStatus::kOk);
  ASSERT_EQ(vast.status, sim::RunStatus::kOk) << vast.reason;
  ASSERT_TRUE(vast.trace.has("supply_Pa_abs"));
  EXPECT_FALSE(infinite.trace.has("supply_Pa_abs"));
  ASSERT_EQ(vast.trace.rows(), infinite.trace.rows());
  // 10⁴ m³ loses a few Pa for grams of air: the runs agree to the solver's tolerance.
  const auto& supply = vast.trace.column("supply_Pa_abs");
  EXPECT_GT(*std::min_element(supply.begin(), supply.end()), 10.0e5 - 10.0);
  EXPECT_LT(max_abs_difference(vast.trace.column("body_accel_m_s2"),
                               infinite.trace.column("body_accel_m_s2")),
            1e-4);
  EXPECT_LT(max_abs_difference(vast.trace.column("pressure_Pa_abs"),
                               infinite.trace.column("pressure_Pa_abs")),
            1.0);
  EXPECT_TRUE(vast.compressor_switches.empty());
}

TEST(Reservoir, PressureFallsByTheAirDrawnThroughTheSupplyPort) {
  // Realistic preset (sampled LQR, spool, saturation) and a 1 L tank with no compressor.
  const io::Scenario s = test2(
      "preset: realistic\n"
      "supply: {reservoir: true, volume_m3: 0.001, initial_pressure_bar: 10, cut_in_bar: 0.5,"
      " cut_out_bar: 11, compressor_flow_g_s: 0}\n");
  const sim::RunResult r = run(s);
  ASSERT_EQ(r.status, sim::RunStatus::kOk) << r.reason;
  const auto& t = r.trace.column("t_s");
  const auto& flow = r.trace.column("mass_flow_kg_s");
  const auto& opening = r.trace.column("valve_V");
  const auto& supply = r.trace.column("supply_Pa_abs");
  const auto& gas = s.setup.active.gas;
  const double gain = gas.polytropic_exponent * gas.gas_constant_J_kgK * gas.temperature_K / 0.001;
  // P_r(t) = P_r(0) − (k R T / V_r) ∫ ṁ_supply dt, with ṁ_supply = ṁ while u > 0.
  double drawn_kg = 0.0;
  double worst_Pa = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double a = opening[i - 1] > 0.0 ? flow[i - 1] : 0.0;
    const double b = opening[i] > 0.0 ? flow[i] : 0.0;
    drawn_kg += 0.5 * (a + b) * (t[i] - t[i - 1]);
    worst_Pa = std::max(worst_Pa, std::fabs(supply[i] - (10.0e5 - gain * drawn_kg)));
  }
  const double drop_Pa = supply.front() - *std::min_element(supply.begin(), supply.end());
  EXPECT_GT(drop_Pa, 1000.0) << "the bump must draw a measurable amount of air";
  // The trapezoid on the 1 kHz grid against the solver's exact integral: within 1 %.
  EXPECT_LT(worst_Pa, 0.01 * drop_Pa) << "drop " << drop_Pa << " Pa";
  const metrics::RunMetrics m = metrics::compute_metrics(r);
  ASSERT_TRUE(m.supply_min_bar.has_value());
  EXPECT_NEAR(*m.supply_min_bar, (supply.front() - drop_Pa) / 1e5, 1e-12);
  EXPECT_EQ(*m.compressor_on_s, 0.0);
  EXPECT_LE(*m.u_max_V, 5.0);
}

TEST(Reservoir, CompressorSwitchesAtCutInAndCutOut) {
  // A 2 L tank that the bump drains below cut-in; the compressor refills it to cut-out.
  const io::Scenario s = test2(
      "preset: realistic\n"
      "supply: {reservoir: true, volume_m3: 0.002, initial_pressure_bar: 10,"
      " cut_in_bar: 9.9, cut_out_bar: 10, compressor_flow_g_s: 4}\n");
  const sim::RunResult r = run(s);
  ASSERT_EQ(r.status, sim::RunStatus::kOk) << r.reason;
  ASSERT_GE(r.compressor_switches.size(), 2u);
  bool on = false;
  for (const auto& sw : r.compressor_switches) {
    EXPECT_NE(sw.on, on) << "switches alternate, at t = " << sw.t_s;
    on = sw.on;
    const double threshold = sw.on ? 9.9e5 : 10.0e5;
    std::printf("compressor %s at t = %.4f s, P_r = %.6f bar\n", sw.on ? "on" : "off", sw.t_s,
                sw.supply_pressure_Pa / 1e5);
    EXPECT_NEAR(sw.supply_pressure_Pa, threshold, 1e-3) << "at t = " << sw.t_s;
  }
  // Between the switches the trace shows the compressor's state, and the pressure never
  // exceeds cut-out.
  const auto& t = r.trace.column("t_s");
  const auto& running = r.trace.column("compressor_on");
  const auto& supply = r.trace.column("supply_Pa_abs");
  double on_grid_s = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) on_grid_s += running[i] * (t[i] - t[i - 1]);
  const metrics::RunMetrics m = metrics::compute_metrics(r);
  EXPECT_GT(*m.compressor_on_s, 0.0);
  EXPECT_NEAR(on_grid_s, *m.compressor_on_s, 2e-3 * static_cast<double>(r.compressor_switches.size()));
  EXPECT_LE(*std::max_element(supply.begin(), supply.end()), 10.0e5 + 1e-3);
}

TEST(Reservoir, AnEmptyingReservoirLimitsTheActiveCar) {
  // Started below the spring's peak demand, a tank without a compressor cannot lift the
  // body back: the run reports where the charge became impossible, or the law copes.
  const io::Scenario low = test2(
      "preset: realistic\n"
      "supply: {reservoir: true, volume_m3: 0.0005, initial_pressure_bar: 5.5, cut_in_bar: 0.5,"
      " cut_out_bar: 11, compressor_flow_g_s: 0}\n");
  const io::Scenario full = test2("preset: realistic\n");
  const metrics::RunMetrics weak = metrics::compute_metrics(run(low));
  const metrics::RunMetrics strong = metrics::compute_metrics(run(full));
  // Less supply pressure moves less air in: the body's peak acceleration is no better.
  EXPECT_GE(weak.max_abs_body_accel_m_s2, strong.max_abs_body_accel_m_s2 - 1e-9);
  EXPECT_LT(*weak.air_mass_used_kg, *strong.air_mass_used_kg);
}

TEST(ReservoirScenario, CutOutMustExceedCutIn) {
  try {
    test2("supply: {reservoir: true, cut_in_bar: 10, cut_out_bar: 9}\n");
    FAIL() << "no error";
  } catch (const io::ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("supply.cut_out_bar"), std::string::npos) << what;
    EXPECT_NE(what.find("cut_out_bar > cut_in_bar [bar]"), std::string::npos) << what;
    EXPECT_NE(what.find("<test>"), std::string::npos) << what;
  }
}

TEST(ReservoirScenario, OffByDefaultAndReadInSIWhenOn) {
  EXPECT_FALSE(test2("").setup.reservoir.has_value());
  const io::Scenario s = test2(
      "supply: {reservoir: true, volume_m3: 0.004, initial_pressure_bar: 12, cut_in_bar: 11,"
      " cut_out_bar: 12.5, compressor_flow_g_s: 0.8}\n");
  ASSERT_TRUE(s.setup.reservoir.has_value());
  EXPECT_DOUBLE_EQ(s.setup.reservoir->volume_m3, 0.004);
  EXPECT_DOUBLE_EQ(s.setup.reservoir->initial_pressure_Pa, 12.0e5);
  EXPECT_DOUBLE_EQ(s.setup.reservoir->cut_in_Pa, 11.0e5);
  EXPECT_DOUBLE_EQ(s.setup.reservoir->cut_out_Pa, 12.5e5);
  EXPECT_DOUBLE_EQ(s.setup.reservoir->compressor_flow_kg_s, 0.8e-3);
}

}  // namespace
}  // namespace airsusp
