// frequency.md, frequency.csv, the figures and the page of `airsusp frequency`.
#include "airsusp/experiments/frequency.hpp"

#include <fmt/format.h>

#include <cmath>
#include <complex>
#include <iterator>
#include <limits>
#include <numbers>

#include "airsusp/io/atomic_file.hpp"
#include "airsusp/io/figures.hpp"
#include "airsusp/io/output_folder.hpp"
#include "airsusp/io/report_html.hpp"
#include "airsusp/io/summary.hpp"

namespace airsusp::experiments {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// One quantity of the study: how its value is read and shown.
struct Quantity {
  const char* key;    ///< in file and column names
  const char* title;  ///< in titles
  const char* unit;   ///< of the transmissibility
  std::complex<double> analysis::Transmissibility::*value;
};

constexpr Quantity kQuantities[] = {
    {"body_accel", "body acceleration", "(m/s^2)/m",
     &analysis::Transmissibility::body_accel_m_s2_per_m},
    {"travel", "suspension travel", "m/m", &analysis::Transmissibility::travel_m_per_m},
    {"tyre_load", "dynamic tyre load", "N/m", &analysis::Transmissibility::tyre_load_N_per_m},
};

/// The units in column names: (m/s²)/m as m_s2_per_m.
const char* column_unit(const Quantity& q) {
  const std::string key = q.key;
  if (key == "body_accel") return "m_s2_per_m";
  if (key == "travel") return "m_per_m";
  return "N_per_m";
}

double phase_deg(std::complex<double> h) { return std::arg(h) * 180.0 / kPi; }

std::string number(double v) { return std::isfinite(v) ? fmt::format("{:.9g}", v) : "NaN"; }

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string fixed(double v, int digits) {
  return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : std::string("–");
}

/// Significant digits for a table.
std::string sig(double v) { return std::isfinite(v) ? fmt::format("{:.4g}", v) : "–"; }

std::size_t index_of(const std::vector<double>& f, double hz) {
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (std::fabs(f[i] - hz) <= 1e-12 * hz) return i;
  }
  return std::string::npos;
}

/// The grid's text of a resonance for the tables: its frequency [Hz] when found, else where
/// the band's largest value lies.
std::string resonance_text(const Resonance& r) {
  if (!r.any) return "–";
  switch (r.edge) {
    case ResonanceEdge::kNone:
      return fixed(r.largest_at_Hz, 2);
    case ResonanceEdge::kGridLowerEnd:
      return fmt::format("≤ {:.2f} (at the grid's lower end)", r.largest_at_Hz);
    case ResonanceEdge::kGridUpperEnd:
      return fmt::format("≥ {:.2f} (at the grid's upper end)", r.largest_at_Hz);
    case ResonanceEdge::kSplit:
      break;
  }
  return fmt::format("no peak inside {:.2f}–{:.2f} Hz (largest at {:.2f})", r.band_lo_Hz,
                     r.band_hi_Hz, r.largest_at_Hz);
}

std::string frequency_csv(const FrequencyStudy& study) {
  std::string out = "system,method,frequency_Hz";
  for (const Quantity& q : kQuantities) {
    out += fmt::format(",{}_gain_{},{}_phase_deg", q.key, column_unit(q), q.key);
  }
  out += ",status\n";
  for (const FrequencyCurve& c : study.curves) {
    for (std::size_t i = 0; i < study.frequency_Hz.size(); ++i) {
      out += fmt::format("{},{},{}", csv_field(c.system), c.method, number(study.frequency_Hz[i]));
      for (const Quantity& q : kQuantities) {
        const std::complex<double> h = c.values[i].*q.value;
        out += fmt::format(",{},{}", number(std::abs(h)), number(phase_deg(h)));
      }
      fmt::format_to(std::back_inserter(out), ",{}\n", csv_field(c.status[i]));
    }
  }
  return out;
}

/// The tables of frequency.md and of the page: resonances, then each quantity at the
/// table's frequencies.
std::vector<io::ReportTable> frequency_tables(const FrequencyStudy& study) {
  std::vector<io::ReportTable> tables;
  io::ReportTable peaks;
  peaks.caption = fmt::format(
      "Resonances on the grid: the body's, the largest body displacement |H_a|/ω² below "
      "{:.2f} Hz; the wheel hop, the largest dynamic tyre load above it",
      study.split_Hz);
  peaks.header = {"system",         "method",
                  "body [Hz]",      "body accel. gain there [(m/s²)/m]",
                  "wheel hop [Hz]", "tyre load gain there [N/m]"};
  for (const FrequencyCurve& c : study.curves) {
    const CurveResonances r = resonances_of(study, c);
    const auto gain = [](const Resonance& x) { return x.any ? sig(x.gain) : sig(kNaN); };
    peaks.rows.push_back({c.system, c.method, resonance_text(r.body), gain(r.body),
                          resonance_text(r.wheel_hop), gain(r.wheel_hop)});
  }
  tables.push_back(std::move(peaks));
  std::vector<double> at;
  for (double hz : kTableFrequencies_Hz) {
    if (index_of(study.frequency_Hz, hz) != std::string::npos) at.push_back(hz);
  }
  if (at.empty()) return tables;
  for (const Quantity& q : kQuantities) {
    io::ReportTable t;
    t.caption = fmt::format("{}: gain [{}] and phase [deg]", q.title, q.unit);
    t.header = {"system", "method"};
    for (double hz : at) t.header.push_back(fmt::format("{:g} Hz", hz));
    for (const FrequencyCurve& c : study.curves) {
      std::vector<std::string> row = {c.system, c.method};
      for (double hz : at) {
        const std::complex<double> h = c.values[index_of(study.frequency_Hz, hz)].*q.value;
        row.push_back(std::isfinite(std::abs(h))
                          ? fmt::format("{} ∠{:.1f}°", sig(std::abs(h)), phase_deg(h))
                          : std::string("–"));
      }
      t.rows.push_back(std::move(row));
    }
    tables.push_back(std::move(t));
  }
  return tables;
}

