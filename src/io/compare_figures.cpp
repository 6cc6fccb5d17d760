#include "airsusp/io/compare_figures.hpp"

#include <stdexcept>

namespace airsusp::io {

namespace {

/// 1-based column of `name` among `columns` (gnuplot counts from 1); 0 when absent.
int column_of(const std::vector<std::string>& columns, const std::string& name) {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<int>(i) + 1;
  }
  return 0;
}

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
      const int t = column_of(run.columns, "t_s");
      const int y = column_of(run.columns, q.column);
      if (t == 0 || (y == 0 && q.every_run)) {
        throw std::logic_error("compare_trace_figures: no column t_s or " + std::string(q.column) +
                               " in the trace of " + run.label);
      }
      if (y == 0) continue;
      Series s;
      s.label = run.label;
      s.csv = run.csv;
      s.x_column = t;
      s.y_column = y;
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
