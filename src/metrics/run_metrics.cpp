#include "airsusp/metrics/run_metrics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <span>
#include <stdexcept>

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
double rms(const std::vector<double>& t, const std::vector<double>& x) {
  if (t.size() < 2) return x.empty() ? 0.0 : std::fabs(x.front());
  double integral = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    integral += 0.5 * (x[i] * x[i] + x[i - 1] * x[i - 1]) * (t[i] - t[i - 1]);
  }
  const double span = t.back() - t.front();
  return span > 0.0 ? std::sqrt(integral / span) : 0.0;
}

/// Time during which the linear interpolant of the samples (t, x) lies above `level`:
/// whole intervals above it, and the fraction above the crossing of the others.
double time_above(const std::vector<double>& t, const std::vector<double>& x, double level) {
  double total = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double dt = t[i] - t[i - 1];
    const double a = x[i - 1] - level;
    const double b = x[i] - level;
    if (a > 0.0 && b > 0.0) {
      total += dt;
    } else if (a > 0.0 || b > 0.0) {
      const double above = std::max(a, b);  // > 0
      const double below = std::min(a, b);  // ≤ 0
      total += dt * above / (above - below);
    }
  }
  return total;
}

/// ∫ max(x, 0) dt of the linear interpolant of (t, x): the trapezoidal rule where the
/// sign does not change, the positive triangle where it does.
double positive_part_integral(const std::vector<double>& t, const std::vector<double>& x) {
  double total = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double dt = t[i] - t[i - 1];
    const double a = x[i - 1];
    const double b = x[i];
    if (a >= 0.0 && b >= 0.0) {
      total += 0.5 * (a + b) * dt;
    } else if (a > 0.0 || b > 0.0) {
      const double p = std::max(a, b);  // > 0
      const double q = std::min(a, b);  // < 0
      total += 0.5 * p * p / (p - q) * dt;
    }
  }
  return total;
}

std::vector<double> negated(const std::vector<double>& x) {
  std::vector<double> out(x.size());
  std::transform(x.begin(), x.end(), out.begin(), [](double v) { return -v; });
  return out;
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
  const physics::QuarterCarParams car;  // Table A.1: Mb = 290 kg, Mus = 59 kg, g = 9.81 m/s²
  MetricsContext c;
  c.static_wheel_load_N = (car.sprung_mass_kg + car.unsprung_mass_kg) * car.gravity_m_s2;
  c.max_command_V = physics::ValveParams{}.max_command_V;
  return c;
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
    const ComfortFigures c = comfort_figures(on_grid, std::max(grid->rate_Hz, kWkMinSampleRate_Hz));
    m.weighted_rms_body_accel_m_s2 = c.weighted_rms_m_s2;
    m.crest_factor = c.crest_factor;
    m.vdv_m_s1_75 = c.vdv_m_s1_75;
    m.comfort_band = c.comfort_band;
  }

  // Road holding.
  m.rms_tyre_force_N = rms(t, tyre);
  m.time_lost_contact_s = time_above(t, negated(tyre), context.static_wheel_load_N);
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
    // Saturated: the law asked for more than the valve's full opening (its request, where
    // the trace has one; otherwise the command itself).
    const auto& request = trace.has("u_request_V") ? trace.column("u_request_V") : u;
    m.time_saturated_s = time_above(t, request, context.max_command_V) +
                         time_above(t, negated(request), context.max_command_V);
    m.air_mass_used_kg = positive_part_integral(t, flow);
    m.air_mass_vented_kg = positive_part_integral(t, negated(flow));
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
