#pragma once
/// The defaults a scenario starts from: the thesis' test 2, and the presets over it.

#include <string>

#include "airsusp/io/scenario.hpp"

namespace airsusp::io::scenario_detail {

/// The `realistic` preset (issue 4): a real valve (±5 V, 60 Hz spool with damping 0.7), a
/// 1 kHz ECU with zero-order hold, a height-dependent air spring, bump stops at ±0.1 m, and
/// the controller that beats the passive car on test 2 within 110 % of its stroke (LQR;
/// docs/controllers.md).
void apply_preset(Scenario& s, const std::string& preset);

/// The thesis' test 2 as a scenario.
Scenario default_scenario();

}  // namespace airsusp::io::scenario_detail
