#include "airsusp/io/spectrum_figures.hpp"

#include <fmt/format.h>

#include <algorithm>

#include <cmath>
#include <filesystem>
#include <optional>

#include "airsusp/io/atomic_file.hpp"
#include "airsusp/io/profile_csv.hpp"
#include "airsusp/metrics/spectrum.hpp"

namespace airsusp::io {

namespace {

/// One quantity: its trace column and how it is shown.
struct Quantity {
  const char* suffix;  ///< of the figure's file name
  const char* title;
  const char* column;  ///< in sim::trace_columns
  const char* unit;    ///< of the density
};

constexpr Quantity kQuantities[] = {
    {"psd_body_accel", "PSD of the body acceleration", "body_accel_m_s2", "(m/s^2)^2/Hz"},
    {"psd_travel", "PSD of the suspension travel", "travel_m", "m^2/Hz"},
    {"psd_tyre_load", "PSD of the dynamic tyre load", "tyre_force_N", "N^2/Hz"},
};

/// The spectra of one run, or none when its CSV cannot give them.
std::optional<std::vector<metrics::PowerSpectrum>> run_spectra(const RunCsv& run) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(run.csv, ec)) return std::nullopt;
  std::vector<metrics::PowerSpectrum> out;
  try {
    for (const Quantity& q : kQuantities) {
      const ProfileTable table = read_profile_csv(run.csv, "t_s", q.column);
      if (table.x.size() < 16) return std::nullopt;
      const double rate =
          static_cast<double>(table.x.size() - 1) / (table.x.back() - table.x.front());
      out.push_back(metrics::welch_psd(table.y, rate));
    }
  } catch (const std::exception&) {
    return std::nullopt;  // a run cut short with no usable record
  }
  return out;
}

std::string spectra_csv(const std::vector<metrics::PowerSpectrum>& spectra) {
  std::string out = "frequency_Hz";
  for (const Quantity& q : kQuantities) out += fmt::format(",{}_psd,{}_psd_dB", q.column, q.column);
  out += "\n";
  const metrics::PowerSpectrum& first = spectra.front();
  for (std::size_t k = 1; k < first.frequency_Hz.size(); ++k) {
    out += fmt::format("{:.9g}", first.frequency_Hz[k]);
    for (const auto& s : spectra) {
      const double density = s.density[k];
      out += density > 0.0 ? fmt::format(",{:.9g},{:.6f}", density, 10.0 * std::log10(density))
                           : fmt::format(",{:.9g},NaN", density);
    }
    out += "\n";
  }
  return out;
}

}  // namespace

void append_spectrum_figures(const std::string& scenario_name, const std::vector<RunCsv>& runs,
                             std::vector<Figure>& figures) {
  std::vector<Figure> list;
  for (const Quantity& q : kQuantities) {
    Figure f;
    f.file_name = scenario_name + "_" + q.suffix + ".svg";
    f.title = scenario_name + " - " + q.title + " (Welch, Hann, 50 % overlap)";
    f.x_label = "frequency [Hz]";
    f.y_label = fmt::format("PSD [dB re 1 {}]", q.unit);
    f.log_x = true;
    list.push_back(std::move(f));
  }
  for (const RunCsv& run : runs) {
    const auto spectra = run_spectra(run);
    if (!spectra) continue;
    std::filesystem::path data = run.csv;
    data.replace_filename(run.csv.stem().string() + "_psd.csv");
    bool drawn = false;
    for (std::size_t i = 0; i < std::size(kQuantities); ++i) {
      // A signal that never moved (a run that ended before its road began) has no spectrum
      // to draw on a dB scale.
      const auto& density = (*spectra)[i].density;
      if (density.size() < 2 ||
          std::none_of(density.begin() + 1, density.end(), [](double d) { return d > 0.0; })) {
        continue;
      }
      Series s;
      // A run that ended early has the spectrum of what it ran: its legend says how long.
      s.label = run.end_status == "ok"
                    ? run.label
                    : fmt::format("{} (to {:.3f} s: {})", run.label, run.t_end_s, run.end_status);
      s.csv = data;
      s.x_column = 1;
      s.y_column = 2 * static_cast<int>(i) + 3;  // the dB column
      list[i].series.push_back(std::move(s));
      drawn = true;
    }
    // Written only when a figure draws it, so that it is one of the figures' outputs.
    if (drawn) write_file_atomically(data, spectra_csv(*spectra));
  }
  for (Figure& f : list) {
    if (!f.series.empty()) figures.push_back(std::move(f));
  }
}

}  // namespace airsusp::io
