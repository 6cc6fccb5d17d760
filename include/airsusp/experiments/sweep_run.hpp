#pragma once
/// Running a sweep's runs on a pool of threads, their rows in run order.

#include <cstddef>
#include <cstdint>
#include <functional>

#include "airsusp/experiments/sweep_table.hpp"

namespace airsusp::experiments {

/// Loads the scenario of every run in `range` (on `threads` threads, 0 = all cores) and
/// throws the error of the lowest-numbered run that is not a valid scenario: combinations
/// the per-key checks of make_sweep_plan cannot see (e.g. a minimum pressure above a
/// maximum). Nothing is simulated.
void validate_sweep_runs(const SweepPlan& plan, RunRange range, int threads = 0);

struct SweepOptions {
  int threads = 0;  ///< worker threads; 0 = std::thread::hardware_concurrency()
  /// k: the reorder buffer holds at most threads × k finished runs that wait for an earlier
  /// one, so memory does not grow with the number of runs. ≥ 1.
  int window_per_thread = 4;
};

struct SweepStats {
  std::uint64_t runs = 0;
  std::uint64_t rows = 0;
  int threads = 0;
  std::size_t window = 0;             ///< threads × k
  std::size_t max_buffered_runs = 0;  ///< most finished runs held at once; ≤ window
  std::uint64_t solver_failures = 0;  ///< runs with a row whose status is solver_failure
  double seconds = 0.0;               ///< wall time
};

/// Receives rows in run order (a run's rows together); called on the calling thread only.
using SweepSink = std::function<void(const SweepRow& row)>;
/// Called on the calling thread now and then with the runs finished and the runs in all.
using SweepProgressFn = std::function<void(std::uint64_t done, std::uint64_t total)>;

/// Runs `range` of the plan on a pool of threads and hands each run's rows to `sink` in
/// run order, as soon as all earlier runs are done (a bounded reorder buffer). Rethrows
/// the first exception of a run or of the sink after stopping the pool.
SweepStats run_sweep(const SweepPlan& plan, RunRange range, const SweepOptions& options,
                     const SweepSink& sink, const SweepProgressFn& progress = {});

/// Runs `range` and keeps the rows (for callers such as the Python module; a table of many
/// runs is better streamed with run_sweep).
SweepTable run_sweep_table(const SweepPlan& plan, RunRange range, const SweepOptions& options = {},
                           const SweepProgressFn& progress = {});

}  // namespace airsusp::experiments
