#pragma once
/// Figures as SVG, drawn by gnuplot from the CSV files of the runs.

#include <filesystem>
#include <string>
#include <vector>

namespace airsusp::io {

/// One curve: column `y_column` (1-based) of a CSV against column `x_column`, times `scale`.
struct Series {
  std::string label;
  std::filesystem::path csv;  ///< relative to the figure folder's parent or absolute
  int x_column = 1;
  int y_column = 2;
  double scale = 1.0;
  bool dashed = false;
  bool points = false;  ///< markers instead of a line
  /// With `points`: a CSV column (1-based) of text written beside each point, e.g. the
  /// road a point belongs to; 0: none. Such a figure is drawn without gnuplot's enhanced
  /// text (so "_" stays "_"): write its labels' units as "m/s²", not "m/s^2".
  int text_column = 0;
};

/// A vertical line across the plot at `x` (in the unit of the x axis) with `label` along it,
/// e.g. where a run ended early. Drawn only when `x` lies within the x axis' range.
struct XMarker {
  double x = 0.0;
  std::string label;
};

struct Figure {
  std::string file_name;  ///< e.g. "fig5_8_travel_5cm.svg"
  std::string title;
  std::string x_label;  ///< with unit, e.g. "time [s]"
  std::string y_label;  ///< with unit
  std::vector<Series> series;
  bool log_x = false;  ///< logarithmic x axis
  /// Names for x = 1, 2, … (categories such as the cases of a robustness study) instead of
  /// numbers; empty: a numeric axis.
  std::vector<std::string> x_tick_labels{};
  std::vector<XMarker> x_markers{};
};

/// Size of every figure in SVG user units (pixels at 100 %).
inline constexpr int kFigureWidthPx = 900;
inline constexpr int kFigureHeightPx = 520;

/// Draws every figure into `folder` with gnuplot. Each SVG is written under a temporary name
/// and renamed when gnuplot has finished. Besides gnuplot's drawing each SVG carries
///   <title>             the figure's title;
///   data-x-range, data-y-range  "min max" of the axes as drawn (unit of the axis labels);
///   data-plot-area      "left top right bottom" of the plot box in SVG user units;
///   data-x-log="1"      on a logarithmic x axis; data-x-zoom="1" on a numeric linear one;
///   data-x-label, data-y-label  the axis labels;
///   <g class="x-marker" data-x="…">  one per marker of `x_markers` inside the x range;
/// so that a page can read values off the curves and zoom the x axis (report_html.hpp). Throws std::runtime_error with
/// gnuplot's message when gnuplot is missing or fails; no partial figure is left then.
void render_figures(const std::vector<Figure>& figures, const std::filesystem::path& folder);

/// The gnuplot script for the figures, with the output names given (for tests). With
/// `axes_file`, gnuplot prints there a line per figure: its index and the axes' ranges and
/// plot box, "f xmin xmax ymin ymax term_xmin term_xmax term_ymin term_ymax" (term y from
/// the bottom, in SVG user units).
std::string gnuplot_script(const std::vector<Figure>& figures,
                           const std::vector<std::filesystem::path>& outputs,
                           const std::filesystem::path& axes_file = {});

/// `text` with "^2", "^3" and "^4" (powers of a unit) as the characters ², ³ and ⁴.
std::string with_unicode_powers(const std::string& text);

}  // namespace airsusp::io
