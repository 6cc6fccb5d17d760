#include "airsusp/experiments/frequency.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iterator>
#include <limits>
#include <mutex>
#include <numbers>
#include <optional>
#include <thread>

#include "airsusp/analysis/linear_loop.hpp"
#include "airsusp/control/controller_choice.hpp"
#include "airsusp/control/controller_registry.hpp"
#include "airsusp/experiments/worker_threads.hpp"
#include "airsusp/io/atomic_file.hpp"
#include "airsusp/io/controller_list.hpp"
#include "airsusp/io/figures.hpp"
#include "airsusp/io/number_text.hpp"
#include "airsusp/io/output_folder.hpp"
#include "airsusp/io/report_html.hpp"
#include "airsusp/io/scenario_file.hpp"
#include "airsusp/io/summary.hpp"
#include "airsusp/metrics/spectrum.hpp"
#include "airsusp/physics/road_profiles.hpp"
#include "elapsed.hpp"

namespace airsusp::experiments {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kMinPoints = 2;
constexpr int kMaxPoints = 2000;
constexpr int kMaxThreads = 4096;  ///< as sweep and robustness take
// A stepped sine lasts several of its periods on the output grid: 0.01 Hz is minutes a
// point, 500 Hz a handful of samples a period at the highest output rates.
constexpr double kLowestFrequency_Hz = 0.01;
constexpr double kHighestFrequency_Hz = 500.0;
constexpr double kLargestAmplitude_m = 0.5;  ///< a road amplitude; the linear response is read off small ones
constexpr int kMinSamplesPerPeriod = 64;
constexpr double kLeastOutputRate_Hz = 1000.0;

analysis::Transmissibility nan_transmissibility() {
  return {{kNaN, kNaN}, {kNaN, kNaN}, {kNaN, kNaN}};
}

/// One stepped-sine run: the plan of its time grid.
struct SinePlan {
  int samples_per_period = kMinSamplesPerPeriod;
  long settle_periods = 0;
  long measured_periods = 0;
};

SinePlan sine_plan(double frequency_Hz) {
  SinePlan p;
  p.samples_per_period = std::max(kMinSamplesPerPeriod,
                                  static_cast<int>(std::ceil(kLeastOutputRate_Hz / frequency_Hz)));
  p.settle_periods = static_cast<long>(std::ceil(kSettle_s * frequency_Hz - 1e-9));
  p.measured_periods = std::max<long>(
      kMinMeasuredPeriods, static_cast<long>(std::ceil(kMeasure_s * frequency_Hz - 1e-9)));
  return p;
}

struct SineOutcome {
  analysis::Transmissibility value = nan_transmissibility();
  std::string status = "ok";
};

SineOutcome stepped_sine(const sim::RunSetup& base, double frequency_Hz, double amplitude_m) {
  const SinePlan plan = sine_plan(frequency_Hz);
  sim::RunSetup setup = base;
  setup.road = std::make_shared<physics::SineRoad>(amplitude_m, frequency_Hz, 0.0,
                                                   std::numeric_limits<double>::infinity());
  setup.sample_rate_Hz = plan.samples_per_period * frequency_Hz;
  setup.duration_s =
      static_cast<double>(plan.settle_periods + plan.measured_periods) / frequency_Hz;
  const sim::RunResult r = sim::simulate(setup);
  SineOutcome out;
  if (r.status != sim::RunStatus::kOk) {
    out.status = fmt::format("{}: {}", sim::to_string(r.status), r.reason);
    return out;
  }
  const std::size_t first = static_cast<std::size_t>(plan.settle_periods) *
                            static_cast<std::size_t>(plan.samples_per_period);
  const std::size_t count = static_cast<std::size_t>(plan.measured_periods) *
                            static_cast<std::size_t>(plan.samples_per_period);
  if (r.trace.rows() < first + count) {
    out.status = "the run's trace is shorter than its measured window";
    return out;
  }
  const auto window = [&](const char* column) {
    return std::span<const double>(r.trace.column(column)).subspan(first, count);
  };
  const auto t = window("t_s");
  const std::complex<double> road = metrics::sine_component(window("road_m"), t, frequency_Hz);
  out.value.body_accel_m_s2_per_m =
      metrics::sine_component(window("body_accel_m_s2"), t, frequency_Hz) / road;
  out.value.travel_m_per_m = metrics::sine_component(window("travel_m"), t, frequency_Hz) / road;
  out.value.tyre_load_N_per_m =
      metrics::sine_component(window("tyre_force_N"), t, frequency_Hz) / road;
  return out;
}

/// The linear curve of one system, or why there is none.
struct LinearOutcome {
  std::vector<analysis::Transmissibility> values;
  std::string note;  ///< non-empty: no curve
};

LinearOutcome linear_curve(const FrequencySystem& system, const std::vector<double>& f) {
  LinearOutcome out;
  const sim::RunSetup& setup = system.setup;
  if (setup.system == sim::SuspensionSystem::kPassive) {
    for (double hz : f) out.values.push_back(analysis::passive_transmissibility(setup.passive, hz));
    return out;
  }
  if (!setup.ecu.sampled) {
    out.note = fmt::format(
        "{}: no linear curve: the loop is continuous (ecu.sampled: false, the thesis' law as the "
        "thesis ran it) and not linearisable here; set ecu.sampled: true or preset: realistic",
        system.label);
    return out;
  }
  analysis::LinearLoop loop;
  try {
    loop = analysis::linearise_loop(setup, analysis::ValveSide::kCharging);
  } catch (const analysis::LinearisationError& e) {
    out.note = fmt::format("{}: no linear curve: {}", system.label, e.what());
    return out;
  }
  const double radius = analysis::closed_loop_spectral_radius(loop);
  if (!(radius < 1.0)) {
    out.note = fmt::format(
        "{}: no linear curve: the linearised closed loop is unstable (largest |z| = {:.6f})",
        system.label, radius);
    return out;
  }
  const double nyquist = 0.5 * setup.ecu.sample_rate_Hz;
  for (double hz : f) {
    out.values.push_back(hz < nyquist ? analysis::loop_transmissibility(loop, setup.active.car, hz)
                                      : nan_transmissibility());
  }
  return out;
}

}  // namespace

