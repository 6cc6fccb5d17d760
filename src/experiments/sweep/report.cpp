// The report of a sweep, read back (streaming) from sweep.csv: sweep.md (the plan, the ends,
// the best runs, the Pareto front of comfort against travel) and the figures.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>

#include "airsusp/experiments/sweep_report.hpp"
#include "airsusp/io/atomic_file.hpp"
#include "airsusp/io/csv_columns.hpp"
#include "airsusp/io/figures.hpp"
#include "airsusp/io/number_text.hpp"
#include "csv_codec.hpp"

namespace airsusp::experiments {

using namespace sweep_detail;
using io::number_text;

namespace {

/// A run as the report names it.
struct RunRef {
  std::string run;
  std::string system;
  std::string inputs;  ///< "key=value, ..."
  double peak = 0.0;
  double a_w = std::numeric_limits<double>::quiet_NaN();
  double travel = 0.0;
};

/// The runs no other run beats in both a_w and travel, kept as rows arrive (sorted by
/// travel, a_w falling); a run equal to one kept is left out, so the first one stays.
class ParetoFront {
 public:
  void add(const RunRef& r) {
    auto it = front_.upper_bound(r.travel);
    if (it != front_.begin()) {
      auto previous = std::prev(it);
      if (previous->second.a_w <= r.a_w) return;  // beaten or equalled
      if (previous->first == r.travel) front_.erase(previous);
    }
    it = front_.emplace(r.travel, r).first;
    for (++it; it != front_.end() && it->second.a_w >= r.a_w;) it = front_.erase(it);
  }
  const std::map<double, RunRef>& points() const { return front_; }

 private:
  std::map<double, RunRef> front_;
};

std::string safe_name(const std::string& key) {
  std::string out = key;
  for (char& c : out) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') c = '_';
  }
  return out;
}

/// A CSV data file for gnuplot, written whole or not at all.
class DataFile {
 public:
  DataFile(std::filesystem::path path, const std::string& header) : file_(std::move(path)) {
    text_ = header + "\n";
  }
  void line(const std::string& s) {
    text_ += s;
    text_ += '\n';
    // Written out in pieces, so a long sweep's data never sits in memory whole.
    if (text_.size() > (1u << 20)) flush();
  }
  void commit() {
    flush();
    file_.commit();
  }

 private:
  void flush() {
    file_.write(text_);
    text_.clear();
  }
  io::TemporaryFile file_;
  std::string text_;
};

/// A key as a gnuplot axis label: enhanced text reads '_' as a subscript unless escaped.
std::string axis_text(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '_' || c == '^' || c == '{' || c == '}' || c == '@' || c == '&' || c == '~') {
      out += '\\';
    }
    out += c;
  }
  return out;
}

std::string fixed(double v, int digits) {
  return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : std::string("–");
}

}  // namespace

