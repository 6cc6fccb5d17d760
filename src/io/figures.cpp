#include "airsusp/io/figures.hpp"

#include <fmt/format.h>
#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "airsusp/io/atomic_file.hpp"
#include "airsusp/io/provenance.hpp"
#include "airsusp/io/report_html.hpp"

namespace airsusp::io {

namespace {

/// A gnuplot single-quoted string: inside it only the quote itself needs doubling.
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    out += c;
    if (c == '\'') out += '\'';
  }
  return out + "'";
}

constexpr const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                    "#ff7f0e", "#8c564b", "#17becf", "#7f7f7f"};

/// Colour of the markers of x_markers (where a run ended early).
constexpr const char* kMarkerColour = "#4d4d4d";

/// What gnuplot printed of one figure's axes (see gnuplot_script's `axes_file`).
struct Axes {
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;
  double left = 0.0, right = 0.0, top = 0.0, bottom = 0.0;  ///< SVG user units, y down
};

/// The lines of an axes file, one per figure in the order gnuplot drew them.
std::vector<Axes> read_axes(const std::filesystem::path& file) {
  std::vector<Axes> axes;
  std::ifstream in(file);
  int index = 0;
  Axes a;
  double term_y_min = 0.0, term_y_max = 0.0;
  while (in >> index >> a.x_min >> a.x_max >> a.y_min >> a.y_max >> a.left >> a.right >>
         term_y_min >> term_y_max) {
    a.top = kFigureHeightPx - term_y_max;
    a.bottom = kFigureHeightPx - term_y_min;
    axes.push_back(a);
  }
  return axes;
}

/// Horizontal SVG coordinate of `x` on the x axis of `a`.
double x_px(const Axes& a, double x, bool log_x) {
  const double from = log_x ? std::log10(a.x_min) : a.x_min;
  const double to = log_x ? std::log10(a.x_max) : a.x_max;
  const double at = log_x ? std::log10(x) : x;
  return a.left + (at - from) / (to - from) * (a.right - a.left);
}

/// The vertical line and its label of one marker, as SVG.
std::string marker_svg(const XMarker& m, const Axes& a, bool log_x) {
  const double px = x_px(a, m.x, log_x);
  return fmt::format(
      "<g class=\"x-marker\" data-x=\"{:.10g}\">\n"
      "\t<path stroke=\"{}\" stroke-width=\"1.5\" stroke-dasharray=\"6,4\" fill=\"none\" "
      "d=\"M{:.2f},{:.2f} L{:.2f},{:.2f}\"/>\n"
      "\t<text transform=\"translate({:.2f},{:.2f}) rotate(-90)\" fill=\"{}\" "
      "font-family=\"sans\" font-size=\"13.00\" text-anchor=\"start\">{}</text>\n"
      "</g>\n",
      m.x, kMarkerColour, px, a.top, px, a.bottom, px - 6.0, a.bottom - 8.0, kMarkerColour,
      html_escaped(m.label));
}

/// The unit of an axis label "name [unit]", empty without brackets.
std::string unit_of(const std::string& label) {
  const auto open = label.rfind('[');
  const auto close = label.rfind(']');
  if (open == std::string::npos || close == std::string::npos || close < open) return "";
  return label.substr(open + 1, close - open - 1);
}

/// gnuplot's SVG of `fig` with its title, the axes' ranges for a page's script and the
/// markers (see render_figures).
std::string annotated_svg(std::string svg, const Figure& fig, const Axes& a) {
  const std::string gnuplot_title = "<title>Gnuplot</title>";
  if (const auto at = svg.find(gnuplot_title); at != std::string::npos) {
    svg.replace(at, gnuplot_title.size(),
                "<title>" + html_escaped(with_unicode_powers(fig.title)) + "</title>");
  }
  const bool numeric_linear = !fig.log_x && fig.x_tick_labels.empty();
  const std::string attributes = fmt::format(
      " data-x-range=\"{:.10g} {:.10g}\" data-y-range=\"{:.10g} {:.10g}\""
      " data-plot-area=\"{:.2f} {:.2f} {:.2f} {:.2f}\"{}{}"
      " data-x-label=\"{}\" data-y-label=\"{}\" data-x-unit=\"{}\" data-y-unit=\"{}\"",
      a.x_min, a.x_max, a.y_min, a.y_max, a.left, a.top, a.right, a.bottom,
      fig.log_x ? " data-x-log=\"1\"" : "", numeric_linear ? " data-x-zoom=\"1\"" : "",
      html_escaped(with_unicode_powers(fig.x_label)),
      html_escaped(with_unicode_powers(fig.y_label)),
      html_escaped(with_unicode_powers(unit_of(fig.x_label))),
      html_escaped(with_unicode_powers(unit_of(fig.y_label))));
  if (const auto at = svg.find("<svg"); at != std::string::npos) svg.insert(at + 4, attributes);
  std::string markers;
  for (const XMarker& m : fig.x_markers) {
    const double lo = std::min(a.x_min, a.x_max), hi = std::max(a.x_min, a.x_max);
    if (m.x >= lo && m.x <= hi && (!fig.log_x || m.x > 0.0)) markers += marker_svg(m, a, fig.log_x);
  }
  if (const auto at = svg.rfind("</svg>"); at != std::string::npos) svg.insert(at, markers);
  return svg;
}

