#include "airsusp/metrics/run_metrics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <span>
#include <stdexcept>

#include "airsusp/metrics/command_activity.hpp"
#include "airsusp/metrics/high_pass.hpp"
#include "airsusp/metrics/iso2631.hpp"
#include "airsusp/physics/quarter_car.hpp"

namespace airsusp::metrics {

namespace {

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}

/// RMS of a sampled signal over its time span, by the trapezoidal rule on x².
double rms(std::span<const double> t, std::span<const double> x) {
  if (t.size() < 2) return x.empty() ? 0.0 : std::fabs(x.front());
  double integral = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    integral += 0.5 * (x[i] * x[i] + x[i - 1] * x[i - 1]) * (t[i] - t[i - 1]);
  }
  const double span = t.back() - t.front();
  return span > 0.0 ? std::sqrt(integral / span) : 0.0;
}

/// The air through the valve by path and direction (RunMetrics' air_mass_* figures) [kg].
struct AirMasses {
  double from_supply = 0.0;
  double returned_to_supply = 0.0;
  double vented = 0.0;
  double from_atmosphere = 0.0;
};

/// The path an opening connects: +1 the supply (valve_V > 0), −1 the atmosphere (< 0); a
/// closed valve (0, where no air flows, or a trace without the column) counts as the path a
/// flow of that direction takes when opened: into the spring from the supply, out of it to
/// the atmosphere.
int valve_path(double valve_V, double flow_kg_s) {
  if (valve_V > 0.0) return 1;
  if (valve_V < 0.0) return -1;
  return flow_kg_s > 0.0 ? 1 : -1;
}

/// ∫ ṁ dt split by path and direction, on the linear interpolant of (t, ṁ): where the flow
/// keeps its sign over an interval, the trapezoidal rule (its two halves to the paths of
/// their ends when the path changes within it); where it changes sign, the positive and the
/// negative triangle, each to the path of the end it lies at.
AirMasses air_masses(std::span<const double> t, std::span<const double> flow,
                     std::span<const double> valve) {
  AirMasses m;
  const auto bucket = [&](int path, bool into_spring) -> double& {
    if (path > 0) return into_spring ? m.from_supply : m.returned_to_supply;
    return into_spring ? m.from_atmosphere : m.vented;
  };
  // The part of one direction: x = ṁ (into the spring) or −ṁ (out of it) at the two ends.
  const auto add = [&](double a, double b, int path_a, int path_b, double dt, bool into) {
    if (a >= 0.0 && b >= 0.0) {
      if (path_a == path_b) {
        bucket(path_a, into) += 0.5 * (a + b) * dt;
      } else {
        bucket(path_a, into) += 0.5 * a * dt;
        bucket(path_b, into) += 0.5 * b * dt;
      }
    } else if (a > 0.0 || b > 0.0) {
      const double p = std::max(a, b);  // > 0
      const double q = std::min(a, b);  // < 0
      bucket(a > 0.0 ? path_a : path_b, into) += 0.5 * p * p / (p - q) * dt;
    }
  };
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double dt = t[i] - t[i - 1];
    const double a = flow[i - 1];
    const double b = flow[i];
    const int path_a = valve_path(valve[i - 1], a);
    const int path_b = valve_path(valve[i], b);
    add(a, b, path_a, path_b, dt, true);
    add(-a, -b, path_a, path_b, dt, false);
  }
  return m;
}

/// "12 ms", "0.4 ms", "1.25 s": a duration for a sentence.
std::string duration_text(double s) {
  if (s >= 1.0) return fmt::format("{:.2f} s", s);
  if (s >= 0.01) return fmt::format("{:.0f} ms", 1e3 * s);
  return fmt::format("{:.1f} ms", 1e3 * s);
}

