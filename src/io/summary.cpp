#include "airsusp/io/summary.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <iterator>
#include <map>
#include <optional>
#include <variant>

namespace airsusp::io {

namespace {

nlohmann::ordered_json optional_number(const std::optional<double>& v) {
  return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json run_json(const SummaryEntry& e) {
  const metrics::RunMetrics& m = e.metrics;
  nlohmann::ordered_json j;
  j["status"] = m.status;
  j["expected_status"] = e.expected_status;
  if (!m.reason.empty()) j["reason"] = m.reason;
  j["warnings"] = m.warnings;
  j["description"] = e.description;
  j["t_end_s"] = m.t_end_s;
  j["max_abs_body_accel_m_s2"] = m.max_abs_body_accel_m_s2;
  j["rms_body_accel_m_s2"] = m.rms_body_accel_m_s2;
  j["weighted_rms_body_accel_m_s2"] = optional_number(m.weighted_rms_body_accel_m_s2);
  j["crest_factor"] = optional_number(m.crest_factor);
  j["vdv_m_s1_75"] = optional_number(m.vdv_m_s1_75);
  j["comfort_band"] =
      m.comfort_band ? nlohmann::ordered_json(*m.comfort_band) : nlohmann::ordered_json(nullptr);
  j["rms_body_accel_above_20Hz_m_s2"] = optional_number(m.rms_body_accel_above_20Hz_m_s2);
  j["final_window"] = {{"window_s", m.final_window.window_s},
                       {"rms_body_accel_m_s2", m.final_window.rms_body_accel_m_s2},
                       {"max_abs_u_V", optional_number(m.final_window.max_abs_u_V)},
                       {"settled", m.final_window.settled}};
  j["max_travel_m"] = m.max_travel_m;
  j["min_travel_m"] = m.min_travel_m;
  j["stroke_used_extension"] = m.stroke_used_extension;
  j["stroke_used_compression"] = m.stroke_used_compression;
  j["max_abs_roll_deg"] = m.max_abs_roll_deg;
  j["max_abs_tyre_force_N"] = m.max_abs_tyre_force_N;
  j["rms_tyre_force_N"] = m.rms_tyre_force_N;
  j["max_dynamic_load_ratio"] = m.max_dynamic_load_ratio;
  j["time_lost_contact_s"] = m.time_lost_contact_s;
  j["contact_losses"] = m.contact_losses;
  j["first_contact_loss_s"] = optional_number(m.first_contact_loss_s);
  j["u_min_V"] = optional_number(m.u_min_V);
  j["u_max_V"] = optional_number(m.u_max_V);
  j["p_min_bar"] = optional_number(m.p_min_bar);
  j["p_max_bar"] = optional_number(m.p_max_bar);
  j["time_saturated_s"] = optional_number(m.time_saturated_s);
  j["command_reversals_per_s"] = optional_number(m.command_reversals_per_s);
  if (m.limit_cycle) {
    j["limit_cycle"] = {{"from_s", m.limit_cycle->start_s},
                        {"duration_s", m.limit_cycle->duration_s},
                        {"frequency_Hz", m.limit_cycle->frequency_Hz},
                        {"amplitude_V", m.limit_cycle->amplitude_V}};
  } else {
    j["limit_cycle"] = nullptr;
  }
  j["air_mass_used_kg"] = optional_number(m.air_mass_used_kg);
  j["air_mass_returned_kg"] = optional_number(m.air_mass_returned_kg);
  j["air_mass_vented_kg"] = optional_number(m.air_mass_vented_kg);
  j["air_mass_from_atmosphere_kg"] = optional_number(m.air_mass_from_atmosphere_kg);
  j["design_fingerprint"] = m.design_fingerprint ? nlohmann::ordered_json(*m.design_fingerprint)
                                                 : nlohmann::ordered_json(nullptr);
  if (m.supply_min_bar) {
    j["supply_min_bar"] = *m.supply_min_bar;
    j["compressor_on_s"] = optional_number(m.compressor_on_s);
  }
  if (e.system == "active") {
    const auto& r = m.pressure_range;
    j["pressure_range"] = {{"first_below_min_s", optional_number(r.first_below_s)},
                           {"first_above_max_s", optional_number(r.first_above_s)},
                           {"time_below_min_s", r.time_below_s},
                           {"time_above_max_s", r.time_above_s}};
  } else {
    j["pressure_range"] = nullptr;
  }
  nlohmann::ordered_json switches = nlohmann::ordered_json::array();
  for (const auto& s : m.mode_switches) switches.push_back({{"t_s", s.t_s}, {"mode", s.mode}});
  j["mode_switches"] = switches;
  // New keys go last, so that every earlier key keeps its place.
  j["complete"] = m.complete();
  j["preset"] = e.preset;
  j["controller"] = e.controller;
  j["overrides"] = e.overrides;
  return j;
}

/// "— (ended at 0.572 s: actuator_limit)": in place of a figure a run that ended early has
/// no meaningful value of.
std::string ended_early_text(const metrics::RunMetrics& m) {
  return fmt::format("— (ended at {:.3f} s: {})", m.t_end_s, m.status);
}

/// `text` as a Markdown code span, with a fence longer than any run of '`' in it.
std::string code_span(const std::string& text) {
  std::size_t longest = 0, run = 0;
  for (const char c : text) {
    run = c == '`' ? run + 1 : 0;
    longest = std::max(longest, run);
  }
  const std::string fence(longest + 1, '`');
  return longest == 0 ? fence + text + fence : fence + " " + text + " " + fence;
}

std::string number(double v, const char* unit, int digits) {
  if (*unit == '\0') return fmt::format("{:.{}f}", v, digits);
  return fmt::format("{:.{}f} {}", v, digits, unit);
}

}  // namespace

nlohmann::ordered_json summary_json(const std::vector<SummaryEntry>& entries) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& e : entries) j[summary_key(e)] = run_json(e);
  return j;
}

