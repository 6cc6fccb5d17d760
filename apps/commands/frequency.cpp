// airsusp frequency: transmissibility over road height, passive and per controller,
// linearised and by stepped sines.

#include "airsusp/control/controller_registry.hpp"
#include "airsusp/experiments/frequency.hpp"
#include "airsusp/io/controller_list.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cstdint>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "command.hpp"
#include "errors.hpp"
#include "out_folder.hpp"
#include "progress_bar.hpp"
#include "scenario_inputs.hpp"

namespace airsusp::cli {
namespace {

struct FrequencyOptions {
  std::string file;
  std::string out_dir = "frequency";
  std::string controllers;  // comma-separated; empty: the scenario's own
  std::string method = "both";
  // Numbers read as text: airsusp checks them and names the option, value and range.
  experiments::FrequencySpecText spec_text;
  std::vector<std::string> sets;
  bool no_figures = false;
  bool quiet = false;
};

class FrequencyCommand final : public Command {
 public:
  CLI::App* add_to(CLI::App& app) override;
  int run(const io::Provenance& provenance) override;

 private:
  FrequencyOptions options_;
  CLI::App* command_ = nullptr;
};

CLI::App* FrequencyCommand::add_to(CLI::App& app) {
  FrequencyOptions& o = options_;
  auto* frequency = app.add_subcommand(
      "frequency",
      "Transmissibility of body acceleration, travel and tyre load over road height, passive "
      "and per controller, linearised and by stepped sines; a table, figures and a page");
  frequency->add_option("file", o.file, "Scenario file (YAML)")->required();
  frequency->add_option("--set", o.sets, "Override a key of every run: key.path=value (repeatable)")
      ->allow_extra_args(false);
  frequency->add_option("--controllers", o.controllers,
                        "Comma-separated controller.type values (default: the scenario's own)");
  frequency->add_option("--f-min", o.spec_text.f_min_Hz, "Lowest frequency [Hz]")
      ->capture_default_str();
  frequency->add_option("--f-max", o.spec_text.f_max_Hz, "Highest frequency [Hz]")
      ->capture_default_str();
  frequency->add_option("--points", o.spec_text.points, "Log-spaced frequencies, 2 to 2000")
      ->capture_default_str();
  frequency->add_option("--method", o.method, "linear, simulation or both")->capture_default_str();
  frequency
      ->add_option("--amplitude-m", o.spec_text.amplitude_m,
                   "Road amplitude of the stepped sines [m]")
      ->capture_default_str();
  frequency->add_option("--threads", o.spec_text.threads, "Worker threads; 0 = every core")
      ->capture_default_str();
  frequency->add_option("--out", o.out_dir, "Output folder")->capture_default_str();
  frequency->add_flag("--no-figures", o.no_figures, "Skip the gnuplot figures");
  frequency->add_flag("-q,--quiet", o.quiet, "Print nothing but errors; no progress bar");
  frequency->footer(
      "Writes frequency.csv, frequency.md, figures/frequency_*.svg and index.html "
      "(docs/frequency.md).\n\n"
      "Examples:\n"
      "  airsusp frequency scenarios/test2_bump_5cm.yaml --out frequency\n"
      "  airsusp frequency scenarios/test2_bump_5cm.yaml --set preset=realistic "
      "--controllers lqr,limited_backstepping\n"
      "  airsusp frequency my.yaml --method linear --f-min 0.1 --f-max 50 --points 200");
  command_ = frequency;
  return frequency;
}

int FrequencyCommand::run(const io::Provenance& provenance) {
  const FrequencyOptions& o = options_;
  check_out_folder(o.out_dir);
  experiments::FrequencyOptions options;
  options.scenario_file = o.file;
  options.overrides = o.sets;
  // Split as written: an empty item between two commas stays, and is refused.
  options.controllers = io::split_controller_list(o.controllers);
  options.out_dir = o.out_dir;
  options.figures = !o.no_figures;
  std::vector<experiments::FrequencySystem> systems;
  try {
    options.spec = experiments::parse_frequency_spec(o.spec_text,
                                                     experiments::frequency_method_from(o.method));
    if (command_->count("--controllers") > 0 && options.controllers.empty()) {
      throw experiments::FrequencyError(
          fmt::format("--controllers: an empty list; give at least one of {}",
                      fmt::join(control::controller_type_names(), ", ")));
    }
    // Every scenario is valid and every option in range before anything runs.
    systems = experiments::frequency_plan(options);
  } catch (const experiments::FrequencyError& e) {
    print_error(e.what());
    return kExitBadInput;
  }
  app::ProgressBar bar(!o.quiet);
  const auto study = experiments::run_frequency_study(
      systems.front().setup.name, systems, options.spec, [&](int done, int total) {
        bar.update_count(static_cast<std::uint64_t>(done), static_cast<std::uint64_t>(total));
      });
  bar.finish();
  const auto outputs =
      experiments::write_frequency_outputs(study, options.out_dir, options.figures, provenance);
  write_resolved(options.out_dir, o.file, o.sets, provenance);
  if (!o.quiet) {
    std::fputs(outputs.markdown.c_str(), stdout);
    fmt::print("{} runs in {:.2f} s on {} thread{}; written to {}\n", study.runs, study.seconds,
               study.threads, study.threads == 1 ? "" : "s", o.out_dir);
  }
  return 0;
}

}  // namespace

std::unique_ptr<Command> make_frequency_command() { return std::make_unique<FrequencyCommand>(); }

}  // namespace airsusp::cli