/// The warnings of RunMetrics::warnings, from the figures and the run's contact events.
std::vector<std::string> warnings_of(const RunMetrics& m, const sim::RunResult& result,
                                     const MetricsContext& context) {
  const double max_command_V = context.max_command_V;
  std::vector<std::string> w;
  // Travel past the stroke: a real suspension would be on its stops (or, without them in the
  // model, the figures are of a car that does not exist).
  if (m.stroke_used_extension > 1.0) {
    w.push_back(fmt::format("travel past the stroke in extension: {:.5g} m, {:.1f} % of the {:g} m stroke",
                            m.max_travel_m, 100.0 * m.stroke_used_extension,
                            context.stroke_extension_m));
  }
  if (m.stroke_used_compression > 1.0) {
    w.push_back(fmt::format("travel past the stroke in compression: {:.5g} m, {:.1f} % of the {:g} m stroke",
                            -m.min_travel_m, 100.0 * m.stroke_used_compression,
                            context.stroke_compression_m));
  }
  if (m.limit_cycle) {
    const LimitCycle& c = *m.limit_cycle;
    w.push_back(fmt::format("limit cycle of the command at {:.0f} Hz from {:.2f} s ({}, ±{:.1f} V)",
                            c.frequency_Hz, c.start_s, duration_text(c.duration_s), c.amplitude_V));
  }
  if (m.contact_losses > 0) {
    // The longest flight, with its start.
    double longest = 0.0;
    double longest_from = 0.0;
    std::optional<double> since;
    for (const sim::ContactChange& c : result.contact_changes) {
      if (!c.in_contact) since = c.t_s;
      if (c.in_contact && since) {
        if (c.t_s - *since > longest) longest = c.t_s - *since, longest_from = *since;
        since.reset();
      }
    }
    if (since && result.t_end_s - *since > longest) {
      longest = result.t_end_s - *since;
      longest_from = *since;
    }
    std::string text =
        fmt::format("tyre off the road for {} from {:.2f} s", duration_text(longest), longest_from);
    if (m.contact_losses > 1) {
      text += fmt::format(" ({} times, {} in all)", m.contact_losses,
                          duration_text(m.time_lost_contact_s));
    }
    w.push_back(std::move(text));
  }
  if (m.time_saturated_s && *m.time_saturated_s >= kSaturationWarning_s) {
    w.push_back(fmt::format("command at or beyond its limit ±{:g} V for {}", max_command_V,
                            duration_text(*m.time_saturated_s)));
  }
  return w;
}

/// The rows of a trace on its uniform sample grid and the grid's rate, or nothing when it
/// has none. Every interval must equal the first (to 1e-6 of it) except the last, which
/// may differ: a run that ends between samples closes its trace with an off-grid row, and
/// that row is left out.
struct UniformGrid {
  std::size_t rows = 0;
  double rate_Hz = 0.0;
};

std::optional<UniformGrid> uniform_grid(const std::vector<double>& t) {
  if (t.size() < 2) return std::nullopt;
  const double step = t[1] - t[0];
  if (!(step > 0.0)) return std::nullopt;
  auto on_grid = [&](std::size_t i) { return std::fabs((t[i] - t[i - 1]) - step) <= 1e-6 * step; };
  UniformGrid grid{t.size(), 0.0};
  if (t.size() >= 3 && !on_grid(t.size() - 1)) grid.rows = t.size() - 1;
  for (std::size_t i = 2; i < grid.rows; ++i) {
    if (!on_grid(i)) return std::nullopt;
  }
  grid.rate_Hz = static_cast<double>(grid.rows - 1) / (t[grid.rows - 1] - t[0]);
  return grid;
}

void require_positive(double value, const char* name, const char* unit) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw std::invalid_argument(fmt::format(
        "compute_metrics: MetricsContext.{} = {} {} is out of range: it must be finite and > 0",
        name, value, unit));
  }
}

}  // namespace

MetricsContext table_a1_metrics_context() {
  // The default set-up's car and valve are Table A.1's: Mb = 290 kg, Mus = 59 kg, g = 9.81
  // m/s², umax = 5 V.
  return metrics_context_for(sim::RunSetup{});
}

MetricsContext metrics_context_for(const sim::RunSetup& setup) {
  const physics::QuarterCarParams& car =
      setup.system == sim::SuspensionSystem::kActive ? setup.active.car : setup.passive.car;
  MetricsContext c;
  c.static_wheel_load_N = (car.sprung_mass_kg + car.unsprung_mass_kg) * car.gravity_m_s2;
  c.max_command_V = setup.active.valve.max_command_V;
  return c;
}

