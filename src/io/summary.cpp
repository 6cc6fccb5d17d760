#include "airsusp/io/summary.hpp"

#include <fmt/format.h>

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
  j["description"] = e.description;
  j["t_end_s"] = m.t_end_s;
  j["max_abs_body_accel_m_s2"] = m.max_abs_body_accel_m_s2;
  j["rms_body_accel_m_s2"] = m.rms_body_accel_m_s2;
  j["weighted_rms_body_accel_m_s2"] = optional_number(m.weighted_rms_body_accel_m_s2);
  j["crest_factor"] = optional_number(m.crest_factor);
  j["vdv_m_s1_75"] = optional_number(m.vdv_m_s1_75);
  j["comfort_band"] =
      m.comfort_band ? nlohmann::ordered_json(*m.comfort_band) : nlohmann::ordered_json(nullptr);
  j["max_travel_m"] = m.max_travel_m;
  j["min_travel_m"] = m.min_travel_m;
  j["stroke_used_extension"] = m.stroke_used_extension;
  j["stroke_used_compression"] = m.stroke_used_compression;
  j["max_abs_roll_deg"] = m.max_abs_roll_deg;
  j["max_abs_tyre_force_N"] = m.max_abs_tyre_force_N;
  j["rms_tyre_force_N"] = m.rms_tyre_force_N;
  j["max_dynamic_load_ratio"] = m.max_dynamic_load_ratio;
  j["time_lost_contact_s"] = m.time_lost_contact_s;
  j["u_min_V"] = optional_number(m.u_min_V);
  j["u_max_V"] = optional_number(m.u_max_V);
  j["p_min_bar"] = optional_number(m.p_min_bar);
  j["p_max_bar"] = optional_number(m.p_max_bar);
  j["time_saturated_s"] = optional_number(m.time_saturated_s);
  j["air_mass_used_kg"] = optional_number(m.air_mass_used_kg);
  j["air_mass_vented_kg"] = optional_number(m.air_mass_vented_kg);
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
  return j;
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

