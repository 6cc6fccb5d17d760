#pragma once
/// The summary of a set of runs: `summary.json` (a stable interface other tools read) and
/// `summary.md` (Table 5.2 of the thesis, for every test).

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "airsusp/io/provenance.hpp"
#include "airsusp/metrics/run_metrics.hpp"

namespace airsusp::io {

struct SummaryEntry {
  std::string test;  ///< e.g. "test2_bump_5cm"
  std::string description;
  std::string system;           ///< "active" or "passive"
  std::string expected_status;  ///< the end the run was expected to reach
  metrics::RunMetrics metrics;
  std::string preset;                  ///< the defaults the scenario started from, e.g. "thesis"
  std::string controller;              ///< controller.type of an active run, "passive" else
  std::vector<std::string> overrides;  ///< the --set key.path=value that reached the run
};

/// Key of a run in summary.json: "<test>/<system>".
inline std::string summary_key(const SummaryEntry& e) { return e.test + "/" + e.system; }

/// One object per run under its key; numbers in SI with units in the key names, pressure
/// in bar absolute; quantities that do not apply (passive command, pressure, valve
/// saturation and air mass) are null. Besides the thesis' figures each run carries its
/// warnings (a list of sentences, empty when none), ride comfort after ISO 2631-1
/// (weighted_rms_body_accel_m_s2, crest_factor, vdv_m_s1_75, comfort_band), the unweighted
/// rms_body_accel_above_20Hz_m_s2, the final_window object (window_s, rms_body_accel_m_s2,
/// max_abs_u_V, settled), road holding (rms_tyre_force_N, max_dynamic_load_ratio,
/// time_lost_contact_s, contact_losses, first_contact_loss_s), stroke use as fractions of
/// the available stroke (stroke_used_extension, stroke_used_compression) and, active only,
/// the actuator's time_saturated_s, command_reversals_per_s, limit_cycle (from_s,
/// duration_s, frequency_Hz, amplitude_V; null without one), air_mass_used_kg,
/// air_mass_returned_kg, air_mass_vented_kg and air_mass_from_atmosphere_kg (see
/// metrics::RunMetrics). Last come `complete` (whether the run reached its end time: the
/// ISO 2631 figures a_w, crest factor, VDV and comfort band are null when not), `preset`,
/// `controller` and `overrides` (a list of "key.path=value").
nlohmann::ordered_json summary_json(const std::vector<SummaryEntry>& entries);

/// summary.json: the runs of summary_json, then "provenance": {airsusp_version,
/// command_line} (command_line null when empty).
nlohmann::ordered_json summary_document(const std::vector<SummaryEntry>& entries,
                                        const Provenance& provenance);

/// "Written by airsusp 0.1.0: `airsusp run ...`." ("Written by airsusp 0.1.0." without a
/// command line).
std::string provenance_sentence(const Provenance& provenance);

/// "Preset thesis; controller backstepping (active run); overrides: none.": how a test's
/// runs were set up, from its entries (`passive` or `active` may be null).
std::string setup_sentence(const SummaryEntry* passive, const SummaryEntry* active);

/// What the tables show, in a paragraph for the top of a summary.
inline constexpr const char* kSummaryIntroduction =
    "Maxima over each run; travel is positive in extension; pressure is absolute. Improvement = "
    "1 − |active| / |passive|, given only where both runs reached the same end time. Ride "
    "comfort after ISO 2631-1: a_w is the RMS of the body acceleration weighted by Wk, VDV = "
    "(∫ a_w⁴ dt)^¼, the comfort band the highest whose lower limit a_w reaches. The tyre is off "
    "the road while its contact force is zero (the dynamic load then −(Mb + Mus) g); stroke use "
    "is the travel peak as a fraction of the available stroke.";

/// One row of a test's table, as display text.
struct SummaryRow {
  std::string quantity;
  std::string passive;  ///< "–" where it does not apply
  std::string active;
  std::string improvement;  ///< "" where it means nothing, "n/a" where runs differ in length
  std::optional<double> improvement_percent;
};

/// The table of one test, as Table 5.2 with the comfort, tyre and actuator figures, and
/// notes (the set-up, how runs ended, road-adaptation states, pressure outside its range).
/// A run that did not reach its end time shows no ISO 2631 figure or comfort band but
/// "— (ended at 0.572 s: actuator_limit)".
struct SummaryTable {
  std::string test;
  std::string description;
  const SummaryEntry* passive = nullptr;  ///< into the entries given; null when not run
  const SummaryEntry* active = nullptr;
  std::vector<SummaryRow> rows;
  std::vector<std::string> notes;
};

/// The tables of all tests, in order of first appearance. Markdown and HTML render these.
std::vector<SummaryTable> summary_tables(const std::vector<SummaryEntry>& entries);

/// "ok at t = 3.0000 s": how a run ended.
std::string run_end_text(const SummaryEntry& entry);

/// The run's warnings in one line, "; " between them; empty when none.
std::string warnings_text(const SummaryEntry& entry);

/// One table per test (see summary_tables), with how each run ended; with `provenance`, its
/// sentence under the title (summary.md as written to a folder).
std::string summary_markdown(const std::vector<SummaryEntry>& entries,
                             const Provenance* provenance = nullptr);

}  // namespace airsusp::io