RunMetrics compute_metrics(const sim::RunResult& result, const MetricsContext& context) {
  require_positive(context.static_wheel_load_N, "static_wheel_load_N", "N");
  require_positive(context.stroke_extension_m, "stroke_extension_m", "m");
  require_positive(context.stroke_compression_m, "stroke_compression_m", "m");
  require_positive(context.max_command_V, "max_command_V", "V");

  RunMetrics m;
  m.status = sim::to_string(result.status);
  m.reason = result.reason;
  m.t_end_s = result.t_end_s;
  const bool active = result.system == sim::SuspensionSystem::kActive;
  const sim::Trace& trace = result.trace;
  if (trace.rows() == 0) return m;
  const auto& t = trace.column("t_s");
  const auto& accel = trace.column("body_accel_m_s2");
  const auto& travel = trace.column("travel_m");
  const auto& tyre = trace.column("tyre_force_N");
  const bool active_trace = active && trace.has("u_V");
  m.max_abs_body_accel_m_s2 = max_abs(accel);
  m.rms_body_accel_m_s2 = rms(t, accel);
  m.max_travel_m = *std::max_element(travel.begin(), travel.end());
  m.min_travel_m = *std::min_element(travel.begin(), travel.end());
  m.max_abs_roll_deg = max_abs(trace.column("roll_deg"));
  m.max_abs_tyre_force_N = max_abs(tyre);

  // Comfort: Wk on the uniform grid.
  const std::optional<UniformGrid> grid = uniform_grid(t);
  // (A grid of exactly 250 Hz may come out a rounding error below it.)
  if (grid && grid->rate_Hz >= kWkMinSampleRate_Hz * (1.0 - 1e-9)) {
    const std::span<const double> on_grid(accel.data(), grid->rows);
    if (m.complete()) {
      const ComfortFigures c =
          comfort_figures(on_grid, std::max(grid->rate_Hz, kWkMinSampleRate_Hz));
      m.weighted_rms_body_accel_m_s2 = c.weighted_rms_m_s2;
      m.crest_factor = c.crest_factor;
      m.vdv_m_s1_75 = c.vdv_m_s1_75;
      m.comfort_band = c.comfort_band;
    }
    const double rate = std::max(grid->rate_Hz, kWkMinSampleRate_Hz);
    const std::vector<double> high = high_pass(on_grid, rate, kHighFrequencyCorner_Hz);
    m.rms_body_accel_above_20Hz_m_s2 = rms(std::span<const double>(t.data(), grid->rows), high);
  }

  // The final window: the samples from t_end − window on.
  {
    FinalWindow& w = m.final_window;
    const double end = t.back();
    w.window_s = std::min(kFinalWindow_s, end - t.front());
    const double from = end - w.window_s - 1e-9 * kFinalWindow_s;
    const auto first =
        static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), from) - t.begin());
    const std::size_t n = t.size() - first;
    w.rms_body_accel_m_s2 = rms(std::span<const double>(t.data() + first, n),
                                std::span<const double>(accel.data() + first, n));
    // Settled says something only of a run that ended as expected of a whole window long.
    const bool whole =
        end - t.front() >= kFinalWindow_s * (1.0 - 1e-9) && result.status == sim::RunStatus::kOk;
    w.settled = whole && w.rms_body_accel_m_s2 < kSettledRms_m_s2;
    if (active_trace) {
      const auto& u = trace.column("u_V");
      w.max_abs_u_V = max_abs(std::vector<double>(u.begin() + static_cast<long>(first), u.end()));
      w.settled = w.settled && *w.max_abs_u_V < kSettledCommandFraction * context.max_command_V;
    }
  }

  // Road holding.
  m.rms_tyre_force_N = rms(t, tyre);
  {
    // From the contact events: exact, not on the output grid.
    std::optional<double> since;
    for (const sim::ContactChange& c : result.contact_changes) {
      if (!c.in_contact && !since) {
        since = c.t_s;
        ++m.contact_losses;
        if (!m.first_contact_loss_s) m.first_contact_loss_s = c.t_s;
      } else if (c.in_contact && since) {
        m.time_lost_contact_s += c.t_s - *since;
        since.reset();
      }
    }
    if (since) m.time_lost_contact_s += result.t_end_s - *since;
  }
  m.max_dynamic_load_ratio = m.max_abs_tyre_force_N / context.static_wheel_load_N;

  // Stroke.
  m.stroke_used_extension = std::max(m.max_travel_m, 0.0) / context.stroke_extension_m;
  m.stroke_used_compression = std::max(-m.min_travel_m, 0.0) / context.stroke_compression_m;

  if (active) {
    const auto& u = trace.column("u_V");
    const auto& p = trace.column("pressure_Pa_abs");
    const auto& flow = trace.column("mass_flow_kg_s");
    m.u_min_V = *std::min_element(u.begin(), u.end());
    m.u_max_V = *std::max_element(u.begin(), u.end());
    m.p_min_bar = *std::min_element(p.begin(), p.end()) / 1e5;
    m.p_max_bar = *std::max_element(p.begin(), p.end()) / 1e5;
    m.pressure_range = result.pressure_range;
    m.mode_switches = result.mode_switches;
    if (!result.design_fingerprint.empty()) m.design_fingerprint = result.design_fingerprint;
    // At the limit: the law asked for more than the valve's full opening (its request, where
    // the trace has one), or the command sits at the limit.
    const auto& request = trace.has("u_request_V") ? trace.column("u_request_V") : u;
    m.time_saturated_s = time_at_limit_s(t, request, u, context.max_command_V);
    const double span = t.back() - t.front();
    m.command_reversals_per_s =
        span > 0.0
            ? command_reversals(u, kReversalHysteresisFraction * context.max_command_V) / span
            : 0.0;
    m.limit_cycle = find_limit_cycle(t, u, context.max_command_V);
    if (m.limit_cycle) {
      // A command that cycles at the frequency the road or a body force oscillates at over the
      // same stretch follows that input: a forced response, no limit cycle.
      const LimitCycle& c = *m.limit_cycle;
      const double to = c.start_s + c.duration_s;
      for (const auto& [column, still] :
           {std::pair{"road_m", 1e-6}, std::pair{"body_force_N", 1e-3}}) {
        if (!trace.has(column)) continue;
        const auto f = input_oscillation_Hz(t, trace.column(column), c.start_s, to, still);
        if (f && std::fabs(*f - c.frequency_Hz) <= 0.25 * c.frequency_Hz) {
          m.limit_cycle.reset();
          break;
        }
      }
    }
    const std::vector<double> closed(t.size(), 0.0);
    const AirMasses air =
        air_masses(t, flow, trace.has("valve_V") ? trace.column("valve_V") : closed);
    m.air_mass_used_kg = air.from_supply;
    m.air_mass_returned_kg = air.returned_to_supply;
    m.air_mass_vented_kg = air.vented;
    m.air_mass_from_atmosphere_kg = air.from_atmosphere;
    if (trace.has("supply_Pa_abs")) {
      const auto& supply = trace.column("supply_Pa_abs");
      m.supply_min_bar = *std::min_element(supply.begin(), supply.end()) / 1e5;
      // From the switch events, exact rather than on the output grid.
      double on_s = 0.0;
      std::optional<double> since;
      for (const auto& s : result.compressor_switches) {
        if (s.on && !since) since = s.t_s;
        if (!s.on && since) {
          on_s += s.t_s - *since;
          since.reset();
        }
      }
      if (since) on_s += result.t_end_s - *since;
      m.compressor_on_s = on_s;
    }
  }
  m.warnings = warnings_of(m, result, context);
  return m;
}

RunMetrics compute_metrics(const sim::RunResult& result) {
  return compute_metrics(result, table_a1_metrics_context());
}

double improvement_percent(double passive, double active) {
  if (passive == 0.0) return 0.0;
  return 100.0 * (1.0 - std::fabs(active) / std::fabs(passive));
}

}  // namespace airsusp::metrics
