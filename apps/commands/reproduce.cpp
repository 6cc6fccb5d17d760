// airsusp reproduce: the thesis' tests, active and passive, with their report.

#include "airsusp/experiments/reproduce.hpp"

#include <string>

#include "command.hpp"
#include "errors.hpp"
#include "out_folder.hpp"
#include "progress_bar.hpp"
#include "reports.hpp"

namespace airsusp::cli {
namespace {

struct ReproduceOptions {
  std::string out_dir = "results";
  bool no_figures = false;
  bool quiet = false;
};

class ReproduceCommand final : public Command {
 public:
  CLI::App* add_to(CLI::App& app) override {
    auto* reproduce =
        app.add_subcommand("reproduce",
                           "Run the thesis' tests 1, 2, 3a and 3b, active and passive; write CSV, "
                           "summary.json, summary.md, figures and index.html");
    reproduce->add_option("--out", options_.out_dir, "Output folder (created when missing)")
        ->capture_default_str();
    reproduce->add_flag("--no-figures", options_.no_figures, "Skip the gnuplot figures");
    reproduce->add_flag("-q,--quiet", options_.quiet, "Print nothing but errors");
    reproduce->footer("Example:\n  airsusp reproduce --out results");
    return reproduce;
  }

  int run(const io::Provenance& provenance) override {
    const ReproduceOptions& o = options_;
    check_out_folder(o.out_dir);
    app::ProgressBar bar(!o.quiet);
    const auto report = experiments::reproduce(
        {o.out_dir, !o.no_figures}, [&](double fraction) { bar.update(fraction); }, provenance);
    bar.finish();
    if (!o.quiet) print_report(report, o.out_dir, !o.no_figures);
    return report.all_as_expected ? 0 : kExitUnexpected;
  }

 private:
  ReproduceOptions options_;
};

}  // namespace

std::unique_ptr<Command> make_reproduce_command() { return std::make_unique<ReproduceCommand>(); }

}  // namespace airsusp::cli
