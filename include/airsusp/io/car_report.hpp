#pragma once
/// `airsusp check`: a scenario's car described at rest (analysis/car_description) as a short
/// aligned text block for the terminal and as JSON (a stable interface: SI or the unit in
/// each key's name, pressures in bar as in scenario files, null where a figure does not
/// apply).

#include <nlohmann/json.hpp>
#include <string>

#include "airsusp/analysis/car_description.hpp"
#include "airsusp/io/scenario.hpp"

namespace airsusp::io {

/// Describes the car of a validated scenario (analysis::describe_car on its active set-up,
/// its name and runs, the metrics' strokes). Cheap: no simulation.
analysis::CarDescription describe_car(const Scenario& scenario);

/// The description as JSON: scenario, source, preset, the masses, "static" (pressures in bar
/// absolute or gauge, their margins, the spring's area, volume and air), "passive_closed_valve"
/// and "passive_reference" (stiffness parts and the body and wheel modes), "active" (the
/// linearised loop's body-like and wheel-like modes, or why not), "travel" (stroke at rest,
/// road heights and speed) and "warnings" (sentences).
nlohmann::ordered_json car_json(const analysis::CarDescription& description);

/// The description as text: one aligned line a figure, indented by two spaces, each line
/// ending in a newline; the warnings last.
std::string car_text(const analysis::CarDescription& description);

}  // namespace airsusp::io
