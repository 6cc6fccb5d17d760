#include "reports.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>

namespace airsusp::cli {
namespace {

/// The last line of `run` and `reproduce`: whether every run ended as expected, and where
/// the report is.
void print_outcome_line(const experiments::RunReport& report, const std::string& out_dir) {
  std::size_t unexpected = 0;
  std::string first;
  for (const auto& run : report.runs) {
    if (run.result.status == run.expected) continue;
    if (unexpected++ == 0) {
      first =
          fmt::format("{}/{}: {} at t = {:.4f} s", run.scenario, sim::to_string(run.result.system),
                      sim::to_string(run.result.status), run.result.t_end_s);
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

}  // namespace

void print_report(const experiments::RunReport& report, const std::string& out_dir, bool figures) {
  std::fputs(report.summary_markdown.c_str(), stdout);
  std::fputs("\n", stdout);
  for (const auto& run : report.runs) {
    if (run.result.status != run.expected) {
      // A run that ended ok where a limit was expected has no reason to give.
      fmt::print("UNEXPECTED: {}/{} ended {} (expected {}){}{}\n", run.scenario,
                 sim::to_string(run.result.system), sim::to_string(run.result.status),
                 sim::to_string(run.expected), run.result.reason.empty() ? "" : ": ",
                 run.result.reason);
    }
  }
  fmt::print("{} runs simulated in {:.3f} s; outputs{} written to {} in {:.3f} s\n",
             report.runs.size(), report.simulation_seconds, figures ? " and figures" : "", out_dir,
             report.output_seconds);
  print_outcome_line(report, out_dir);
}

void print_sweep_end(const experiments::SweepReport& report, const std::string& what,
                     const std::string& out_dir) {
  std::fputs(report.markdown.c_str(), stdout);
  fmt::print("\n{}; written to {}\n", what, out_dir);
}

}  // namespace airsusp::cli