nlohmann::ordered_json summary_document(const std::vector<SummaryEntry>& entries,
                                        const Provenance& provenance) {
  nlohmann::ordered_json j = summary_json(entries);
  j["provenance"] = {{"airsusp_version", provenance.airsusp_version},
                     {"command_line", provenance.command_line.empty()
                                          ? nlohmann::ordered_json(nullptr)
                                          : nlohmann::ordered_json(provenance.command_line)}};
  return j;
}

std::string provenance_sentence(const Provenance& provenance) {
  if (provenance.command_line.empty()) {
    return fmt::format("Written by airsusp {}.", provenance.airsusp_version);
  }
  return fmt::format("Written by airsusp {}: {}.", provenance.airsusp_version,
                     code_span(provenance.command_line));
}

std::string setup_sentence(const SummaryEntry* passive, const SummaryEntry* active) {
  const SummaryEntry* any = active ? active : passive;
  if (any == nullptr || (any->preset.empty() && any->controller.empty())) return "";
  const std::string overrides =
      any->overrides.empty() ? "none" : fmt::format("{}", fmt::join(any->overrides, ", "));
  const std::string controller =
      active ? fmt::format("{} (active run)", active->controller) : "none (passive)";
  return fmt::format("Preset {}; controller {}; overrides: {}.", any->preset, controller,
                     overrides);
}

std::string run_end_text(const SummaryEntry& e) {
  return fmt::format("{} at t = {:.4f} s", e.metrics.status, e.metrics.t_end_s);
}

std::string warnings_text(const SummaryEntry& e) {
  std::string text;
  for (const std::string& w : e.metrics.warnings) text += (text.empty() ? "" : "; ") + w;
  return text;
}

