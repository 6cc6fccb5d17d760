#pragma once
/// The figures of `airsusp compare`: per road every run's traces overlaid (one curve per
/// controller), and comfort against travel over every road with each point named by its
/// road, drawn from the runs' CSV files (see figures.hpp).

#include <filesystem>
#include <string>
#include <vector>

#include "airsusp/io/figures.hpp"

namespace airsusp::io {

/// The CSV file of one run of a road, as write_trace_csv writes it.
struct CompareTrace {
  std::string label;                 ///< legend entry: "passive" or the controller
  std::filesystem::path csv;         ///< absolute, or relative to gnuplot's working folder
  std::vector<std::string> columns;  ///< the trace's column names, in the CSV's order
};

/// The figures of road `road`, named `<road>_<quantity>.svg`, a curve per run in the order
/// of `runs`:
///   body_accel  body acceleration [m/s^2]                      every run
///   travel      suspension travel ζ [m], positive in extension every run
///   tyre_load   dynamic tyre load [N]                          every run
///   command     valve command u [V]                            runs with a u_V column
/// A figure with no run to draw is left out. Throws std::logic_error when a run's columns
/// lack t_s or one of the every-run quantities.
std::vector<Figure> compare_trace_figures(const std::string& road,
                                          const std::vector<CompareTrace>& runs);

/// The CSV of one controller's points of the scatter: columns travel_m, a_w_m_s2, road.
struct ComfortPoints {
  std::string controller;
  std::filesystem::path csv;
};

/// comfort_vs_travel.svg: a_w against max |travel|, a series (marker and colour) per
/// controller, every point labelled with its road.
Figure comfort_travel_figure(const std::string& title, const std::vector<ComfortPoints>& points);

}  // namespace airsusp::io
