#pragma once
/// The plan of `airsusp sweep`: one scenario over a grid of key values and, optionally,
/// random samples of other keys; its arguments, its size and the scenario of each run.
///
/// Runs are numbered 0 … run_count − 1. Run r is grid point g = r / samples and sample
/// s = r % samples: the samples of one grid point are neighbours. The grid is row-major in
/// the order the axes were given: the first `--vary` changes slowest, the last fastest.
/// Each sampled value depends only on (seed, sample index s, key): every grid point sees the
/// same samples (common random numbers), and a run's inputs depend on nothing but the plan
/// and its index, so any thread count, order or split into shards gives the same rows.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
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

}  // namespace airsusp::experiments
