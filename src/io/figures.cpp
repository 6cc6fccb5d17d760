#include "airsusp/io/figures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "airsusp/io/atomic_file.hpp"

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

std::string shell_quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

constexpr const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                    "#ff7f0e", "#8c564b", "#17becf", "#7f7f7f"};

}  // namespace

std::string gnuplot_script(const std::vector<Figure>& figures,
                           const std::vector<std::filesystem::path>& outputs) {
  fmt::memory_buffer out;
  auto add = [&](const std::string& s) { fmt::format_to(std::back_inserter(out), "{}\n", s); };
  add("set terminal svg size 900,520 dynamic enhanced font 'sans,13' linewidth 1.5");
  add("set datafile separator ','");
  add("set datafile columnheaders");
  add("set grid lc rgb '#dddddd'");
  add("set key top right box opaque");
  add("set border lw 1");
  for (std::size_t f = 0; f < figures.size(); ++f) {
    const Figure& fig = figures[f];
    add("set output " + quoted(outputs[f].string()));
    add("set title " + quoted(fig.title) + " noenhanced");
    add("set xlabel " + quoted(fig.x_label));
    add("set ylabel " + quoted(fig.y_label));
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
                          s.scale, style, kColours[i % std::size(kColours)], quoted(s.label));
      if (s.points && s.text_column > 0) {
        plot += fmt::format(
            ", {} using {}:(${}*{:.10g}):{} with labels left offset char 0.7,0.4 font ',10' "
            "tc rgb '{}' notitle",
            quoted(s.csv.string()), s.x_column, s.y_column, s.scale, s.text_column,
            kColours[i % std::size(kColours)]);
      }
    }
    add(plot);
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
  std::vector<std::filesystem::path> temporaries;
  for (const Figure& fig : figures)
    temporaries.push_back(temporary_sibling(folder / fig.file_name));
  // Two gnuplot processes, each drawing every other figure: the figures do not depend on
  // each other, so the bytes are the same whichever finishes first.
  const std::size_t processes = std::min<std::size_t>(2, figures.size());
  std::vector<std::filesystem::path> scripts, errors;
  for (std::size_t p = 0; p < processes; ++p) {
    scripts.push_back(temporary_sibling(folder / fmt::format("figures{}.gp", p)));
    errors.push_back(temporary_sibling(folder / fmt::format("gnuplot{}.err", p)));
  }
  auto clean = [&] {
    std::error_code ec;
    for (const auto& t : temporaries) std::filesystem::remove(t, ec);
    for (const auto& t : scripts) std::filesystem::remove(t, ec);
    for (const auto& t : errors) std::filesystem::remove(t, ec);
  };
  std::vector<FILE*> running;
  for (std::size_t p = 0; p < processes; ++p) {
    std::vector<Figure> share;
    std::vector<std::filesystem::path> outputs;
    for (std::size_t f = p; f < figures.size(); f += processes) {
      share.push_back(figures[f]);
      outputs.push_back(temporaries[f]);
    }
    {
      std::ofstream script(scripts[p]);
      script << gnuplot_script(share, outputs);
    }
    const std::string command =
        "gnuplot " + shell_quoted(scripts[p].string()) + " 2>" + shell_quoted(errors[p].string());
    running.push_back(::popen(command.c_str(), "r"));
  }
  std::string failure;
  for (std::size_t p = 0; p < running.size(); ++p) {
    const int status = running[p] == nullptr ? -1 : ::pclose(running[p]);
    if (status != 0 && failure.empty()) {
      std::ifstream e(errors[p]);
      std::stringstream message;
      message << e.rdbuf();
      failure =
          message.str().empty() ? std::string(" (is gnuplot installed?)") : ": " + message.str();
    }
  }
  if (!failure.empty()) {
    clean();
    throw std::runtime_error("gnuplot failed drawing the figures in " + folder.string() + failure);
  }
  for (std::size_t f = 0; f < figures.size(); ++f) {
    std::filesystem::rename(temporaries[f], folder / figures[f].file_name);
  }
  clean();
}

}  // namespace airsusp::io
