#pragma once
/// `airsusp valve-sizing`: the smallest valve with which each bounded law halves test 2's
/// peak body acceleration against the passive car, under a preset.

#include <filesystem>
#include <string>
#include <vector>

#include "airsusp/control/controller_registry.hpp"
#include "airsusp/experiments/run_scenarios.hpp"

namespace airsusp::experiments {

struct SizingOptions {
  std::filesystem::path out_dir = "valve_sizing";
  /// The laws designed for a real valve (control::bounded_controller_names()).
  std::vector<std::string> controllers = control::bounded_controller_names();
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
