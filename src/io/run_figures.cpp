#include "airsusp/io/run_figures.hpp"

#include <fmt/format.h>

#include "airsusp/io/csv_columns.hpp"
#include "airsusp/io/spectrum_figures.hpp"

namespace airsusp::io {

namespace {

constexpr double kBarPerPa = 1.0e-5;

Series series_of(const RunCsv& run, const std::string& column, double scale) {
  Series s;
  s.label = run.label;
  s.csv = run.csv;
  s.x_column = column_of(run.system, "t_s");
  s.y_column = column_of(run.system, column);
  s.scale = scale;
  return s;
}

/// One quantity of the runs: where it is in the CSV and how it is shown.
struct Quantity {
  const char* suffix;   ///< of the file name
  const char* title;    ///< in words, before the scenario's name
  const char* y_label;  ///< with unit
  const char* column;   ///< in sim::trace_columns
  double scale;         ///< CSV (SI) to the unit of `y_label`
};

}  // namespace

std::vector<Figure> scenario_figures(const std::string& scenario_name,
                                     const std::vector<RunCsv>& runs, bool has_body_force) {
  std::vector<Figure> figures;
  if (runs.empty()) return figures;
  const std::string time_label = "time [s]";
  // Where each run that ended early stopped, marked on every figure.
  std::vector<XMarker> ends;
  for (const RunCsv& run : runs) {
    if (run.end_status == "ok" || run.end_status.empty()) continue;
    ends.push_back({run.t_end_s, fmt::format("{} ended at {:.3f} s: {}", run.label, run.t_end_s,
                                             run.end_status)});
  }
  auto figure = [&](const Quantity& q, std::vector<Series> series) {
    Figure f;
    f.file_name = scenario_name + "_" + q.suffix + ".svg";
    f.title = std::string(q.title) + " — " + scenario_name;
    f.x_label = time_label;
    f.y_label = q.y_label;
    f.series = std::move(series);
    f.x_markers = ends;
    figures.push_back(std::move(f));
  };
  // Every run.
  for (const Quantity& q : {
           Quantity{"body_accel", "Body acceleration", "body acceleration [m/s²]",
                    "body_accel_m_s2", 1.0},
           Quantity{"travel", "Suspension travel", "suspension travel [m]", "travel_m", 1.0},
           Quantity{"tyre_load", "Dynamic tyre load", "dynamic tyre load [N]", "tyre_force_N", 1.0},
       }) {
    std::vector<Series> series;
    series.reserve(runs.size());
    for (const RunCsv& run : runs) series.push_back(series_of(run, q.column, q.scale));
    figure(q, std::move(series));
  }
  // The road is the same under every run: drawn once.
  {
    const Quantity road{"road", "Road height", "road height [m]", "road_m", 1.0};
    Series s = series_of(runs.front(), road.column, road.scale);
    s.label = "road";
    figure(road, {s});
  }
  // Active runs only: the air spring and its valve.
  for (const Quantity& q : {
           Quantity{"pressure", "Air-spring pressure (absolute)",
                    "air-spring pressure, absolute [bar]", "pressure_Pa_abs", kBarPerPa},
           Quantity{"command", "Valve command", "valve command u [V]", "u_V", 1.0},
       }) {
    std::vector<Series> series;
    for (const RunCsv& run : runs) {
      if (run.system == sim::SuspensionSystem::kActive) {
        series.push_back(series_of(run, q.column, q.scale));
      }
    }
    if (!series.empty()) figure(q, std::move(series));
  }
  if (has_body_force) {
    const Quantity roll{"roll", "Roll angle", "roll angle [deg]", "roll_deg", 1.0};
    std::vector<Series> series;
    series.reserve(runs.size());
    for (const RunCsv& run : runs) series.push_back(series_of(run, roll.column, roll.scale));
    figure(roll, std::move(series));
  }
  append_spectrum_figures(scenario_name, runs, figures);  // PSDs, from the runs' CSV files
  return figures;
}

}  // namespace airsusp::io
