#pragma once
/// `airsusp reproduce`: every test of the thesis, active and passive, with tables and figures.

#include <filesystem>
#include <string>
#include <vector>

#include "airsusp/experiments/run_scenarios.hpp"
#include "airsusp/experiments/thesis_tests.hpp"
#include "airsusp/io/figures.hpp"

namespace airsusp::experiments {

struct ReproduceOptions {
  std::filesystem::path out_dir = "results";
  bool figures = true;
};

/// Runs all tests and returns their results without writing anything.
RunReport run_thesis_tests(const ProgressFn& progress = {});

/// Runs all tests and writes, into `out_dir`: one CSV per run, summary.json, summary.md,
/// index.html and (unless disabled) the figures of the thesis and of each run in
/// `figures/`. Every file is written whole or not at all. Throws std::runtime_error when a
/// file cannot be written. `provenance` (the version and the command) goes into every file.
RunReport reproduce(const ReproduceOptions& options, const ProgressFn& progress = {},
                    const io::Provenance& provenance = {});

/// The figures of the thesis (5.4, 5.8–5.10, 5.12–5.16) drawn from the run CSVs in `out_dir`.
std::vector<io::Figure> thesis_figures(const std::filesystem::path& out_dir);

}  // namespace airsusp::experiments
