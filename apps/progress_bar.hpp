#pragma once
// A progress bar on standard error, shown only on a terminal and only once the work has
// taken more than a second: by fraction of simulated time, or by runs done with their rate
// and the time left.

#include <unistd.h>

#include <chrono>
#include <cstdint>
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
    if (!due()) return;
    const double elapsed = seconds();
    const double left = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
    draw(fraction, duration_text(left) + " left");
  }

  /// Counted work (a sweep's runs): the bar, done/total, the rate in `unit`/s since the
  /// start and the time left at that rate.
  void update_count(std::uint64_t done, std::uint64_t total, const char* unit = "runs") {
    if (!due() || total == 0) return;
    const double elapsed = seconds();
    const double rate = static_cast<double>(done) / elapsed;
    const std::string left =
        rate > 0 ? duration_text(static_cast<double>(total - done) / rate) + " left" : "";
    draw(static_cast<double>(done) / static_cast<double>(total),
         std::to_string(done) + "/" + std::to_string(total) + " " + unit + "  " +
             format_rate(rate) + " " + unit + "/s  " + left);
  }

  /// "42 s", "3 min 05 s", "2 h 07 min".
  static std::string duration_text(double s) {
    char text[32];
    const long total = static_cast<long>(s + 0.5);
    if (total < 60) {
      std::snprintf(text, sizeof text, "%ld s", total);
    } else if (total < 3600) {
      std::snprintf(text, sizeof text, "%ld min %02ld s", total / 60, total % 60);
    } else {
      std::snprintf(text, sizeof text, "%ld h %02ld min", total / 3600, total / 60 % 60);
    }
    return text;
  }

  void finish() {
    if (shown_) std::fputs("\r\033[K", stderr);
    shown_ = false;
  }

 private:
  /// True when the bar is on and was last drawn more than 0.1 s ago, after the first second.
  bool due() {
    if (!enabled_) return false;
    const double elapsed = seconds();
    if (elapsed < 1.0 || elapsed - last_drawn_ < 0.1) return false;
    last_drawn_ = elapsed;
    shown_ = true;
    return true;
  }
  void draw(double fraction, const std::string& text) {
    constexpr int kWidth = 40;
    const int filled = static_cast<int>(fraction * kWidth + 0.5);
    std::fprintf(stderr, "\r[%s%s] %5.1f %%  %s \033[K", std::string(filled, '#').c_str(),
                 std::string(kWidth - filled, ' ').c_str(), 100.0 * fraction, text.c_str());
    std::fflush(stderr);
  }
  static std::string format_rate(double rate) {
    char text[32];
    std::snprintf(text, sizeof text, rate < 10 ? "%.2f" : rate < 100 ? "%.1f" : "%.0f", rate);
    return text;
  }
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  bool enabled_;
  bool shown_ = false;
  double last_drawn_ = 0.0;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace airsusp::app
