#pragma once
/// A sampled time series: named columns of equal length, units in the names.

#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace airsusp::sim {

class Trace {
 public:
  Trace() = default;
  explicit Trace(std::vector<std::string> names)
      : names_(std::move(names)), columns_(names_.size()) {}

  const std::vector<std::string>& names() const { return names_; }
  std::size_t rows() const { return columns_.empty() ? 0 : columns_.front().size(); }
  std::size_t column_count() const { return names_.size(); }

  void reserve(std::size_t rows) {
    for (auto& c : columns_) c.reserve(rows);
  }
  /// Appends one row; `values` holds one value per column in order.
  void append(std::span<const double> values) {
    if (values.size() != columns_.size()) throw std::logic_error("Trace row of the wrong width");
    for (std::size_t i = 0; i < values.size(); ++i) columns_[i].push_back(values[i]);
  }

  bool has(const std::string& name) const { return index_of(name) < names_.size(); }
  /// The column called `name`; throws std::out_of_range when there is none.
  const std::vector<double>& column(const std::string& name) const {
    const std::size_t i = index_of(name);
    if (i >= names_.size()) throw std::out_of_range("no column '" + name + "' in the trace");
    return columns_[i];
  }
  const std::vector<double>& column(std::size_t i) const { return columns_.at(i); }

 private:
  std::size_t index_of(const std::string& name) const {
    for (std::size_t i = 0; i < names_.size(); ++i) {
      if (names_[i] == name) return i;
    }
    return names_.size();
  }

  std::vector<std::string> names_;
  std::vector<std::vector<double>> columns_;
};

}  // namespace airsusp::sim
