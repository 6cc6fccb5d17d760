#pragma once
/// The schema of a scenario file: every key of the plant, the controllers, the ECU, the
/// solver and the outputs, with its unit, accepted range, description and place in Scenario.
/// The road's and the body forces' keys depend on their type (road.hpp, body_force.hpp).

#include "airsusp/io/scenario.hpp"
#include "field.hpp"

namespace airsusp::io::scenario_detail {

/// The sections and keys of a scenario (the root's fields first: preset, name, ...), bound
/// to their places in Scenario; pressures in bar, the rest in the SI unit its key names.
Section<Scenario> scenario_schema();

}  // namespace airsusp::io::scenario_detail
