// airsusp sweep-merge: the shard tables of one sweep joined into the table one machine
// would have made.

#include <fmt/format.h>

#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "airsusp/experiments/sweep.hpp"
#include "airsusp/io/scenario_file.hpp"
#include "command.hpp"
#include "out_folder.hpp"
#include "reports.hpp"

namespace airsusp::cli {
namespace {

struct SweepMergeOptions {
  std::vector<std::string> tables;
  std::string out_dir = "sweep";
  bool no_figures = false;
  bool quiet = false;
};

class SweepMergeCommand final : public Command {
 public:
  CLI::App* add_to(CLI::App& app) override {
    auto* merge = app.add_subcommand(
        "sweep-merge",
        "Join the shard tables of one sweep into the table one machine would have made");
    merge->add_option("tables", options_.tables, "sweep.csv of every shard, in any order")
        ->required();
    merge->add_option("--out", options_.out_dir, "Output folder: sweep.csv, sweep.md, figures/")
        ->capture_default_str();
    merge->add_flag("--no-figures", options_.no_figures, "Skip the gnuplot figures");
    merge->add_flag("-q,--quiet", options_.quiet, "Print nothing but errors");
    merge->footer(
        "Refuses tables of different sweeps (the fingerprint in their first line), two tables "
        "holding the same runs,\nand runs no table holds.\n\n"
        "Example:\n  airsusp sweep-merge shard_*/sweep.csv --out sweep");
    return merge;
  }

  int run(const io::Provenance& /*provenance*/) override {
    const SweepMergeOptions& o = options_;
    check_out_folder(o.out_dir);
    std::vector<std::filesystem::path> inputs(o.tables.begin(), o.tables.end());
    // A sweep's folder stands for its table.
    for (auto& input : inputs) {
      std::error_code ec;
      if (!std::filesystem::is_directory(input, ec)) continue;
      if (!std::filesystem::is_regular_file(input / "sweep.csv", ec)) {
        throw io::ScenarioError(
            fmt::format("{}: is a folder without a sweep.csv; give the sweep's table or its folder",
                        input.string()));
      }
      input /= "sweep.csv";
    }
    // The merged table must not replace one of its own inputs.
    for (const auto& input : inputs) {
      std::error_code ec;
      if (std::filesystem::equivalent(input, std::filesystem::path(o.out_dir) / "sweep.csv", ec)) {
        throw io::ScenarioError(
            fmt::format("--out {}: holds {}, one of the tables merged; give another folder",
                        o.out_dir, input.string()));
      }
    }
    const CreatedFolder folder(o.out_dir);
    try {
      experiments::merge_sweep_csv(inputs, folder.path / "sweep.csv");
    } catch (...) {
      folder.undo();
      throw;
    }
    const auto report = experiments::write_sweep_report(folder.path, !o.no_figures);
    if (!o.quiet) {
      print_sweep_end(
          report, fmt::format("{} table{} merged", inputs.size(), inputs.size() == 1 ? "" : "s"),
          o.out_dir);
    }
    return 0;
  }

 private:
  SweepMergeOptions options_;
};

}  // namespace

std::unique_ptr<Command> make_sweep_merge_command() {
  return std::make_unique<SweepMergeCommand>();
}

}  // namespace airsusp::cli
