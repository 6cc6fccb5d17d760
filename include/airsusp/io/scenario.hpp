#pragma once
/// A scenario: one vehicle, road and controller set-up, run for one or both systems, with
/// what its file said (name, description, source, the keys the plant is built from).

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "airsusp/sim/simulation.hpp"

namespace airsusp::metrics {
struct MetricsContext;
}  // namespace airsusp::metrics

namespace airsusp::io {

struct Scenario {
  std::string preset = "thesis";  ///< "thesis" or "realistic": the defaults the file starts from
  std::string name;               ///< names the outputs; [A-Za-z0-9_.-]+
  std::string description;        ///< one line for tables
  bool description_given = true;  ///< false: said of the road by the loader (none in the file)
  std::string source;             ///< the file (or "<text>") it was read from
  std::vector<sim::SuspensionSystem> systems{sim::SuspensionSystem::kActive,
                                             sim::SuspensionSystem::kPassive};
  /// The end each run is expected to reach; a diagnosed limit can be expected.
  std::map<sim::SuspensionSystem, sim::RunStatus> expected{
      {sim::SuspensionSystem::kActive, sim::RunStatus::kOk},
      {sim::SuspensionSystem::kPassive, sim::RunStatus::kOk}};
  sim::RunSetup setup;                ///< `system` is set per run
  double stroke_extension_m = 0.1;    ///< available stroke in extension, for metrics
  double stroke_compression_m = 0.1;  ///< available stroke in compression, for metrics
  bool figures = true;                ///< draw per-run figures
  /// Largest memory the traces of one scenario may take (every system's, 8 bytes a value)
  /// [MiB]; a longer or denser run is refused at load with the size it would need.
  double max_trace_MiB = 2048.0;
  // What the file said of the air spring's characteristic and the bump stops; the plant's
  // parameters in `setup` are built from these.
  std::string spring_characteristic = "constant";
  std::string spring_table_file;
  double spring_table_stroke_m = 0.1;
  bool bump_stops_enabled = false;
  physics::BumpStopParams bump_stops;
  // What the file said of the supply; setup.reservoir is set from these when enabled.
  bool reservoir_enabled = false;
  physics::ReservoirParams reservoir;

  // What the loader read of the road, the body forces and the design section, as YAML
  // with every key (file names absolute), for the scenario as run (scenario.resolved.yaml).
  std::string resolved_road_yaml;
  std::string resolved_design_yaml;
  std::string base_dir;  ///< absolute folder the file's relative paths are relative to

  sim::RunSetup setup_for(sim::SuspensionSystem system) const {
    sim::RunSetup s = setup;
    s.system = system;
    s.name = name;
    return s;
  }
  /// Whether `system` is among the systems this scenario runs.
  bool runs(sim::SuspensionSystem system) const {
    return std::find(systems.begin(), systems.end(), system) != systems.end();
  }
  sim::RunStatus expected_status(sim::SuspensionSystem system) const {
    const auto it = expected.find(system);
    return it == expected.end() ? sim::RunStatus::kOk : it->second;
  }
};

/// What the metrics of a run of `system` are measured against: the static wheel load of its
/// car and umax of its valve (metrics::metrics_context_for of its set-up) and the scenario's
/// strokes. Include airsusp/metrics/run_metrics.hpp to use it.
metrics::MetricsContext metrics_context(const Scenario& scenario, sim::SuspensionSystem system);

}  // namespace airsusp::io