const char* to_string(FrequencyMethod method) {
  switch (method) {
    case FrequencyMethod::kLinear:
      return "linear";
    case FrequencyMethod::kSimulation:
      return "simulation";
    case FrequencyMethod::kBoth:
      return "both";
  }
  return "both";
}

FrequencyMethod frequency_method_from(const std::string& name) {
  for (FrequencyMethod m :
       {FrequencyMethod::kLinear, FrequencyMethod::kSimulation, FrequencyMethod::kBoth}) {
    if (name == to_string(m)) return m;
  }
  throw FrequencyError(
      fmt::format("--method: value '{}' is not one of linear, simulation, both", name));
}

void validate_frequency_spec(const FrequencySpec& spec) {
  if (!std::isfinite(spec.f_min_Hz)) {
    throw FrequencyError(fmt::format(
        "--f-min: value {} Hz is not a finite number; accepted [0.01, 500) Hz", spec.f_min_Hz));
  }
  if (!(spec.f_min_Hz > 0.0)) {
    throw FrequencyError(
        fmt::format("--f-min: value {} Hz is not positive; accepted [0.01, 500) Hz", spec.f_min_Hz));
  }
  if (spec.f_min_Hz < kLowestFrequency_Hz || spec.f_min_Hz >= kHighestFrequency_Hz) {
    throw FrequencyError(fmt::format(
        "--f-min: value {} Hz is out of range; accepted [0.01, 500) Hz (a stepped sine runs for "
        "several of its periods)",
        spec.f_min_Hz));
  }
  if (!std::isfinite(spec.f_max_Hz)) {
    throw FrequencyError(
        fmt::format("--f-max: value {} Hz is not a finite number; accepted ({}, 500] Hz",
                    spec.f_max_Hz, spec.f_min_Hz));
  }
  if (!(spec.f_max_Hz > spec.f_min_Hz)) {
    throw FrequencyError(
        fmt::format("--f-max: value {} Hz is not above --f-min = {} Hz; accepted ({}, 500] Hz",
                    spec.f_max_Hz, spec.f_min_Hz, spec.f_min_Hz));
  }
  if (spec.f_max_Hz > kHighestFrequency_Hz) {
    throw FrequencyError(fmt::format(
        "--f-max: value {} Hz is out of range; accepted ({}, 500] Hz (a stepped sine runs for "
        "several of its periods)",
        spec.f_max_Hz, spec.f_min_Hz));
  }
  if (spec.points < kMinPoints || spec.points > kMaxPoints) {
    throw FrequencyError(fmt::format("--points: value {} is out of range; accepted [{}, {}]",
                                     spec.points, kMinPoints, kMaxPoints));
  }
  if (!std::isfinite(spec.amplitude_m)) {
    throw FrequencyError(fmt::format(
        "--amplitude-m: value {} m is not a finite number; accepted (0, 0.5] m", spec.amplitude_m));
  }
  if (!(spec.amplitude_m > 0.0)) {
    throw FrequencyError(fmt::format(
        "--amplitude-m: value {} m is not positive; accepted (0, 0.5] m", spec.amplitude_m));
  }
  if (spec.amplitude_m > 0.5) {
    throw FrequencyError(fmt::format(
        "--amplitude-m: value {} m is above 0.5 m; accepted (0, 0.5] m (a road amplitude; the "
        "linear response is read off small ones)",
        spec.amplitude_m));
  }
  if (spec.threads < 0 || spec.threads > kMaxThreads) {
    throw FrequencyError(fmt::format(
        "--threads: value {} is out of range; accepted [0, {}], 0 = every core", spec.threads,
        kMaxThreads));
  }
}

