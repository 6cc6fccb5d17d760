#pragma once
/// The figures of one scenario: every quantity of its runs against time, passive and active
/// in one plot when both ran, drawn from the runs' CSV files (see figures.hpp).

#include <filesystem>
#include <string>
#include <vector>

#include "airsusp/io/figures.hpp"
#include "airsusp/sim/simulation.hpp"

namespace airsusp::io {

/// The CSV file of one run, as written by write_trace_csv; its columns are
/// sim::trace_columns(system).
struct RunCsv {
  std::string label;  ///< legend entry, "active" or "passive"
  sim::SuspensionSystem system = sim::SuspensionSystem::kActive;
  std::filesystem::path csv;  ///< absolute, or relative to the working folder of gnuplot
  std::string end_status = "ok";  ///< how the run ended (sim::to_string of its RunStatus)
  double t_end_s = 0.0;           ///< when it ended [s]
};

/// The figures of scenario `scenario_name`, named `<scenario_name>_<quantity>.svg`, titled
/// in words ("Body acceleration — <scenario_name>"), each a curve per run in the order of
/// `runs`:
///   body_accel  body acceleration [m/s²]                      every run
///   travel      suspension travel ζ [m], positive in extension every run
///   tyre_load   dynamic tyre load k_t (road − wheel) [N]      every run
///   road        road height [m]                               once, from the first run
///   pressure    air-spring pressure, absolute [bar]           active runs only (Pa × 1e-5)
///   command     valve command u [V]                           active runs only
///   roll        roll angle [deg]                              only when `has_body_force`
/// A figure with no run to draw (pressure and command of a passive-only scenario) is left
/// out; no runs give no figures. A run whose end_status is not "ok" is marked on every
/// figure by a vertical line at its t_end_s labelled "<label> ended at 0.581 s:
/// actuator_limit". Columns are looked up by name in sim::trace_columns;
/// throws std::logic_error if one is missing there.
std::vector<Figure> scenario_figures(const std::string& scenario_name,
                                     const std::vector<RunCsv>& runs, bool has_body_force);

}  // namespace airsusp::io
