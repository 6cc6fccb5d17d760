#include "preset.hpp"

namespace airsusp::io::scenario_detail {

void apply_preset(Scenario& s, const std::string& preset) {
  s.preset = preset;
  if (preset != "realistic") return;
  s.setup.valve_drive.saturate = true;
  s.setup.valve_drive.max_command_V = s.setup.active.valve.max_command_V;
  s.setup.valve_drive.natural_frequency_Hz = 60.0;
  s.setup.valve_drive.damping_ratio = 0.7;
  s.setup.spool_dynamics = true;
  s.setup.ecu.sampled = true;
  s.setup.ecu.sample_rate_Hz = 1000.0;
  s.spring_characteristic = "double_convoluted";
  s.bump_stops_enabled = true;
  s.setup.controller.type = "lqr";
}

Scenario default_scenario() {
  Scenario s;
  s.name = "test2_bump_5cm";
  s.description = "";  // said of the road when the file gives none
  s.setup.duration_s = 3.0;
  return s;
}

}  // namespace airsusp::io::scenario_detail