namespace {

/// The bounds of a number option: lo < v (or lo <= v when `lo_closed`), v <= hi.
struct Bounds {
  double lo;
  bool lo_closed;
  double hi;
};

/// A number option's text read whole and checked against its bounds, the text quoted as
/// typed in every refusal ("--f-min: value 1e400 Hz is not a finite number; accepted
/// [0.01, 500) Hz"): io::parse_number's plain decimals only (no hexadecimal), a value that
/// overflows or "inf"/"nan" called not finite. Throws FrequencyError.
double number_option(const std::string& option, const std::string& text, const char* unit,
                     const std::string& range, Bounds bounds) {
  const std::optional<double> v = io::parse_number(text, io::Infinity::kRejected);
  if (!v) {
    // Not a finite decimal: an infinity, a NaN or a decimal too large for a double is a
    // number that is not finite; anything else (hexadecimal, words, "") is not a number.
    std::string lower;
    for (const char c : text) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const bool hex = lower.find('x') != std::string::npos;
    char* end = nullptr;
    const double read = text.empty() || hex ? 0.0 : std::strtod(text.c_str(), &end);
    const bool whole = end != nullptr && end != text.c_str() && *end == '\0';
    if (whole && !std::isfinite(read)) {
      throw FrequencyError(fmt::format("{}: value {} {} is not a finite number; accepted {} {}",
                                       option, text, unit, range, unit));
    }
    throw FrequencyError(
        fmt::format("{}: value '{}' is not a number; accepted {} {}", option, text, range, unit));
  }
  const bool above_lo = bounds.lo_closed ? *v >= bounds.lo : *v > bounds.lo;
  if (!above_lo || *v > bounds.hi) {
    throw FrequencyError(fmt::format("{}: value {} {} is out of range; accepted {} {}", option,
                                     text, unit, range, unit));
  }
  return *v;
}

/// A whole-number option's text: digits with an optional sign, in [lo, hi] (hi < 0: no
/// upper bound); throws FrequencyError "--points: value 1e9 is not a whole number in [2, 2000]".
int whole_option(const std::string& option, const std::string& text, int lo, int hi,
                 const std::string& range) {
  long long v = 0;
  const char* first = text.data() + (!text.empty() && text[0] == '+' ? 1 : 0);
  const char* last = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(first, last, v);
  const bool whole = !text.empty() && ec != std::errc::invalid_argument && ptr == last;
  if (!whole) {
    throw FrequencyError(
        fmt::format("{}: value {} is not a whole number in {}", option, text, range));
  }
  if (ec == std::errc::result_out_of_range || v < lo || (hi >= 0 && v > hi)) {
    throw FrequencyError(
        fmt::format("{}: value {} is out of range; accepted {}", option, text, range));
  }
  return static_cast<int>(v);
}

}  // namespace

FrequencySpec parse_frequency_spec(const FrequencySpecText& text, FrequencyMethod method) {
  FrequencySpec spec;
  spec.method = method;
  spec.f_min_Hz = number_option("--f-min", text.f_min_Hz, "Hz", "[0.01, 500)",
                                {kLowestFrequency_Hz, true, std::nextafter(kHighestFrequency_Hz, 0.0)});
  spec.f_max_Hz = number_option("--f-max", text.f_max_Hz, "Hz",
                                fmt::format("({}, 500]", io::number_text(spec.f_min_Hz)),
                                {spec.f_min_Hz, false, kHighestFrequency_Hz});
  spec.points = whole_option("--points", text.points, kMinPoints, kMaxPoints,
                             fmt::format("[{}, {}]", kMinPoints, kMaxPoints));
  spec.amplitude_m = number_option("--amplitude-m", text.amplitude_m, "m", "(0, 0.5]",
                                   {0.0, false, kLargestAmplitude_m});
  spec.threads = whole_option("--threads", text.threads, 0, kMaxThreads, "[0, 4096], 0 = every core");
  validate_frequency_spec(spec);
  return spec;
}

