#include "airsusp/io/summary.hpp"

#include <fmt/format.h>

#include <iterator>
#include <map>
#include <optional>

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
  j["max_travel_m"] = m.max_travel_m;
  j["min_travel_m"] = m.min_travel_m;
  j["max_abs_roll_deg"] = m.max_abs_roll_deg;
  j["max_abs_tyre_force_N"] = m.max_abs_tyre_force_N;
  j["u_min_V"] = optional_number(m.u_min_V);
  j["u_max_V"] = optional_number(m.u_max_V);
  j["p_min_bar"] = optional_number(m.p_min_bar);
  j["p_max_bar"] = optional_number(m.p_max_bar);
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
  auto line = [&](const std::string& s) {
    fmt::format_to(std::back_inserter(out), "{}\n", s);
  };
  line("# airsusp reproduction of the thesis' tests");
  line("");
  line("Maxima over each run; travel is positive in extension. Improvement = 1 − |active| / "
       "|passive|, given only where both runs reached the same end time.");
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
    struct Row {
      const char* name;
      double metrics::RunMetrics::*field;
      const char* unit;
      int digits;
    };
    const Row rows[] = {
        {"max \\|body acceleration\\|", &metrics::RunMetrics::max_abs_body_accel_m_s2, "m/s²", 3},
        {"RMS body acceleration", &metrics::RunMetrics::rms_body_accel_m_s2, "m/s²", 3},
        {"max suspension travel (extension)", &metrics::RunMetrics::max_travel_m, "m", 4},
        {"min suspension travel (compression)", &metrics::RunMetrics::min_travel_m, "m", 4},
        {"max \\|roll angle\\|", &metrics::RunMetrics::max_abs_roll_deg, "°", 2},
        {"max \\|dynamic tyre load\\|", &metrics::RunMetrics::max_abs_tyre_force_N, "N", 0},
    };
    for (const Row& r : rows) {
      const std::string pv = p ? number(p->metrics.*(r.field), r.unit, r.digits) : "–";
      const std::string av = a ? number(a->metrics.*(r.field), r.unit, r.digits) : "–";
      // Runs that ended at different times are not compared: the shorter saw less road.
      const bool comparable = p && a && p->metrics.t_end_s == a->metrics.t_end_s;
      const std::string imp =
          comparable ? fmt::format("{:.1f} %", metrics::improvement_percent(p->metrics.*(r.field),
                                                                           a->metrics.*(r.field)))
                   : "n/a";
      line(fmt::format("| {} | {} | {} | {} |", r.name, pv, av, imp));
    }
    if (a && a->metrics.u_min_V) {
      line(fmt::format("| command u range | – | {:.2f} … {:.2f} V | |", *a->metrics.u_min_V,
                       *a->metrics.u_max_V));
      line(fmt::format("| pressure range (absolute) | – | {:.3f} … {:.3f} bar | |",
                       *a->metrics.p_min_bar, *a->metrics.p_max_bar));
    }
    for (const SummaryEntry* e : {p, a}) {
      if (!e) continue;
      line(fmt::format("| end ({}) | {} | | |", e->system,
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
