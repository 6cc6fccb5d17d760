// The airsusp command line.

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "airsusp/experiments/compare.hpp"
#include "airsusp/experiments/reproduce.hpp"
#include "airsusp/experiments/run_scenarios.hpp"
#include "airsusp/io/scenario_file.hpp"
#include "progress_bar.hpp"

namespace {

constexpr int kExitUnexpected = 1;  // a run ended other than expected, or output failed
constexpr int kExitBadInput = 2;    // bad command line or scenario

using airsusp::experiments::RunReport;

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
}

std::vector<airsusp::io::Override> parse_overrides(const std::vector<std::string>& sets) {
  std::vector<airsusp::io::Override> overrides;
  for (const auto& s : sets) overrides.push_back(airsusp::io::parse_override(s));
  return overrides;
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"airsusp - simulation and control of active pneumatic (air-spring) suspensions"};
  app.set_version_flag("--version", std::string("airsusp ") + AIRSUSP_VERSION);
  app.require_subcommand(1);
  app.footer(
      "Examples:\n"
      "  airsusp reproduce                          # the thesis' tests into results/\n"
      "  airsusp defaults > my.yaml                 # every key, default and unit\n"
      "  airsusp run my.yaml --out out              # run a scenario\n"
      "  airsusp run my.yaml --set road.type=iso8608 --set road.speed_m_s=25\n"
      "  airsusp check scenarios/*.yaml             # validate only");

  bool quiet = false;
  bool no_figures = false;
  std::string out_dir = "results";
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
  run->add_option("--out", out_dir, "Output folder (created when missing)")->capture_default_str();
  run->add_option("--set", sets, "Override a key: key.path=value (repeatable)");
  run->add_flag("--no-figures", no_figures, "Skip the gnuplot figures");
  run->add_flag("-q,--quiet", quiet, "Print nothing but errors; no progress bar");
  run->footer(
      "Examples:\n"
      "  airsusp run my.yaml\n"
      "  airsusp run scenarios/test2_bump_5cm.yaml --set vehicle.sprung_mass_kg=320 --out heavy\n"
      "  airsusp run a.yaml b.yaml --out both --no-figures");

  auto* check = app.add_subcommand("check", "Validate scenario files without running them");
  check->add_option("files", files, "Scenario files (YAML)")->required();
  check->add_option("--set", sets, "Override a key: key.path=value (repeatable)");
  check->footer("Example:\n  airsusp check my.yaml --set solver.rel_tol=1e-6");

  auto* compare = app.add_subcommand(
      "compare", "Run controllers over the thesis tests and ISO 8608 roads; one table, one plot");
  std::string controllers_text = "passive,backstepping,limited_backstepping,skyhook,lqr";
  std::string preset = "realistic";
  double iso_duration = 5.0;
  compare->add_option("--out", out_dir, "Output folder")->default_str("compare");
  compare->add_option("--controllers", controllers_text, "Comma-separated list")
      ->capture_default_str();
  compare->add_option("--preset", preset, "thesis or realistic")->capture_default_str();
  compare->add_option("--iso-duration", iso_duration, "Length of each ISO 8608 run [s]")
      ->capture_default_str();
  compare->add_option("--set", sets, "Override a key of every run: key.path=value (repeatable)");
  compare->add_flag("--no-figures", no_figures, "Skip the comfort-against-travel plot");
  compare->add_flag("-q,--quiet", quiet, "Print nothing but errors");
  compare->footer(
      "Examples:\n  airsusp compare --out compare\n"
      "  airsusp compare --controllers passive,lqr --set valve.max_area_m2=6e-5");

  auto* sizing = app.add_subcommand(
      "valve-sizing",
      "Smallest valve at which a controller halves test 2's peak body acceleration");
  std::string sizing_controllers = "limited_backstepping,skyhook,lqr";
  int sizing_points = 9;
  double sizing_max = 16.0;
  sizing->add_option("--out", out_dir, "Output folder")->default_str("valve_sizing");
  sizing->add_option("--controllers", sizing_controllers, "Comma-separated list")
      ->capture_default_str();
  sizing->add_option("--points", sizing_points, "Valve sizes on the grid")->capture_default_str();
  sizing->add_option("--max-factor", sizing_max, "Largest area, in thesis Amax (3e-5 m2)")
      ->capture_default_str();
  sizing->add_option("--set", sets, "Override a key of every run: key.path=value (repeatable)");
  sizing->add_flag("--no-figures", no_figures, "Skip the figure");
  sizing->add_flag("-q,--quiet", quiet, "Print nothing but errors");
  sizing->footer("Example:\n  airsusp valve-sizing --out valve_sizing");

  auto* defaults = app.add_subcommand(
      "defaults", "Print a complete, commented scenario with every key, default and unit");
  defaults->footer("Example:\n  airsusp defaults > my.yaml && airsusp run my.yaml");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }

  try {
    if (defaults->parsed()) {
      std::fputs(airsusp::io::default_scenario_yaml().c_str(), stdout);
      return 0;
    }
    if (check->parsed()) {
      int status = 0;
      const auto overrides = parse_overrides(sets);
      for (const auto& file : files) {
        try {
          const auto s = airsusp::io::load_scenario_file(file, overrides);
          fmt::print("{}: ok ({}, {} system{}, {} s)\n", file, s.name, s.systems.size(),
                     s.systems.size() == 1 ? "" : "s", s.setup.duration_s);
        } catch (const airsusp::io::ScenarioError& e) {
          fmt::print(stderr, "airsusp: error: {}\n", e.what());
          status = kExitBadInput;
        }
      }
      return status;
    }
    if (run->parsed()) {
      const auto scenarios = load_all(files, sets);
      airsusp::app::ProgressBar bar(!quiet);
      RunReport report = airsusp::experiments::run_scenarios(
          scenarios, [&](double fraction) { bar.update(fraction); });
      bar.finish();
      airsusp::experiments::OutputOptions output;
      output.out_dir = out_dir;
      output.figures = !no_figures;
      airsusp::experiments::write_outputs(report, scenarios, output);
      if (!quiet) print_report(report, out_dir, !no_figures);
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
      options.out_dir = out_dir == "results" ? "compare" : out_dir;
      options.controllers = split(controllers_text);
      options.preset = preset;
      options.iso_duration_s = iso_duration;
      options.figures = !no_figures;
      options.overrides = sets;
      // Validate every run before any runs.
      airsusp::experiments::comparison_scenarios(options);
      airsusp::app::ProgressBar bar(!quiet);
      const auto report = airsusp::experiments::compare(options, [&](double f) { bar.update(f); });
      bar.finish();
      if (!quiet) {
        std::fputs(report.table_markdown.c_str(), stdout);
        fmt::print("\n{} runs in {:.1f} s; written to {}\n", report.runs.runs.size(),
                   report.runs.simulation_seconds, options.out_dir.string());
      }
      return 0;
    }
    if (sizing->parsed()) {
      airsusp::experiments::SizingOptions options;
      options.out_dir = out_dir == "results" ? "valve_sizing" : out_dir;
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
          {out_dir, !no_figures}, [&](double fraction) { bar.update(fraction); });
      bar.finish();
      if (!quiet) print_report(report, out_dir, !no_figures);
      return report.all_as_expected ? 0 : kExitUnexpected;
    }
  } catch (const airsusp::io::ScenarioError& e) {
    fmt::print(stderr, "airsusp: error: {}\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "airsusp: error: {}\n", e.what());
    return kExitUnexpected;
  }
  return 0;
}
