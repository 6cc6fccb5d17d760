#pragma once
// The wall-clock time a study took, for its report (never for its results).

#include <chrono>

namespace airsusp::experiments {

/// Seconds of steady-clock time since `start`.
inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace airsusp::experiments
