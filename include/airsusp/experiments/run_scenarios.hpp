#pragma once
/// Runs scenarios and writes what a vehicle engineer reads: per run a CSV time series, for
/// all runs summary.json, summary.md, figures and an index.html that shows them.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "airsusp/io/figures.hpp"
#include "airsusp/io/output_folder.hpp"
#include "airsusp/io/provenance.hpp"
#include "airsusp/io/scenario.hpp"
#include "airsusp/io/summary.hpp"

namespace airsusp::experiments {

struct ScenarioRun {
  std::string scenario;  ///< its name
  sim::RunResult result;
  sim::RunStatus expected = sim::RunStatus::kOk;
};

struct RunReport {
  std::vector<ScenarioRun> runs;
  std::vector<io::SummaryEntry> summary;
  std::string summary_markdown;
  bool all_as_expected = true;
  double simulation_seconds = 0.0;  ///< wall time of the simulations alone
  double output_seconds = 0.0;      ///< wall time of writing the outputs
};

/// Called now and then with the fraction of all simulated time done, in [0, 1].
using ProgressFn = std::function<void(double fraction)>;

/// Runs every system of every scenario, in order. Writes nothing.
RunReport run_scenarios(const std::vector<io::Scenario>& scenarios,
                        const ProgressFn& progress = {});

struct OutputOptions {
  std::filesystem::path out_dir = "results";
  bool figures = true;                    ///< per-scenario figures (each scenario may opt out)
  std::vector<io::Figure> extra_figures;  ///< drawn into figures/ as well (e.g. the thesis')
  std::string title = "airsusp results";
  io::Provenance provenance;           ///< the version and the command, in every file
  std::vector<std::string> overrides;  ///< the --set key.path=value given for every scenario
  /// What a command writes beside these outputs (compare's tables and figures), through the
  /// folder so that its manifest lists them; called before the manifest is written.
  std::function<void(io::OutputFolder&)> more_outputs;
};

/// Writes into `out_dir`: "<scenario>_<system>.csv" per run, summary.json, summary.md,
/// figures/*.svg and index.html, each with the provenance, and the folder's manifest
/// (io::OutputFolder: what an earlier command wrote there and this one does not is
/// removed). Sets each summary entry's overrides and the report's markdown. Every file is
/// written whole or not at all. Throws std::runtime_error when a file cannot be written.
void write_outputs(RunReport& report, const std::vector<io::Scenario>& scenarios,
                   const OutputOptions& options);

/// File name of a run's CSV: "<scenario>_<system>.csv".
std::string run_csv_name(const std::string& scenario, sim::SuspensionSystem system);

/// Where `airsusp run` writes without --out: "runs/<stem>" of the scenario file, for several
/// files their stems joined by '+' ("runs/a+b"); never `reproduce`'s "results".
std::filesystem::path default_run_folder(const std::vector<std::string>& scenario_files);

/// The controller a run of `system` uses: controller.type for the active system,
/// "passive" for the passive one.
std::string run_controller_name(const io::Scenario& scenario, sim::SuspensionSystem system);

/// The comment lines at the top of a run's CSV, without their "# ": "airsusp <version>",
/// "command: ..." (when there is one), "scenario: <name>; preset: ...; controller: ...;
/// overrides: ..." and how the run ended.
std::vector<std::string> run_csv_comments(const ScenarioRun& run, const io::SummaryEntry& entry,
                                          const io::Provenance& provenance);

}  // namespace airsusp::experiments