std::vector<SummaryTable> summary_tables(const std::vector<SummaryEntry>& entries) {
  // Tests in order of first appearance, each with its passive and active entry.
  std::vector<SummaryTable> tables;
  for (const auto& e : entries) {
    auto it = std::find_if(tables.begin(), tables.end(),
                           [&](const SummaryTable& t) { return t.test == e.test; });
    if (it == tables.end()) {
      tables.push_back({e.test, e.description, nullptr, nullptr, {}, {}});
      it = tables.end() - 1;
    }
    (e.system == "active" ? it->active : it->passive) = &e;
  }
  using metrics::RunMetrics;
  struct Row {
    const char* name;
    /// A figure every run has, or one that some runs lack.
    std::variant<double RunMetrics::*, std::optional<double> RunMetrics::*> field;
    const char* unit;
    int digits;
    double scale;          ///< display unit per SI unit
    bool improvement;      ///< whether 1 − |active| / |passive| means something
    bool iso2631 = false;  ///< a comfort figure: none for a run that ended early
  };
  const Row rows[] = {
      {"max |body acceleration|", &RunMetrics::max_abs_body_accel_m_s2, "m/s²", 3, 1.0, true},
      {"RMS body acceleration", &RunMetrics::rms_body_accel_m_s2, "m/s²", 3, 1.0, true},
      {"RMS body acceleration above 20 Hz (unweighted)",
       &RunMetrics::rms_body_accel_above_20Hz_m_s2, "m/s²", 3, 1.0, true},
      {"max suspension travel (extension)", &RunMetrics::max_travel_m, "m", 4, 1.0, true},
      {"min suspension travel (compression)", &RunMetrics::min_travel_m, "m", 4, 1.0, true},
      {"max |roll angle|", &RunMetrics::max_abs_roll_deg, "°", 2, 1.0, true},
      {"max |dynamic tyre load|", &RunMetrics::max_abs_tyre_force_N, "N", 0, 1.0, true},
      {"weighted RMS body acceleration a_w (ISO 2631-1 Wk)",
       &RunMetrics::weighted_rms_body_accel_m_s2, "m/s²", 3, 1.0, true, true},
      {"vibration dose value VDV", &RunMetrics::vdv_m_s1_75, "m/s^1.75", 3, 1.0, true, true},
      {"crest factor of a_w", &RunMetrics::crest_factor, "", 2, 1.0, false, true},
      {"RMS dynamic tyre load", &RunMetrics::rms_tyre_force_N, "N", 0, 1.0, true},
      {"time of lost tyre contact", &RunMetrics::time_lost_contact_s, "s", 4, 1.0, false},
      {"stroke used (extension)", &RunMetrics::stroke_used_extension, "%", 1, 100.0, false},
      {"stroke used (compression)", &RunMetrics::stroke_used_compression, "%", 1, 100.0, false},
  };
  for (SummaryTable& table : tables) {
    const SummaryEntry* p = table.passive;
    const SummaryEntry* a = table.active;
    // Runs that ended at different times are not compared: the shorter saw less road.
    const bool comparable = p && a && p->metrics.t_end_s == a->metrics.t_end_s;
    for (const Row& r : rows) {
      auto get = [&](const SummaryEntry* e) -> std::optional<double> {
        if (!e) return std::nullopt;
        return std::visit([&](auto field) -> std::optional<double> { return e->metrics.*field; },
                          r.field);
      };
      const std::optional<double> pv = get(p);
      const std::optional<double> av = get(a);
      auto value = [&](const SummaryEntry* e, const std::optional<double>& v) {
        if (r.iso2631 && e && !e->metrics.complete()) return ended_early_text(e->metrics);
        return v ? number(*v * r.scale, r.unit, r.digits) : std::string("–");
      };
      SummaryRow row{r.name, value(p, pv), value(a, av), "", std::nullopt};
      if (r.improvement) {
        if (comparable && pv && av) {
          row.improvement_percent = metrics::improvement_percent(*pv, *av);
          row.improvement = fmt::format("{:.1f} %", *row.improvement_percent);
        } else {
          row.improvement = "n/a";
        }
      }
      table.rows.push_back(std::move(row));
    }
    auto band = [](const SummaryEntry* e) {
      if (e && !e->metrics.complete()) return ended_early_text(e->metrics);
      return e && e->metrics.comfort_band ? *e->metrics.comfort_band : std::string("–");
    };
    table.rows.push_back({"comfort band (ISO 2631-1)", band(p), band(a), "", std::nullopt});
    auto losses = [](const SummaryEntry* e) -> std::string {
      if (!e) return "–";
      const RunMetrics& m = e->metrics;
      if (m.contact_losses == 0) return "0";
      return fmt::format("{} (first at {:.3f} s)", m.contact_losses, *m.first_contact_loss_s);
    };
    table.rows.push_back({"tyre contact losses", losses(p), losses(a), "", std::nullopt});
    auto window_rms = [](const SummaryEntry* e) {
      if (!e) return std::string("–");
      const metrics::FinalWindow& w = e->metrics.final_window;
      // A run shorter than the window (one that ended early) is measured over all of it.
      const std::string over = w.window_s < metrics::kFinalWindow_s * (1.0 - 1e-9)
                                   ? fmt::format(" over its {:.2f} s", w.window_s)
                                   : std::string();
      return fmt::format("{:.3f} m/s²{}{}", w.rms_body_accel_m_s2, over,
                         w.settled ? " (settled)" : "");
    };
    const double window_s = metrics::kFinalWindow_s;
    SummaryRow settling{fmt::format("RMS body acceleration over the final {:.1f} s", window_s),
                        window_rms(p), window_rms(a), "", std::nullopt};
    if (comparable) {
      settling.improvement_percent = metrics::improvement_percent(
          p->metrics.final_window.rms_body_accel_m_s2, a->metrics.final_window.rms_body_accel_m_s2);
      settling.improvement = fmt::format("{:.1f} %", *settling.improvement_percent);
    } else {
      settling.improvement = "n/a";
    }
    table.rows.push_back(std::move(settling));
    if (a && a->metrics.final_window.max_abs_u_V) {
      table.rows.push_back({fmt::format("max |u| over the final {:.1f} s", window_s), "–",
                            fmt::format("{:.2f} V", *a->metrics.final_window.max_abs_u_V), "",
                            std::nullopt});
    }
    if (a && a->metrics.air_mass_used_kg) {
      table.rows.push_back({"air mass used (from the supply)", "–",
                            fmt::format("{:.3f} g", *a->metrics.air_mass_used_kg * 1e3), "",
                            std::nullopt});
      table.rows.push_back({"air mass returned to the supply", "–",
                            fmt::format("{:.3f} g", *a->metrics.air_mass_returned_kg * 1e3), "",
                            std::nullopt});
      table.rows.push_back({"air mass vented to the atmosphere", "–",
                            fmt::format("{:.3f} g", *a->metrics.air_mass_vented_kg * 1e3), "",
                            std::nullopt});
      if (*a->metrics.air_mass_from_atmosphere_kg > 0.0) {
        table.rows.push_back(
            {"air mass drawn in from the atmosphere", "–",
             fmt::format("{:.3f} g", *a->metrics.air_mass_from_atmosphere_kg * 1e3), "",
             std::nullopt});
      }
    }
    if (a && a->metrics.supply_min_bar) {
      table.rows.push_back({"lowest reservoir pressure (absolute)", "–",
                            fmt::format("{:.3f} bar", *a->metrics.supply_min_bar), "",
                            std::nullopt});
      table.rows.push_back({"compressor running", "–",
                            fmt::format("{:.3f} s", *a->metrics.compressor_on_s), "",
                            std::nullopt});
    }
    if (a && a->metrics.time_saturated_s) {
      table.rows.push_back({"time with the command at its limit (±umax)", "–",
                            fmt::format("{:.4f} s", *a->metrics.time_saturated_s), "",
                            std::nullopt});
    }
    if (a && a->metrics.command_reversals_per_s) {
      table.rows.push_back({"command reversals", "–",
                            fmt::format("{:.1f} /s", *a->metrics.command_reversals_per_s), "",
                            std::nullopt});
    }
    if (a && a->metrics.u_min_V) {
      table.rows.push_back(
          {"command u range", "–",
           fmt::format("{:.2f} … {:.2f} V", *a->metrics.u_min_V, *a->metrics.u_max_V), "",
           std::nullopt});
      table.rows.push_back(
          {"pressure range (absolute)", "–",
           fmt::format("{:.3f} … {:.3f} bar", *a->metrics.p_min_bar, *a->metrics.p_max_bar), "",
           std::nullopt});
    }
    if (std::string setup = setup_sentence(p, a); !setup.empty()) {
      table.notes.push_back(std::move(setup));
    }
    for (const SummaryEntry* e : {p, a}) {
      if (e && !e->metrics.reason.empty()) {
        table.notes.push_back(fmt::format(
            "{} run: {}.", e->system == "active" ? "Active" : "Passive", e->metrics.reason));
      }
    }
    if (a && !a->metrics.mode_switches.empty()) {
      std::string modes;
      for (const auto& sw : a->metrics.mode_switches) {
        modes += fmt::format("{}{} at {:.3f} s", modes.empty() ? "" : ", ", sw.mode, sw.t_s);
      }
      table.notes.push_back(fmt::format("Road-adaptation states entered: {}.", modes));
    }
    if (a && a->metrics.pressure_range.first_above_s) {
      table.notes.push_back(fmt::format(
          "Pressure above the spring's working range from {:.4f} s, {:.4f} s in all.",
          *a->metrics.pressure_range.first_above_s, a->metrics.pressure_range.time_above_s));
    }
    if (a && a->metrics.pressure_range.first_below_s) {
      table.notes.push_back(fmt::format(
          "Pressure below the spring's working range from {:.4f} s, {:.4f} s in all.",
          *a->metrics.pressure_range.first_below_s, a->metrics.pressure_range.time_below_s));
    }
  }
  return tables;
}

