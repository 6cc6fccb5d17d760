#include "airsusp/io/compare_figures.hpp"

#include <fmt/format.h>

#include <optional>

#include "airsusp/io/csv_columns.hpp"

namespace airsusp::io {

namespace {

/// One quantity of the traces: where it is in the CSV and how it is shown.
struct Quantity {
  const char* suffix;   ///< of the file name
  const char* title;    ///< after the road's name
  const char* y_label;  ///< with unit
  const char* column;   ///< in sim::trace_columns
  bool every_run;       ///< a column every run has (else: active runs only)
};

constexpr Quantity kQuantities[] = {
    {"body_accel", "body acceleration", "body acceleration [m/s^2]", "body_accel_m_s2", true},
    {"travel", "suspension travel", "suspension travel [m]", "travel_m", true},
    {"tyre_load", "dynamic tyre load", "dynamic tyre load [N]", "tyre_force_N", true},
    {"command", "valve command", "valve command u [V]", "u_V", false},
};

}  // namespace

std::vector<Figure> compare_trace_figures(const std::string& road,
                                          const std::vector<CompareTrace>& runs) {
  std::vector<Figure> figures;
  for (const Quantity& q : kQuantities) {
    Figure f;
    f.file_name = road + "_" + q.suffix + ".svg";
    f.title = road + " - " + q.title + ", every controller";
    f.x_label = "time [s]";
    f.y_label = q.y_label;
    for (const CompareTrace& run : runs) {
      const std::string trace = fmt::format("the trace of {}", run.label);
      const int t = column_of(run.columns, "t_s", trace);
      // A column of the active system alone is left out of a passive run's figure.
      const std::optional<int> y = q.every_run ? column_of(run.columns, q.column, trace)
                                               : find_column(run.columns, q.column);
      if (!y) continue;
      Series s;
      s.label = run.label;
      s.csv = run.csv;
      s.x_column = t;
      s.y_column = *y;
      f.series.push_back(s);
    }
    if (!f.series.empty()) figures.push_back(std::move(f));
  }
  return figures;
}

Figure comfort_travel_figure(const std::string& title, const std::vector<ComfortPoints>& points) {
  // Point texts turn gnuplot's enhanced text off for this figure: units as written.
  Figure f{"comfort_vs_travel.svg",
           title,
           "max |suspension travel| [m]",
           "Wk-weighted RMS body acceleration a_w [m/s²]",
           {}};
  for (const ComfortPoints& p : points) {
    Series s;
    s.label = p.controller;
    s.csv = p.csv;
    s.x_column = 1;
    s.y_column = 2;
    s.points = true;
    s.text_column = 3;
    f.series.push_back(s);
  }
  return f;
}

}  // namespace airsusp::io
