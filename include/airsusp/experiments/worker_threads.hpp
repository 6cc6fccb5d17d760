#pragma once
/// Worker threads as many as the system lets a command start: a `--threads` beyond what it
/// allows (a process or memory limit) runs on fewer threads, with the same results (every
/// parallel command's output does not depend on its thread count), instead of ending in
/// std::terminate with joinable threads destroyed.

#include <algorithm>
#include <cstdint>
#include <system_error>
#include <thread>
#include <vector>

namespace airsusp::experiments {

/// The threads a command runs on: `requested`, or every core when it is 0; at least one and
/// never more than the `work` items there are.
inline int worker_thread_count(int requested, std::uint64_t work) {
  int n = requested > 0 ? requested : static_cast<int>(std::thread::hardware_concurrency());
  if (n < 1) n = 1;
  if (work < static_cast<std::uint64_t>(n)) n = static_cast<int>(std::max<std::uint64_t>(work, 1));
  return n;
}

/// Starts up to `count` threads running `work` and returns those that started (maybe none).
template <class Work>
std::vector<std::thread> start_worker_threads(int count, Work& work) {
  std::vector<std::thread> pool;
  for (int i = 0; i < count; ++i) {
    try {
      pool.emplace_back(work);
    } catch (const std::system_error&) {
      break;  // the system will start no more; the threads started do the work
    }
  }
  return pool;
}

}  // namespace airsusp::experiments
