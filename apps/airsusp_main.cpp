// The airsusp command line.

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <exception>
#include <string>

#include "airsusp/experiments/reproduce.hpp"

namespace {

constexpr int kExitUnexpected = 1;  // a run ended other than expected, or output failed
constexpr int kExitUsage = 2;       // bad command line or input

int run_reproduce(const std::string& out_dir, bool figures, bool quiet) {
  airsusp::experiments::ReproduceOptions options;
  options.out_dir = out_dir;
  options.figures = figures;
  const auto report = airsusp::experiments::reproduce(options);
  if (!quiet) {
    std::fputs(report.summary_markdown.c_str(), stdout);
    std::fputs("\n", stdout);
    for (const auto& run : report.runs) {
      if (run.result.status != run.expected) {
        fmt::print("UNEXPECTED: {}/{} ended {} (expected {}): {}\n", run.test,
                   airsusp::sim::to_string(run.result.system),
                   airsusp::sim::to_string(run.result.status),
                   airsusp::sim::to_string(run.expected), run.result.reason);
      }
    }
    fmt::print("{} runs simulated in {:.3f} s; outputs{} written to {} in {:.3f} s\n",
               report.runs.size(), report.simulation_seconds, figures ? " and figures" : "",
               out_dir, report.output_seconds);
  }
  return report.all_as_expected ? 0 : kExitUnexpected;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"airsusp - simulation and control of active pneumatic (air-spring) suspensions"};
  app.set_version_flag("--version", std::string("airsusp ") + AIRSUSP_VERSION);
  app.require_subcommand(1);
  app.footer("Examples:\n  airsusp reproduce\n  airsusp reproduce --out /tmp/thesis --no-figures");

  auto* reproduce = app.add_subcommand(
      "reproduce", "Run the thesis' tests 1, 2, 3a and 3b, active and passive; write CSV, "
                   "summary.json, summary.md and figures");
  std::string out_dir = "results";
  bool no_figures = false;
  bool quiet = false;
  reproduce->add_option("--out", out_dir, "Output folder (created when missing)")
      ->capture_default_str();
  reproduce->add_flag("--no-figures", no_figures, "Skip the gnuplot figures");
  reproduce->add_flag("-q,--quiet", quiet, "Print nothing but errors");
  reproduce->footer("Example:\n  airsusp reproduce --out results");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitUsage;
  }

  try {
    if (reproduce->parsed()) return run_reproduce(out_dir, !no_figures, quiet);
  } catch (const std::exception& e) {
    fmt::print(stderr, "airsusp: error: {}\n", e.what());
    return kExitUnexpected;
  }
  return 0;
}
