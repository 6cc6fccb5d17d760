#pragma once
/// An ordered, bounded pool of worker threads: items begin … end − 1 are computed on several
/// threads and their results handed over on the calling thread in index order, each as soon as all
/// earlier ones are. A worker takes item i only while i < (the next item to hand over) + window, so
/// at most `window` finished results wait for an earlier one and memory does not grow with the
/// number of items.

#include <algorithm>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "airsusp/experiments/worker_threads.hpp"

namespace airsusp::experiments::sweep_detail {

struct OrderedPoolStats {
  int threads = 0;               ///< worker threads that started
  std::size_t max_buffered = 0;  ///< most finished results held at once; ≤ window
};

/// Computes `work(i)` for every i in [begin, end) on up to `threads` worker threads, and calls
/// `deliver(result)` for i = begin, begin + 1, … on the calling thread; `progress(done)` there too
/// when more items have finished. `no_thread(threads)` is called (and is to throw) when the system
/// starts not a single worker. The first exception of a work item stops the pool and is rethrown;
/// one of `deliver` or `progress` stops the pool and propagates.
template <class Result, class Work, class Deliver, class Progress, class NoThread>
OrderedPoolStats run_ordered_pool(std::uint64_t begin, std::uint64_t end, int threads,
                                  std::size_t window, const Work& work, const Deliver& deliver,
                                  const Progress& progress, const NoThread& no_thread) {
  OrderedPoolStats stats;
  // Slot i % window holds item i's result from when it is done until it is handed over.
  std::mutex mutex;
  std::condition_variable room;   // a worker may take an item, or stop
  std::condition_variable ready;  // an item is done, or the pool stops
  std::vector<std::optional<Result>> slots(window);
  std::uint64_t next_claim = begin;
  std::uint64_t next_emit = begin;
  std::uint64_t done = 0;
  std::size_t buffered = 0;
  bool stop = false;
  std::exception_ptr failure;

  auto worker = [&] {
    for (;;) {
      std::uint64_t item = 0;
      {
        std::unique_lock lock(mutex);
        room.wait(lock,
                  [&] { return stop || next_claim >= end || next_claim < next_emit + window; });
        if (stop || next_claim >= end) return;
        item = next_claim++;
      }
      try {
        Result result = work(item);
        std::lock_guard lock(mutex);
        slots[item % window] = std::move(result);
        ++done;
        ++buffered;
        stats.max_buffered = std::max(stats.max_buffered, buffered);
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!failure) failure = std::current_exception();
        stop = true;
        room.notify_all();
      }
      ready.notify_one();
    }
  };

  std::vector<std::thread> pool = start_worker_threads(threads, worker);
  if (pool.empty()) no_thread(threads);
  stats.threads = static_cast<int>(pool.size());
  auto halt = [&] {
    {
      std::lock_guard lock(mutex);
      stop = true;
    }
    room.notify_all();
    for (auto& t : pool) t.join();
  };

  try {
    std::uint64_t reported = 0;
    std::unique_lock lock(mutex);
    while (next_emit < end) {
      ready.wait(lock, [&] { return stop || slots[next_emit % window] || done != reported; });
      if (stop) break;
      if (done != reported) {
        reported = done;
        lock.unlock();
        progress(reported);
        lock.lock();
      }
      reported = done;
      while (next_emit < end && slots[next_emit % window]) {
        Result result = std::move(*slots[next_emit % window]);
        lock.unlock();
        deliver(result);
        lock.lock();
        slots[next_emit % window].reset();
        --buffered;
        ++next_emit;
        room.notify_all();
      }
    }
  } catch (...) {
    halt();
    throw;
  }
  halt();
  if (failure) std::rethrow_exception(failure);
  return stats;
}

}  // namespace airsusp::experiments::sweep_detail
