#pragma once
/// `airsusp frequency`: the transmissibility of body acceleration, suspension travel and
/// dynamic tyre load over road height, for the passive car and each controller, from the
/// linearised loop and from stepped-sine runs of the nonlinear model (docs/frequency.md).
///
/// Frequencies: `points` spaced evenly in log f from f_min to f_max, and 1, 2, 5 and 10 Hz
/// where they lie inside (the table's frequencies), ascending.
///
/// Linear method: analysis::passive_transmissibility for the passive car; for an active
/// set-up, its sampled loop linearised on the valve's charging side (linear_loop.hpp) and
/// analysis::loop_transmissibility. A continuous loop (ecu.sampled: false), a loop that
/// cannot be linearised and an unstable closed loop give no linear curve, and a note.
///
/// Simulation method (stepped sine): per frequency f one run of the nonlinear model on the
/// road r = a sin(2π f t) from t = 0, output at M f with M = max(64, ⌈1000 Hz / f⌉) samples
/// a period; it settles for the whole periods that last at least kSettle_s and is measured
/// over the whole periods that last at least kMeasure_s (at least kMinMeasuredPeriods).
/// Each quantity's complex amplitude c_q (metrics::sine_component) over the road's c_r gives
/// H_q = c_q / c_r. Runs go on `threads` threads; each result lands at its own index, so the
/// outputs do not depend on the thread count.

#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "airsusp/analysis/frequency_response.hpp"
#include "airsusp/io/provenance.hpp"
#include "airsusp/io/scenario.hpp"

