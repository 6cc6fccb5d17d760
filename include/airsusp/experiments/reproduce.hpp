#pragma once
/// `airsusp reproduce`: every test of the thesis, active and passive, with tables and figures.

#include <filesystem>
#include <string>
#include <vector>

#include "airsusp/experiments/thesis_tests.hpp"
#include "airsusp/io/figures.hpp"
#include "airsusp/io/summary.hpp"
#include "airsusp/sim/simulation.hpp"

namespace airsusp::experiments {

struct ReproduceOptions {
  std::filesystem::path out_dir = "results";
  bool figures = true;
};

struct ReproducedRun {
  std::string test;
  sim::RunResult result;
  sim::RunStatus expected;
};

struct ReproduceReport {
  std::vector<ReproducedRun> runs;
  std::vector<io::SummaryEntry> summary;
  std::string summary_markdown;
  bool all_as_expected = true;
  double simulation_seconds = 0.0;  ///< wall time of the simulations alone
  double output_seconds = 0.0;      ///< wall time of writing CSV, summaries and figures
};

/// Runs all tests and returns their results without writing anything.
ReproduceReport run_thesis_tests();

/// Runs all tests and writes, into `out_dir`: one CSV per run, summary.json, summary.md and
/// (unless disabled) the figures of the thesis in `figures/`. Every file is written whole
/// or not at all. Throws std::runtime_error when a file cannot be written.
ReproduceReport reproduce(const ReproduceOptions& options);

/// The figures of the thesis (5.4, 5.8–5.10, 5.12–5.16) drawn from the run CSVs in `out_dir`.
std::vector<io::Figure> thesis_figures(const std::filesystem::path& out_dir);

/// File name of a run's CSV: "<test>_<system>.csv".
std::string run_csv_name(const std::string& test, sim::SuspensionSystem system);

}  // namespace airsusp::experiments
