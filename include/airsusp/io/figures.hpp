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
};

/// Draws every figure into `folder` with one gnuplot process. Each SVG is written under a
/// temporary name and renamed when gnuplot has finished. Throws std::runtime_error with
/// gnuplot's message when gnuplot is missing or fails; no partial figure is left then.
void render_figures(const std::vector<Figure>& figures, const std::filesystem::path& folder);

/// The gnuplot script for the figures, with the output names given (for tests).
std::string gnuplot_script(const std::vector<Figure>& figures,
                           const std::vector<std::filesystem::path>& outputs);

}  // namespace airsusp::io
