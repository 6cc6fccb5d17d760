#pragma once
/// The report of a sweep: sweep.md and its figures, read back from sweep.csv.

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace airsusp::experiments {

/// What a sweep's table says, read back (streaming) for the summary and the figures.
struct SweepReport {
  std::uint64_t rows = 0;
  std::vector<std::pair<std::string, std::uint64_t>> status_counts;  ///< by first appearance
  std::string markdown;                   ///< sweep.md: plan, ends, best runs, the Pareto front
  std::vector<std::string> figure_files;  ///< relative to the output folder
};

/// Reads `out_dir`/sweep.csv and writes `out_dir`/sweep.md and, when `figures`, for every
/// numeric input key the peak body acceleration, a_w and max |travel| against it, and a_w
/// against max |travel| with the Pareto front (no other run has both less a_w and less
/// travel), as SVG in figures/ (runs that ended ok only), with their data as CSV there.
SweepReport write_sweep_report(const std::filesystem::path& out_dir, bool figures);

}  // namespace airsusp::experiments
