#pragma once
/// Worker threads as many as the system lets a command start: a `--threads` beyond what it
/// allows (a process or memory limit) runs on fewer threads, with the same results (every
/// parallel command's output does not depend on its thread count), instead of ending in
/// std::terminate with joinable threads destroyed.

#include <system_error>
#include <thread>
#include <vector>

namespace airsusp::experiments {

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
