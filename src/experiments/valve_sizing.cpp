#include "airsusp/experiments/valve_sizing.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "airsusp/control/controller_registry.hpp"
#include "airsusp/experiments/thesis_tests.hpp"
#include "airsusp/io/atomic_file.hpp"
#include "airsusp/io/controller_list.hpp"
#include "airsusp/io/figures.hpp"
#include "airsusp/io/scenario_file.hpp"
#include "airsusp/metrics/run_metrics.hpp"
#include "airsusp/sim/simulation.hpp"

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
  const io::Scenario s =
      io::load_scenario_text(thesis_scenario_text("test2_bump_5cm.yaml"), "sizing:test2", ".", overrides);
  const auto system = s.systems.front();
  const sim::RunResult r = sim::simulate(s.setup_for(system));
  if (status) *status = sim::to_string(r.status);
  return metrics::compute_metrics(r).max_abs_body_accel_m_s2;
}

}  // namespace

SizingReport size_valve(const SizingOptions& options, const ProgressFn& progress) {
  constexpr double kThesisArea_m2 = 3.0e-5;
  if (options.controllers.empty()) {
    throw io::ScenarioError(fmt::format("--controllers: an empty list; give at least one of {}",
                                        fmt::join(control::bounded_controller_names(), ", ")));
  }
  try {
    io::checked_controllers(options.controllers, io::PassiveInList::kRefused);
  } catch (const std::invalid_argument& e) {
    throw io::ScenarioError(e.what());
  }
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