std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

std::string with_unicode_powers(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const bool power =
        text[i] == '^' && i + 1 < text.size() &&
        (i + 2 >= text.size() || !std::isdigit(static_cast<unsigned char>(text[i + 2])));
    if (power && text[i + 1] == '2') {
      out += "²";
    } else if (power && text[i + 1] == '3') {
      out += "³";
    } else if (power && text[i + 1] == '4') {
      out += "⁴";
    } else {
      out += text[i];
      continue;
    }
    ++i;
  }
  return out;
}

std::string gnuplot_script(const std::vector<Figure>& figures,
                           const std::vector<std::filesystem::path>& outputs,
                           const std::filesystem::path& axes_file) {
  fmt::memory_buffer out;
  auto add = [&](const std::string& s) { fmt::format_to(std::back_inserter(out), "{}\n", s); };
  add(fmt::format("set terminal svg size {},{} dynamic enhanced font 'sans,13' linewidth 1.5",
                  kFigureWidthPx, kFigureHeightPx));
  if (!axes_file.empty()) add("set print " + quoted(axes_file.string()));
  add("set datafile separator ','");
  add("set datafile columnheaders");
  add("set grid lc rgb '#dddddd'");
  add("set key top right box opaque");
  add("set border lw 1");
  for (std::size_t f = 0; f < figures.size(); ++f) {
    const Figure& fig = figures[f];
    add("set output " + quoted(outputs[f].string()));
    add("set title " + quoted(with_unicode_powers(fig.title)) + " noenhanced");
    add("set xlabel " + quoted(with_unicode_powers(fig.x_label)));
    add("set ylabel " + quoted(with_unicode_powers(fig.y_label)));
    add(fig.log_x ? "set logscale x" : "unset logscale x");
    if (!fig.x_tick_labels.empty()) {
      std::string tics;
      for (std::size_t i = 0; i < fig.x_tick_labels.size(); ++i) {
        tics += fmt::format("{}{} {}", i == 0 ? "" : ", ", quoted(fig.x_tick_labels[i]), i + 1);
      }
      add("set xtics rotate by -35 noenhanced (" + tics + ")");
      add("set key outside right top box opaque");  // categories fill the whole width
      add(fmt::format("set xrange [0.5:{}.5]", fig.x_tick_labels.size()));
    }
    // Texts from the data (road names) are written as they are: no enhanced text.
    const bool point_texts = std::any_of(fig.series.begin(), fig.series.end(), [](const Series& s) {
      return s.points && s.text_column > 0;
    });
    if (point_texts) {
      add("set termoption noenhanced");
      add("set key outside right top box opaque");  // the key hides no point nor its text
      add("set offsets graph 0.04, graph 0.16, graph 0.06, graph 0.06");  // room for texts
    }
    std::string plot = "plot ";
    for (std::size_t i = 0; i < fig.series.size(); ++i) {
      const Series& s = fig.series[i];
      const std::string style =
          s.points ? fmt::format("with points pt {} ps 1.3", 5 + 2 * static_cast<int>(i % 4))
                   : fmt::format("with lines lw {} dt {}", s.dashed ? 1.5 : 2.0, s.dashed ? 2 : 1);
      plot += fmt::format("{}{} using {}:(${}*{:.10g}) {} lc rgb '{}' title {} noenhanced",
                          i == 0 ? "" : ", ", quoted(s.csv.string()), s.x_column, s.y_column,
                          s.scale, style, kColours[i % std::size(kColours)],
                          quoted(with_unicode_powers(s.label)));
      if (s.points && s.text_column > 0) {
        plot += fmt::format(
            ", {} using {}:(${}*{:.10g}):{} with labels left offset char 0.7,0.4 font ',10' "
            "tc rgb '{}' notitle",
            quoted(s.csv.string()), s.x_column, s.y_column, s.scale, s.text_column,
            kColours[i % std::size(kColours)]);
      }
    }
    add(plot);
    if (!axes_file.empty()) {
      add(fmt::format(
          "print sprintf('{} %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g', GPVAL_X_MIN, "
          "GPVAL_X_MAX, GPVAL_Y_MIN, GPVAL_Y_MAX, GPVAL_TERM_XMIN, GPVAL_TERM_XMAX, "
          "GPVAL_TERM_YMIN, GPVAL_TERM_YMAX)",
          f));
    }
    if (point_texts) {
      add("set termoption enhanced");
      add("set key top right box opaque");
      add("set offsets 0, 0, 0, 0");
    }
    if (!fig.x_tick_labels.empty()) {
      add("set xtics autofreq norotate");
      add("set autoscale x");
      add("set key top right box opaque");
    }
    add("unset output");
  }
  return fmt::to_string(out);
}

