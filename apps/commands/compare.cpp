// airsusp compare: the passive car once and each controller on the user's scenarios or the
// built-in roads, in one table.

#include "airsusp/control/controller_registry.hpp"
#include "airsusp/experiments/compare.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cstdio>
#include <string>
#include <vector>

#include "airsusp/io/controller_list.hpp"
#include "airsusp/io/scenario_file.hpp"
#include "command.hpp"
#include "errors.hpp"
#include "option_values.hpp"
#include "out_folder.hpp"
#include "progress_bar.hpp"
#include "scenario_inputs.hpp"

namespace airsusp::cli {
namespace {

struct CompareOptions {
  std::vector<std::string> files;
  std::string out_dir = "compare";
  std::string controllers;  // comma-separated; empty: every controller
  std::string preset = "realistic";
  std::string iso_duration_s = "5";  // read by number_value
  std::vector<std::string> sets;
  bool no_figures = false;
  bool quiet = false;
};

class CompareCommand final : public Command {
 public:
  CLI::App* add_to(CLI::App& app) override {
    auto* compare = app.add_subcommand(
        "compare",
        "Run the passive car once and each controller on your scenarios (or the built-in "
        "roads); one table with improvements over passive, overlaid traces, comfort against "
        "travel");
    compare->add_option("files", options_.files,
                        "Scenario files (YAML), each a road named by its scenario name; none: "
                        "the built-in roads (thesis tests 2 and 3a, ISO 8608 B-D at 50 and 90 "
                        "km/h)");
    compare->add_option("--out", options_.out_dir, "Output folder")->capture_default_str();
    compare->add_option("--controllers", options_.controllers,
                        "Comma-separated controller.type values, each designed from the "
                        "scenario's design model (default: every controller); the passive car "
                        "always runs once per road");
    compare->add_option("--preset", options_.preset, "Built-in roads only: thesis or realistic")
        ->capture_default_str();
    compare
        ->add_option("--iso-duration", options_.iso_duration_s,
                     "Built-in roads only: length of each ISO 8608 run [s]")
        ->capture_default_str();
    compare
        ->add_option("--set", options_.sets,
                     "Override a key of every run: key.path=value (repeatable)")
        ->allow_extra_args(false);
    compare->add_flag("--no-figures", options_.no_figures, "Skip the gnuplot figures");
    compare->add_flag("-q,--quiet", options_.quiet, "Print nothing but errors; no progress bar");
    compare->footer(
        "Exit status 1 when a run ended early (its row then has no figures), 2 for bad input.\n\n"
        "Examples:\n  airsusp compare my.yaml --controllers lqr,skyhook --out compare\n"
        "  airsusp compare a.yaml b.yaml --set vehicle.sprung_mass_kg=450\n"
        "  airsusp compare --preset realistic --iso-duration 3   # the built-in roads");
    command_ = compare;
    return compare;
  }

  int run(const io::Provenance& provenance) override {
    const CompareOptions& o = options_;
    check_out_folder(o.out_dir);
    experiments::CompareOptions options;
    options.files.assign(o.files.begin(), o.files.end());
    options.out_dir = o.out_dir;
    options.provenance = provenance;
    options.controllers = io::split_controller_list(o.controllers);
    if (command_->count("--controllers") > 0 && options.controllers.empty()) {
      throw io::ScenarioError(
          fmt::format("--controllers: an empty list; give at least one of {}",
                      fmt::join(control::controller_type_names(), ", ")));
    }
    for (const char* option : {"--preset", "--iso-duration"}) {
      if (!options.files.empty() && command_->count(option) > 0) {
        throw io::ScenarioError(
            fmt::format("{}: only for the built-in roads; with scenario files set the key instead "
                        "(--set preset=..., --set duration_s=...)",
                        option));
      }
    }
    options.preset = o.preset;
    options.iso_duration_s = number_value("--iso-duration", o.iso_duration_s, 0.0, 1e6, "(0, 1e6] s");
    options.figures = !o.no_figures;
    options.overrides = o.sets;
    // Every run is valid before anything runs or is written.
    const auto plan = experiments::compare_plan(experiments::comparison_roads(options),
                                                options.controllers, options.files.empty());
    app::ProgressBar bar(!o.quiet);
    auto report = experiments::run_compare(plan, [&](double f) { bar.update(f); });
    bar.finish();
    experiments::write_compare(report, plan, options.out_dir, options.figures, options.provenance,
                               options.overrides);
    if (!o.quiet) {
      std::fputs(report.table_markdown.c_str(), stdout);
      fmt::print("\n{} runs in {:.1f} s; written to {}\n", report.runs.runs.size(),
                 report.runs.simulation_seconds, options.out_dir.string());
    }
    for (const std::string& line : report.ended_early) {
      fmt::print(stderr, "airsusp: compare: {}; its row has no figures\n", line);
    }
    return report.ended_early.empty() ? 0 : kExitUnexpected;
  }

 private:
  CompareOptions options_;
  CLI::App* command_ = nullptr;
};

}  // namespace

std::unique_ptr<Command> make_compare_command() { return std::make_unique<CompareCommand>(); }

}  // namespace airsusp::cli
