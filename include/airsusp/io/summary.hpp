#pragma once
/// The summary of a set of runs: `summary.json` (a stable interface other tools read) and
/// `summary.md` (Table 5.2 of the thesis, for every test).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "airsusp/metrics/run_metrics.hpp"

namespace airsusp::io {

struct SummaryEntry {
  std::string test;  ///< e.g. "test2_bump_5cm"
  std::string description;
  std::string system;           ///< "active" or "passive"
  std::string expected_status;  ///< the end the run was expected to reach
  metrics::RunMetrics metrics;
};

/// Key of a run in summary.json: "<test>/<system>".
inline std::string summary_key(const SummaryEntry& e) { return e.test + "/" + e.system; }

/// One object per run under its key; numbers in SI with units in the key names, pressure
/// in bar absolute; quantities that do not apply (passive command, pressure, valve
/// saturation and air mass) are null. Besides the thesis' figures each run carries ride
/// comfort after ISO 2631-1 (weighted_rms_body_accel_m_s2, crest_factor, vdv_m_s1_75,
/// comfort_band), road holding (rms_tyre_force_N, max_dynamic_load_ratio,
/// time_lost_contact_s), stroke use as fractions of the available stroke
/// (stroke_used_extension, stroke_used_compression) and, active only, the actuator's
/// time_saturated_s, air_mass_used_kg and air_mass_vented_kg (see metrics::RunMetrics).
nlohmann::ordered_json summary_json(const std::vector<SummaryEntry>& entries);

/// One table per test: quantity, passive, active, improvement, as Table 5.2, followed by
/// the comfort, road-holding, stroke and actuator rows.
std::string summary_markdown(const std::vector<SummaryEntry>& entries);

}  // namespace airsusp::io
