#pragma once
// What `run`, `reproduce`, `sweep` and `sweep-merge` print when they are done.

#include <string>

#include "airsusp/experiments/run_scenarios.hpp"
#include "airsusp/experiments/sweep.hpp"

namespace airsusp::cli {

/// The summary, the unexpected ends and the timing, as `run` and `reproduce` print them,
/// then one line on whether every run ended as expected and where the report is.
void print_report(const experiments::RunReport& report, const std::string& out_dir, bool figures);

/// A sweep's table, then "`what`; written to `out_dir`".
void print_sweep_end(const experiments::SweepReport& report, const std::string& what,
                     const std::string& out_dir);

}  // namespace airsusp::cli
