#pragma once
/// `airsusp compare`: a set of controllers over a set of roads under one preset, in one table
/// and one comfort-against-travel plot.

#include <filesystem>
#include <string>
#include <vector>

#include "airsusp/experiments/run_scenarios.hpp"

namespace airsusp::experiments {

struct CompareOptions {
  std::filesystem::path out_dir = "compare";
  /// "passive" and any of control::controller_type_names().
  std::vector<std::string> controllers = {"passive", "backstepping", "limited_backstepping",
                                          "skyhook", "lqr"};
  std::string preset = "realistic";
  double iso_duration_s = 5.0;  ///< length of each ISO 8608 run
  bool figures = true;
  /// Extra `--set` overrides applied to every run (e.g. valve.max_area_m2=6e-5).
  std::vector<std::string> overrides;
};

/// One road of the comparison: a scenario text and a name.
struct CompareRoad {
  std::string name;
  std::string yaml;
};

/// The roads: the thesis' test 2 and test 3a (10 cm, A = 0.0075 m²), and ISO 8608 classes B,
/// C and D at 50 and 90 km/h.
std::vector<CompareRoad> comparison_roads(double iso_duration_s);

struct CompareReport {
  RunReport runs;
  std::string table_markdown;  ///< one row per road and controller
};

/// Builds the scenarios (validated as files are), runs them, and writes into out_dir:
/// compare.md (the table), compare.csv, summary.json and comfort_vs_travel.svg.
CompareReport compare(const CompareOptions& options, const ProgressFn& progress = {});

/// The scenarios of a comparison, without running them.
std::vector<sim::Scenario> comparison_scenarios(const CompareOptions& options);

}  // namespace airsusp::experiments

namespace airsusp::experiments {

struct SizingOptions {
  std::filesystem::path out_dir = "valve_sizing";
  std::vector<std::string> controllers = {"limited_backstepping", "skyhook", "lqr"};
  std::string preset = "realistic";
  /// Valve areas tried, as multiples of the thesis' Amax = 3e-5 m² (geometric grid).
  double min_factor = 1.0;
  double max_factor = 16.0;
  int points = 9;
  double target_reduction = 0.5;  ///< cut of test 2's peak body acceleration against passive
  bool figures = true;
  std::vector<std::string> overrides;
};

struct SizingResult {
  std::string controller;
  std::vector<double> area_m2;
  std::vector<double> peak_accel_m_s2;
  std::vector<std::string> status;
  /// Smallest area reaching the target, refined by bisection between grid points; 0 if none.
  double smallest_area_m2 = 0.0;
};

struct SizingReport {
  double passive_peak_m_s2 = 0.0;
  std::vector<SizingResult> results;
  std::string best_controller;  ///< the one with the smallest area reaching the target
  double best_area_m2 = 0.0;    ///< 0 when no controller reaches it on the grid
  std::string table_markdown;
};

/// Test 2 under the preset for every controller and valve size; writes sizing.md,
/// sizing.csv and valve_sizing.svg (peak acceleration against valve area, per controller).
SizingReport size_valve(const SizingOptions& options, const ProgressFn& progress = {});

}  // namespace airsusp::experiments
