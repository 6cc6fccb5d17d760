#pragma once
/// Shape-preserving C¹ interpolation of sampled signals (roads, force tables).

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace airsusp::physics {

namespace detail {

/// Shortest text that reads back as the same double ("0.2", "1e-07", "inf").
inline std::string format_number(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

}  // namespace detail

/// A monotone piecewise-cubic Hermite interpolant (PCHIP; Fritsch & Carlson 1980, with the
/// weighted harmonic-mean slopes of Fritsch & Butland 1984 as in MATLAB's `pchip`).
///
/// On [x_k, x_{k+1}], with h = x_{k+1} − x_k, s = (x − x_k)/h and the slopes d_k:
///   p(x) = y_k H00(s) + h d_k H10(s) + y_{k+1} H01(s) + h d_{k+1} H11(s),
///   H00 = 2s³ − 3s² + 1, H10 = s³ − 2s² + s, H01 = −2s³ + 3s², H11 = s³ − s².
/// Slopes, with the secants δ_k = (y_{k+1} − y_k)/h_k:
///   interior: d_k = 0 where δ_{k−1} δ_k ≤ 0 (a local extremum of the data), else
///     d_k = (w1 + w2) / (w1/δ_{k−1} + w2/δ_k), w1 = 2h_k + h_{k−1}, w2 = h_k + 2h_{k−1};
///   ends: the one-sided three-point formula d_0 = ((2h_0 + h_1)δ_0 − h_0 δ_1)/(h_0 + h_1),
///     set to 0 if its sign differs from δ_0's, limited to 3δ_0 if δ_0 and δ_1 differ in sign
///     (mirrored at the last sample); two samples give the straight line.
/// The result passes through every sample, is C¹ on [x_0, x_{n−1}] (no kinks at the samples),
/// and is monotone on every interval where the samples are: it never overshoots the data.
/// Outside [x_0, x_{n−1}] it holds the first/last value, so its slope may jump at the two
/// end samples (they are breakpoints of any signal built on it).
/// Units are the caller's: x and y are plain numbers here.
class MonotoneCubic {
 public:
  /// Validates and builds the interpolant. Throws std::invalid_argument when the sizes
  /// differ, there are fewer than 2 samples, a value is not finite, or x is not strictly
  /// increasing; the message starts with `context` and names the index and the values,
  /// using `x_name` and `y_name` for the two sequences (e.g. "t_s", "height_m").
  MonotoneCubic(std::vector<double> x, std::vector<double> y, std::string_view context = "table",
                std::string_view x_name = "x", std::string_view y_name = "y")
      : x_(std::move(x)), y_(std::move(y)) {
    validate(context, x_name, y_name);
    compute_slopes();
  }

  /// p(x); the first/last sample value outside [x_0, x_{n−1}].
  double value(double x) const {
    if (x <= x_.front()) return y_.front();
    if (x >= x_.back()) return y_.back();
    const std::size_t k = interval(x);
    const double h = x_[k + 1] - x_[k];
    const double s = (x - x_[k]) / h;
    const double s2 = s * s;
    const double s3 = s2 * s;
    return y_[k] * (2.0 * s3 - 3.0 * s2 + 1.0) + h * slope_[k] * (s3 - 2.0 * s2 + s) +
           y_[k + 1] * (-2.0 * s3 + 3.0 * s2) + h * slope_[k + 1] * (s3 - s2);
  }

  /// dp/dx; 0 outside (x_0, x_{n−1}).
  double derivative(double x) const {
    if (x <= x_.front() || x >= x_.back()) return 0.0;
    const std::size_t k = interval(x);
    const double h = x_[k + 1] - x_[k];
    const double s = (x - x_[k]) / h;
    const double s2 = s * s;
    return (y_[k] * (6.0 * s2 - 6.0 * s) + y_[k + 1] * (-6.0 * s2 + 6.0 * s)) / h +
           slope_[k] * (3.0 * s2 - 4.0 * s + 1.0) + slope_[k + 1] * (3.0 * s2 - 2.0 * s);
  }

  /// d²p/dx² of the cubic of the interval x lies in (x_k ≤ x < x_{k+1}); 0 outside
  /// (x_0, x_{n−1}). p is only C¹: p'' jumps at the inner samples, where this is the
  /// right-hand value.
  double second_derivative(double x) const {
    if (x <= x_.front() || x >= x_.back()) return 0.0;
    return evaluate(x).second;
  }

  /// p, dp/dx and d²p/dx² at x with one interval search: the values of value, derivative and
  /// second_derivative.
  struct Point {
    double value;
    double first;
    double second;
  };
  Point evaluate(double x) const {
    if (x <= x_.front()) return {y_.front(), 0.0, 0.0};
    if (x >= x_.back()) return {y_.back(), 0.0, 0.0};
    return evaluate_in(interval(x), x);
  }

  /// k with x_k ≤ x < x_{k+1}, for x_0 < x < x_{n−1}: the interval evaluate_in needs.
  std::size_t interval_of(double x) const { return interval(x); }

  /// evaluate(x) for x_0 < x < x_{n−1} in the known interval k (interval_of(x), or that of a
  /// curve on the same samples): one search serves several curves.
  Point evaluate_in(std::size_t k, double x) const {
    const double h = x_[k + 1] - x_[k];
    const double s = (x - x_[k]) / h;
    const double s2 = s * s;
    const double s3 = s2 * s;
    return {
        y_[k] * (2.0 * s3 - 3.0 * s2 + 1.0) + h * slope_[k] * (s3 - 2.0 * s2 + s) +
            y_[k + 1] * (-2.0 * s3 + 3.0 * s2) + h * slope_[k + 1] * (s3 - s2),
        (y_[k] * (6.0 * s2 - 6.0 * s) + y_[k + 1] * (-6.0 * s2 + 6.0 * s)) / h +
            slope_[k] * (3.0 * s2 - 4.0 * s + 1.0) + slope_[k + 1] * (3.0 * s2 - 2.0 * s),
        ((y_[k] - y_[k + 1]) * (12.0 * s - 6.0) / h + slope_[k] * (6.0 * s - 4.0) +
         slope_[k + 1] * (6.0 * s - 2.0)) /
            h,
    };
  }

  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& y() const { return y_; }
  /// Slopes d_k at the samples.
  const std::vector<double>& slopes() const { return slope_; }
  double x_front() const { return x_.front(); }
  double x_back() const { return x_.back(); }

 private:
  /// k with x_k ≤ x < x_{k+1}, for x_0 < x < x_{n−1}.
  std::size_t interval(double x) const {
    const auto it = std::upper_bound(x_.begin(), x_.end(), x);
    return static_cast<std::size_t>(it - x_.begin()) - 1;
  }

  void validate(std::string_view context, std::string_view x_name, std::string_view y_name) const {
    const std::string prefix = std::string(context) + ": ";
    if (x_.size() != y_.size()) {
      throw std::invalid_argument(prefix + std::string(x_name) + " has " +
                                  std::to_string(x_.size()) + " values but " + std::string(y_name) +
                                  " has " + std::to_string(y_.size()) +
                                  "; they must have the same size");
    }
    if (x_.size() < 2) {
      throw std::invalid_argument(prefix + "needs at least 2 samples, got " +
                                  std::to_string(x_.size()));
    }
    for (std::size_t i = 0; i < x_.size(); ++i) {
      for (const auto& [name, values] : {std::pair{x_name, &x_}, std::pair{y_name, &y_}}) {
        if (!std::isfinite((*values)[i])) {
          throw std::invalid_argument(prefix + std::string(name) + "[" + std::to_string(i) +
                                      "] = " + detail::format_number((*values)[i]) +
                                      " is not finite");
        }
      }
      if (i > 0 && !(x_[i] > x_[i - 1])) {
        const std::string xn(x_name);
        throw std::invalid_argument(prefix + xn + "[" + std::to_string(i) +
                                    "] = " + detail::format_number(x_[i]) + " is not after " + xn +
                                    "[" + std::to_string(i - 1) +
                                    "] = " + detail::format_number(x_[i - 1]) +
                                    "; the samples must be strictly increasing in " + xn);
      }
    }
  }

  void compute_slopes() {
    const std::size_t n = x_.size();
    std::vector<double> h(n - 1);
    std::vector<double> delta(n - 1);
    for (std::size_t k = 0; k + 1 < n; ++k) {
      h[k] = x_[k + 1] - x_[k];
      delta[k] = (y_[k + 1] - y_[k]) / h[k];
    }
    slope_.assign(n, 0.0);
    if (n == 2) {
      slope_[0] = slope_[1] = delta[0];
      return;
    }
    for (std::size_t k = 1; k + 1 < n; ++k) {
      if (delta[k - 1] * delta[k] > 0.0) {
        const double w1 = 2.0 * h[k] + h[k - 1];
        const double w2 = h[k] + 2.0 * h[k - 1];
        slope_[k] = (w1 + w2) / (w1 / delta[k - 1] + w2 / delta[k]);
      }
    }
    slope_[0] = end_slope(h[0], h[1], delta[0], delta[1]);
    slope_[n - 1] = end_slope(h[n - 2], h[n - 3], delta[n - 2], delta[n - 3]);
  }

  /// One-sided shape-preserving end slope from the end interval (h0, δ0) and its neighbour.
  static double end_slope(double h0, double h1, double delta0, double delta1) {
    double d = ((2.0 * h0 + h1) * delta0 - h0 * delta1) / (h0 + h1);
    if (d * delta0 <= 0.0) {
      d = 0.0;
    } else if (delta0 * delta1 < 0.0 && std::fabs(d) > std::fabs(3.0 * delta0)) {
      d = 3.0 * delta0;
    }
    return d;
  }

  std::vector<double> x_;
  std::vector<double> y_;
  std::vector<double> slope_;
};

}  // namespace airsusp::physics
