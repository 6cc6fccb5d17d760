#pragma once
/// Reading a sweep table's lines: its first two lines (the sweep it is of, its columns), a
/// row's cells once its check matches, and the order of its runs.

#include <cstddef>
#include <cstdint>
#include <istream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "airsusp/experiments/sweep_table.hpp"

namespace airsusp::experiments::sweep_detail {

inline constexpr const char* kCommentStart = "# airsusp sweep ";
inline constexpr const char* kCheckColumn = "check";  ///< the last column: each row's check

struct CsvHead {
  std::string fingerprint;
  std::uint64_t run_count = 0;
  RunRange range;
  std::string header;  ///< the column line as written
  std::vector<std::string> columns;
};

/// Reads the two first lines of a sweep table.
CsvHead read_head(std::istream& in, const std::string& name);

/// A row's cells, once its check (the last field) matches them; else a SweepError naming
/// the file, line and run.
std::string_view checked_cells(const std::string& line, const std::string& name,
                               std::size_t number);

/// Splits a CSV line into fields, undoing the quoting of the writer.
std::optional<std::vector<std::string>> split_csv(const std::string& line);

/// The fields of a row of a table of `columns` columns (the check left out), once its check
/// matches and it has them all; else a SweepError naming the file and line.
std::vector<std::string> row_fields(const std::string& line, const std::string& name,
                                    std::size_t number, std::size_t columns);

/// "run 3" or "runs 3 to 7" of [begin, end).
std::string runs_text(std::uint64_t begin, std::uint64_t end);

/// The run index a row starts with; a SweepError naming the file and line when it has none.
std::uint64_t row_run(const std::string& line, const std::string& name, std::size_t number);

/// Checks that the run indices of a table's rows go begin, …, end − 1, each run's rows
/// together (a run has one row per system).
class RunSequence {
 public:
  RunSequence(std::string name, RunRange range) : name_(std::move(name)), range_(range) {}
  void next(std::uint64_t run, const std::string& system, std::size_t line) {
    const std::uint64_t expected_new = started_ ? last_ + 1 : range_.begin;
    if (started_ && run == last_) {
      // A run's rows: one per system, each once.
      if (std::find(systems_.begin(), systems_.end(), system) != systems_.end()) {
        throw SweepError(
            fmt::format("{}:{}: run {} has a second row of system {}; each run "
                        "has one row per system (a row duplicated?)",
                        name_, line, run, system));
      }
      systems_.push_back(system);
      return;
    }
    if (run == expected_new) {
      if (run >= range_.end) {
        throw SweepError(fmt::format("{}:{}: run {} is outside the table's {}", name_, line, run,
                                     runs_text(range_.begin, range_.end)));
      }
      if (started_) end_run(line);
      started_ = true;
      last_ = run;
      systems_.assign(1, system);
      return;
    }
    throw SweepError(
        fmt::format("{}:{}: run {} where run {} was expected", name_, line, run, expected_new));
  }
  /// Every run has as many rows as the first (one per system of the sweep).
  void end_run(std::size_t line) {
    if (systems_per_run_ == 0) {
      systems_per_run_ = systems_.size();
    } else if (systems_.size() != systems_per_run_) {
      const std::string where = line == 0 ? name_ : fmt::format("{}:{}", name_, line);
      throw SweepError(fmt::format("{}: run {} has {} row{} where the runs before it have {}",
                                   where, last_, systems_.size(), systems_.size() == 1 ? "" : "s",
                                   systems_per_run_));
    }
  }
  void finish() {
    if (started_) end_run(0);
    const std::uint64_t held = started_ ? last_ + 1 : range_.begin;
    if (held != range_.end) {
      throw SweepError(fmt::format("{}: {} missing from the table (a table cut short?)", name_,
                                   runs_text(held, range_.end)));
    }
  }

 private:
  std::string name_;
  RunRange range_;
  bool started_ = false;
  std::uint64_t last_ = 0;
  std::vector<std::string> systems_;  ///< of the run `last_`, in order
  std::size_t systems_per_run_ = 0;   ///< of the first run; 0 until the second run starts
};

}  // namespace airsusp::experiments::sweep_detail
