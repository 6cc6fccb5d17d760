#pragma once
/// The table of a sweep: one row of inputs and figures of merit per run and system.
///
/// The table is CSV: a comment line "# airsusp sweep fingerprint=<16 hex> runs=<N>
/// range=<begin>:<end>", a header of column names, then the rows in run order. Numbers are
/// written in their shortest round-trip form, so the same plan writes the same bytes.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "airsusp/experiments/sweep_plan.hpp"

namespace airsusp::experiments {

/// One cell of a table: empty (null), a number or a text.
using SweepValue = std::variant<std::monostate, double, std::string>;

/// One row: one system of one run. `values` is aligned with the table's columns; the first
/// is the run index (as a number) and the second the system.
struct SweepRow {
  std::uint64_t run = 0;
  std::vector<SweepValue> values;
};

/// The columns: run, system, each axis key, each distribution key, status, t_end_s, the
/// figures of merit of metrics::RunMetrics (body acceleration peak, RMS, a_w, crest factor,
/// VDV, comfort band, travel peaks, max |travel|, stroke use, roll, tyre load, lost contact,
/// command range, saturation, air mass, pressure range) and reason last.
std::vector<std::string> sweep_columns(const SweepPlan& plan);

/// The rows of one run (one per system of its scenario, passive first, as the tables show
/// them). A physical limit or a numerical failure is a row with its status and reason.
std::vector<SweepRow> run_rows(const SweepPlan& plan, std::uint64_t run);

/// A table in memory: a shard's or a whole sweep's.
struct SweepTable {
  std::string fingerprint;
  std::uint64_t run_count = 0;  ///< of the whole sweep
  RunRange range;               ///< the runs this table holds
  std::vector<std::string> columns;
  std::vector<SweepRow> rows;
};

/// The first line of a table's CSV (without the newline).
std::string sweep_csv_comment(const std::string& fingerprint, std::uint64_t run_count,
                              RunRange range);
/// The header line of column names (without the newline), the row check `check` last.
std::string sweep_csv_header(const std::vector<std::string>& columns);
/// One row's cells as CSV (without the newline and the check): numbers shortest
/// round-trip, null empty, text quoted when it holds a comma or a quote (line breaks in a
/// reason become spaces).
std::string sweep_csv_line(const SweepRow& row);
/// The check a row's line ends with: 16 hex digits of FNV-1a over the row's cells as
/// sweep_csv_line writes them (the run index among them). A cell edited or garbled no longer
/// matches; sweep-merge and read_sweep_csv refuse it. (Rows of another sweep are told apart
/// by the table's fingerprint in its first line.)
std::string sweep_row_check(std::string_view cells);
/// The whole CSV text of a table.
std::string sweep_table_csv(const SweepTable& table);
/// Reads a table written by this module (a shard's or a whole sweep's). Throws SweepError
/// naming the file and line when it is not one.
SweepTable read_sweep_csv(const std::filesystem::path& path);

/// Writes a table's CSV row by row under a temporary name and renames it over `path` on
/// commit(); destroyed before commit() it removes the temporary file, so the target appears
/// whole or not at all. Throws std::runtime_error naming the path when writing fails.
class SweepCsvWriter {
 public:
  SweepCsvWriter(const std::filesystem::path& path, const std::string& fingerprint,
                 std::uint64_t run_count, RunRange range, const std::vector<std::string>& columns);
  ~SweepCsvWriter();
  SweepCsvWriter(const SweepCsvWriter&) = delete;
  SweepCsvWriter& operator=(const SweepCsvWriter&) = delete;
  void write(const SweepRow& row);
  /// A line already in the table's form (sweep-merge copies shards' lines as they are).
  void write_line(const std::string& csv_line);
  void commit();

 private:
  struct File;
  std::unique_ptr<File> file_;
};

/// Joins shard tables into the table of the whole sweep. Refuses (SweepError) tables of
/// different sweeps (fingerprint, run count or columns), two tables holding the same runs,
/// and runs no table holds, naming them.
SweepTable merge_sweep_tables(const std::vector<SweepTable>& shards);

/// The same for CSV files, streaming: checks every file's first lines, then copies the rows
/// in run order into `output` (atomically), checking each row's run index. The result has
/// the bytes the whole sweep run on one machine writes.
void merge_sweep_csv(const std::vector<std::filesystem::path>& inputs,
                     const std::filesystem::path& output);

}  // namespace airsusp::experiments
