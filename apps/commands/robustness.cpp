// airsusp robustness: a scenario's controllers, each designed once, on perturbed plants.

#include "airsusp/control/controller_registry.hpp"
#include "airsusp/experiments/robustness.hpp"
#include "airsusp/io/controller_list.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "command.hpp"
#include "option_values.hpp"
#include "out_folder.hpp"
#include "progress_bar.hpp"
#include "scenario_inputs.hpp"

namespace airsusp::cli {
namespace {

struct RobustnessOptions {
  std::string file;
  std::string out_dir = "robustness";
  std::string controllers;  // comma-separated; empty: the bounded controllers of the registry
  std::vector<std::string> cases;
  std::vector<std::string> vary;
  std::vector<std::string> sets;
  std::string threads = "0";  // read by whole_value
  bool no_figures = false;
  bool quiet = false;
};

class RobustnessCommand final : public Command {
 public:
  CLI::App* add_to(CLI::App& app) override;
  int run(const io::Provenance& provenance) override;

 private:
  RobustnessOptions options_;
  CLI::App* command_ = nullptr;
};

CLI::App* RobustnessCommand::add_to(CLI::App& app) {
  RobustnessOptions& o = options_;
  auto* robustness = app.add_subcommand(
      "robustness",
      "Run a scenario's controllers, each designed once, on perturbed plants (delay, spool, "
      "body mass, sensor noise, valve size); a table of who settles, and figures");
  robustness->add_option("file", o.file, "Scenario file (YAML)")->required();
  robustness
      ->add_option("--set", o.sets, "Override a key of every run: key.path=value (repeatable)")
      ->allow_extra_args(false);
  robustness->add_option(
      "--controllers", o.controllers,
      fmt::format("Comma-separated controller.type values (default {})",
                  fmt::join(experiments::default_robustness_controllers(), ",")));
  robustness
      ->add_option("--case", o.cases,
                   "A perturbed plant, NAME:key.path=value[,key.path=value...] (repeatable; "
                   "replaces the default cases)")
      ->allow_extra_args(false);
  robustness
      ->add_option("--vary", o.vary,
                   "A grid axis of perturbations, key.path=a,b,c or START:STOP:N[:log] "
                   "(repeatable; without --case it replaces the default cases)")
      ->allow_extra_args(false);
  robustness->add_option("--threads", o.threads, "Worker threads; 0 = every core; [0, 4096]");
  robustness->add_option("--out", o.out_dir, "Output folder")->capture_default_str();
  robustness->add_flag("--no-figures", o.no_figures, "Skip the gnuplot figures");
  robustness->add_flag("-q,--quiet", o.quiet, "Print nothing but errors; no progress bar");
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
  command_ = robustness;
  return robustness;
}

int RobustnessCommand::run(const io::Provenance& provenance) {
  const RobustnessOptions& o = options_;
  check_out_folder(o.out_dir);
  experiments::RobustnessOptions options;
  options.scenario_file = o.file;
  options.overrides = o.sets;
  // Split as written: an empty item between two commas stays, and is refused.
  options.controllers = io::split_controller_list(o.controllers);
  if (command_->count("--controllers") > 0 && options.controllers.empty()) {
    std::vector<std::string> accepted = experiments::default_robustness_controllers();
    for (const std::string& name : control::controller_type_names()) {
      if (std::find(accepted.begin(), accepted.end(), name) == accepted.end()) {
        accepted.push_back(name);
      }
    }
    throw experiments::SweepError(fmt::format(
        "--controllers: an empty list; give at least one of {}", fmt::join(accepted, ", ")));
  }
  options.cases = o.cases;
  options.vary = o.vary;
  options.threads = static_cast<int>(whole_value("--threads", o.threads, 0, 4096));
  options.out_dir = o.out_dir;
  options.figures = !o.no_figures;
  // Every run's scenario is valid before anything runs or is written.
  experiments::robustness_plan(options);
  app::ProgressBar bar(!o.quiet);
  const auto report = experiments::run_robustness(
      options, [&](std::uint64_t done, std::uint64_t total) { bar.update_count(done, total); });
  bar.finish();
  write_resolved(o.out_dir, o.file, o.sets, provenance);
  if (!o.quiet) {
    std::fputs(report.markdown.c_str(), stdout);
    fmt::print("{} runs in {:.2f} s on {} thread{}; written to {}\n", report.stats.runs,
               report.stats.seconds, report.stats.threads, report.stats.threads == 1 ? "" : "s",
               o.out_dir);
  }
  return 0;
}

}  // namespace

std::unique_ptr<Command> make_robustness_command() { return std::make_unique<RobustnessCommand>(); }

}  // namespace airsusp::cli