namespace airsusp::experiments {

/// Bad options of a frequency study; what() is the whole message for the user.
class FrequencyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class FrequencyMethod { kLinear, kSimulation, kBoth };
const char* to_string(FrequencyMethod method);
/// "linear", "simulation" or "both"; throws FrequencyError otherwise.
FrequencyMethod frequency_method_from(const std::string& name);

inline constexpr double kSettle_s = 8.0;         ///< least settling time of a stepped sine
inline constexpr double kMeasure_s = 4.0;        ///< least measured time
inline constexpr int kMinMeasuredPeriods = 4;    ///< least measured periods
inline constexpr double kTableFrequencies_Hz[] = {1.0, 2.0, 5.0, 10.0};

/// The grid and the runs.
struct FrequencySpec {
  double f_min_Hz = 0.5;
  double f_max_Hz = 20.0;
  int points = 40;  ///< [2, 2000]
  FrequencyMethod method = FrequencyMethod::kBoth;
  double amplitude_m = 1.0e-3;  ///< road amplitude a of the stepped sines, > 0
  int threads = 0;              ///< 0: every core
};

/// Checks the ranges above; throws FrequencyError naming the option, value, range and unit
/// (a NaN or infinite frequency or amplitude "is not a finite number").
void validate_frequency_spec(const FrequencySpec& spec);

/// The numeric options of `airsusp frequency` as typed on the command line.
struct FrequencySpecText {
  std::string f_min_Hz = "0.5";
  std::string f_max_Hz = "20";
  std::string points = "40";
  std::string amplitude_m = "0.001";
  std::string threads = "0";
};

/// Reads the options' text into a spec (method left as given) and validates it; throws
/// FrequencyError: "--points: value 1e9 is not a whole number in [2, 2000]",
/// "--f-min: value abc Hz is not a number; accepted (0, inf) Hz", or validate_frequency_spec's.
FrequencySpec parse_frequency_spec(const FrequencySpecText& text,
                                   FrequencyMethod method = FrequencyMethod::kBoth);

/// The frequencies of a study (see above).
std::vector<double> study_frequencies(const FrequencySpec& spec);

/// One system of a study: "passive" or a controller's name, and the set-up of its runs.
struct FrequencySystem {
  std::string label;
  sim::RunSetup setup;
};

/// The passive car of `scenario`, then the active set-up of each controller scenario (the
/// scenario loaded with controller.type set, its controller designed from its design model).
std::vector<FrequencySystem> frequency_systems(const io::Scenario& scenario,
                                               const std::vector<io::Scenario>& controllers);

/// One curve: a system by one method, a value per study frequency (NaN where none).
struct FrequencyCurve {
  std::string system;
  std::string method;  ///< "linear" or "simulation"
  std::vector<analysis::Transmissibility> values;
  std::vector<std::string> status;  ///< per frequency: "ok", or how the run ended
};

struct FrequencyStudy {
  std::string title;  ///< the scenario's name
  std::vector<double> frequency_Hz;
  std::vector<FrequencyCurve> curves;  ///< per system: linear, then simulation
  std::vector<std::string> notes;      ///< curves left out and why, in system order
  double amplitude_m = 0.0;
  double split_Hz = 0.0;  ///< between the body and the wheel-hop resonance (see md)
  int runs = 0;           ///< simulated
  double seconds = 0.0;   ///< wall time of the runs
  int threads = 1;
};

/// A resonance looked for in one band of the grid: the largest value of a quantity there, and
/// whether it is a peak. It is one (`found`) when a grid point on each side of it is lower;
/// the largest value at the grid's first or last point, or at the band's edge next to the
/// other band with a higher point beyond, is not a resonance found: `edge` says where it lies.
enum class ResonanceEdge { kNone, kGridLowerEnd, kGridUpperEnd, kSplit };
const char* to_string(ResonanceEdge edge);  ///< "", "grid_lower_end", "grid_upper_end", "split"

struct Resonance {
  bool found = false;
  bool any = false;                  ///< false: no finite value in the band
  double largest_at_Hz = 0.0;        ///< where the band's largest value lies (found or not)
  double gain = 0.0;                 ///< the reported quantity's gain there
  ResonanceEdge edge = ResonanceEdge::kNone;  ///< where it lies when not found
  double band_lo_Hz = 0.0, band_hi_Hz = 0.0;  ///< the band's first and last grid points
};

/// The body resonance (the largest body displacement |H_a|/ω² below split_Hz, gain of the
/// body acceleration) and the wheel hop (the largest |H_F| from split_Hz on, its gain).
struct CurveResonances {
  Resonance body, wheel_hop;
};
CurveResonances resonances_of(const FrequencyStudy& study, const FrequencyCurve& curve);

/// Called after each simulated run with (done, total).
using FrequencyProgressFn = std::function<void(int done, int total)>;

/// Computes the curves; throws FrequencyError for a bad spec.
FrequencyStudy run_frequency_study(const std::string& title,
                                   const std::vector<FrequencySystem>& systems,
                                   const FrequencySpec& spec,
                                   const FrequencyProgressFn& progress = {});

/// What `airsusp frequency` reads.
struct FrequencyOptions {
  std::filesystem::path scenario_file;
  std::vector<std::string> overrides;    ///< --set
  std::vector<std::string> controllers;  ///< controller.type values; empty: the scenario's own
  FrequencySpec spec;
  std::filesystem::path out_dir = "frequency";
  bool figures = true;
};

/// Loads the scenario and one per controller and checks the spec: everything that can be
/// refused is refused here (FrequencyError, io::ScenarioError), before anything is written.
std::vector<FrequencySystem> frequency_plan(const FrequencyOptions& options);

/// The outputs written by write_frequency_outputs, relative to the output folder.
struct FrequencyOutputs {
  std::string markdown;  ///< frequency.md
  std::vector<std::string> figure_files;
};

/// frequency.csv, frequency.md, index.html and (with `figures`) figures/frequency_*.svg and
/// their data into `out_dir` (created when missing), each file atomically.
FrequencyOutputs write_frequency_outputs(const FrequencyStudy& study,
                                         const std::filesystem::path& out_dir, bool figures,
                                         const io::Provenance& provenance = {});

}  // namespace airsusp::experiments
