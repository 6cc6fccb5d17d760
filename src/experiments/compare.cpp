#include "airsusp/experiments/compare.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <set>

#include "airsusp/analysis/margins.hpp"
#include "airsusp/control/controller_choice.hpp"
#include "airsusp/control/controller_registry.hpp"
#include "airsusp/io/atomic_file.hpp"
#include "airsusp/io/compare_figures.hpp"
#include "airsusp/io/controller_list.hpp"
#include "airsusp/io/figures.hpp"

namespace airsusp::experiments {

namespace {

constexpr const char* kPassive = "passive";
constexpr const char* kNoFigure = "—";       ///< a run that ended early
constexpr const char* kNotApplicable = "–";  ///< e.g. the passive run's improvement

/// "road__controller": the scenario name of one cell of the comparison.
std::string cell_name(const std::string& road, const std::string& controller) {
  return road + "__" + controller;
}

std::string joined(const std::vector<std::string>& items, const char* separator) {
  return fmt::format("{}", fmt::join(items, separator));
}

/// 100 (passive − value) / passive [%]: positive when the controller's figure is smaller.
std::optional<double> improvement_pct(const std::optional<double>& passive,
                                      const std::optional<double>& value) {
  if (!passive || !value || !(*passive > 0.0)) return std::nullopt;
  return 100.0 * (*passive - *value) / *passive;
}

std::optional<double> max_abs_travel(const CompareRow& row) {
  if (!row.max_travel_m || !row.min_travel_m) return std::nullopt;
  return std::max(*row.max_travel_m, -*row.min_travel_m);
}

/// "ok", or "solver_failure at 2.103 s of 5 s".
std::string end_text(const CompareRow& row) {
  if (row.complete) return row.status;
  return fmt::format("{} at {:.3f} s of {:g} s", row.status, row.t_end_s, row.duration_s);
}

std::string figure_text(const CompareRow& row, const std::optional<double>& v, const char* spec) {
  if (!row.complete) return kNoFigure;
  return v ? fmt::format(fmt::runtime(spec), *v) : std::string(kNotApplicable);
}

std::string improvement_text(const CompareRow& row, const std::optional<double>& v) {
  if (row.controller == kPassive) return kNotApplicable;
  return v ? fmt::format("{:+.1f} %", *v) : std::string(kNoFigure);
}

/// A column of compare.csv: its name, and its value in a row. `whole_run` columns are
/// figures over the run: empty for a run that ended early.
struct Column {
  const char* name;
  bool whole_run;
  CompareValue (*value)(const CompareRow&);
};

CompareValue optional_value(const std::optional<double>& v) {
  return v ? CompareValue(*v) : CompareValue();
}

const std::vector<Column>& columns() {
  static const std::vector<Column> kColumns = {
      {"road", false, [](const CompareRow& r) { return CompareValue(r.road); }},
      {"controller", false, [](const CompareRow& r) { return CompareValue(r.controller); }},
      {"status", false, [](const CompareRow& r) { return CompareValue(r.status); }},
      {"t_end_s", false, [](const CompareRow& r) { return CompareValue(r.t_end_s); }},
      {"duration_s", false, [](const CompareRow& r) { return CompareValue(r.duration_s); }},
      {"complete", false, [](const CompareRow& r) { return CompareValue(r.complete); }},
      {"max_abs_body_accel_m_s2", true,
       [](const CompareRow& r) { return optional_value(r.max_abs_body_accel_m_s2); }},
      {"rms_body_accel_m_s2", true,
       [](const CompareRow& r) { return optional_value(r.rms_body_accel_m_s2); }},
      {"weighted_rms_body_accel_m_s2", true,
       [](const CompareRow& r) { return optional_value(r.weighted_rms_body_accel_m_s2); }},
      {"max_travel_m", true, [](const CompareRow& r) { return optional_value(r.max_travel_m); }},
      {"min_travel_m", true, [](const CompareRow& r) { return optional_value(r.min_travel_m); }},
      {"rms_tyre_force_N", true,
       [](const CompareRow& r) { return optional_value(r.rms_tyre_force_N); }},
      {"max_abs_body_accel_improvement_pct", true,
       [](const CompareRow& r) { return optional_value(r.max_abs_body_accel_improvement_pct); }},
      {"rms_body_accel_improvement_pct", true,
       [](const CompareRow& r) { return optional_value(r.rms_body_accel_improvement_pct); }},
      {"weighted_rms_body_accel_improvement_pct", true,
       [](const CompareRow& r) {
         return optional_value(r.weighted_rms_body_accel_improvement_pct);
       }},
      {"max_abs_travel_improvement_pct", true,
       [](const CompareRow& r) { return optional_value(r.max_abs_travel_improvement_pct); }},
      {"rms_tyre_force_improvement_pct", true,
       [](const CompareRow& r) { return optional_value(r.rms_tyre_force_improvement_pct); }},
      {"max_abs_tyre_force_N", true,
       [](const CompareRow& r) { return CompareValue(r.metrics.max_abs_tyre_force_N); }},
      {"u_min_V", true, [](const CompareRow& r) { return optional_value(r.metrics.u_min_V); }},
      {"u_max_V", true, [](const CompareRow& r) { return optional_value(r.metrics.u_max_V); }},
      {"rms_body_accel_above_20Hz_m_s2", true,
       [](const CompareRow& r) {
         return optional_value(r.metrics.rms_body_accel_above_20Hz_m_s2);
       }},
      {"final_window_rms_body_accel_m_s2", true,
       [](const CompareRow& r) {
         return CompareValue(r.metrics.final_window.rms_body_accel_m_s2);
       }},
      {"final_window_max_abs_u_V", true,
       [](const CompareRow& r) { return optional_value(r.metrics.final_window.max_abs_u_V); }},
      {"command_reversals_per_s", true,
       [](const CompareRow& r) { return optional_value(r.metrics.command_reversals_per_s); }},
      {"time_saturated_s", true,
       [](const CompareRow& r) { return optional_value(r.metrics.time_saturated_s); }},
      {"limit_cycle_Hz", true,
       [](const CompareRow& r) {
         return r.metrics.limit_cycle ? CompareValue(r.metrics.limit_cycle->frequency_Hz)
                                      : CompareValue();
       }},
      {"time_lost_contact_s", false,
       [](const CompareRow& r) { return CompareValue(r.metrics.time_lost_contact_s); }},
      {"contact_losses", false,
       [](const CompareRow& r) {
         return CompareValue(static_cast<double>(r.metrics.contact_losses));
       }},
      {"reason", false, [](const CompareRow& r) { return CompareValue(r.reason); }},
      {"warnings", false,
       [](const CompareRow& r) { return CompareValue(joined(r.warnings, "; ")); }},
  };
  return kColumns;
}

/// A CSV cell: numbers to 10 significant digits, texts quoted when they hold ',', '"' or a
/// line break.
std::string csv_cell(const CompareValue& v) {
  if (std::holds_alternative<std::monostate>(v)) return "";
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const double* d = std::get_if<double>(&v)) return fmt::format("{:.10g}", *d);
  const std::string& text = std::get<std::string>(v);
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

CompareRow row_of(const CompareCell& cell, const io::SummaryEntry& entry) {
  const metrics::RunMetrics& m = entry.metrics;
  CompareRow row;
  row.road = cell.road;
  row.controller = cell.controller;
  row.status = m.status;
  row.reason = m.reason;
  row.t_end_s = m.t_end_s;
  row.duration_s = cell.scenario.setup.duration_s;
  // The trace's last sample is at the duration; a hair below it is rounding, not an end.
  row.complete = m.status == "ok" && m.t_end_s >= row.duration_s * (1.0 - 1e-9) - 1e-12;
  row.warnings = m.warnings;
  row.metrics = m;
  if (!row.complete) return row;
  row.max_abs_body_accel_m_s2 = m.max_abs_body_accel_m_s2;
  row.rms_body_accel_m_s2 = m.rms_body_accel_m_s2;
  row.weighted_rms_body_accel_m_s2 = m.weighted_rms_body_accel_m_s2;
  row.max_travel_m = m.max_travel_m;
  row.min_travel_m = m.min_travel_m;
  row.rms_tyre_force_N = m.rms_tyre_force_N;
  return row;
}

void add_improvements(CompareRow& row, const CompareRow& passive) {
  if (row.controller == kPassive) return;
  row.max_abs_body_accel_improvement_pct =
      improvement_pct(passive.max_abs_body_accel_m_s2, row.max_abs_body_accel_m_s2);
  row.rms_body_accel_improvement_pct =
      improvement_pct(passive.rms_body_accel_m_s2, row.rms_body_accel_m_s2);
  row.weighted_rms_body_accel_improvement_pct =
      improvement_pct(passive.weighted_rms_body_accel_m_s2, row.weighted_rms_body_accel_m_s2);
  row.max_abs_travel_improvement_pct =
      improvement_pct(max_abs_travel(passive), max_abs_travel(row));
  row.rms_tyre_force_improvement_pct =
      improvement_pct(passive.rms_tyre_force_N, row.rms_tyre_force_N);
}

/// Where the roads come from and under which preset, for the table's caption.
std::string roads_text(const ComparePlan& plan) {
  if (plan.builtin) {
    const std::string preset = plan.cells.empty() ? "" : plan.cells.front().scenario.preset;
    return fmt::format("the built-in roads, `{}` preset", preset);
  }
  std::vector<std::string> items;
  for (const CompareCell& c : plan.cells) {
    if (c.controller != kPassive) continue;
    items.push_back(
        fmt::format("{} ({}, `{}` preset)", c.road, c.scenario.source, c.scenario.preset));
  }
  return "each scenario's own car and road: " + joined(items, ", ");
}

io::ReportTable comparison_table(const ComparePlan& plan, const std::vector<CompareRow>& rows) {
  io::ReportTable t;
  t.caption = fmt::format(
      "Controllers against the passive car on {}. Peak, RMS and Wk-weighted RMS (a_w, "
      "ISO 2631-1) body acceleration, travel both ways (extension positive), RMS dynamic tyre "
      "load, and each figure's improvement over the road's passive run, 100 (passive − "
      "controller) / passive, positive = better (travel: of max |travel|). A run that ended "
      "early has no figures ({}).",
      roads_text(plan), kNoFigure);
  t.header = {"road",
              "controller",
              "end",
              "peak |a| [m/s²]",
              "RMS a [m/s²]",
              "a_w [m/s²]",
              "max extension [m]",
              "max compression [m]",
              "RMS tyre load [N]",
              "peak |a| better",
              "RMS a better",
              "a_w better",
              "travel better",
              "tyre load better"};
  for (const CompareRow& r : rows) {
    t.rows.push_back(
        {r.road, r.controller, end_text(r), figure_text(r, r.max_abs_body_accel_m_s2, "{:.3f}"),
         figure_text(r, r.rms_body_accel_m_s2, "{:.3f}"),
         figure_text(r, r.weighted_rms_body_accel_m_s2, "{:.3f}"),
         figure_text(r, r.max_travel_m, "{:.4f}"), figure_text(r, r.min_travel_m, "{:.4f}"),
         figure_text(r, r.rms_tyre_force_N, "{:.0f}"),
         improvement_text(r, r.max_abs_body_accel_improvement_pct),
         improvement_text(r, r.rms_body_accel_improvement_pct),
         improvement_text(r, r.weighted_rms_body_accel_improvement_pct),
         improvement_text(r, r.max_abs_travel_improvement_pct),
         improvement_text(r, r.rms_tyre_force_improvement_pct)});
  }
  return t;
}

/// What the Wk weighting hides, and the warnings.
io::ReportTable activity_table(const std::vector<CompareRow>& rows) {
  io::ReportTable t;
  t.caption = fmt::format(
      "What a_w does not show: unweighted RMS body acceleration above 20 Hz, the RMS and max "
      "|u| over the final {:.1f} s (settled: RMS below {} m/s² and |u| below {:.0f} % of umax), "
      "command reversals (hysteresis 1 % of umax), time with the command at its limit, time "
      "with the tyre off the road, and the warnings.",
      metrics::kFinalWindow_s, metrics::kSettledRms_m_s2, 100.0 * metrics::kSettledCommandFraction);
  t.header = {"road",
              "controller",
              "RMS accel > 20 Hz [m/s²]",
              "final RMS accel [m/s²]",
              "final max |u| [V]",
              "reversals [1/s]",
              "at limit [s]",
              "tyre off road [s]",
              "warnings"};
  for (const CompareRow& r : rows) {
    const metrics::RunMetrics& m = r.metrics;
    const auto optional_text = [&](const std::optional<double>& v, const char* spec) {
      if (!r.complete) return std::string(kNoFigure);
      return v ? fmt::format(fmt::runtime(spec), *v) : std::string(kNotApplicable);
    };
    const std::string final_rms = r.complete
                                      ? fmt::format("{:.3f}{}", m.final_window.rms_body_accel_m_s2,
                                                    m.final_window.settled ? " (settled)" : "")
                                      : std::string(kNoFigure);
    t.rows.push_back(
        {r.road, r.controller, optional_text(m.rms_body_accel_above_20Hz_m_s2, "{:.3f}"), final_rms,
         optional_text(m.final_window.max_abs_u_V, "{:.2f}"),
         optional_text(m.command_reversals_per_s, "{:.1f}"),
         optional_text(m.time_saturated_s, "{:.3f}"), fmt::format("{:.4f}", m.time_lost_contact_s),
         r.warnings.empty() ? std::string(kNotApplicable) : joined(r.warnings, "; ")});
  }
  return t;
}

/// Each controller's stability margins on a road's car, from the loop linearised as
/// `airsusp margins` does: the first road's for the built-in roads (one car), every road's
/// for the user's files.
io::ReportTable margins_table(const ComparePlan& plan, std::string& csv) {
  io::ReportTable t;
  t.caption =
      plan.builtin
          ? "Stability margins of each sampled loop at the nominal car (`airsusp margins`): "
            "broken at the valve command, the worse of the valve's two sides."
          : "Stability margins of each sampled loop on each scenario's car (`airsusp "
            "margins`): broken at the valve command, the worse of the valve's two sides.";
  t.header = {"road",
              "controller",
              "closed loop",
              "gain margin up [dB]",
              "gain margin down [dB]",
              "phase margin [°]",
              "delay margin [ms]",
              "disk margin α",
              "lowest damping of a pole"};
  fmt::memory_buffer out;
  fmt::format_to(std::back_inserter(out),
                 "road,controller,stable,gain_margin_up_dB,gain_margin_down_dB,phase_margin_deg,"
                 "delay_margin_ms,disk_margin,min_damping,min_damping_Hz\n");
  const auto csv_number = [](const std::optional<double>& v) {
    return v ? fmt::format("{:.10g}", *v) : std::string();
  };
  for (const CompareCell& cell : plan.cells) {
    if (cell.controller == kPassive) continue;
    if (plan.builtin && cell.road != plan.roads.front()) continue;
    analysis::MarginsReport r;
    try {
      r = analysis::margins_report(cell.scenario.setup_for(sim::SuspensionSystem::kActive));
    } catch (const analysis::LinearisationError& e) {
      t.rows.push_back({cell.road, cell.controller, std::string("not linearised: ") + e.what(), "",
                        "", "", "", "", ""});
      continue;
    }
    const analysis::LoopMargins& w = r.worst;
    const analysis::ClosedLoopPole* least = nullptr;
    for (const auto& p : w.poles) {
      if (!least || p.damping < least->damping) least = &p;
    }
    const auto db = [](const std::optional<double>& v) {
      return v ? fmt::format("{:.1f}", *v) : std::string("unbounded");
    };
    // An unstable loop has no margin to speak of: only its least damped pole is shown.
    t.rows.push_back({cell.road, cell.controller, w.stable ? "stable" : "**unstable**",
                      w.stable ? db(w.gain_margin_up_dB) : kNotApplicable,
                      w.stable ? db(w.gain_margin_down_dB) : kNotApplicable,
                      w.stable && w.phase_margin_deg ? fmt::format("{:.1f}", *w.phase_margin_deg)
                                                     : kNotApplicable,
                      w.stable && w.delay_margin_s ? fmt::format("{:.2f}", *w.delay_margin_s * 1e3)
                                                   : kNotApplicable,
                      w.stable ? fmt::format("{:.3f}", w.disk_margin) : kNotApplicable,
                      least
                          ? fmt::format("{:.3f} at {:.1f} Hz", least->damping, least->frequency_Hz)
                          : std::string(kNotApplicable)});
    fmt::format_to(std::back_inserter(out), "{},{},{},{},{},{},{},{:.10g},{},{}\n", cell.road,
                   cell.controller, w.stable ? 1 : 0, csv_number(w.gain_margin_up_dB),
                   csv_number(w.gain_margin_down_dB), csv_number(w.phase_margin_deg),
                   w.delay_margin_s ? fmt::format("{:.10g}", *w.delay_margin_s * 1e3) : "",
                   w.disk_margin, least ? fmt::format("{:.10g}", least->damping) : "",
                   least ? fmt::format("{:.10g}", least->frequency_Hz) : "");
  }
  csv = fmt::to_string(out);
  return t;
}

}  // namespace

ComparePlan compare_plan(const std::vector<CompareRoad>& roads,
                         const std::vector<std::string>& controllers, bool builtin) {
  const std::vector<std::string>& known = control::controller_type_names();
  std::vector<std::string> requested;
  try {
    requested = io::checked_controllers(controllers, io::PassiveInList::kDropped);
  } catch (const std::invalid_argument& e) {
    throw io::ScenarioError(e.what());
  }
  if (controllers.empty()) requested = known;
  if (requested.empty()) {
    // Only "passive": a comparison of the passive car with itself.
    throw io::ScenarioError(fmt::format(
        "--controllers: value 'passive' alone compares nothing (the passive car always runs); "
        "give at least one of {}",
        joined(known, ", ")));
  }
  const std::set<std::string> chosen(requested.begin(), requested.end());
  ComparePlan plan;
  plan.builtin = builtin;
  // The passive car once per road, then the controllers in the registry's order, so that the
  // rows do not depend on the order they were listed in.
  plan.controllers.push_back(kPassive);
  for (const std::string& c : known) {
    if (chosen.count(c) > 0) plan.controllers.push_back(c);
  }
  if (roads.empty()) throw io::ScenarioError("compare: no road to compare on; give a scenario");
  std::map<std::string, std::string> sources;
  for (const CompareRoad& road : roads) {
    if (const auto [it, fresh] = sources.emplace(road.name, road.source); !fresh) {
      throw io::ScenarioError(fmt::format(
          "{}: name: value '{}' is already the name of {}; give each scenario its own name "
          "(outputs would overwrite each other)",
          road.source, road.name, it->second));
    }
    plan.roads.push_back(road.name);
    for (const std::string& controller : plan.controllers) {
      std::vector<io::Override> extra = {{"name", cell_name(road.name, controller)}};
      if (controller == kPassive) {
        extra.push_back({"systems", "passive"});
      } else {
        extra.push_back({"systems", "active"});
        extra.push_back({"controller.type", controller});
      }
      CompareCell cell{road.name, controller, {}};
      try {
        cell.scenario = road.load(extra);
      } catch (const io::ScenarioError& e) {
        throw io::ScenarioError(
            fmt::format("{} with --controllers {}: {}", road.source, controller, e.what()));
      }
      cell.scenario.figures = false;
      cell.scenario.description = road.name + ", " + controller;
      cell.scenario.description_given = true;
      // Every run is expected to reach its end; one that does not is reported as such.
      for (const auto system : cell.scenario.systems) {
        cell.scenario.expected[system] = sim::RunStatus::kOk;
      }
      plan.cells.push_back(std::move(cell));
    }
  }
  plan.title = builtin
                   ? fmt::format(
                         "airsusp compare: controllers over the built-in roads ({} "
                         "preset)",
                         plan.cells.front().scenario.preset)
                   : fmt::format("airsusp compare: controllers on {}", joined(plan.roads, ", "));
  return plan;
}

const std::vector<std::string>& compare_columns() {
  static const std::vector<std::string> kNames = [] {
    std::vector<std::string> names;
    for (const Column& c : columns()) names.push_back(c.name);
    return names;
  }();
  return kNames;
}

std::vector<CompareValue> compare_row_values(const CompareRow& row) {
  std::vector<CompareValue> values;
  for (const Column& c : columns()) {
    values.push_back(c.whole_run && !row.complete ? CompareValue() : c.value(row));
  }
  return values;
}

CompareReport run_compare(const ComparePlan& plan, const ProgressFn& progress) {
  std::vector<io::Scenario> scenarios;
  for (const CompareCell& c : plan.cells) scenarios.push_back(c.scenario);
  CompareReport report;
  report.runs = run_scenarios(scenarios, progress);
  std::map<std::string, const io::SummaryEntry*> by_name;
  for (const auto& e : report.runs.summary) by_name[e.test] = &e;
  std::map<std::string, std::size_t> passive_row;
  for (const CompareCell& cell : plan.cells) {
    report.rows.push_back(row_of(cell, *by_name.at(cell.scenario.name)));
    if (cell.controller == kPassive) passive_row[cell.road] = report.rows.size() - 1;
  }
  for (CompareRow& row : report.rows) {
    add_improvements(row, report.rows[passive_row.at(row.road)]);
    if (!row.complete) {
      report.ended_early.push_back(fmt::format(
          "{}/{} ended {} at {:.3f} s of {:g} s{}", row.road, row.controller, row.status,
          row.t_end_s, row.duration_s, row.reason.empty() ? "" : ": " + row.reason));
    }
  }
  report.tables = {comparison_table(plan, report.rows), activity_table(report.rows),
                   margins_table(plan, report.margins_csv)};
  for (std::size_t i = 0; i < report.tables.size(); ++i) {
    report.table_markdown += (i == 0 ? "" : "\n") + io::markdown_table(report.tables[i]);
  }
  fmt::memory_buffer csv;
  fmt::format_to(std::back_inserter(csv), "{}\n", joined(compare_columns(), ","));
  for (const CompareRow& row : report.rows) {
    std::vector<std::string> cells;
    for (const CompareValue& v : compare_row_values(row)) cells.push_back(csv_cell(v));
    fmt::format_to(std::back_inserter(csv), "{}\n", joined(cells, ","));
  }
  report.csv = fmt::to_string(csv);
  return report;
}

/// compare's own outputs beside the runs': its tables, the scatter's data, the figures and
/// its page, each through `folder` (its manifest).
void write_compare_outputs(io::OutputFolder& folder, CompareReport& report, const ComparePlan& plan,
                           const std::filesystem::path& out_dir, bool figures,
                           const io::Provenance& provenance) {
  io::write_file_atomically(folder.file("compare.md"), report.table_markdown);
  io::write_file_atomically(folder.file("compare.csv"), report.csv);
  io::write_file_atomically(folder.file("compare_margins.csv"), report.margins_csv);

  // The scatter's data: one file per controller, a point per road that ran to its end.
  std::vector<io::ComfortPoints> points;
  for (const std::string& controller : plan.controllers) {
    fmt::memory_buffer data;
    fmt::format_to(std::back_inserter(data), "travel_m,a_w_m_s2,road\n");
    for (const CompareRow& r : report.rows) {
      if (r.controller != controller || !r.weighted_rms_body_accel_m_s2) continue;
      fmt::format_to(std::back_inserter(data), "{:.10g},{:.10g},{}\n", *max_abs_travel(r),
                     *r.weighted_rms_body_accel_m_s2, r.road);
    }
    const auto file = folder.file("comfort_vs_travel_" + controller + ".csv");
    io::write_file_atomically(file, fmt::to_string(data));
    points.push_back({controller, file});
  }

  io::ReportOptions page;
  page.run_tables = false;
  page.provenance = provenance;
  io::ReportSection lead{"comparison", "Comparison", {}, {report.tables[0]}, {}};
  for (const std::string& line : report.ended_early) {
    lead.paragraphs.push_back("Ended early, so no figures: " + line + ".");
  }
  std::vector<io::ReportSection> road_sections;
  if (figures) {
    std::vector<io::Figure> list;
    for (const std::string& road : plan.roads) {
      std::vector<io::CompareTrace> traces;
      for (const ScenarioRun& run : report.runs.runs) {
        const auto cell = std::find_if(plan.cells.begin(), plan.cells.end(), [&](const auto& c) {
          return c.scenario.name == run.scenario;
        });
        if (cell == plan.cells.end() || cell->road != road) continue;
        traces.push_back({cell->controller, out_dir / run_csv_name(run.scenario, run.result.system),
                          run.result.trace.names()});
      }
      io::ReportSection section{road, road, {}, {}, {}};
      for (const io::Figure& f : io::compare_trace_figures(road, traces)) {
        section.figures.push_back({"figures/" + f.file_name, f.title});
        list.push_back(f);
      }
      road_sections.push_back(std::move(section));
    }
    const io::Figure scatter = io::comfort_travel_figure(
        "Comfort against travel, every road (each point named by its road)", points);
    list.push_back(scatter);
    lead.figures.push_back({"figures/" + scatter.file_name, scatter.title});
    io::render_figures(list, out_dir / "figures");
    for (const io::Figure& f : list) folder.file("figures/" + f.file_name);
  }
  page.lead_sections.push_back(std::move(lead));
  for (auto& s : road_sections) page.lead_sections.push_back(std::move(s));
  page.lead_sections.push_back({"activity", "What a_w does not show", {}, {report.tables[1]}, {}});
  page.lead_sections.push_back({"margins", "Stability margins", {}, {report.tables[2]}, {}});
  io::write_index_html(out_dir, plan.title, report.runs.summary, {}, page);
}

void write_compare(CompareReport& report, const ComparePlan& plan,
                   const std::filesystem::path& out_dir, bool figures,
                   const io::Provenance& provenance, const std::vector<std::string>& overrides) {
  std::vector<io::Scenario> scenarios;
  for (const CompareCell& c : plan.cells) scenarios.push_back(c.scenario);
  OutputOptions output;
  output.out_dir = out_dir;
  output.figures = false;  // compare draws its own: every run of a road in one figure
  output.title = plan.title;
  output.provenance = provenance;
  output.overrides = overrides;
  output.more_outputs = [&](io::OutputFolder& folder) {
    write_compare_outputs(folder, report, plan, out_dir, figures, provenance);
  };
  write_outputs(report.runs, scenarios, output);
}

CompareReport compare(const CompareOptions& options, const ProgressFn& progress) {
  const ComparePlan plan =
      compare_plan(comparison_roads(options), options.controllers, options.files.empty());
  CompareReport report = run_compare(plan, progress);
  write_compare(report, plan, options.out_dir, options.figures, options.provenance,
                options.overrides);
  return report;
}

}  // namespace airsusp::experiments
