// Running a sweep: every run's scenario checked first (the lowest failing run reported), then
// the runs on a pool of threads with their rows handed over in run order.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "airsusp/experiments/sweep_run.hpp"
#include "airsusp/experiments/worker_threads.hpp"
#include "ordered_pool.hpp"
#include "rows.hpp"

namespace airsusp::experiments {

void validate_sweep_runs(const SweepPlan& plan, RunRange range, int threads) {
  if (range.end > plan.run_count || range.begin > range.end) {
    throw SweepError(fmt::format("run range [{}, {}): the sweep has runs 0 to {}", range.begin,
                                 range.end, plan.run_count - 1));
  }
  const int n = worker_thread_count(threads, range.size());
  std::mutex mutex;
  std::uint64_t next = range.begin;
  std::uint64_t failed_run = std::numeric_limits<std::uint64_t>::max();
  std::exception_ptr failure;
  auto work = [&] {
    for (;;) {
      std::uint64_t run = 0;
      {
        std::lock_guard lock(mutex);
        // Runs after a failed one need no check: the lowest failure is reported.
        if (next >= range.end || next > failed_run) return;
        run = next++;
      }
      try {
        (void)run_scenario(plan, run);
      } catch (...) {
        std::lock_guard lock(mutex);
        if (run < failed_run) {
          failed_run = run;
          failure = std::current_exception();
        }
      }
    }
  };
  std::vector<std::thread> pool = start_worker_threads(n - 1, work);
  work();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

SweepStats run_sweep(const SweepPlan& plan, RunRange range, const SweepOptions& options,
                     const SweepSink& sink, const SweepProgressFn& progress) {
  if (range.end > plan.run_count || range.begin > range.end) {
    throw SweepError(fmt::format("run range [{}, {}): the sweep has runs 0 to {}", range.begin,
                                 range.end, plan.run_count - 1));
  }
  if (options.window_per_thread < 1) {
    throw std::invalid_argument("SweepOptions::window_per_thread must be >= 1");
  }
  const auto start = std::chrono::steady_clock::now();
  SweepStats stats;
  const int threads = worker_thread_count(options.threads, range.size());
  stats.window =
      static_cast<std::size_t>(threads) * static_cast<std::size_t>(options.window_per_thread);
  const std::size_t status_column = sweep_detail::status_column(plan);
  const sweep_detail::OrderedPoolStats pool = sweep_detail::run_ordered_pool<std::vector<SweepRow>>(
      range.begin, range.end, threads, stats.window,
      [&](std::uint64_t run) { return run_rows(plan, run); },
      [&](const std::vector<SweepRow>& rows) {
        for (const SweepRow& row : rows) {
          if (sink) sink(row);
          ++stats.rows;
          if (std::get<std::string>(row.values[status_column]) == "solver_failure") {
            ++stats.solver_failures;
          }
        }
        ++stats.runs;
      },
      [&](std::uint64_t done) {
        if (progress) progress(done, range.size());
      },
      [](int count) {
        throw SweepError(
            fmt::format("--threads {}: the system would not start a single worker "
                        "thread",
                        count));
      });
  stats.threads = pool.threads;
  stats.max_buffered_runs = pool.max_buffered;
  if (progress) progress(range.size(), range.size());
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return stats;
}
SweepTable run_sweep_table(const SweepPlan& plan, RunRange range, const SweepOptions& options,
                           const SweepProgressFn& progress) {
  SweepTable table;
  table.fingerprint = plan.fingerprint;
  table.run_count = plan.run_count;
  table.range = range;
  table.columns = sweep_columns(plan);
  run_sweep(
      plan, range, options, [&](const SweepRow& row) { table.rows.push_back(row); }, progress);
  return table;
}

}  // namespace airsusp::experiments