std::string summary_markdown(const std::vector<SummaryEntry>& entries,
                             const Provenance* provenance) {
  fmt::memory_buffer out;
  auto line = [&](const std::string& s) { fmt::format_to(std::back_inserter(out), "{}\n", s); };
  auto cell = [](const std::string& s) {
    std::string escaped;
    for (char c : s) {
      if (c == '|') escaped += '\\';
      escaped += c;
    }
    return escaped;
  };
  line("# airsusp results");
  line("");
  if (provenance) {
    line(provenance_sentence(*provenance));
    line("");
  }
  line(std::string(kSummaryIntroduction));
  for (const SummaryTable& table : summary_tables(entries)) {
    line("");
    line(fmt::format("## {}", table.test));
    line("");
    line(table.description);
    line("");
    line("| quantity | passive | active | improvement |");
    line("|---|---|---|---|");
    for (const SummaryRow& r : table.rows) {
      line(fmt::format("| {} | {} | {} | {} |", cell(r.quantity), cell(r.passive), cell(r.active),
                       r.improvement));
    }
    for (const SummaryEntry* e : {table.passive, table.active}) {
      if (!e) continue;
      const std::string warnings = warnings_text(*e);
      line(fmt::format("| end ({}) | {}{}{} | | |", e->system, run_end_text(*e),
                       e->metrics.status == e->expected_status ? "" : " (UNEXPECTED)",
                       warnings.empty() ? "" : cell("; warning: " + warnings)));
    }
    for (const std::string& note : table.notes) {
      line("");
      line(note);
    }
  }
  return fmt::to_string(out);
}

}  // namespace airsusp::io
