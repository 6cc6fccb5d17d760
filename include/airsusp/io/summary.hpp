#pragma once
/// The summary of a set of runs: `summary.json` (a stable interface other tools read) and
/// `summary.md` (Table 5.2 of the thesis, for every test).

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "airsusp/metrics/run_metrics.hpp"

namespace airsusp::io {

struct SummaryEntry {
  std::string test;             ///< e.g. "test2_bump_5cm"
  std::string description;
  std::string system;           ///< "active" or "passive"
  std::string expected_status;  ///< the end the run was expected to reach
  metrics::RunMetrics metrics;
};

/// Key of a run in summary.json: "<test>/<system>".
inline std::string summary_key(const SummaryEntry& e) { return e.test + "/" + e.system; }

/// One object per run under its key; numbers in SI with units in the key names, pressure
/// in bar absolute; quantities that do not apply (passive command, pressure) are null.
nlohmann::ordered_json summary_json(const std::vector<SummaryEntry>& entries);

/// One table per test: quantity, passive, active, improvement, as Table 5.2.
std::string summary_markdown(const std::vector<SummaryEntry>& entries);

}  // namespace airsusp::io