SweepReport write_sweep_report(const std::filesystem::path& out_dir, bool figures) {
  const std::filesystem::path csv = out_dir / "sweep.csv";
  std::ifstream in(csv, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + csv.string());
  const CsvHead head = read_head(in, csv.string());
  const auto column = [&](const std::string& name) {
    const std::optional<int> c = io::find_column(head.columns, name);
    if (!c) throw SweepError(fmt::format("{}:2: no column {}", csv.string(), name));
    return static_cast<std::size_t>(*c - 1);
  };
  const std::size_t status_col = column("status");
  const std::size_t peak_col = column("max_abs_body_accel_m_s2");
  const std::size_t a_w_col = column("weighted_rms_body_accel_m_s2");
  const std::size_t travel_col = column("max_abs_travel_m");
  const std::size_t reason_col = column("reason");
  std::vector<std::string> inputs(head.columns.begin() + 2,
                                  head.columns.begin() + static_cast<long>(status_col));
  std::vector<bool> numeric(inputs.size(), true);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> lowest(inputs.size(), kInf), highest(inputs.size(), -kInf);
  std::vector<std::set<std::string>> texts(inputs.size());  // of non-numeric inputs, up to 10

  SweepReport report;
  std::map<std::string, std::uint64_t> counts;
  std::optional<RunRef> best_peak, best_a_w, best_travel;
  ParetoFront front;
  std::map<std::string, std::unique_ptr<DataFile>> data;  // per system
  std::string data_header = "run";
  for (const auto& k : inputs) data_header += "," + k;
  data_header += ",max_abs_body_accel_m_s2,weighted_rms_body_accel_m_s2,max_abs_travel_m";
  std::map<std::string, std::string> first_failure;  // status -> an example reason
  const std::filesystem::path figure_dir = out_dir / "figures";

  std::string line;
  for (std::size_t number = 3; std::getline(in, line); ++number) {
    const std::vector<std::string> fields =
        row_fields(line, csv.string(), number, head.columns.size());
    const auto& f = fields;
    ++report.rows;
    const std::string& status = f[status_col];
    if (counts[status]++ == 0) report.status_counts.emplace_back(status, 0);
    if (status != "ok" && !first_failure.count(status)) {
      first_failure[status] = fmt::format("run {}: {}", f[0], f[reason_col]);
    }
    RunRef r;
    r.run = f[0];
    r.system = f[1];
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      r.inputs += (i ? ", " : "") + inputs[i] + "=" + f[2 + i];
      const auto v = io::parse_number(f[2 + i], io::Infinity::kRejected);
      if (v) {
        lowest[i] = std::min(lowest[i], *v);
        highest[i] = std::max(highest[i], *v);
      } else {
        numeric[i] = false;
        if (texts[i].size() < 10) texts[i].insert(f[2 + i]);
      }
    }
    if (status != "ok") continue;
    r.peak = io::parse_number(f[peak_col], io::Infinity::kRejected).value_or(std::nan(""));
    r.a_w = io::parse_number(f[a_w_col], io::Infinity::kRejected).value_or(std::nan(""));
    r.travel = io::parse_number(f[travel_col], io::Infinity::kRejected).value_or(std::nan(""));
    if (!best_peak || r.peak < best_peak->peak) best_peak = r;
    if (std::isfinite(r.a_w) && (!best_a_w || r.a_w < best_a_w->a_w)) best_a_w = r;
    if (!best_travel || r.travel < best_travel->travel) best_travel = r;
    if (std::isfinite(r.a_w) && std::isfinite(r.travel)) front.add(r);
    if (figures) {
      auto& file = data[r.system];
      if (!file) {
        std::filesystem::create_directories(figure_dir);
        file = std::make_unique<DataFile>(figure_dir / ("sweep_" + safe_name(r.system) + ".csv"),
                                          data_header);
      }
      std::string row = f[0];
      for (std::size_t i = 0; i < inputs.size(); ++i) row += "," + f[2 + i];
      row += "," + f[peak_col] + "," + f[a_w_col] + "," + f[travel_col];
      file->line(row);
    }
  }
  for (auto& [status, n] : report.status_counts) n = counts[status];

  // sweep.md
  fmt::memory_buffer md;
  auto add = [&](const std::string& s) { fmt::format_to(std::back_inserter(md), "{}\n", s); };
  add("# Sweep");
  add("");
  add(fmt::format(
      "Fingerprint `{}`: {} of {} runs, {} rows. Table: `sweep.csv` (one row per run "
      "and system; read it with `pandas.read_csv('sweep.csv', skiprows=1)`).",
      head.fingerprint, runs_text(head.range.begin, head.range.end), head.run_count, report.rows));
  add("");
  if (!inputs.empty()) {
    add("| input | values |");
    add("|---|---|");
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      std::string values;
      if (numeric[i] && std::isfinite(lowest[i])) {
        values = fmt::format("{} … {}", number_text(lowest[i]), number_text(highest[i]));
      } else {
        for (const auto& t : texts[i]) values += (values.empty() ? "" : ", ") + t;
      }
      add(fmt::format("| {} | {} |", inputs[i], values));
    }
    add("");
  }
  std::string ends;
  for (const auto& [status, n] : report.status_counts) {
    ends += (ends.empty() ? "" : ", ") + fmt::format("{} {}", n, status);
  }
  add("Ends: " + (ends.empty() ? std::string("no rows") : ends) + ".");
  for (const auto& [status, example] : first_failure) {
    add(fmt::format("- first `{}`: {}", status, example));
  }
  add("");
  const auto table_row = [&](const std::string& what, const RunRef& r) {
    add(fmt::format("| {} | {} | {} | {} | {} | {} | {} |", what, r.run, r.system,
                    r.inputs.empty() ? "–" : r.inputs, fixed(r.peak, 4), fixed(r.a_w, 4),
                    fixed(r.travel, 5)));
  };
  if (best_peak) {
    add("Best runs among those that ended ok:");
    add("");
    add("| best by | run | system | inputs | peak accel [m/s²] | a_w [m/s²] | max travel [m] |");
    add("|---|---|---|---|---|---|---|");
    table_row("lowest peak body acceleration", *best_peak);
    if (best_a_w) table_row("lowest a_w (ISO 2631-1 Wk)", *best_a_w);
    table_row("least max |travel|", *best_travel);
    add("");
  }
  if (!front.points().empty()) {
    constexpr std::size_t kShown = 20;
    add(fmt::format(
        "Pareto front of comfort against travel: {} run{} that no other run beats in "
        "both a_w and max |travel|{}:",
        front.points().size(), front.points().size() == 1 ? "" : "s",
        front.points().size() > kShown ? fmt::format(" (the first {} by travel)", kShown) : ""));
    add("");
    add("| point | run | system | inputs | peak accel [m/s²] | a_w [m/s²] | max travel [m] |");
    add("|---|---|---|---|---|---|---|");
    std::size_t shown = 0;
    for (const auto& [travel, r] : front.points()) {
      if (shown++ == kShown) break;
      table_row(std::to_string(shown), r);
    }
    add("");
  }

  if (figures && !data.empty()) {
    std::vector<io::Figure> list;
    const int peak_data = static_cast<int>(inputs.size()) + 2;
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      if (!numeric[i]) continue;
      const struct {
        const char* suffix;
        const char* what;
        const char* label;
        int column;
      } metrics_shown[] = {
          {"peak_accel", "peak body acceleration", "peak |body acceleration| [m/s^2]", peak_data},
          {"a_w", "a_w", "Wk-weighted RMS body acceleration a_w [m/s^2]", peak_data + 1},
          {"max_travel", "max |travel|", "max |suspension travel| [m]", peak_data + 2},
      };
      for (const auto& m : metrics_shown) {
        io::Figure fig{safe_name(inputs[i]) + "_" + m.suffix + ".svg",
                       fmt::format("Sweep: {} against {} (runs ended ok)", m.what, inputs[i]),
                       axis_text(inputs[i]),
                       m.label,
                       {}};
        for (const auto& [system, file] : data) {
          io::Series s;
          s.label = system;
          s.csv = figure_dir / ("sweep_" + safe_name(system) + ".csv");
          s.x_column = static_cast<int>(i) + 2;
          s.y_column = m.column;
          s.points = true;
          fig.series.push_back(s);
        }
        list.push_back(std::move(fig));
      }
    }
    io::Figure pareto{"comfort_vs_travel.svg",
                      "Sweep: comfort against travel, Pareto front highlighted (runs ended ok)",
                      "max |suspension travel| [m]",
                      "Wk-weighted RMS body acceleration a_w [m/s^2]",
                      {}};
    for (const auto& [system, file] : data) {
      io::Series s;
      s.label = system + " runs";
      s.csv = figure_dir / ("sweep_" + safe_name(system) + ".csv");
      s.x_column = peak_data + 2;
      s.y_column = peak_data + 1;
      s.points = true;
      pareto.series.push_back(s);
    }
    DataFile front_file(figure_dir / "pareto_front.csv", "max_abs_travel_m,a_w_m_s2,run");
    for (const auto& [travel, r] : front.points()) {
      front_file.line(fmt::format("{},{},{}", number_text(r.travel), number_text(r.a_w), r.run));
    }
    front_file.commit();
    io::Series line_series;
    line_series.label = "Pareto front";
    line_series.csv = figure_dir / "pareto_front.csv";
    line_series.x_column = 1;
    line_series.y_column = 2;
    pareto.series.push_back(line_series);
    list.push_back(std::move(pareto));
    for (auto& [system, file] : data) file->commit();
    io::render_figures(list, figure_dir);
    add("Figures:");
    add("");
    for (const auto& fig : list) {
      report.figure_files.push_back("figures/" + fig.file_name);
      add(fmt::format("- [{}](figures/{})", fig.title, fig.file_name));
    }
  }
  report.markdown = fmt::to_string(md);
  io::write_file_atomically(out_dir / "sweep.md", report.markdown);
  return report;
}

}  // namespace airsusp::experiments
