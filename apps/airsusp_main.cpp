// The airsusp command line.

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "airsusp/control/controller_registry.hpp"
#include "airsusp/experiments/compare.hpp"
#include "airsusp/experiments/frequency.hpp"
#include "airsusp/experiments/reproduce.hpp"
#include "airsusp/experiments/robustness.hpp"
#include "airsusp/experiments/run_scenarios.hpp"
#include "airsusp/experiments/sweep.hpp"
#include "airsusp/io/car_report.hpp"
#include "airsusp/io/output_folder.hpp"
#include "airsusp/io/margins_report.hpp"
#include "airsusp/io/scenario_file.hpp"
#include "interrupts.hpp"
#include "progress_bar.hpp"

namespace {

constexpr int kExitUnexpected = 1;  // a run ended other than expected, or output failed
constexpr int kExitBadInput = 2;    // bad command line or scenario

using airsusp::experiments::RunReport;

/// The last line of `run` and `reproduce`: whether every run ended as expected, and where
/// the report is.
void print_outcome_line(const RunReport& report, const std::string& out_dir) {
  std::size_t unexpected = 0;
  std::string first;
  for (const auto& run : report.runs) {
    if (run.result.status == run.expected) continue;
    if (unexpected++ == 0) {
      first = fmt::format("{}/{}: {} at t = {:.4f} s", run.scenario,
                          airsusp::sim::to_string(run.result.system),
                          airsusp::sim::to_string(run.result.status), run.result.t_end_s);
    }
  }
  const std::string page = (std::filesystem::path(out_dir) / "index.html").string();
  if (unexpected == 0) {
    fmt::print("airsusp: every run ended as expected ({} of {}); report: {}\n", report.runs.size(),
               report.runs.size(), page);
  } else {
    fmt::print("airsusp: {} of {} runs did not end as expected ({}{}); report: {}\n", unexpected,
               report.runs.size(), first, unexpected > 1 ? ", ..." : "", page);
  }
}

/// The summary, the unexpected ends and the timing, as `run` and `reproduce` print them.
void print_report(const RunReport& report, const std::string& out_dir, bool figures) {
  std::fputs(report.summary_markdown.c_str(), stdout);
  std::fputs("\n", stdout);
  for (const auto& run : report.runs) {
    if (run.result.status != run.expected) {
      fmt::print("UNEXPECTED: {}/{} ended {} (expected {}): {}\n", run.scenario,
                 airsusp::sim::to_string(run.result.system),
                 airsusp::sim::to_string(run.result.status), airsusp::sim::to_string(run.expected),
                 run.result.reason);
    }
  }
  fmt::print("{} runs simulated in {:.3f} s; outputs{} written to {} in {:.3f} s\n",
             report.runs.size(), report.simulation_seconds, figures ? " and figures" : "", out_dir,
             report.output_seconds);
  print_outcome_line(report, out_dir);
}

std::vector<airsusp::io::Override> parse_overrides(const std::vector<std::string>& sets) {
  std::vector<airsusp::io::Override> overrides;
  for (const auto& s : sets) overrides.push_back(airsusp::io::parse_override(s));
  return overrides;
}

/// `folder`/scenario.resolved.yaml: the scenario a command ran, every key as run, headed by
/// what wrote it.
void write_resolved(const std::filesystem::path& folder, const std::string& file,
                    const std::vector<std::string>& sets,
                    const airsusp::io::Provenance& provenance) {
  const auto scenario = airsusp::io::load_scenario_file(file, parse_overrides(sets));
  airsusp::io::write_resolved_scenario(folder / "scenario.resolved.yaml", scenario,
                                       airsusp::io::resolved_header(provenance));
}

/// The output folders this command creates (the topmost folder of each that did not exist):
/// when the command fails afterwards (a full disk), the files it wrote there and the folders
/// are removed again, so that a failure leaves no half output set behind.
std::vector<std::filesystem::path>& new_out_folders() {
  static std::vector<std::filesystem::path> folders;
  return folders;
}

void remove_new_out_folders() {
  std::error_code ec;
  for (const auto& top : new_out_folders()) {
    const auto root = std::filesystem::weakly_canonical(top, ec);
    for (const auto& file : airsusp::io::committed_files()) {
      const auto f = std::filesystem::weakly_canonical(file, ec);
      const auto rel = f.lexically_relative(root);
      if (!rel.empty() && *rel.begin() != "..") std::filesystem::remove(f, ec);
    }
    // The folders left empty, deepest first; a folder holding anything else stays.
    std::vector<std::filesystem::path> dirs;
    for (auto it = std::filesystem::recursive_directory_iterator(top, ec);
         !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
      if (it->is_directory(ec) && !it->is_symlink(ec)) dirs.push_back(it->path());
    }
    std::sort(dirs.begin(), dirs.end(),
              [](const auto& a, const auto& b) { return a.string().size() > b.string().size(); });
    for (const auto& d : dirs) std::filesystem::remove(d, ec);  // only if empty
    std::filesystem::remove(top, ec);
  }
}

/// An output folder: refused (exit 2) when it is empty, or it or a folder above it is a
/// file, or it cannot be created (a read-only place, /proc), before anything runs.
void check_out_folder(const std::string& folder, const std::string& option = "--out") {
  if (folder.empty()) {
    throw airsusp::io::ScenarioError(
        fmt::format("{}: an empty folder name; give the folder to write to", option));
  }
  std::error_code ec;
  std::filesystem::path missing;  // the topmost folder that does not exist yet
  for (std::filesystem::path p = folder; !p.empty(); p = p.parent_path()) {
    const auto link = std::filesystem::symlink_status(p, ec);
    std::error_code followed;
    const auto status = std::filesystem::status(p, followed);
    if (std::filesystem::is_symlink(link) && !std::filesystem::exists(status)) {
      // A link to nowhere (an unmounted share) or a loop: never removed, never followed.
      std::error_code read;
      const std::string target = std::filesystem::read_symlink(p, read).string();
      throw airsusp::io::ScenarioError(fmt::format(
          "{} {}: {} is a link to {}, which {}; mount or create it, or give another folder", option,
          folder, p.string(), target,
          followed.value() == ELOOP ? "leads round in a loop" : "does not exist"));
    }
    if (std::filesystem::exists(status) && !std::filesystem::is_directory(status)) {
      throw airsusp::io::ScenarioError(
          p == std::filesystem::path(folder)
              ? fmt::format("{} {}: is a file, not a folder", option, folder)
              : fmt::format("{} {}: {} is a file, not a folder", option, folder, p.string()));
    }
    if (!std::filesystem::exists(status)) missing = p;
    if (p == p.parent_path()) break;
  }
  if (missing.empty()) {
    // A folder that is there must take new files (a read-only mount, no permission).
    if (::access(folder.c_str(), W_OK | X_OK) != 0) {
      throw airsusp::io::ScenarioError(fmt::format("{} {}: cannot write into the folder: {}",
                                                   option, folder, std::strerror(errno)));
    }
    // What an earlier command killed outright (SIGKILL, a power cut) left half-written.
    airsusp::io::remove_stale_temporaries(folder);
    return;
  }
  // Created now to know that it can be, and removed again until the outputs are written:
  // each folder this made, deepest first, and only while empty.
  std::filesystem::create_directories(folder, ec);
  const std::string why = ec ? ec.message() : "";
  for (std::filesystem::path p = folder;; p = p.parent_path()) {
    std::error_code ignored;
    if (std::filesystem::is_directory(std::filesystem::symlink_status(p, ignored))) {
      std::filesystem::remove(p, ignored);
    }
    if (p == missing || p.empty() || p == p.parent_path()) break;
  }
  if (!why.empty()) {
    throw airsusp::io::ScenarioError(
        fmt::format("{} {}: cannot create the folder: {}", option, folder, why));
  }
  new_out_folders().push_back(missing);
}

/// Loads every file; all must be valid before anything runs.
std::vector<airsusp::sim::Scenario> load_all(const std::vector<std::string>& files,
                                             const std::vector<std::string>& sets) {
  const auto overrides = parse_overrides(sets);
  std::vector<airsusp::sim::Scenario> scenarios;
  std::set<std::string> names;
  for (const auto& file : files) {
    scenarios.push_back(airsusp::io::load_scenario_file(file, overrides));
    if (!names.insert(scenarios.back().name).second) {
      throw airsusp::io::ScenarioError(
          fmt::format("{}: name: value '{}' is already the name of another scenario given; "
                      "outputs would overwrite each other",
                      file, scenarios.back().name));
    }
  }
  return scenarios;
}

/// Creates `dir` when missing; on failure afterwards, `undo` removes it again if it is still
/// empty, so bad input leaves nothing behind.
struct CreatedFolder {
  explicit CreatedFolder(const std::filesystem::path& dir)
      : path(dir), created(std::filesystem::create_directories(dir)) {}
  void undo() const {
    std::error_code ec;
    if (created) std::filesystem::remove(path, ec);  // removes an empty folder only
  }
  std::filesystem::path path;
  bool created;
};

void print_sweep_end(const airsusp::experiments::SweepReport& report, const std::string& what,
                     const std::string& out_dir) {
  std::fputs(report.markdown.c_str(), stdout);
  fmt::print("\n{}; written to {}\n", what, out_dir);
}

}  // namespace

