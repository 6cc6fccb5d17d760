#include "airsusp/experiments/compare.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>

#include "airsusp/analysis/margins.hpp"
#include "airsusp/experiments/thesis_tests.hpp"
#include "airsusp/io/atomic_file.hpp"
#include "airsusp/io/figures.hpp"
#include "airsusp/io/scenario_file.hpp"

namespace airsusp::experiments {

namespace {

std::string thesis_text(const std::string& file_name) {
  for (const auto& t : thesis_scenario_texts()) {
    if (file_name == t.file_name) return t.text;
  }
  return "";
}

/// "road__controller": the scenario name of one cell of the comparison.
std::string cell_name(const std::string& road, const std::string& controller) {
  return road + "__" + controller;
}

}  // namespace

std::vector<CompareRoad> comparison_roads(double iso_duration_s) {
  std::vector<CompareRoad> roads = {{"test2_bump_5cm", thesis_text("test2_bump_5cm.yaml")},
                                    {"test3a_bump_10cm", thesis_text("test3a_bump_10cm.yaml")}};
  for (char road_class : {'B', 'C', 'D'}) {
    for (int kmh : {50, 90}) {
      const std::string name = fmt::format("iso8608_{}_{}kmh", road_class, kmh);
      roads.push_back(
          {name, fmt::format("name: {}\ndescription: ISO 8608 class {} at {} km/h\nduration_s: {}\n"
                             "road: {{type: iso8608, road_class: {}, speed_m_s: {}, seed: 1}}\n",
                             name, road_class, kmh, iso_duration_s, road_class, kmh / 3.6)});
    }
  }
  return roads;
}

std::vector<sim::Scenario> comparison_scenarios(const CompareOptions& options) {
  std::vector<io::Override> common;
  common.push_back({"preset", options.preset});
  for (const auto& o : options.overrides) common.push_back(io::parse_override(o));
  std::vector<sim::Scenario> scenarios;
  for (const CompareRoad& road : comparison_roads(options.iso_duration_s)) {
    for (const std::string& controller : options.controllers) {
      std::vector<io::Override> overrides = common;
      overrides.push_back({"name", cell_name(road.name, controller)});
      // A limit reached on a road is a result of the comparison, not a failure of it.
      if (controller == "passive") {
        overrides.push_back({"systems", "passive"});
      } else {
        overrides.push_back({"systems", "active"});
        overrides.push_back({"controller.type", controller});
        if (controller == "backstepping") overrides.push_back({"ecu.sampled", "true"});
      }
      sim::Scenario s = io::load_scenario_text(road.yaml, "compare:" + road.name, ".", overrides);
      s.figures = false;
      s.description = road.name + ", " + controller;
      // Whatever end a run reaches is reported; none is "unexpected" here.
      for (auto system : s.systems) s.expected[system] = sim::RunStatus::kOk;
      scenarios.push_back(std::move(s));
    }
  }
  return scenarios;
}

CompareReport compare(const CompareOptions& options, const ProgressFn& progress) {
  const std::vector<sim::Scenario> scenarios = comparison_scenarios(options);
  CompareReport report;
  report.runs = run_scenarios(scenarios, progress);
  OutputOptions output;
  output.out_dir = options.out_dir;
  output.figures = false;
  output.title = fmt::format("airsusp comparison of controllers ({} preset)", options.preset);
  write_outputs(report.runs, scenarios, output);

  // The table: one row per road and controller, travel relative to the passive car's.
  const auto roads = comparison_roads(options.iso_duration_s);
  std::map<std::string, const io::SummaryEntry*> by_name;
  for (const auto& e : report.runs.summary) by_name[e.test] = &e;
  fmt::memory_buffer md;
  fmt::memory_buffer csv;
  auto add = [](fmt::memory_buffer& b, const std::string& s) {
    fmt::format_to(std::back_inserter(b), "{}\n", s);
  };
  add(md, fmt::format("Controllers over roads, `{}` preset. Peak and Wk-weighted RMS (a_w) body "
                      "acceleration, travel as a share of the passive car's on the same road, "
                      "peak dynamic tyre load, and the command range.",
                      options.preset));
  add(md, "");
  add(md,
      "| road | controller | end | peak accel [m/s²] | a_w [m/s²] | max travel [m] | "
      "travel vs passive | peak tyre load [N] | u range [V] |");
  add(md, "|---|---|---|---|---|---|---|---|---|");
  add(csv,
      "road,controller,status,t_end_s,max_abs_body_accel_m_s2,weighted_rms_body_accel_m_s2,"
      "max_abs_travel_m,travel_vs_passive,max_abs_tyre_force_N,u_min_V,u_max_V,"
      "rms_body_accel_above_20Hz_m_s2,final_window_rms_body_accel_m_s2,"
      "final_window_max_abs_u_V,command_reversals_per_s,time_saturated_s,limit_cycle_Hz,"
      "time_lost_contact_s,contact_losses,warnings");
  // The second table: what the Wk weighting hides, and the warnings.
  fmt::memory_buffer hidden;
  add(hidden, "");
  add(hidden,
      fmt::format("What a_w does not show: unweighted RMS body acceleration above 20 Hz, the "
                  "RMS and max |u| over the final {:.1f} s (settled: RMS below {} m/s² and "
                  "|u| below {:.0f} % of umax), command reversals (hysteresis 1 % of umax), "
                  "time with the command at its limit, time with the tyre off the road, and "
                  "the warnings.",
                  metrics::kFinalWindow_s, metrics::kSettledRms_m_s2,
                  100.0 * metrics::kSettledCommandFraction));
  add(hidden, "");
  add(hidden,
      "| road | controller | RMS accel > 20 Hz [m/s²] | final RMS accel [m/s²] | final max "
      "\\|u\\| [V] | reversals [1/s] | at limit [s] | tyre off road [s] | warnings |");
  add(hidden, "|---|---|---|---|---|---|---|---|---|");
  const auto optional_text = [](const std::optional<double>& v, const char* spec) {
    return v ? fmt::format(fmt::runtime(spec), *v) : std::string("–");
  };
  const auto csv_number = [](const std::optional<double>& v) {
    return v ? fmt::format("{:.10g}", *v) : std::string();
  };
  struct Point {
    double travel;
    double a_w;
  };
  std::map<std::string, std::vector<Point>> points;
  for (const CompareRoad& road : roads) {
    double passive_travel = 0.0;
    if (const auto it = by_name.find(cell_name(road.name, "passive")); it != by_name.end()) {
      passive_travel =
          std::max(it->second->metrics.max_travel_m, -it->second->metrics.min_travel_m);
    }
    for (const std::string& controller : options.controllers) {
      const auto it = by_name.find(cell_name(road.name, controller));
      if (it == by_name.end()) continue;
      const metrics::RunMetrics& m = it->second->metrics;
      const double travel = std::max(m.max_travel_m, -m.min_travel_m);
      const double share = passive_travel > 0.0 ? travel / passive_travel : NAN;
      const std::string end =
          m.status == "ok" ? "ok" : fmt::format("{} at {:.3f} s", m.status, m.t_end_s);
      const double a_w = m.weighted_rms_body_accel_m_s2.value_or(NAN);
      add(md, fmt::format("| {} | {} | {} | {:.3f} | {:.3f} | {:.4f} | {:.0f} % | {:.0f} | {} |",
                          road.name, controller, end, m.max_abs_body_accel_m_s2, a_w, travel,
                          100.0 * share, m.max_abs_tyre_force_N,
                          m.u_min_V ? fmt::format("{:.2f} … {:.2f}", *m.u_min_V, *m.u_max_V)
                                    : std::string("–")));
      std::string warnings;
      for (const std::string& w : m.warnings) warnings += (warnings.empty() ? "" : "; ") + w;
      const std::optional<double> cycle_Hz =
          m.limit_cycle ? std::optional<double>(m.limit_cycle->frequency_Hz) : std::nullopt;
      add(csv,
          fmt::format("{},{},{},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{},{},{},"
                      "{:.10g},{},{},{},{},{:.10g},{},\"{}\"",
                      road.name, controller, m.status, m.t_end_s, m.max_abs_body_accel_m_s2, a_w,
                      travel, share, m.max_abs_tyre_force_N,
                      m.u_min_V ? fmt::format("{:.10g}", *m.u_min_V) : "",
                      m.u_max_V ? fmt::format("{:.10g}", *m.u_max_V) : "",
                      csv_number(m.rms_body_accel_above_20Hz_m_s2),
                      m.final_window.rms_body_accel_m_s2, csv_number(m.final_window.max_abs_u_V),
                      csv_number(m.command_reversals_per_s), csv_number(m.time_saturated_s),
                      csv_number(cycle_Hz), m.time_lost_contact_s, m.contact_losses, warnings));
      std::string cell_warnings;
      for (const char c : warnings) {
        if (c == '|') cell_warnings += '\\';
        cell_warnings += c;
      }
      add(hidden, fmt::format("| {} | {} | {} | {:.3f}{} | {} | {} | {} | {:.4f} | {} |", road.name,
                              controller, optional_text(m.rms_body_accel_above_20Hz_m_s2, "{:.3f}"),
                              m.final_window.rms_body_accel_m_s2,
                              m.final_window.settled ? " (settled)" : "",
                              optional_text(m.final_window.max_abs_u_V, "{:.2f}"),
                              optional_text(m.command_reversals_per_s, "{:.1f}"),
                              optional_text(m.time_saturated_s, "{:.3f}"), m.time_lost_contact_s,
                              cell_warnings.empty() ? "–" : cell_warnings));
      if (m.status == "ok" && std::isfinite(a_w)) points[controller].push_back({travel, a_w});
    }
  }
  // The third table: each controller's stability margins on the first road's car (the
  // preset's nominal car), from the loop linearised as `airsusp margins` does.
  fmt::memory_buffer margins;
  fmt::memory_buffer margins_csv;
  add(margins, "");
  add(margins,
      fmt::format("Stability margins of each sampled loop at the nominal car (`airsusp margins`, "
                  "{} preset): broken at the valve command, the worse of the valve's two sides.",
                  options.preset));
  add(margins, "");
  add(margins,
      "| controller | closed loop | gain margin up [dB] | gain margin down [dB] | phase margin "
      "[°] | delay margin [ms] | disk margin α | lowest damping of a pole |");
  add(margins, "|---|---|---|---|---|---|---|---|");
  add(margins_csv,
      "controller,stable,gain_margin_up_dB,gain_margin_down_dB,phase_margin_deg,delay_margin_ms,"
      "disk_margin,min_damping,min_damping_Hz");
  for (const sim::Scenario& s : scenarios) {
    if (s.name.rfind(cell_name(roads.front().name, ""), 0) != 0) continue;
    if (std::find(s.systems.begin(), s.systems.end(), sim::SuspensionSystem::kActive) ==
        s.systems.end()) {
      continue;
    }
    const std::string controller = s.name.substr(cell_name(roads.front().name, "").size());
    analysis::MarginsReport r;
    try {
      r = analysis::margins_report(s.setup_for(sim::SuspensionSystem::kActive));
    } catch (const analysis::LinearisationError& e) {
      add(margins, fmt::format("| {} | not linearised: {} | | | | | | |", controller, e.what()));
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
    add(margins,
        fmt::format(
            "| {} | {} | {} | {} | {} | {} | {} | {} |", controller,
            w.stable ? "stable" : "**unstable**", w.stable ? db(w.gain_margin_up_dB) : "–",
            w.stable ? db(w.gain_margin_down_dB) : "–",
            w.stable && w.phase_margin_deg ? fmt::format("{:.1f}", *w.phase_margin_deg) : "–",
            w.stable && w.delay_margin_s ? fmt::format("{:.2f}", *w.delay_margin_s * 1e3) : "–",
            w.stable ? fmt::format("{:.3f}", w.disk_margin) : "–",
            least ? fmt::format("{:.3f} at {:.1f} Hz", least->damping, least->frequency_Hz)
                  : std::string("–")));
    add(margins_csv,
        fmt::format("{},{},{},{},{},{},{:.10g},{},{}", controller, w.stable ? 1 : 0,
                    csv_number(w.gain_margin_up_dB), csv_number(w.gain_margin_down_dB),
                    csv_number(w.phase_margin_deg),
                    w.delay_margin_s ? fmt::format("{:.10g}", *w.delay_margin_s * 1e3) : "",
                    w.disk_margin, least ? fmt::format("{:.10g}", least->damping) : "",
                    least ? fmt::format("{:.10g}", least->frequency_Hz) : ""));
  }
  report.table_markdown = fmt::to_string(md) + fmt::to_string(hidden) + fmt::to_string(margins);
  io::write_file_atomically(options.out_dir / "compare.md", report.table_markdown);
  io::write_file_atomically(options.out_dir / "compare_margins.csv", fmt::to_string(margins_csv));
  io::write_file_atomically(options.out_dir / "compare.csv", fmt::to_string(csv));

  if (options.figures) {
    io::Figure figure{"comfort_vs_travel.svg",
                      fmt::format("Comfort against travel, {} preset (every road)", options.preset),
                      "max |suspension travel| [m]",
                      "Wk-weighted RMS body acceleration a_w [m/s^2]",
                      {}};
    for (const std::string& controller : options.controllers) {
      fmt::memory_buffer data;
      add(data, "travel_m,a_w_m_s2");
      for (const Point& p : points[controller])
        add(data, fmt::format("{:.10g},{:.10g}", p.travel, p.a_w));
      const auto file = options.out_dir / ("comfort_vs_travel_" + controller + ".csv");
      io::write_file_atomically(file, fmt::to_string(data));
      io::Series s;
      s.label = controller;
      s.csv = file;
      s.x_column = 1;
      s.y_column = 2;
      s.points = true;
      figure.series.push_back(s);
    }
    io::render_figures({figure}, options.out_dir);
  }
  return report;
}

}  // namespace airsusp::experiments

namespace airsusp::experiments {

namespace {

double test2_peak(const std::string& preset, const std::string& controller, double area_m2,
                  const std::vector<std::string>& extra, std::string* status) {
  std::vector<io::Override> overrides = {{"preset", preset}};
  for (const auto& o : extra) overrides.push_back(io::parse_override(o));
  if (controller == "passive") {
    overrides.push_back({"systems", "passive"});
  } else {
    overrides.push_back({"systems", "active"});
    overrides.push_back({"controller.type", controller});
    overrides.push_back({"ecu.sampled", "true"});
    // The controller is designed for the valve it drives: the plant's and the design's.
    overrides.push_back({"valve.max_area_m2", fmt::format("{:.17g}", area_m2)});
    overrides.push_back({"design.valve.max_area_m2", fmt::format("{:.17g}", area_m2)});
  }
  const sim::Scenario s =
      io::load_scenario_text(thesis_text("test2_bump_5cm.yaml"), "sizing:test2", ".", overrides);
  const auto system = s.systems.front();
  const sim::RunResult r = sim::simulate(s.setup_for(system));
  if (status) *status = sim::to_string(r.status);
  return metrics::compute_metrics(r).max_abs_body_accel_m_s2;
}

}  // namespace

SizingReport size_valve(const SizingOptions& options, const ProgressFn& progress) {
  constexpr double kThesisArea_m2 = 3.0e-5;
  SizingReport report;
  report.passive_peak_m_s2 =
      test2_peak(options.preset, "passive", kThesisArea_m2, options.overrides, nullptr);
  const double target = (1.0 - options.target_reduction) * report.passive_peak_m_s2;
  const int n = std::max(options.points, 2);
  const double total =
      static_cast<double>(options.controllers.size() * static_cast<std::size_t>(n));
  double done = 0.0;
  for (const std::string& controller : options.controllers) {
    SizingResult r;
    r.controller = controller;
    for (int i = 0; i < n; ++i) {
      const double factor = options.min_factor * std::pow(options.max_factor / options.min_factor,
                                                          static_cast<double>(i) / (n - 1));
      std::string status;
      r.area_m2.push_back(kThesisArea_m2 * factor);
      r.peak_accel_m_s2.push_back(
          test2_peak(options.preset, controller, r.area_m2.back(), options.overrides, &status));
      r.status.push_back(status);
      if (progress) progress(++done / total);
    }
    // The first grid point at or below the target, refined between it and its neighbour.
    for (int i = 0; i < n; ++i) {
      if (r.status[static_cast<std::size_t>(i)] != "ok" ||
          r.peak_accel_m_s2[static_cast<std::size_t>(i)] > target) {
        continue;
      }
      double hi = r.area_m2[static_cast<std::size_t>(i)];
      double lo = i > 0 ? r.area_m2[static_cast<std::size_t>(i - 1)] : hi;
      for (int k = 0; k < 6 && i > 0; ++k) {
        const double mid = std::sqrt(lo * hi);
        std::string status;
        const double peak = test2_peak(options.preset, controller, mid, options.overrides, &status);
        (status == "ok" && peak <= target ? hi : lo) = mid;
      }
      r.smallest_area_m2 = hi;
      break;
    }
    if (r.smallest_area_m2 > 0.0 &&
        (report.best_area_m2 == 0.0 || r.smallest_area_m2 < report.best_area_m2)) {
      report.best_area_m2 = r.smallest_area_m2;
      report.best_controller = controller;
    }
    report.results.push_back(std::move(r));
  }

  std::filesystem::create_directories(options.out_dir);
  fmt::memory_buffer md;
  fmt::memory_buffer csv;
  auto add = [](fmt::memory_buffer& b, const std::string& s) {
    fmt::format_to(std::back_inserter(b), "{}\n", s);
  };
  add(md, fmt::format("Test 2 (5 cm bump), `{}` preset: peak body acceleration against the "
                      "valve's maximum area. Passive: {:.3f} m/s²; target ({:.0f} % less): "
                      "{:.3f} m/s².",
                      options.preset, report.passive_peak_m_s2, 100.0 * options.target_reduction,
                      target));
  add(md, "");
  add(md, "| controller | smallest area reaching the target | × thesis Amax |");
  add(md, "|---|---|---|");
  add(csv, "controller,max_area_m2,peak_body_accel_m_s2,status");
  for (const SizingResult& r : report.results) {
    add(md, r.smallest_area_m2 > 0.0
                ? fmt::format("| {} | {:.3g} m² | {:.2f} |", r.controller, r.smallest_area_m2,
                              r.smallest_area_m2 / kThesisArea_m2)
                : fmt::format("| {} | not reached up to {:.3g} m² | – |", r.controller,
                              r.area_m2.back()));
    for (std::size_t i = 0; i < r.area_m2.size(); ++i) {
      add(csv, fmt::format("{},{:.10g},{:.10g},{}", r.controller, r.area_m2[i],
                           r.peak_accel_m_s2[i], r.status[i]));
    }
  }
  add(md, "");
  add(md, report.best_area_m2 > 0.0
              ? fmt::format("Smallest valve: {} with Amax = {:.3g} m² ({:.2f} × the thesis' "
                            "3e-5 m²).",
                            report.best_controller, report.best_area_m2,
                            report.best_area_m2 / kThesisArea_m2)
              : std::string("No controller reaches the target on this grid."));
  report.table_markdown = fmt::to_string(md);
  io::write_file_atomically(options.out_dir / "sizing.md", report.table_markdown);
  io::write_file_atomically(options.out_dir / "sizing.csv", fmt::to_string(csv));
  if (options.figures) {
    io::Figure figure{"valve_sizing.svg",
                      "Test 2: peak body acceleration against valve size",
                      "maximum valve area Amax [m^2]",
                      "peak |body acceleration| [m/s^2]",
                      {}};
    for (const SizingResult& r : report.results) {
      fmt::memory_buffer data;
      add(data, "max_area_m2,peak_body_accel_m_s2");
      for (std::size_t i = 0; i < r.area_m2.size(); ++i) {
        add(data, fmt::format("{:.10g},{:.10g}", r.area_m2[i], r.peak_accel_m_s2[i]));
      }
      const auto file = options.out_dir / ("sizing_" + r.controller + ".csv");
      io::write_file_atomically(file, fmt::to_string(data));
      io::Series s;
      s.label = r.controller;
      s.csv = file;
      figure.series.push_back(s);
    }
    fmt::memory_buffer line;
    add(line, "max_area_m2,target_m_s2");
    add(line,
        fmt::format("{:.10g},{:.10g}",
                    report.results.empty() ? 3e-5 : report.results[0].area_m2.front(), target));
    add(line,
        fmt::format("{:.10g},{:.10g}",
                    report.results.empty() ? 5e-4 : report.results[0].area_m2.back(), target));
    const auto file = options.out_dir / "sizing_target.csv";
    io::write_file_atomically(file, fmt::to_string(line));
    io::Series t;
    t.label = fmt::format("target: {:.0f} % below passive", 100.0 * options.target_reduction);
    t.csv = file;
    t.dashed = true;
    figure.series.push_back(t);
    figure.log_x = true;
    io::render_figures({figure}, options.out_dir);
  }
  return report;
}

}  // namespace airsusp::experiments