const char* to_string(ResonanceEdge edge) {
  switch (edge) {
    case ResonanceEdge::kNone:
      return "";
    case ResonanceEdge::kGridLowerEnd:
      return "grid_lower_end";
    case ResonanceEdge::kGridUpperEnd:
      return "grid_upper_end";
    case ResonanceEdge::kSplit:
      return "split";
  }
  return "";
}

namespace {

/// The largest finite `score` among the grid points [first, last) (a band) and whether it is
/// a peak: a lower finite score on each side on the whole grid.
Resonance band_resonance(const std::vector<double>& f, const std::vector<double>& score,
                         const std::vector<double>& gain, std::size_t first, std::size_t last) {
  Resonance r;
  std::size_t best = std::string::npos;
  for (std::size_t i = first; i < last; ++i) {
    if (!std::isfinite(score[i])) continue;
    if (best == std::string::npos || score[i] > score[best]) best = i;
  }
  if (best == std::string::npos) return r;
  r.any = true;
  r.largest_at_Hz = f[best];
  r.gain = gain[best];
  r.band_lo_Hz = f[first];
  r.band_hi_Hz = f[last - 1];
  const auto lower = [&](std::size_t i) {
    return std::isfinite(score[i]) && score[i] < score[best];
  };
  if (best == 0) {
    r.edge = ResonanceEdge::kGridLowerEnd;
  } else if (best + 1 == f.size()) {
    r.edge = ResonanceEdge::kGridUpperEnd;
  } else if (!lower(best - 1) || !lower(best + 1)) {
    r.edge = ResonanceEdge::kSplit;  // inside a band its neighbours are lower: the band's edge
  }
  r.found = r.edge == ResonanceEdge::kNone;
  return r;
}

}  // namespace

CurveResonances resonances_of(const FrequencyStudy& study, const FrequencyCurve& c) {
  const std::vector<double>& f = study.frequency_Hz;
  std::vector<double> body(f.size()), accel(f.size()), tyre(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double omega = 2.0 * kPi * f[i];
    accel[i] = std::abs(c.values[i].body_accel_m_s2_per_m);
    body[i] = accel[i] / (omega * omega);
    tyre[i] = std::abs(c.values[i].tyre_load_N_per_m);
  }
  const auto split =
      static_cast<std::size_t>(std::lower_bound(f.begin(), f.end(), study.split_Hz) - f.begin());
  CurveResonances r;
  if (split > 0) r.body = band_resonance(f, body, accel, 0, split);
  if (split < f.size()) r.wheel_hop = band_resonance(f, tyre, tyre, split, f.size());
  return r;
}

std::vector<double> study_frequencies(const FrequencySpec& spec) {
  std::vector<double> f =
      analysis::log_spaced_frequencies(spec.f_min_Hz, spec.f_max_Hz, spec.points);
  for (double hz : kTableFrequencies_Hz) {
    if (hz < spec.f_min_Hz || hz > spec.f_max_Hz) continue;
    const bool present =
        std::any_of(f.begin(), f.end(), [&](double g) { return std::fabs(g - hz) <= 1e-12 * hz; });
    if (!present) f.push_back(hz);
  }
  std::sort(f.begin(), f.end());
  return f;
}

std::vector<FrequencySystem> frequency_systems(const io::Scenario& scenario,
                                               const std::vector<io::Scenario>& controllers) {
  std::vector<FrequencySystem> systems;
  systems.push_back({"passive", scenario.setup_for(sim::SuspensionSystem::kPassive)});
  for (const io::Scenario& s : controllers) {
    systems.push_back({s.setup.controller.type, s.setup_for(sim::SuspensionSystem::kActive)});
  }
  return systems;
}