namespace {
int run_command(int argc, char** argv);
}  // namespace

/// The command, then the standard output flushed: a table or defaults file cut short by a
/// full disk or a closed pipe is an error, not exit 0.
int main(int argc, char** argv) {
  airsusp::cli::start_interrupt_handling();
  const int status = run_command(argc, argv);
  if (std::fflush(stdout) != 0 || std::ferror(stdout) != 0) {
    fmt::print(stderr, "airsusp: error: cannot write the standard output: {}\n",
               std::strerror(errno));
    return status == 0 ? kExitUnexpected : status;
  }
  return status;
}

namespace {

int run_command(int argc, char** argv) {
  CLI::App app{"airsusp - simulation and control of active pneumatic (air-spring) suspensions"};
  app.set_version_flag("--version", std::string("airsusp ") + AIRSUSP_VERSION);
  app.require_subcommand(1);
  app.footer(
      "Examples:\n"
      "  airsusp reproduce                          # the thesis' tests into results/\n"
      "  airsusp defaults > my.yaml                 # every key, default and unit\n"
      "  airsusp run my.yaml                        # run a scenario into runs/my/\n"
      "  airsusp run my.yaml --set road.type=iso8608 --set road.speed_m_s=25\n"
      "  airsusp check scenarios/*.yaml             # validate only\n"
      "  airsusp sweep my.yaml --vary air_spring.stiffness_N_m=10000:30000:11  # one key, 11 runs");

  bool quiet = false;
  bool no_figures = false;
  std::string out_dir = "results";
  std::string run_out;  // empty: experiments::default_run_folder of the files
  airsusp::io::Provenance provenance;
  provenance.command_line = airsusp::io::command_line_of(argc, argv);
  std::vector<std::string> files;
  std::vector<std::string> sets;

  auto* reproduce =
      app.add_subcommand("reproduce",
                         "Run the thesis' tests 1, 2, 3a and 3b, active and passive; write CSV, "
                         "summary.json, summary.md, figures and index.html");
  reproduce->add_option("--out", out_dir, "Output folder (created when missing)")
      ->capture_default_str();
  reproduce->add_flag("--no-figures", no_figures, "Skip the gnuplot figures");
  reproduce->add_flag("-q,--quiet", quiet, "Print nothing but errors");
  reproduce->footer("Example:\n  airsusp reproduce --out results");

  auto* run = app.add_subcommand("run", "Run scenario files and write their results");
  run->add_option("files", files, "Scenario files (YAML)")->required();
  run->add_option("--out", run_out,
                  "Output folder (created when missing); default runs/<file stem>, the stems "
                  "of several files joined by '+'");
  run->add_option("--set", sets, "Override a key: key.path=value (repeatable)");
  run->add_flag("--no-figures", no_figures, "Skip the gnuplot figures");
  run->add_flag("-q,--quiet", quiet, "Print nothing but errors; no progress bar");
  run->footer(
      "A re-run into a folder removes the files the previous run wrote there (listed in its\n"
      ".airsusp-outputs) that it does not write again; no other file.\n\n"
      "Examples:\n"
      "  airsusp run my.yaml                          # into runs/my/\n"
      "  airsusp run scenarios/test2_bump_5cm.yaml --set vehicle.sprung_mass_kg=320 --out heavy\n"
      "  airsusp run a.yaml b.yaml --out both --no-figures");

  auto* check = app.add_subcommand(
      "check",
      "Validate scenario files without running them and describe each car at rest: static "
      "pressure and its margins, passive and linearised active modes, stroke, warnings");
  bool check_json = false;
  check->add_option("files", files, "Scenario files (YAML)")->required();
  check->add_option("--set", sets, "Override a key: key.path=value (repeatable)");
  check->add_flag("--json", check_json,
                  "Print one JSON object a file (one line each) instead of the text");
  check->footer(
      "Examples:\n"
      "  airsusp check my.yaml --set solver.rel_tol=1e-6\n"
      "  airsusp check scenarios/test2_bump_5cm.yaml --set vehicle.sprung_mass_kg=450\n"
      "  airsusp check scenarios/test2_bump_5cm.yaml --set preset=realistic --json");

  auto* compare = app.add_subcommand(
      "compare",
      "Run the passive car once and each controller on your scenarios (or the built-in roads); "
      "one table with improvements over passive, overlaid traces, comfort against travel");
  std::vector<std::string> compare_files;
  std::string controllers_text;
  std::string preset = "realistic";
  double iso_duration = 5.0;
  std::string compare_out = "compare";
  compare->add_option("files", compare_files,
                      "Scenario files (YAML), each a road named by its scenario name; none: the "
                      "built-in roads (thesis tests 2 and 3a, ISO 8608 B-D at 50 and 90 km/h)");
  compare->add_option("--out", compare_out, "Output folder")->capture_default_str();
  compare->add_option("--controllers", controllers_text,
                      "Comma-separated controller.type values, each designed from the "
                      "scenario's design model (default: every controller); the passive car "
                      "always runs once per road");
  compare->add_option("--preset", preset, "Built-in roads only: thesis or realistic")
      ->capture_default_str();
  compare
      ->add_option("--iso-duration", iso_duration,
                   "Built-in roads only: length of each ISO 8608 run [s]")
      ->capture_default_str();
  compare->add_option("--set", sets, "Override a key of every run: key.path=value (repeatable)")
      ->allow_extra_args(false);
  compare->add_flag("--no-figures", no_figures, "Skip the gnuplot figures");
  compare->add_flag("-q,--quiet", quiet, "Print nothing but errors; no progress bar");
  compare->footer(
      "Exit status 1 when a run ended early (its row then has no figures), 2 for bad input.\n\n"
      "Examples:\n  airsusp compare my.yaml --controllers lqr,skyhook --out compare\n"
      "  airsusp compare a.yaml b.yaml --set vehicle.sprung_mass_kg=450\n"
      "  airsusp compare --preset realistic --iso-duration 3   # the built-in roads");

  auto* sizing = app.add_subcommand(
      "valve-sizing",
      "Smallest valve at which a controller halves test 2's peak body acceleration");
  std::string sizing_controllers =
      fmt::format("{}", fmt::join(airsusp::experiments::SizingOptions{}.controllers, ","));
  int sizing_points = 9;
  double sizing_max = 16.0;
  std::string sizing_out = "valve_sizing";
  sizing->add_option("--out", sizing_out, "Output folder")->capture_default_str();
  sizing->add_option("--controllers", sizing_controllers, "Comma-separated list")
      ->capture_default_str();
  sizing->add_option("--points", sizing_points, "Valve sizes on the grid")->capture_default_str();
  sizing->add_option("--max-factor", sizing_max, "Largest area, in thesis Amax (3e-5 m2)")
      ->capture_default_str();
  sizing->add_option("--set", sets, "Override a key of every run: key.path=value (repeatable)");
  sizing->add_flag("--no-figures", no_figures, "Skip the figure");
  sizing->add_flag("-q,--quiet", quiet, "Print nothing but errors");
  sizing->footer("Example:\n  airsusp valve-sizing --out valve_sizing");

  auto* sweep = app.add_subcommand(
      "sweep",
      "Run one scenario over a grid of key values and random samples, on all cores; one table "
      "row per run and system, figures and a summary");
  std::string sweep_file;
  std::string sweep_out = "sweep";
  std::vector<std::string> vary;
  std::vector<std::string> distributions;
  std::uint64_t samples = 1;
  std::uint64_t seed = 1;
  int threads = 0;
  std::string shard;
  bool check_only = false;
  sweep->add_option("file", sweep_file, "Scenario file (YAML)")->required();
  // One value per flag, so that `--vary a=1,2 my.yaml` leaves the file to the positional.
  sweep
      ->add_option("--vary", vary,
                   "A grid axis: key.path=a,b,c or key.path=START:STOP:N[:log] (repeatable; "
                   "the first varies slowest)")
      ->allow_extra_args(false);
  sweep
      ->add_option("--distribution", distributions,
                   "A sampled key: key.path=normal(mu,sigma) or key.path=uniform(a,b) "
                   "(repeatable)")
      ->allow_extra_args(false);
  std::vector<std::string> cases;
  sweep
      ->add_option("--case", cases,
                   "A named set of overrides, NAME:key.path=value[,key.path=value...] "
                   "(repeatable; the cases together are one axis, 'case', varying slowest)")
      ->allow_extra_args(false);
  sweep->add_option("--samples", samples, "Random samples per grid point")->capture_default_str();
  sweep->add_option("--seed", seed, "Seed of the samples")->capture_default_str();
  std::uint64_t max_runs = airsusp::experiments::kDefaultMaxRuns;
  sweep
      ->add_option("--max-runs", max_runs,
                   "The most runs the plan may have; a larger one is refused before anything runs")
      ->capture_default_str();
  sweep->add_option("--set", sets, "Override a key of every run: key.path=value (repeatable)")
      ->allow_extra_args(false);
  sweep->add_option("--threads", threads, "Worker threads; 0 = every core")
      ->check(CLI::Range(0, 4096))
      ->capture_default_str();
  sweep->add_option("--shard", shard,
                    "Run only slice I of N (0 <= I < N), e.g. $SLURM_ARRAY_TASK_ID/8; join the "
                    "slices with sweep-merge");
  sweep->add_option("--out", sweep_out, "Output folder: sweep.csv, sweep.md, figures/")
      ->capture_default_str();
  sweep->add_flag("--check", check_only,
                  "Validate every run and print the run count and fingerprint; run nothing");
  sweep->add_flag("--no-figures", no_figures, "Skip the gnuplot figures");
  sweep->add_flag("-q,--quiet", quiet, "Print nothing but errors; no progress bar");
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

  auto* merge = app.add_subcommand(
      "sweep-merge",
      "Join the shard tables of one sweep into the table one machine would have made");
  std::vector<std::string> tables;
  std::string merge_out = "sweep";
  merge->add_option("tables", tables, "sweep.csv of every shard, in any order")->required();
  merge->add_option("--out", merge_out, "Output folder: sweep.csv, sweep.md, figures/")
      ->capture_default_str();
  merge->add_flag("--no-figures", no_figures, "Skip the gnuplot figures");
  merge->add_flag("-q,--quiet", quiet, "Print nothing but errors");
  merge->footer(
      "Refuses tables of different sweeps (the fingerprint in their first line), two tables "
      "holding the same runs,\nand runs no table holds.\n\n"
      "Example:\n  airsusp sweep-merge shard_*/sweep.csv --out sweep");

  auto* margins = app.add_subcommand(
      "margins",
      "Stability margins of a scenario's sampled loop: closed-loop poles, gain, phase, delay "
      "and disk margins at the valve command");
  std::string margins_file;
  bool margins_json = false;
  margins->add_option("file", margins_file, "Scenario file (YAML)")->required();
  margins->add_option("--set", sets, "Override a key: key.path=value (repeatable)");
  margins->add_flag("--json", margins_json,
                    "Print JSON (margins, poles and the linearised blocks) instead of a table");
  margins->footer(
      "The loop is linearised about the plant's static point, once with the valve's charging "
      "slope and once\nwith its venting slope; the controller is the one designed from the "
      "design model.\n\n"
      "Examples:\n"
      "  airsusp margins scenarios/test2_bump_5cm.yaml --set preset=realistic\n"
      "  airsusp margins my.yaml --set ecu.delay_samples=2 --set vehicle.sprung_mass_kg=450\n"
      "  airsusp margins my.yaml --set preset=realistic --json > margins.json");

  auto* robustness = app.add_subcommand(
      "robustness",
      "Run a scenario's controllers, each designed once, on perturbed plants (delay, spool, "
      "body mass, sensor noise, valve size); a table of who settles, and figures");
  std::string robustness_file;
  std::string robustness_out = "robustness";
  std::string robustness_controllers;
  std::vector<std::string> robustness_cases;
  std::vector<std::string> robustness_vary;
  robustness->add_option("file", robustness_file, "Scenario file (YAML)")->required();
  robustness->add_option("--set", sets, "Override a key of every run: key.path=value (repeatable)")
      ->allow_extra_args(false);
  robustness->add_option(
      "--controllers", robustness_controllers,
      fmt::format("Comma-separated controller.type values (default {})",
                  fmt::join(airsusp::experiments::default_robustness_controllers(), ",")));
  robustness
      ->add_option("--case", robustness_cases,
                   "A perturbed plant, NAME:key.path=value[,key.path=value...] (repeatable; "
                   "replaces the default cases)")
      ->allow_extra_args(false);
  robustness
      ->add_option("--vary", robustness_vary,
                   "A grid axis of perturbations, key.path=a,b,c or START:STOP:N[:log] "
                   "(repeatable; without --case it replaces the default cases)")
      ->allow_extra_args(false);
  robustness->add_option("--threads", threads, "Worker threads; 0 = every core")
      ->check(CLI::Range(0, 4096));
  robustness->add_option("--out", robustness_out, "Output folder")->capture_default_str();
  robustness->add_flag("--no-figures", no_figures, "Skip the gnuplot figures");
  robustness->add_flag("-q,--quiet", quiet, "Print nothing but errors; no progress bar");
  robustness->footer(
      "Keys set by a case or --vary are the plant's: the controller stays designed for the "
      "design model\n(the scenario's plant and its design: section). Default cases, from the "
      "scenario's own car: nominal, ECU\ndelay 1 and 2 samples, spool 45 and 40 Hz and damping "
      "0.5, the body at 200/290 and 450/290 of its\nmass (200 and 450 kg for the thesis' car), "
      "delay 1 + spool 45 Hz + the heavy body, sensor noise,\nvalve area x0.7 and x1.5.\n\n"
      "Examples:\n"
      "  airsusp robustness scenarios/test2_bump_5cm.yaml --set preset=realistic --set "
      "duration_s=5\n"
      "  airsusp robustness my.yaml --controllers lqr --vary vehicle.sprung_mass_kg=200:500:7 "
      "--vary ecu.delay_samples=0,1,2,3");

  auto* frequency = app.add_subcommand(
      "frequency",
      "Transmissibility of body acceleration, travel and tyre load over road height, passive "
      "and per controller, linearised and by stepped sines; a table, figures and a page");
  std::string frequency_file;
  std::string frequency_controllers;
  std::string frequency_method = "both";
  std::string frequency_out = "frequency";
  frequency->add_option("file", frequency_file, "Scenario file (YAML)")->required();
  frequency->add_option("--set", sets, "Override a key of every run: key.path=value (repeatable)")
      ->allow_extra_args(false);
  frequency->add_option("--controllers", frequency_controllers,
                        "Comma-separated controller.type values (default: the scenario's own)");
  // Numbers read as text: airsusp checks them and names the option, value and range.
  airsusp::experiments::FrequencySpecText frequency_text;
  frequency->add_option("--f-min", frequency_text.f_min_Hz, "Lowest frequency [Hz]")
      ->capture_default_str();
  frequency->add_option("--f-max", frequency_text.f_max_Hz, "Highest frequency [Hz]")
      ->capture_default_str();
  frequency->add_option("--points", frequency_text.points, "Log-spaced frequencies, 2 to 2000")
      ->capture_default_str();
  frequency->add_option("--method", frequency_method, "linear, simulation or both")
      ->capture_default_str();
  frequency
      ->add_option("--amplitude-m", frequency_text.amplitude_m,
                   "Road amplitude of the stepped sines [m]")
      ->capture_default_str();
  frequency->add_option("--threads", frequency_text.threads, "Worker threads; 0 = every core")
      ->capture_default_str();
  frequency->add_option("--out", frequency_out, "Output folder")->capture_default_str();
  frequency->add_flag("--no-figures", no_figures, "Skip the gnuplot figures");
  frequency->add_flag("-q,--quiet", quiet, "Print nothing but errors; no progress bar");
  frequency->footer(
      "Writes frequency.csv, frequency.md, figures/frequency_*.svg and index.html "
      "(docs/frequency.md).\n\n"
      "Examples:\n"
      "  airsusp frequency scenarios/test2_bump_5cm.yaml --out frequency\n"
      "  airsusp frequency scenarios/test2_bump_5cm.yaml --set preset=realistic "
      "--controllers lqr,limited_backstepping\n"
      "  airsusp frequency my.yaml --method linear --f-min 0.1 --f-max 50 --points 200");

  auto* defaults = app.add_subcommand(
      "defaults", "Print a complete, commented scenario with every key, default and unit");
  std::string defaults_preset = "thesis";
  defaults
      ->add_option("--preset", defaults_preset,
                   "thesis (the thesis' car and law) or realistic (a real valve, ECU, spring, "
                   "bump stops and the LQR)")
      ->capture_default_str();
  defaults->footer(
      "Examples:\n  airsusp defaults > my.yaml && airsusp run my.yaml\n"
      "  airsusp defaults --preset realistic > my.yaml   # the starting point for your own car");

  // A first word that is no command is named as such (CLI11 would say a command is missing).
  if (argc > 1 && argv[1][0] != '-') {
    std::vector<std::string> names;
    for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
    if (std::find(names.begin(), names.end(), argv[1]) == names.end()) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      fmt::print(stderr, "airsusp: error: '{}' is not a command; the commands are {}\n", argv[1],
                 list);
      return kExitBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // One line in airsusp's own form, naming the command to ask for help.
    std::string command = "airsusp";
    for (const CLI::App* sub : app.get_subcommands()) command += " " + sub->get_name();
    std::string what = e.what();
    std::replace(what.begin(), what.end(), '\n', ' ');
    fmt::print(stderr, "airsusp: error: {}; see {} --help\n", what, command);
    return kExitBadInput;
  }

  try {
    // An output folder that cannot be one is refused before anything runs.
    const std::pair<CLI::App*, const std::string*> outs[] = {
        {reproduce, &out_dir},         {run, &run_out},
        {compare, &compare_out},       {sizing, &sizing_out},
        {sweep, &sweep_out},           {merge, &merge_out},
        {robustness, &robustness_out}, {frequency, &frequency_out}};
    for (const auto& [command, folder] : outs) {
      // run's default is a folder per file, checked below.
      if (command->parsed() && (command->count("--out") > 0 || !folder->empty())) {
        check_out_folder(*folder);
      }
    }
    if (run->parsed() && run_out.empty()) {
      check_out_folder(airsusp::experiments::default_run_folder(files).string(), "runs folder");
    }
    if (defaults->parsed()) {
      std::fputs(airsusp::io::default_scenario_yaml(defaults_preset).c_str(), stdout);
      return 0;
    }
    if (robustness->parsed()) {
      airsusp::experiments::RobustnessOptions options;
      options.scenario_file = robustness_file;
      options.overrides = sets;
      std::stringstream list(robustness_controllers);
      for (std::string item; std::getline(list, item, ',');) options.controllers.push_back(item);
      if (robustness->count("--controllers") > 0 && options.controllers.empty()) {
        std::vector<std::string> accepted = airsusp::experiments::default_robustness_controllers();
        for (const std::string& name : airsusp::control::controller_type_names()) {
          if (std::find(accepted.begin(), accepted.end(), name) == accepted.end()) {
            accepted.push_back(name);
          }
        }
        throw airsusp::experiments::SweepError(fmt::format(
            "--controllers: an empty list; give at least one of {}", fmt::join(accepted, ", ")));
      }
      options.cases = robustness_cases;
      options.vary = robustness_vary;
      options.threads = threads;
      options.out_dir = robustness_out;
      options.figures = !no_figures;
      // Every run's scenario is valid before anything runs or is written.
      airsusp::experiments::robustness_plan(options);
      airsusp::app::ProgressBar bar(!quiet);
      const auto report = airsusp::experiments::run_robustness(
          options, [&](std::uint64_t done, std::uint64_t total) { bar.update_count(done, total); });
      bar.finish();
      write_resolved(robustness_out, robustness_file, sets, provenance);
      if (!quiet) {
        std::fputs(report.markdown.c_str(), stdout);
        fmt::print("{} runs in {:.2f} s on {} thread{}; written to {}\n", report.stats.runs,
                   report.stats.seconds, report.stats.threads, report.stats.threads == 1 ? "" : "s",
                   robustness_out);
      }
      return 0;
    }
    if (frequency->parsed()) {
      airsusp::experiments::FrequencyOptions options;
      options.scenario_file = frequency_file;
      options.overrides = sets;
      std::stringstream list(frequency_controllers);
      for (std::string item; std::getline(list, item, ',');) options.controllers.push_back(item);
      options.out_dir = frequency_out;
      options.figures = !no_figures;
      std::vector<airsusp::experiments::FrequencySystem> systems;
      try {
        options.spec = airsusp::experiments::parse_frequency_spec(
            frequency_text, airsusp::experiments::frequency_method_from(frequency_method));
        if (frequency->count("--controllers") > 0 && options.controllers.empty()) {
          throw airsusp::experiments::FrequencyError(
              fmt::format("--controllers: an empty list; give at least one of {}",
                          fmt::join(airsusp::control::controller_type_names(), ", ")));
        }
        // Every scenario is valid and every option in range before anything runs.
        systems = airsusp::experiments::frequency_plan(options);
      } catch (const airsusp::experiments::FrequencyError& e) {
        fmt::print(stderr, "airsusp: error: {}\n", e.what());
        return kExitBadInput;
      }
      airsusp::app::ProgressBar bar(!quiet);
      const auto study = airsusp::experiments::run_frequency_study(
          systems.front().setup.name, systems, options.spec, [&](int done, int total) {
            bar.update_count(static_cast<std::uint64_t>(done), static_cast<std::uint64_t>(total));
          });
      bar.finish();
      const auto outputs = airsusp::experiments::write_frequency_outputs(
          study, options.out_dir, options.figures, provenance);
      write_resolved(options.out_dir, frequency_file, sets, provenance);
      if (!quiet) {
        std::fputs(outputs.markdown.c_str(), stdout);
        fmt::print("{} runs in {:.2f} s on {} thread{}; written to {}\n", study.runs, study.seconds,
                   study.threads, study.threads == 1 ? "" : "s", frequency_out);
      }
      return 0;
    }
    if (margins->parsed()) {
      const auto scenario = airsusp::io::load_scenario_file(margins_file, parse_overrides(sets));
      airsusp::sim::RunSetup setup = scenario.setup_for(airsusp::sim::SuspensionSystem::kActive);
      airsusp::analysis::MarginsReport report;
      try {
        report = airsusp::analysis::margins_report(setup);
      } catch (const airsusp::analysis::LinearisationError& e) {
        fmt::print(stderr, "airsusp: error: {}: {}\n", margins_file, e.what());
        return kExitBadInput;
      }
      if (margins_json) {
        std::fputs((airsusp::io::margins_json(scenario, report)
                        .dump(2, ' ', false, nlohmann::json::error_handler_t::replace) +
                    "\n")
                       .c_str(),
                   stdout);
      } else {
        std::fputs(airsusp::io::margins_text(scenario, report).c_str(), stdout);
      }
      return 0;
    }
    if (check->parsed()) {
      int status = 0;
      const auto overrides = parse_overrides(sets);
      for (const auto& file : files) {
        try {
          const auto s = airsusp::io::load_scenario_file(file, overrides);
          const auto car = airsusp::io::describe_car(s);
          if (check_json) {
            std::fputs((airsusp::io::car_json(car).dump(-1, ' ', false,
                                                        nlohmann::json::error_handler_t::replace) +
                        "\n")
                           .c_str(),
                       stdout);
            continue;
          }
          fmt::print("{}: ok ({}, {} system{}, {} s)\n", file, s.name, s.systems.size(),
                     s.systems.size() == 1 ? "" : "s", s.setup.duration_s);
          std::fputs(airsusp::io::car_text(car).c_str(), stdout);
        } catch (const airsusp::io::ScenarioError& e) {
          fmt::print(stderr, "airsusp: error: {}\n", e.what());
          status = kExitBadInput;
        }
      }
      return status;
    }
    if (sweep->parsed()) {
      airsusp::experiments::SweepSpec spec;
      spec.scenario_file = sweep_file;
      spec.overrides = sets;
      spec.vary = vary;
      spec.distributions = distributions;
      spec.cases = cases;
      spec.samples = samples;
      spec.seed = seed;
      spec.max_runs = max_runs;
      const auto plan = airsusp::experiments::make_sweep_plan(spec);
      airsusp::experiments::RunRange range{0, plan.run_count};
      std::string shard_text;
      if (!shard.empty()) {
        const auto [index, count] = airsusp::experiments::parse_shard(shard);
        range = airsusp::experiments::shard_range(plan.run_count, index, count);
        shard_text = fmt::format(", shard {}/{}", index, count);
      }
      // Every run's scenario is valid before anything runs or is written.
      airsusp::experiments::validate_sweep_runs(plan, range, threads);
      const std::string runs_text = range.size() == 0
                                        ? std::string("no runs")
                                        : fmt::format("runs {} to {}", range.begin, range.end - 1);
      if (check_only) {
        fmt::print("{}: ok ({} runs: {} grid point{} x {} sample{}; fingerprint {}{}: {})\n",
                   sweep_file, plan.run_count, plan.grid_points, plan.grid_points == 1 ? "" : "s",
                   plan.samples, plan.samples == 1 ? "" : "s", plan.fingerprint, shard_text,
                   runs_text);
        return 0;
      }
      const CreatedFolder folder(sweep_out);
      try {
        airsusp::experiments::SweepCsvWriter table(folder.path / "sweep.csv", plan.fingerprint,
                                                   plan.run_count, range,
                                                   airsusp::experiments::sweep_columns(plan));
        airsusp::app::ProgressBar bar(!quiet);
        airsusp::experiments::SweepOptions options;
        options.threads = threads;
        const auto stats = airsusp::experiments::run_sweep(
            plan, range, options, [&](const auto& row) { table.write(row); },
            [&](std::uint64_t done, std::uint64_t total) { bar.update_count(done, total); });
        bar.finish();
        table.commit();
        write_resolved(folder.path, sweep_file, sets, provenance);
        const auto report = airsusp::experiments::write_sweep_report(folder.path, !no_figures);
        if (!quiet) {
          print_sweep_end(
              report,
              fmt::format(
                  "{} ({}{}) in {:.2f} s on {} thread{}, {:.1f} runs/s", runs_text,
                  stats.rows == 1 ? "1 row" : fmt::format("{} rows", stats.rows), shard_text,
                  stats.seconds, stats.threads, stats.threads == 1 ? "" : "s",
                  stats.seconds > 0 ? static_cast<double>(stats.runs) / stats.seconds : 0.0),
              sweep_out);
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
    if (merge->parsed()) {
      std::vector<std::filesystem::path> inputs(tables.begin(), tables.end());
      // A sweep's folder stands for its table.
      for (auto& input : inputs) {
        std::error_code ec;
        if (!std::filesystem::is_directory(input, ec)) continue;
        if (!std::filesystem::is_regular_file(input / "sweep.csv", ec)) {
          throw airsusp::io::ScenarioError(fmt::format(
              "{}: is a folder without a sweep.csv; give the sweep's table or its folder",
              input.string()));
        }
        input /= "sweep.csv";
      }
      // The merged table must not replace one of its own inputs.
      for (const auto& input : inputs) {
        std::error_code ec;
        if (std::filesystem::equivalent(input, std::filesystem::path(merge_out) / "sweep.csv",
                                        ec)) {
          throw airsusp::io::ScenarioError(
              fmt::format("--out {}: holds {}, one of the tables merged; give another folder",
                          merge_out, input.string()));
        }
      }
      const CreatedFolder folder(merge_out);
      try {
        airsusp::experiments::merge_sweep_csv(inputs, folder.path / "sweep.csv");
      } catch (...) {
        folder.undo();
        throw;
      }
      const auto report = airsusp::experiments::write_sweep_report(folder.path, !no_figures);
      if (!quiet) {
        print_sweep_end(
            report, fmt::format("{} table{} merged", inputs.size(), inputs.size() == 1 ? "" : "s"),
            merge_out);
      }
      return 0;
    }
    if (run->parsed()) {
      const auto scenarios = load_all(files, sets);
      airsusp::app::ProgressBar bar(!quiet);
      RunReport report = airsusp::experiments::run_scenarios(
          scenarios, [&](double fraction) { bar.update(fraction); });
      bar.finish();
      airsusp::experiments::OutputOptions output;
      output.out_dir = run_out.empty() ? airsusp::experiments::default_run_folder(files)
                                       : std::filesystem::path(run_out);
      output.figures = !no_figures;
      output.provenance = provenance;
      output.overrides = sets;
      airsusp::experiments::write_outputs(report, scenarios, output);
      if (!quiet) print_report(report, output.out_dir.string(), !no_figures);
      return report.all_as_expected ? 0 : kExitUnexpected;
    }
    auto split = [](const std::string& text) {
      std::vector<std::string> items;
      std::stringstream stream(text);
      std::string item;
      while (std::getline(stream, item, ',')) {
        if (!item.empty()) items.push_back(item);
      }
      return items;
    };
    if (compare->parsed()) {
      airsusp::experiments::CompareOptions options;
      options.files.assign(compare_files.begin(), compare_files.end());
      options.out_dir = compare_out;
      options.provenance = provenance;
      options.controllers = split(controllers_text);
      if (compare->count("--controllers") > 0 && options.controllers.empty()) {
        throw airsusp::io::ScenarioError(
            fmt::format("--controllers: an empty list; give at least one of {}",
                        fmt::join(airsusp::control::controller_type_names(), ", ")));
      }
      for (const char* option : {"--preset", "--iso-duration"}) {
        if (!options.files.empty() && compare->count(option) > 0) {
          throw airsusp::io::ScenarioError(fmt::format(
              "{}: only for the built-in roads; with scenario files set the key instead "
              "(--set preset=..., --set duration_s=...)",
              option));
        }
      }
      options.preset = preset;
      options.iso_duration_s = iso_duration;
      options.figures = !no_figures;
      options.overrides = sets;
      // Every run is valid before anything runs or is written.
      const auto plan =
          airsusp::experiments::compare_plan(airsusp::experiments::comparison_roads(options),
                                             options.controllers, options.files.empty());
      airsusp::app::ProgressBar bar(!quiet);
      auto report = airsusp::experiments::run_compare(plan, [&](double f) { bar.update(f); });
      bar.finish();
      airsusp::experiments::write_compare(report, plan, options.out_dir, options.figures,
                                          options.provenance, options.overrides);
      if (!quiet) {
        std::fputs(report.table_markdown.c_str(), stdout);
        fmt::print("\n{} runs in {:.1f} s; written to {}\n", report.runs.runs.size(),
                   report.runs.simulation_seconds, options.out_dir.string());
      }
      for (const std::string& line : report.ended_early) {
        fmt::print(stderr, "airsusp: compare: {}; its row has no figures\n", line);
      }
      return report.ended_early.empty() ? 0 : kExitUnexpected;
    }
    if (sizing->parsed()) {
      airsusp::experiments::SizingOptions options;
      if (sizing_points < 2 || sizing_points > 200) {
        throw airsusp::io::ScenarioError(fmt::format(
            "--points: value {} is out of range; accepted [2, 200] valve sizes", sizing_points));
      }
      if (!(sizing_max > 1.0) || !(sizing_max <= 100.0)) {
        throw airsusp::io::ScenarioError(fmt::format(
            "--max-factor: value {} is out of range; accepted (1, 100] times Amax", sizing_max));
      }
      options.out_dir = sizing_out;
      options.controllers = split(sizing_controllers);
      options.points = sizing_points;
      options.max_factor = sizing_max;
      options.figures = !no_figures;
      options.overrides = sets;
      airsusp::app::ProgressBar bar(!quiet);
      const auto report =
          airsusp::experiments::size_valve(options, [&](double f) { bar.update(f); });
      bar.finish();
      if (!quiet) {
        std::fputs(report.table_markdown.c_str(), stdout);
        fmt::print("written to {}\n", options.out_dir.string());
      }
      return 0;
    }
    if (reproduce->parsed()) {
      airsusp::app::ProgressBar bar(!quiet);
      const auto report = airsusp::experiments::reproduce(
          {out_dir, !no_figures}, [&](double fraction) { bar.update(fraction); }, provenance);
      bar.finish();
      if (!quiet) print_report(report, out_dir, !no_figures);
      return report.all_as_expected ? 0 : kExitUnexpected;
    }
  } catch (const airsusp::io::ScenarioError& e) {
    remove_new_out_folders();
    fmt::print(stderr, "airsusp: error: {}\n", e.what());
    return kExitBadInput;
  } catch (const airsusp::io::WriteError& e) {
    // A file that could not be written (a full disk): a folder this command made is taken
    // back whole. Other failures keep what was written (the reasons a run gave).
    remove_new_out_folders();
    fmt::print(stderr, "airsusp: error: {}\n", e.what());
    return kExitUnexpected;
  } catch (const std::bad_alloc&) {
    remove_new_out_folders();
    fmt::print(stderr,
               "airsusp: error: out of memory; a long or dense run holds its trace in memory "
               "(output.max_trace_MiB limits it), and a sweep one per thread (--threads)\n");
    return kExitUnexpected;
  } catch (const std::exception& e) {
    fmt::print(stderr, "airsusp: error: {}\n", e.what());
    return kExitUnexpected;
  }
  return 0;
}

}  // namespace
