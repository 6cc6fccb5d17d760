#pragma once
/// `airsusp margins`: the stability margins of a scenario's sampled loop (analysis/margins)
/// as a table for the terminal and as JSON (a stable interface: every figure in SI or the
/// unit in its key's name, null where a margin is unbounded, the linearised blocks too).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "airsusp/analysis/margins.hpp"
#include "airsusp/io/scenario.hpp"

namespace airsusp::io {

/// The report as JSON: scenario, controller, design_fingerprint, the plant's and the
/// design's body mass, the ECU, "worst" and per side ("charging", "venting") the margins
/// and poles, and under "loops" each side's linearised blocks (matrices as lists of rows;
/// open_a/b/c the loop without its delay: L(z) = −h (zI − F)⁻¹ g z^{−d}).
nlohmann::ordered_json margins_json(const Scenario& scenario,
                                    const analysis::MarginsReport& report);

/// What the linearisation leaves out for this scenario, one sentence each (a dead band,
/// sensor noise, a design rate other than the ECU's).
std::vector<std::string> margins_notes(const Scenario& scenario);

/// The report as text: what was linearised, the margins of both sides and of the worse,
/// and the closed-loop poles of the worse side.
std::string margins_text(const Scenario& scenario, const analysis::MarginsReport& report);

}  // namespace airsusp::io