std::string summary_markdown(const std::vector<SummaryEntry>& entries) {
  // Tests in order of first appearance, each with its passive and active entry.
  std::vector<std::string> order;
  std::map<std::string, std::map<std::string, const SummaryEntry*>> by_test;
  for (const auto& e : entries) {
    if (by_test.find(e.test) == by_test.end()) order.push_back(e.test);
    by_test[e.test][e.system] = &e;
  }
  fmt::memory_buffer out;
  auto line = [&](const std::string& s) { fmt::format_to(std::back_inserter(out), "{}\n", s); };
  line("# airsusp reproduction of the thesis' tests");
  line("");
  line(
      "Maxima over each run; travel is positive in extension. Improvement = 1 − |active| / "
      "|passive|, given only where both runs reached the same end time.");
  line("");
  line(
      "Ride comfort after ISO 2631-1: a_w is the RMS of the body acceleration weighted by Wk, "
      "VDV = (∫ a_w⁴ dt)^¼, the comfort band the highest whose lower limit a_w reaches. The "
      "tyre loses contact while the dynamic load is below −(Mb + Mus) g; stroke use is the "
      "travel peak as a fraction of the available stroke.");
  for (const std::string& test : order) {
    const auto& runs = by_test[test];
    const SummaryEntry* p = runs.count("passive") ? runs.at("passive") : nullptr;
    const SummaryEntry* a = runs.count("active") ? runs.at("active") : nullptr;
    const SummaryEntry* any = a ? a : p;
    line("");
    line(fmt::format("## {}", test));
    line("");
    line(any->description);
    line("");
    line("| quantity | passive | active | improvement |");
    line("|---|---|---|---|");
    // Runs that ended at different times are not compared: the shorter saw less road.
    const bool comparable = p && a && p->metrics.t_end_s == a->metrics.t_end_s;
    using metrics::RunMetrics;
    struct Row {
      const char* name;
      /// A figure every run has, or one that some runs lack.
      std::variant<double RunMetrics::*, std::optional<double> RunMetrics::*> field;
      const char* unit;
      int digits;
      double scale;      ///< display unit per SI unit
      bool improvement;  ///< whether 1 − |active| / |passive| means something
    };
    const Row rows[] = {
        {"max \\|body acceleration\\|", &RunMetrics::max_abs_body_accel_m_s2, "m/s²", 3, 1.0, true},
        {"RMS body acceleration", &RunMetrics::rms_body_accel_m_s2, "m/s²", 3, 1.0, true},
        {"max suspension travel (extension)", &RunMetrics::max_travel_m, "m", 4, 1.0, true},
        {"min suspension travel (compression)", &RunMetrics::min_travel_m, "m", 4, 1.0, true},
        {"max \\|roll angle\\|", &RunMetrics::max_abs_roll_deg, "°", 2, 1.0, true},
        {"max \\|dynamic tyre load\\|", &RunMetrics::max_abs_tyre_force_N, "N", 0, 1.0, true},
        {"weighted RMS body acceleration a_w (ISO 2631-1 Wk)",
         &RunMetrics::weighted_rms_body_accel_m_s2, "m/s²", 3, 1.0, true},
        {"vibration dose value VDV", &RunMetrics::vdv_m_s1_75, "m/s^1.75", 3, 1.0, true},
        {"crest factor of a_w", &RunMetrics::crest_factor, "", 2, 1.0, false},
        {"RMS dynamic tyre load", &RunMetrics::rms_tyre_force_N, "N", 0, 1.0, true},
        {"time of lost tyre contact", &RunMetrics::time_lost_contact_s, "s", 4, 1.0, false},
        {"stroke used (extension)", &RunMetrics::stroke_used_extension, "%", 1, 100.0, false},
        {"stroke used (compression)", &RunMetrics::stroke_used_compression, "%", 1, 100.0, false},
    };
    for (const Row& r : rows) {
      auto get = [&](const SummaryEntry* e) -> std::optional<double> {
        if (!e) return std::nullopt;
        return std::visit([&](auto field) -> std::optional<double> { return e->metrics.*field; },
                          r.field);
      };
      const std::optional<double> pv = get(p);
      const std::optional<double> av = get(a);
      auto value = [&](const std::optional<double>& v) {
        return v ? number(*v * r.scale, r.unit, r.digits) : std::string("–");
      };
      const std::string imp = !r.improvement ? ""
                              : comparable && pv && av
                                  ? fmt::format("{:.1f} %", metrics::improvement_percent(*pv, *av))
                                  : "n/a";
      line(fmt::format("| {} | {} | {} | {} |", r.name, value(pv), value(av), imp));
    }
    auto band = [](const SummaryEntry* e) {
      return e && e->metrics.comfort_band ? *e->metrics.comfort_band : std::string("–");
    };
    line(fmt::format("| comfort band (ISO 2631-1) | {} | {} | |", band(p), band(a)));
    if (a && a->metrics.air_mass_used_kg) {
      line(fmt::format("| air mass used (from the supply) | – | {:.3f} g | |",
                       *a->metrics.air_mass_used_kg * 1e3));
      line(fmt::format("| air mass vented | – | {:.3f} g | |",
                       *a->metrics.air_mass_vented_kg * 1e3));
    }
    if (a && a->metrics.time_saturated_s) {
      line(fmt::format("| time with the valve saturated (\\|u\\| > umax) | – | {:.4f} s | |",
                       *a->metrics.time_saturated_s));
    }
    if (a && a->metrics.u_min_V) {
      line(fmt::format("| command u range | – | {:.2f} … {:.2f} V | |", *a->metrics.u_min_V,
                       *a->metrics.u_max_V));
      line(fmt::format("| pressure range (absolute) | – | {:.3f} … {:.3f} bar | |",
                       *a->metrics.p_min_bar, *a->metrics.p_max_bar));
    }
    for (const SummaryEntry* e : {p, a}) {
      if (!e) continue;
      line(
          fmt::format("| end ({}) | {} | | |", e->system,
                      fmt::format("{} at t = {:.4f} s{}", e->metrics.status, e->metrics.t_end_s,
                                  e->metrics.status == e->expected_status ? "" : " (UNEXPECTED)")));
    }
    if (a && !a->metrics.reason.empty()) {
      line("");
      line(fmt::format("Active run: {}.", a->metrics.reason));
    }
    if (a && !a->metrics.mode_switches.empty()) {
      std::string modes;
      for (const auto& s : a->metrics.mode_switches) {
        modes += fmt::format("{}{} at {:.3f} s", modes.empty() ? "" : ", ", s.mode, s.t_s);
      }
      line("");
      line(fmt::format("Road-adaptation states entered: {}.", modes));
    }
    if (a && a->metrics.pressure_range.first_above_s) {
      line("");
      line(fmt::format("Pressure above the spring's working range from {:.4f} s, {:.4f} s in all.",
                       *a->metrics.pressure_range.first_above_s,
                       a->metrics.pressure_range.time_above_s));
    }
    if (a && a->metrics.pressure_range.first_below_s) {
      line("");
      line(fmt::format("Pressure below the spring's working range from {:.4f} s, {:.4f} s in all.",
                       *a->metrics.pressure_range.first_below_s,
                       a->metrics.pressure_range.time_below_s));
    }
  }
  return fmt::to_string(out);
}

}  // namespace airsusp::io
