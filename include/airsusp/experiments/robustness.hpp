#pragma once
/// `airsusp robustness`: the controllers of a scenario, each designed once from its design
/// model, run on a set of perturbed plants (docs/controllers.md, "Robustness").
///
/// A sweep underneath (sweep.hpp): the cases are one axis, "case" (each a named set of
/// overrides of the plant's keys, which perturb the plant and leave the design as it is),
/// the controllers another (controller.type), and any --vary axes a grid on top. Every row
/// carries the controller's design fingerprint, so a table shows that each controller was
/// designed once. A run settles when, over its last 1.5 s, the RMS body acceleration is
/// below 0.02 m/s² and no command sample is within 2 % of the valve's limit
/// (metrics::FinalWindow).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "airsusp/experiments/sweep.hpp"

namespace airsusp::experiments {

/// The default cases for a scenario's car, as --case texts: the nominal plant (the scenario
/// as given); an ECU delay of 1 and 2 samples; the spool at 45 and 40 Hz and with damping
/// 0.5; the body at 200/290 and 450/290 of the scenario's mass (200 and 450 kg for the
/// thesis' 290 kg, named by their masses); delay 1, spool 45 Hz and the heavy body together;
/// sensor noise (0.5 mm, 5 mm/s, 5 mbar); a valve of 0.7 and 1.5 times the scenario's area.
std::vector<std::string> default_robustness_cases(const io::Scenario& nominal);

/// The controllers a robustness study compares by default: the sampled laws designed for
/// a real valve (control::bounded_controller_names()).
std::vector<std::string> default_robustness_controllers();

struct RobustnessOptions {
  std::filesystem::path scenario_file;
  std::vector<std::string> overrides;    ///< --set, for every run (plant and design alike)
  std::vector<std::string> controllers;  ///< controller.type values; empty: the defaults
  std::vector<std::string> cases;        ///< --case texts; empty: the defaults (without --vary)
  std::vector<std::string> vary;         ///< --vary axes on top of (or instead of) the cases
  int threads = 0;
  std::filesystem::path out_dir = "robustness";
  bool figures = true;
};

/// One controller's summary over the cases.
struct RobustnessSummary {
  std::string controller;
  std::uint64_t runs = 0;
  std::uint64_t settled = 0;
  std::uint64_t ok = 0;                   ///< runs that ended ok
  std::vector<std::string> fingerprints;  ///< distinct design fingerprints (one expected)
};

struct RobustnessReport {
  std::string markdown;                    ///< robustness.md
  std::vector<RobustnessSummary> summary;  ///< per controller, in the order given
  std::vector<std::string> figure_files;   ///< relative to the output folder
  SweepStats stats;
};

/// The plan of a study (validated as a sweep's: every run's scenario loads); throws
/// SweepError or io::ScenarioError.
SweepPlan robustness_plan(const RobustnessOptions& options);

/// Runs the study and writes robustness.csv (a sweep table), robustness.md and, with
/// `figures`, figures/robustness_{peak_accel,a_w,travel,tyre_load}.svg with their data.
RobustnessReport run_robustness(const RobustnessOptions& options,
                                const SweepProgressFn& progress = {});

}  // namespace airsusp::experiments
