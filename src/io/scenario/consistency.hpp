#pragma once
/// Checks of values each valid alone that do not fit together, refused at load naming every
/// key involved with its value: the name, the supply above the atmosphere, the spring's
/// working range, what needs a sampled ECU, the static equilibrium the run starts from and
/// the memory its traces take.

#include <string>

#include "airsusp/io/scenario.hpp"
#include "reader.hpp"

namespace airsusp::io::scenario_detail {

/// The name names files; the supply is above the atmosphere; the spring's range is a range;
/// the sampled laws and the spool's lag have a sampled ECU; a design model's delay fits its
/// predictor. `prefix` is "design." for the design model, empty for the plant.
void check_key_combinations(const Reader& reader, const Scenario& scenario,
                            const std::string& prefix);

/// The static equilibrium the run starts from: the air spring carries the body at its
/// static height, P0 = Patm + Mb g / A(0), within the spring's working range and below the
/// supply that fills it (when the active system runs); the static wheel load is finite.
void check_static_equilibrium(const Reader& reader, const Scenario& s, bool active_runs);

/// The traces a run holds: duration x output rate rows of every system, 8 bytes a value.
void check_trace_memory(const Reader& reader, const Scenario& s);

}  // namespace airsusp::io::scenario_detail
