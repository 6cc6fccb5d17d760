#pragma once
// Test 2 (the 5 cm bump) as the benchmarks' workload: its scenario under either preset,
// and the states of one run at the 1 kHz output samples, to feed a right-hand side, a
// Jacobian or a controller a different, realistic state at each iteration.

#include <stdexcept>
#include <string>
#include <vector>

#include "airsusp/experiments/thesis_tests.hpp"
#include "airsusp/io/scenario_file.hpp"
#include "airsusp/sim/simulation.hpp"

namespace airsusp::bench {

/// Test 2's scenario with `overrides` (e.g. {"preset", "realistic"}).
inline io::Scenario test2_scenario(const std::vector<io::Override>& overrides = {}) {
  for (const auto& t : experiments::thesis_scenario_texts()) {
    if (std::string(t.file_name) == "test2_bump_5cm.yaml") {
      return io::load_scenario_text(t.text, t.file_name, ".", overrides);
    }
  }
  throw std::runtime_error("test2_bump_5cm.yaml is not built in");
}

/// One active run's samples: the plant state x1..x4, P, the filter x̄3, the valve's opening
/// (the spool position, clipped) [V] and its rate [V/s] by differences.
struct TraceStates {
  std::vector<physics::ActiveState> plant;
  std::vector<double> filter_m;
  std::vector<double> valve_V;
  std::vector<double> valve_rate_V_s;
  std::size_t size() const { return plant.size(); }
};

inline TraceStates trace_states(const sim::RunResult& run) {
  const sim::Trace& trace = run.trace;
  const char* names[5] = {"body_m", "body_vel_m_s", "wheel_m", "wheel_vel_m_s", "pressure_Pa_abs"};
  TraceStates s;
  s.plant.resize(trace.rows());
  for (std::size_t c = 0; c < 5; ++c) {
    const auto& column = trace.column(names[c]);
    for (std::size_t k = 0; k < s.plant.size(); ++k) s.plant[k][c] = column[k];
  }
  s.filter_m = trace.column("filter_m");
  s.valve_V = trace.column("valve_V");
  const auto& t = trace.column("t_s");
  s.valve_rate_V_s.assign(s.valve_V.size(), 0.0);
  for (std::size_t k = 1; k < s.valve_V.size(); ++k) {
    s.valve_rate_V_s[k] = (s.valve_V[k] - s.valve_V[k - 1]) / (t[k] - t[k - 1]);
  }
  return s;
}

}  // namespace airsusp::bench
