#pragma once
/// `airsusp sweep`: one scenario run over a grid of key values and, optionally, over random
/// samples of other keys; one row of inputs and figures of merit per run and system.
///
/// Runs are numbered 0 … run_count − 1. Run r is grid point g = r / samples and sample
/// s = r % samples: the samples of one grid point are neighbours. The grid is row-major in
/// the order the axes were given: the first `--vary` changes slowest, the last fastest.
/// Each sampled value depends only on (seed, sample index s, key): every grid point sees the
/// same samples (common random numbers), and a run's inputs depend on nothing but the plan
/// and its index, so any thread count, order or split into shards gives the same rows.
///
/// The table is CSV: a comment line "# airsusp sweep fingerprint=<16 hex> runs=<N>
/// range=<begin>:<end>", a header of column names, then the rows in run order. Numbers are
/// written in their shortest round-trip form, so the same plan writes the same bytes.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "airsusp/io/scenario_file.hpp"

namespace airsusp::experiments {

/// A sweep that cannot be planned, run or merged; what() is the whole message for the user.
/// It is bad input (exit status 2), like a scenario error.
class SweepError : public io::ScenarioError {
 public:
  using io::ScenarioError::ScenarioError;
};

/// What a caller asks for, in the command line's own syntax.
/// The default of SweepSpec::max_runs: a million runs, hours on a workstation.
inline constexpr std::uint64_t kDefaultMaxRuns = 1'000'000;
/// The most values one `--vary` range (START:STOP:N) may have.
inline constexpr std::uint64_t kMaxAxisPoints = 1'000'000;

struct SweepSpec {
  /// The scenario as a file, or (when `scenario_file` is empty) as YAML text.
  std::filesystem::path scenario_file;
  std::string scenario_yaml;
  std::string origin = "<text>";           ///< names the text in messages
  std::filesystem::path base_dir = ".";    ///< resolves relative paths in the text
  std::vector<std::string> overrides;      ///< "key.path=value", as `--set`
  std::vector<std::string> vary;           ///< "key.path=a,b,c" or "key.path=START:STOP:N[:log]"
  std::vector<std::string> distributions;  ///< "key.path=normal(mu,sigma)" or "=uniform(a,b)"
  /// "NAME:key.path=value[,key.path=value...]": named sets of overrides, together one axis
  /// "case" (before the --vary axes, so it varies slowest).
  std::vector<std::string> cases;
  std::uint64_t samples = 1;  ///< random samples per grid point, ≥ 1
  std::uint64_t seed = 1;     ///< of the samples
  /// The most runs the plan may have (`--max-runs`): a larger plan is refused before
  /// anything is expanded or run, with the number it would have.
  std::uint64_t max_runs = kDefaultMaxRuns;
};

/// One grid axis: a key and its values. A value is a number (written in its shortest
/// round-trip form) or a YAML scalar kept as text (e.g. a controller type). A case axis
/// (key "case") holds named sets of overrides instead: value i is the name of case i and
/// `cases[i]` its overrides, applied together.
struct SweepAxis {
  std::string key;
  std::vector<std::variant<double, std::string>> values;
  std::string argument;                          ///< as given, for messages
  std::vector<std::vector<io::Override>> cases;  ///< a case axis only
  std::vector<std::string> case_arguments;       ///< each case as given
};

/// Parses `--case` arguments ("NAME:key=value[,key=value...]") into one case axis. Throws
/// SweepError naming the argument when one is malformed, a name is not [A-Za-z0-9_.-]+ or
/// is given twice, or a case sets a key twice.
SweepAxis parse_cases(const std::vector<std::string>& texts);

enum class DistributionKind { kNormal, kUniform };

/// One sampled key: normal(mu, sigma) with sigma ≥ 0, or uniform(a, b) on [a, b), a ≤ b.
struct SweepDistribution {
  std::string key;
  DistributionKind kind = DistributionKind::kNormal;
  double a = 0.0;  ///< mu, or the lower end
  double b = 0.0;  ///< sigma, or the upper end
  std::string argument;
};

/// Parses one `--vary` argument. Throws SweepError naming the argument and the accepted
/// forms when it is malformed (e.g. "k=1:2", "k=", "k=1,,2", N < 1, a log range through 0).
SweepAxis parse_vary(const std::string& text);

/// Parses one `--distribution` argument; throws SweepError as parse_vary does.
SweepDistribution parse_distribution(const std::string& text);

/// A checked plan: the scenario, its overrides, the axes and the distributions. Built by
/// make_sweep_plan; cheap to copy.
struct SweepPlan {
  std::string scenario_yaml;
  std::string origin;
  std::filesystem::path base_dir;
  std::vector<io::Override> overrides;
  std::vector<SweepAxis> axes;
  std::vector<SweepDistribution> distributions;
  std::uint64_t samples = 1;
  std::uint64_t seed = 1;
  std::uint64_t grid_points = 1;  ///< product of the axes' sizes
  std::uint64_t run_count = 1;    ///< grid_points × samples
  /// 16 hex digits of a 64-bit FNV-1a hash of the scenario text, the overrides, the axes,
  /// the distributions, samples and seed: the same sweep has the same fingerprint on any
  /// machine (files the scenario refers to, such as road profiles, are not hashed).
  std::string fingerprint;
};

/// Reads the scenario and checks the plan before anything runs: the syntax of every
/// argument, no key given twice, the overrides, every value of every axis (with the other
/// axes at their first values) and the smallest and largest value each distribution
/// draws; each is loaded as the scenario file loader loads `--set`, so an unknown key or a
/// value out of range gets the loader's message (did-you-mean, accepted range and unit)
/// naming the `--vary` or `--distribution` argument. Throws SweepError or io::ScenarioError.
SweepPlan make_sweep_plan(const SweepSpec& spec);

/// A half-open range of run indices [begin, end).
struct RunRange {
  std::uint64_t begin = 0;
  std::uint64_t end = 0;
  std::uint64_t size() const { return end - begin; }
  bool operator==(const RunRange&) const = default;
};

/// The runs of shard `index` of `count` (0 ≤ index < count): contiguous, disjoint, covering
/// 0 … run_count − 1 together, sizes differing by at most one, the first shards the larger.
RunRange shard_range(std::uint64_t run_count, std::uint64_t index, std::uint64_t count);

/// Parses "I/N" (0 ≤ I < N, e.g. "$SLURM_ARRAY_TASK_ID/4"); throws SweepError.
std::pair<std::uint64_t, std::uint64_t> parse_shard(const std::string& text);

/// The overrides of one run beyond the plan's own: one per axis, then one per distribution.
std::vector<io::Override> run_overrides(const SweepPlan& plan, std::uint64_t run);

/// The value a distribution draws for sample `sample` under `seed` (see the file comment).
/// Uses only IEEE arithmetic, sqrt and a logarithm of its own, so it is the same with any
/// standard library: a counter-based generator (SplitMix64 finaliser over seed, key hash and
/// sample) and the inverse normal CDF of Wichura's AS 241.
double sample_value(const SweepDistribution& distribution, std::uint64_t seed,
                    std::uint64_t sample);

/// The uniform number in (0, 1) behind a sample: (bits >> 11) + 0.5 over 2^53.
double sample_uniform(std::uint64_t seed, const std::string& key, std::uint64_t sample);

/// Φ⁻¹(p), the standard normal quantile, for p in (0, 1) (AS 241, PPND16: about 1e-16
/// relative).
double normal_quantile(double p);

/// The scenario of one run, loaded with the plan's and the run's overrides. Throws
/// SweepError naming the run and its inputs when that combination is not a valid scenario.
io::Scenario run_scenario(const SweepPlan& plan, std::uint64_t run);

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

/// Loads the scenario of every run in `range` (on `threads` threads, 0 = all cores) and
/// throws the error of the lowest-numbered run that is not a valid scenario: combinations
/// the per-key checks of make_sweep_plan cannot see (e.g. a minimum pressure above a
/// maximum). Nothing is simulated.
void validate_sweep_runs(const SweepPlan& plan, RunRange range, int threads = 0);

struct SweepOptions {
  int threads = 0;  ///< worker threads; 0 = std::thread::hardware_concurrency()
  /// k: the reorder buffer holds at most threads × k finished runs that wait for an earlier
  /// one, so memory does not grow with the number of runs. ≥ 1.
  int window_per_thread = 4;
};

struct SweepStats {
  std::uint64_t runs = 0;
  std::uint64_t rows = 0;
  int threads = 0;
  std::size_t window = 0;             ///< threads × k
  std::size_t max_buffered_runs = 0;  ///< most finished runs held at once; ≤ window
  std::uint64_t solver_failures = 0;  ///< runs with a row whose status is solver_failure
  double seconds = 0.0;               ///< wall time
};

/// Receives rows in run order (a run's rows together); called on the calling thread only.
using SweepSink = std::function<void(const SweepRow& row)>;
/// Called on the calling thread now and then with the runs finished and the runs in all.
using SweepProgressFn = std::function<void(std::uint64_t done, std::uint64_t total)>;

/// Runs `range` of the plan on a pool of threads and hands each run's rows to `sink` in
/// run order, as soon as all earlier runs are done (a bounded reorder buffer). Rethrows
/// the first exception of a run or of the sink after stopping the pool.
SweepStats run_sweep(const SweepPlan& plan, RunRange range, const SweepOptions& options,
                     const SweepSink& sink, const SweepProgressFn& progress = {});

/// A table in memory: a shard's or a whole sweep's.
struct SweepTable {
  std::string fingerprint;
  std::uint64_t run_count = 0;  ///< of the whole sweep
  RunRange range;               ///< the runs this table holds
  std::vector<std::string> columns;
  std::vector<SweepRow> rows;
};

/// Runs `range` and keeps the rows (for callers such as the Python module; a table of many
/// runs is better streamed with run_sweep).
SweepTable run_sweep_table(const SweepPlan& plan, RunRange range, const SweepOptions& options = {},
                           const SweepProgressFn& progress = {});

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

/// What a sweep's table says, read back (streaming) for the summary and the figures.
struct SweepReport {
  std::uint64_t rows = 0;
  std::vector<std::pair<std::string, std::uint64_t>> status_counts;  ///< by first appearance
  std::string markdown;                   ///< sweep.md: plan, ends, best runs, the Pareto front
  std::vector<std::string> figure_files;  ///< relative to the output folder
};

/// Reads `out_dir`/sweep.csv and writes `out_dir`/sweep.md and, when `figures`, for every
/// numeric input key the peak body acceleration, a_w and max |travel| against it, and a_w
/// against max |travel| with the Pareto front (no other run has both less a_w and less
/// travel), as SVG in figures/ (runs that ended ok only), with their data as CSV there.
SweepReport write_sweep_report(const std::filesystem::path& out_dir, bool figures);

}  // namespace airsusp::experiments
