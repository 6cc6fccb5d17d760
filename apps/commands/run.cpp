// airsusp run: scenario files run and their results written.

#include <filesystem>
#include <string>
#include <vector>

#include "airsusp/experiments/run_scenarios.hpp"
#include "command.hpp"
#include "errors.hpp"
#include "out_folder.hpp"
#include "progress_bar.hpp"
#include "reports.hpp"
#include "scenario_inputs.hpp"

namespace airsusp::cli {
namespace {

struct RunOptions {
  std::vector<std::string> files;
  std::string out_dir;  // empty: experiments::default_run_folder of the files
  std::vector<std::string> sets;
  bool no_figures = false;
  bool quiet = false;
};

class RunCommand final : public Command {
 public:
  CLI::App* add_to(CLI::App& app) override {
    auto* run = app.add_subcommand("run", "Run scenario files and write their results");
    run->add_option("files", options_.files, "Scenario files (YAML)")->required();
    run->add_option("--out", options_.out_dir,
                    "Output folder (created when missing); default runs/<file stem>, the stems "
                    "of several files joined by '+'");
    run->add_option("--set", options_.sets, "Override a key: key.path=value (repeatable)");
    run->add_flag("--no-figures", options_.no_figures,
                  "Skip the gnuplot figures and the spectra they draw (<scenario>_<system>_psd.csv)");
    run->add_flag("-q,--quiet", options_.quiet, "Print nothing but errors; no progress bar");
    run->footer(
        "A re-run into a folder removes the files the previous run wrote there (listed in its\n"
        ".airsusp-outputs) that it does not write again; no other file.\n\n"
        "Examples:\n"
        "  airsusp run my.yaml                          # into runs/my/\n"
        "  airsusp run scenarios/test2_bump_5cm.yaml --set vehicle.sprung_mass_kg=320 --out "
        "heavy\n"
        "  airsusp run a.yaml b.yaml --out both --no-figures");
    command_ = run;
    return run;
  }

  int run(const io::Provenance& provenance) override {
    const RunOptions& o = options_;
    // The default is a folder per file, checked as such; an --out given, even empty, as given.
    if (command_->count("--out") > 0 || !o.out_dir.empty()) {
      check_out_folder(o.out_dir);
    } else {
      check_out_folder(experiments::default_run_folder(o.files).string(), "runs folder");
    }
    const auto scenarios = load_all(o.files, o.sets);
    app::ProgressBar bar(!o.quiet);
    experiments::RunReport report =
        experiments::run_scenarios(scenarios, [&](double fraction) { bar.update(fraction); });
    bar.finish();
    experiments::OutputOptions output;
    output.out_dir = o.out_dir.empty() ? experiments::default_run_folder(o.files)
                                       : std::filesystem::path(o.out_dir);
    output.figures = !o.no_figures;
    output.provenance = provenance;
    output.overrides = o.sets;
    experiments::write_outputs(report, scenarios, output);
    if (!o.quiet) print_report(report, output.out_dir.string(), !o.no_figures);
    return report.all_as_expected ? 0 : kExitUnexpected;
  }

 private:
  RunOptions options_;
  CLI::App* command_ = nullptr;
};

}  // namespace

std::unique_ptr<Command> make_run_command() { return std::make_unique<RunCommand>(); }

}  // namespace airsusp::cli
