// airsusp sweep: one scenario over a grid of key values and random samples, on all cores.

#include "airsusp/experiments/sweep.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "command.hpp"
#include "errors.hpp"
#include "option_values.hpp"
#include "out_folder.hpp"
#include "progress_bar.hpp"
#include "reports.hpp"
#include "scenario_inputs.hpp"

namespace airsusp::cli {
namespace {

struct SweepOptions {
  std::string file;
  std::string out_dir = "sweep";
  std::vector<std::string> vary;
  std::vector<std::string> distributions;
  std::vector<std::string> cases;
  // Read by whole_value: as unsigned options CLI11 took -1 as 18446744073709551615.
  std::string samples = "1";
  std::string seed = "1";
  std::string max_runs = std::to_string(experiments::kDefaultMaxRuns);
  std::vector<std::string> sets;
  std::string threads = "0";  // read by whole_value
  std::string shard;  // "I/N"; not given: every run
  bool check_only = false;
  bool no_figures = false;
  bool quiet = false;
};

class SweepCommand final : public Command {
 public:
  CLI::App* add_to(CLI::App& app) override;
  int run(const io::Provenance& provenance) override;

 private:
  SweepOptions options_;
  CLI::App* command_ = nullptr;
};

CLI::App* SweepCommand::add_to(CLI::App& app) {
  SweepOptions& o = options_;
  auto* sweep = app.add_subcommand(
      "sweep",
      "Run one scenario over a grid of key values and random samples, on all cores; one table "
      "row per run and system, figures and a summary");
  sweep->add_option("file", o.file, "Scenario file (YAML)")->required();
  // One value per flag, so that `--vary a=1,2 my.yaml` leaves the file to the positional.
  sweep
      ->add_option("--vary", o.vary,
                   "A grid axis: key.path=a,b,c or key.path=START:STOP:N[:log] (repeatable; "
                   "the first varies slowest)")
      ->allow_extra_args(false);
  sweep
      ->add_option("--distribution", o.distributions,
                   "A sampled key: key.path=normal(mu,sigma) or key.path=uniform(a,b) "
                   "(repeatable)")
      ->allow_extra_args(false);
  sweep
      ->add_option("--case", o.cases,
                   "A named set of overrides, NAME:key.path=value[,key.path=value...] "
                   "(repeatable; the cases together are one axis, 'case', varying slowest)")
      ->allow_extra_args(false);
  sweep->add_option("--samples", o.samples, "Random samples per grid point")->capture_default_str();
  sweep->add_option("--seed", o.seed, "Seed of the samples")->capture_default_str();
  sweep
      ->add_option("--max-runs", o.max_runs,
                   "The most runs the plan may have; a larger one is refused before anything runs")
      ->capture_default_str();
  sweep->add_option("--set", o.sets, "Override a key of every run: key.path=value (repeatable)")
      ->allow_extra_args(false);
  sweep->add_option("--threads", o.threads, "Worker threads; 0 = every core; [0, 4096]")
      ->capture_default_str();
  sweep->add_option("--shard", o.shard,
                    "Run only slice I of N (0 <= I < N), e.g. $SLURM_ARRAY_TASK_ID/8; join the "
                    "slices with sweep-merge");
  sweep->add_option("--out", o.out_dir, "Output folder: sweep.csv, sweep.md, figures/")
      ->capture_default_str();
  sweep->add_flag("--check", o.check_only,
                  "Validate every run and print the run count and fingerprint; run nothing");
  sweep->add_flag("--no-figures", o.no_figures, "Skip the gnuplot figures");
  sweep->add_flag("-q,--quiet", o.quiet, "Print nothing but errors; no progress bar");
  sweep->footer(
      "Runs are numbered 0..N-1: grid point r / samples (row-major, the last --vary fastest), "
      "sample r % samples.\nA sample depends only on the seed, its index and the key, so any "
      "--threads and any --shard split give\nthe same table, byte for byte.\n\n"
      "Examples:\n"
      "  airsusp sweep my.yaml --set systems=active \\\n"
      "      --vary air_spring.stiffness_N_m=10000:29500:40 --vary "
      "vehicle.damping_N_s_m=400:2800:25\n"
      "  airsusp sweep my.yaml --set systems=active --vary controller.type=lqr,skyhook \\\n"
      "      --set ecu.sampled=true --distribution 'vehicle.sprung_mass_kg=normal(290,15)' "
      "--samples 50\n"
      "  airsusp sweep my.yaml --vary valve.max_area_m2=3e-5:3e-4:9:log --check\n"
      "  airsusp sweep my.yaml --vary ... --no-figures \\\n"
      "      --shard $SLURM_ARRAY_TASK_ID/8 --out shard_$SLURM_ARRAY_TASK_ID  # a Slurm array "
      "task\n"
      "  airsusp sweep-merge shard_*/sweep.csv --out sweep                   # then join them");
  command_ = sweep;
  return sweep;
}

int SweepCommand::run(const io::Provenance& provenance) {
  const SweepOptions& o = options_;
  check_out_folder(o.out_dir);
  experiments::SweepSpec spec;
  spec.scenario_file = o.file;
  spec.overrides = o.sets;
  spec.vary = o.vary;
  spec.distributions = o.distributions;
  spec.cases = o.cases;
  constexpr std::uint64_t kLargest = std::numeric_limits<std::uint64_t>::max();
  spec.samples = whole_value("--samples", o.samples, 1, kLargest);
  spec.seed = whole_value("--seed", o.seed, 0, kLargest);
  spec.max_runs = whole_value("--max-runs", o.max_runs, 1, kLargest);
  const auto plan = experiments::make_sweep_plan(spec);
  experiments::RunRange range{0, plan.run_count};
  std::string shard_text;
  const int threads = static_cast<int>(whole_value("--threads", o.threads, 0, 4096));
  // Given, it is parsed even when empty: `--shard ""` (an unset $SLURM_ARRAY_TASK_ID/8 is
  // "/8") must not run every run.
  if (command_->count("--shard") > 0) {
    const auto [index, count] = experiments::parse_shard(o.shard);
    range = experiments::shard_range(plan.run_count, index, count);
    shard_text = fmt::format(", shard {}/{}", index, count);
  }
  // Every run's scenario is valid before anything runs or is written.
  experiments::validate_sweep_runs(plan, range, threads);
  const std::string runs_text = range.size() == 0
                                    ? std::string("no runs")
                                    : fmt::format("runs {} to {}", range.begin, range.end - 1);
  if (o.check_only) {
    fmt::print("{}: ok ({} runs: {} grid point{} x {} sample{}; fingerprint {}{}: {})\n", o.file,
               plan.run_count, plan.grid_points, plan.grid_points == 1 ? "" : "s", plan.samples,
               plan.samples == 1 ? "" : "s", plan.fingerprint, shard_text, runs_text);
    return 0;
  }
  const CreatedFolder folder(o.out_dir);
  try {
    experiments::SweepCsvWriter table(folder.path / "sweep.csv", plan.fingerprint, plan.run_count,
                                      range, experiments::sweep_columns(plan));
    app::ProgressBar bar(!o.quiet);
    experiments::SweepOptions options;
    options.threads = threads;
    const auto stats = experiments::run_sweep(
        plan, range, options, [&](const auto& row) { table.write(row); },
        [&](std::uint64_t done, std::uint64_t total) { bar.update_count(done, total); });
    bar.finish();
    table.commit();
    write_resolved(folder.path, o.file, o.sets, provenance);
    const auto report = experiments::write_sweep_report(folder.path, !o.no_figures);
    if (!o.quiet) {
      print_sweep_end(
          report,
          fmt::format("{} ({}{}) in {:.2f} s on {} thread{}, {:.1f} runs/s", runs_text,
                      stats.rows == 1 ? "1 row" : fmt::format("{} rows", stats.rows), shard_text,
                      stats.seconds, stats.threads, stats.threads == 1 ? "" : "s",
                      stats.seconds > 0 ? static_cast<double>(stats.runs) / stats.seconds : 0.0),
          o.out_dir);
    }
    if (stats.solver_failures > 0) {
      fmt::print(stderr,
                 "airsusp: {} run{} ended in solver_failure (see the status and reason "
                 "columns)\n",
                 stats.solver_failures, stats.solver_failures == 1 ? "" : "s");
      return kExitUnexpected;
    }
    return 0;
  } catch (...) {
    folder.undo();
    throw;
  }
}

}  // namespace

std::unique_ptr<Command> make_sweep_command() { return std::make_unique<SweepCommand>(); }

}  // namespace airsusp::cli