std::string lead_paragraph(const FrequencyStudy& study) {
  return fmt::format(
      "Transmissibility from the road height to the body acceleration [(m/s²)/m], the "
      "suspension travel [m/m] and the dynamic tyre load [N/m], {} frequencies from {:g} to "
      "{:g} Hz. linear: the loop linearised about static equilibrium; simulation: stepped "
      "sines of {:g} mm on the nonlinear model, settled for at least {:g} s and measured over "
      "whole periods lasting at least {:g} s ({} runs).",
      study.frequency_Hz.size(), study.frequency_Hz.front(), study.frequency_Hz.back(),
      study.amplitude_m * 1e3, kSettle_s, kMeasure_s, study.runs);
}

std::string unwrap_data(const FrequencyStudy& study, const FrequencyCurve& c) {
  std::string out = "frequency_Hz";
  for (const Quantity& q : kQuantities)
    out += fmt::format(",{}_gain_dB,{}_phase_deg", q.key, q.key);
  out += "\n";
  double previous[std::size(kQuantities)];
  bool started[std::size(kQuantities)] = {};
  for (std::size_t i = 0; i < study.frequency_Hz.size(); ++i) {
    out += number(study.frequency_Hz[i]);
    for (std::size_t k = 0; k < std::size(kQuantities); ++k) {
      const std::complex<double> h = c.values[i].*kQuantities[k].value;
      double phase = phase_deg(h);
      if (std::isfinite(phase) && started[k]) {
        // The branch nearest the previous point: a continuous curve.
        phase -= 360.0 * std::round((phase - previous[k]) / 360.0);
      }
      if (std::isfinite(phase)) {
        previous[k] = phase;
        started[k] = true;
      }
      out += fmt::format(",{},{}", number(20.0 * std::log10(std::abs(h))), number(phase));
    }
    out += "\n";
  }
  return out;
}

}  // namespace

FrequencyOutputs write_frequency_outputs(const FrequencyStudy& study,
                                         const std::filesystem::path& out_dir, bool figures,
                                         const io::Provenance& provenance) {
  // What an earlier command wrote here and this one does not is removed (the manifest).
  io::OutputFolder outputs(out_dir);
  io::write_file_atomically(outputs.file("frequency.csv"), frequency_csv(study));
  const std::vector<io::ReportTable> tables = frequency_tables(study);
  FrequencyOutputs out;
  std::string md = fmt::format("# Frequency response: {}\n\n{}\n\n{}\n\n", study.title,
                               io::provenance_sentence(provenance), lead_paragraph(study));
  for (const std::string& note : study.notes) md += "Note: " + note + ".\n\n";
  for (const io::ReportTable& t : tables) md += io::markdown_table(t, io::CaptionStyle::kBold) + "\n";
  out.markdown = md;
  io::write_file_atomically(outputs.file("frequency.md"), md);

  if (figures && !study.curves.empty()) {
    const std::filesystem::path folder = out_dir / "figures";
    std::filesystem::create_directories(folder);
    std::vector<io::Figure> list;
    for (const Quantity& q : kQuantities) {
      for (const bool gain : {true, false}) {
        io::Figure fig;
        fig.file_name = fmt::format("frequency_{}_{}.svg", q.key, gain ? "gain" : "phase");
        fig.title = fmt::format("{} - {} over road height, {}", study.title, q.title,
                                gain ? "gain" : "phase");
        fig.x_label = "frequency [Hz]";
        fig.y_label = gain ? fmt::format("gain [dB re 1 {}]", q.unit) : "phase [deg]";
        fig.log_x = true;
        list.push_back(std::move(fig));
      }
    }
    for (std::size_t c = 0; c < study.curves.size(); ++c) {
      const FrequencyCurve& curve = study.curves[c];
      const std::filesystem::path data =
          outputs.file(fmt::format("figures/frequency_{}_{}.csv", curve.system, curve.method));
      io::write_file_atomically(data, unwrap_data(study, curve));
      for (std::size_t k = 0; k < std::size(kQuantities); ++k) {
        for (int g = 0; g < 2; ++g) {
          io::Series s;
          s.label = curve.system + " " + curve.method;
          s.csv = data;
          s.x_column = 1;
          s.y_column = 2 + 2 * static_cast<int>(k) + g;
          s.points = curve.method == "simulation";
          list[2 * k + static_cast<std::size_t>(g)].series.push_back(s);
        }
      }
    }
    io::render_figures(list, folder);
    for (const auto& f : list) {
      out.figure_files.push_back("figures/" + f.file_name);
      outputs.file(out.figure_files.back());
    }
  }

  io::ReportSection section;
  section.id = "frequency";
  section.heading = "Frequency response";
  section.paragraphs.push_back(lead_paragraph(study));
  for (const std::string& note : study.notes) section.paragraphs.push_back("Note: " + note + ".");
  section.tables = tables;
  for (const std::string& file : out.figure_files) section.figures.push_back({file, file});
  io::ReportOptions report;
  report.lead_sections.push_back(std::move(section));
  report.run_tables = false;
  report.provenance = provenance;
  io::write_index_html(out_dir, "airsusp frequency response: " + study.title, {}, {}, report);
  outputs.file("index.html");
  outputs.file("scenario.resolved.yaml");  // written beside them by the command
  outputs.commit();
  return out;
}

}  // namespace airsusp::experiments
