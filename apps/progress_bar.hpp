#pragma once
// A progress bar on standard error, shown only on a terminal and only once the work has
// taken more than a second.

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace airsusp::app {

class ProgressBar {
 public:
  explicit ProgressBar(bool enabled)
      : enabled_(enabled && ::isatty(::fileno(stderr)) == 1),
        start_(std::chrono::steady_clock::now()) {}
  ~ProgressBar() { finish(); }

  void update(double fraction) {
    if (!enabled_) return;
    const double elapsed = seconds();
    if (elapsed < 1.0 || elapsed - last_drawn_ < 0.1) return;
    last_drawn_ = elapsed;
    shown_ = true;
    constexpr int kWidth = 40;
    const int filled = static_cast<int>(fraction * kWidth + 0.5);
    const double left = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
    std::fprintf(stderr, "\r[%s%s] %5.1f %%  %.0f s left ", std::string(filled, '#').c_str(),
                 std::string(kWidth - filled, ' ').c_str(), 100.0 * fraction, left);
    std::fflush(stderr);
  }

  void finish() {
    if (shown_) std::fputs("\r\033[K", stderr);
    shown_ = false;
  }

 private:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  bool enabled_;
  bool shown_ = false;
  double last_drawn_ = 0.0;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace airsusp::app
