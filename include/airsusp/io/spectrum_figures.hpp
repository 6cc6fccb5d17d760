#pragma once
/// Power spectra of a scenario's runs as figures: Welch PSDs (metrics/spectrum.hpp) of the
/// body acceleration, the suspension travel and the dynamic tyre load, every run a curve.

#include <string>
#include <vector>

#include "airsusp/io/figures.hpp"
#include "airsusp/io/run_figures.hpp"

namespace airsusp::io {

/// Appends to `figures` `<scenario_name>_psd_{body_accel,travel,tyre_load}.svg`: the
/// one-sided PSD in dB (10 log10 of (m/s²)²/Hz, m²/Hz and N²/Hz) over a logarithmic
/// frequency axis from the first bin above 0 Hz to the Nyquist frequency, a curve per run in
/// the order of `runs`, with the default segment length (default_segment_samples: 1024
/// samples at 1 kHz, 0.98 Hz apart). Reads each run's CSV (it must be written already) and
/// writes the spectra beside it as `<run CSV stem>_psd.csv` (frequency_Hz, then per quantity
/// `<column>_psd` in SI units and `<column>_psd_dB`), atomically. A run whose CSV is not there or holds too few rows is
/// left out; with none left, no figures.
void append_spectrum_figures(const std::string& scenario_name, const std::vector<RunCsv>& runs,
                             std::vector<Figure>& figures);

}  // namespace airsusp::io