FrequencyStudy run_frequency_study(const std::string& title,
                                   const std::vector<FrequencySystem>& systems,
                                   const FrequencySpec& spec, const FrequencyProgressFn& progress) {
  validate_frequency_spec(spec);
  FrequencyStudy study;
  study.title = title;
  study.amplitude_m = spec.amplitude_m;
  study.frequency_Hz = study_frequencies(spec);
  const std::vector<double>& f = study.frequency_Hz;
  // Between the body's and the wheel's undamped frequencies of the passive car (geometric
  // mean): √(K Kt/(K + Kt)/Mb) and √((K + Kt)/Mus), over 2π.
  if (!systems.empty()) {
    const physics::PassivePlantParams& p = systems.front().setup.passive;
    const double k = p.spring_stiffness_N_m;
    const double kt = p.car.tyre_stiffness_N_m;
    const double body = std::sqrt(k * kt / (k + kt) / p.car.sprung_mass_kg) / (2.0 * kPi);
    const double wheel = std::sqrt((k + kt) / p.car.unsprung_mass_kg) / (2.0 * kPi);
    study.split_Hz = std::sqrt(body * wheel);
  }
  const bool linear = spec.method != FrequencyMethod::kSimulation;
  const bool simulation = spec.method != FrequencyMethod::kLinear;

  // The simulated runs, each result at its own index.
  const int total = simulation ? static_cast<int>(systems.size() * f.size()) : 0;
  std::vector<SineOutcome> outcomes(static_cast<std::size_t>(total));
  const auto start = std::chrono::steady_clock::now();
  if (total > 0) {
    std::atomic<int> next{0};
    std::atomic<int> done{0};
    std::mutex progress_mutex;
    auto work = [&] {
      for (int i = next++; i < total; i = next++) {
        const FrequencySystem& system = systems[static_cast<std::size_t>(i) / f.size()];
        const double hz = f[static_cast<std::size_t>(i) % f.size()];
        outcomes[static_cast<std::size_t>(i)] = stepped_sine(system.setup, hz, spec.amplitude_m);
        const int finished = ++done;
        if (progress) {
          const std::lock_guard lock(progress_mutex);
          progress(finished, total);
        }
      }
    };
    study.threads = worker_thread_count(spec.threads, static_cast<std::uint64_t>(total));
    std::vector<std::thread> pool = start_worker_threads(study.threads - 1, work);
    study.threads = static_cast<int>(pool.size()) + 1;
    work();
    for (auto& t : pool) t.join();
  }
  study.runs = total;
  study.seconds = seconds_since(start);

  for (std::size_t s = 0; s < systems.size(); ++s) {
    if (linear) {
      LinearOutcome l = linear_curve(systems[s], f);
      if (l.note.empty()) {
        study.curves.push_back({systems[s].label, "linear", std::move(l.values),
                                std::vector<std::string>(f.size(), "ok")});
      } else {
        study.notes.push_back(std::move(l.note));
      }
    }
    if (simulation) {
      FrequencyCurve c{systems[s].label, "simulation", {}, {}};
      for (std::size_t i = 0; i < f.size(); ++i) {
        const SineOutcome& o = outcomes[s * f.size() + i];
        c.values.push_back(o.value);
        c.status.push_back(o.status);
      }
      study.curves.push_back(std::move(c));
    }
  }
  return study;
}

std::vector<FrequencySystem> frequency_plan(const FrequencyOptions& options) {
  validate_frequency_spec(options.spec);
  std::vector<io::Override> sets;
  for (const auto& o : options.overrides) sets.push_back(io::parse_override(o));
  // The study runs the passive car and the controllers' active loops whatever the file's
  // `systems`: loaded as both, so that what holds for either (solver.max_order applying to
  // the method each one integrates with) is checked for both.
  sets.push_back({"systems", "both"});
  const io::Scenario scenario = io::load_scenario_file(options.scenario_file, sets);
  std::vector<std::string> names;  // "passive" is always drawn: dropped from the list
  try {
    names = io::checked_controllers(options.controllers, io::PassiveInList::kDropped);
  } catch (const std::invalid_argument& e) {
    throw FrequencyError(e.what());
  }
  std::vector<io::Scenario> controllers;
  if (options.controllers.empty()) {
    controllers.push_back(scenario);
  }
  for (const std::string& c : names) {
    std::vector<io::Override> with = sets;
    with.push_back({"controller.type", c});
    try {
      controllers.push_back(io::load_scenario_file(options.scenario_file, with));
    } catch (const io::ScenarioError& e) {
      throw FrequencyError(fmt::format("--controllers {}: {}", c, e.what()));
    }
  }
  return frequency_systems(scenario, controllers);
}

// ---------------------------------------------------------------------------------------
// Outputs.

}  // namespace airsusp::experiments