void render_figures(const std::vector<Figure>& figures, const std::filesystem::path& folder) {
  std::filesystem::create_directories(folder);
  // Every file gnuplot writes is recorded as a temporary (removed when this returns, or by
  // an interrupt), and so is every gnuplot process.
  std::vector<ExpectedTemporary> temporaries;
  for (const Figure& fig : figures)
    temporaries.emplace_back(temporary_sibling(folder / fig.file_name));
  // Two gnuplot processes, each drawing every other figure: the figures do not depend on
  // each other, so the bytes are the same whichever finishes first.
  const std::size_t processes = std::min<std::size_t>(2, figures.size());
  std::vector<TemporaryFile> scripts;
  std::vector<ExpectedTemporary> outputs, errors, axes_files;
  for (std::size_t p = 0; p < processes; ++p) {
    outputs.emplace_back(temporary_sibling(folder / fmt::format("gnuplot{}.out", p)));
    errors.emplace_back(temporary_sibling(folder / fmt::format("gnuplot{}.err", p)));
    axes_files.emplace_back(temporary_sibling(folder / fmt::format("axes{}.txt", p)));
  }
  std::vector<pid_t> running;
  for (std::size_t p = 0; p < processes; ++p) {
    std::vector<Figure> share;
    std::vector<std::filesystem::path> drawn;
    for (std::size_t f = p; f < figures.size(); f += processes) {
      share.push_back(figures[f]);
      drawn.push_back(temporaries[f].path());
    }
    scripts.emplace_back(folder / fmt::format("figures{}.gp", p));
    scripts.back().write(gnuplot_script(share, drawn, axes_files[p].path()));
    scripts.back().close();
    running.push_back(spawn_recorded({"gnuplot", scripts.back().path().string()}, outputs[p].path(),
                                     errors[p].path()));
  }
  std::string failure;
  for (std::size_t p = 0; p < running.size(); ++p) {
    if (running[p] < 0) {
      if (failure.empty()) failure = " (is gnuplot installed?)";
      continue;
    }
    const int status = wait_recorded(running[p]);
    const bool ok = status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (!ok && failure.empty()) {
      const std::string message = slurp(errors[p].path());
      failure = message.empty() ? std::string(" (is gnuplot installed?)") : ": " + message;
    }
  }
  if (!failure.empty()) {
    throw std::runtime_error("gnuplot failed drawing the figures in " + folder.string() + failure);
  }
  // Figure f was the (f / processes)-th of process f % processes.
  std::vector<std::vector<Axes>> axes;
  for (const auto& file : axes_files) axes.push_back(read_axes(file.path()));
  for (std::size_t f = 0; f < figures.size(); ++f) {
    const std::vector<Axes>& printed = axes[f % processes];
    if (f / processes >= printed.size()) {
      throw std::runtime_error("gnuplot did not report the axes of " +
                               (folder / figures[f].file_name).string());
    }
    write_file_atomically(
        folder / figures[f].file_name,
        annotated_svg(slurp(temporaries[f].path()), figures[f], printed[f / processes]));
  }
}

}  // namespace airsusp::io
