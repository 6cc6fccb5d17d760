// airsusp valve-sizing: the smallest valve at which a controller halves test 2's peak body
// acceleration.

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cstdio>
#include <string>
#include <vector>

#include "airsusp/control/controller_registry.hpp"
#include "airsusp/experiments/valve_sizing.hpp"
#include "airsusp/io/controller_list.hpp"
#include "airsusp/io/scenario_file.hpp"
#include "command.hpp"
#include "option_values.hpp"
#include "out_folder.hpp"
#include "progress_bar.hpp"
#include "scenario_inputs.hpp"

namespace airsusp::cli {
namespace {

struct ValveSizingOptions {
  std::string out_dir = "valve_sizing";
  std::string controllers =
      fmt::format("{}", fmt::join(experiments::SizingOptions{}.controllers, ","));
  std::string points = "9";         // read by whole_value
  std::string max_factor = "16";    // largest area, in thesis Amax
  std::vector<std::string> sets;
  bool no_figures = false;
  bool quiet = false;
};

class ValveSizingCommand final : public Command {
 public:
  CLI::App* add_to(CLI::App& app) override {
    auto* sizing = app.add_subcommand(
        "valve-sizing",
        "Smallest valve at which a controller halves test 2's peak body acceleration");
    sizing->add_option("--out", options_.out_dir, "Output folder")->capture_default_str();
    sizing->add_option("--controllers", options_.controllers, "Comma-separated list")
        ->capture_default_str();
    sizing->add_option("--points", options_.points, "Valve sizes on the grid")
        ->capture_default_str();
    sizing
        ->add_option("--max-factor", options_.max_factor, "Largest area, in thesis Amax (3e-5 m2)")
        ->capture_default_str();
    sizing->add_option("--set", options_.sets,
                       "Override a key of every run: key.path=value (repeatable)");
    sizing->add_flag("--no-figures", options_.no_figures, "Skip the figure");
    sizing->add_flag("-q,--quiet", options_.quiet, "Print nothing but errors");
    sizing->footer("Example:\n  airsusp valve-sizing --out valve_sizing");
    return sizing;
  }

  int run(const io::Provenance& /*provenance*/) override {
    const ValveSizingOptions& o = options_;
    check_out_folder(o.out_dir);
    experiments::SizingOptions options;
    const auto points = static_cast<int>(whole_value("--points", o.points, 2, 200, "valve sizes"));
    const double max_factor =
        number_value("--max-factor", o.max_factor, 1.0, 100.0, "(1, 100] times Amax");
    options.out_dir = o.out_dir;
    options.controllers = io::split_controller_list(o.controllers);
    options.points = points;
    options.max_factor = max_factor;
    options.figures = !o.no_figures;
    options.overrides = o.sets;
    app::ProgressBar bar(!o.quiet);
    const auto report = experiments::size_valve(options, [&](double f) { bar.update(f); });
    bar.finish();
    if (!o.quiet) {
      std::fputs(report.table_markdown.c_str(), stdout);
      fmt::print("written to {}\n", options.out_dir.string());
    }
    return 0;
  }

 private:
  ValveSizingOptions options_;
};

}  // namespace

std::unique_ptr<Command> make_valve_sizing_command() {
  return std::make_unique<ValveSizingCommand>();
}

}  // namespace airsusp::cli
