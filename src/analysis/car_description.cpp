#include "airsusp/analysis/car_description.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <tuple>

#include "airsusp/analysis/balance.hpp"
#include "airsusp/physics/bump_stop.hpp"
#include "airsusp/physics/iso8608.hpp"
#include "airsusp/physics/quarter_car.hpp"
#include "airsusp/physics/road_profiles.hpp"

namespace airsusp::analysis {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kPa_per_bar = 1.0e5;
/// The road is sampled on the output grid, at most this many points over the run.
constexpr double kMaxRoadSamples = 200000.0;

/// |v_x1| / (|v_x1| + |v_x3|) of an eigenvector whose first states are (x1, x2, x3, ...).
double body_share_of(const Eigen::VectorXcd& v) {
  const double body = std::abs(v(0));
  const double wheel = std::abs(v(2));
  return body + wheel > 0.0 ? body / (body + wheel) : 0.5;
}

/// A mode of one eigenvalue λ [1/s] (Im λ ≥ 0).
VibrationMode mode_of(std::complex<double> lambda, double body_share) {
  VibrationMode m;
  m.eigenvalue_1_s = lambda;
  m.natural_frequency_Hz = std::abs(lambda) / (2.0 * kPi);
  m.undamped_frequency_Hz = m.natural_frequency_Hz;
  m.damped_frequency_Hz = lambda.imag() / (2.0 * kPi);
  m.damping_ratio = std::abs(lambda) > 0.0 ? -lambda.real() / std::abs(lambda) : 1.0;
  m.body_share = body_share;
  return m;
}

/// An overdamped mode of two real eigenvalues λa, λb [1/s]: λ² + 2 ζ ω λ + ω² with
/// ω² = λa λb and 2 ζ ω = −(λa + λb); its eigenvalue the slower of the two.
VibrationMode real_pair_mode(double a, double b, double body_share) {
  VibrationMode m;
  const double omega = std::sqrt(std::max(0.0, a * b));
  m.eigenvalue_1_s = std::fabs(a) <= std::fabs(b) ? a : b;
  m.natural_frequency_Hz = omega / (2.0 * kPi);
  m.undamped_frequency_Hz = m.natural_frequency_Hz;
  m.damped_frequency_Hz = 0.0;
  m.damping_ratio = omega > 0.0 ? -(a + b) / (2.0 * omega) : 1.0;
  m.body_share = body_share;
  return m;
}

/// A damping ratio with three decimals; one that rounds to zero is 0.000, not −0.000.
std::string ratio_text(double damping_ratio) {
  return fmt::format("{:.3f}", std::fabs(damping_ratio) < 5e-4 ? 0.0 : damping_ratio);
}

/// Bar with two decimals, for sentences.
std::string bar(double pressure_Pa) { return fmt::format("{:.2f} bar", pressure_Pa / kPa_per_bar); }

/// Where the scenario's road is seen at a speed: an ISO 8608 road, alone or in a sum.
std::optional<double> road_speed_m_s(const physics::Road& road) {
  if (const auto* iso = dynamic_cast<const physics::Iso8608Road*>(&road)) {
    return iso->params().speed_m_s;
  }
  if (const auto* sum = dynamic_cast<const physics::SumRoad*>(&road)) {
    for (const auto& part : sum->parts()) {
      if (auto speed = road_speed_m_s(*part)) return speed;
    }
  }
  return std::nullopt;
}

/// Highest and lowest road point over [0, duration] on the output grid (at most
/// kMaxRoadSamples points) and at the road's breakpoints.
std::pair<double, double> road_extremes_m(const sim::RunSetup& setup) {
  const physics::Road& road = *setup.road;
  const double duration = setup.duration_s;
  const double intervals =
      std::max(1.0, std::min(std::ceil(duration * setup.sample_rate_Hz), kMaxRoadSamples));
  double high = -std::numeric_limits<double>::infinity();
  double low = std::numeric_limits<double>::infinity();
  const auto see = [&](double t) {
    const double r = road.height_m(t);
    high = std::max(high, r);
    low = std::min(low, r);
  };
  const auto count = static_cast<long>(intervals);
  for (long i = 0; i <= count; ++i) see(duration * static_cast<double>(i) / intervals);
  for (double t : road.breakpoints_s()) {
    if (t >= 0.0 && t <= duration) see(t);
  }
  return {high, low};
}

/// The linearised closed loop's poles (z ≠ 0, Im s ≥ 0) as modes, with their eigenvectors'
/// body shares, and the loop's spectral radius.
struct LoopPoles {
  std::vector<VibrationMode> modes;
  double spectral_radius = 0.0;
};

LoopPoles loop_poles(const LinearLoop& loop) {
  LoopPoles out;
  if (loop.closed_a.rows() == 0) return out;
  // Balanced as airsusp margins does (margins.cpp): the same eigenvalues; the eigenvectors
  // of M = D M̂ D⁻¹ are D v̂.
  const BalancedMatrix balanced = balance(loop.closed_a);
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(balanced.matrix, true);
  const Eigen::VectorXcd values = solver.eigenvalues();
  const Eigen::MatrixXcd vectors = solver.eigenvectors();
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    const std::complex<double> z = values(i);
    out.spectral_radius = std::max(out.spectral_radius, std::abs(z));
    if (std::abs(z) < 1e-6 || z.imag() < 0.0) continue;
    const Eigen::VectorXcd v =
        balanced.scale.cast<std::complex<double>>().cwiseProduct(vectors.col(i));
    out.modes.push_back(mode_of(std::log(z) / loop.sample_period_s, body_share_of(v)));
  }
  return out;
}

/// Of the modes of one kind (body-like or not), the one nearest in frequency ratio to `near`.
std::optional<VibrationMode> nearest(const std::vector<VibrationMode>& modes, bool body_like,
                                     double near_Hz) {
  std::optional<VibrationMode> best;
  double best_distance = std::numeric_limits<double>::infinity();
  for (const VibrationMode& m : modes) {
    if ((m.body_share >= 0.5) != body_like || m.natural_frequency_Hz <= 0.0) continue;
    const double distance = std::fabs(std::log(m.natural_frequency_Hz / near_Hz));
    if (distance < best_distance) {
      best_distance = distance;
      best = m;
    }
  }
  return best;
}

ActiveLoopModes active_modes(const sim::RunSetup& setup, const QuarterCarModes& passive,
                             const StaticPoint& p) {
  ActiveLoopModes a;
  a.controller = setup.controller.type;
  a.sample_rate_Hz = setup.ecu.sample_rate_Hz;
  if (!setup.ecu.sampled) {
    a.reason =
        "continuous thesis law: not linearised (ecu.sampled: false; the linearisation is of "
        "the sampled loop, as airsusp margins)";
    return a;
  }
  // With the supply at or below the static pressure the charging side cannot fill the
  // spring: its linearisation describes a flow that does not exist, and only venting is left.
  const bool can_charge = p.pressure_Pa < p.supply_pressure_Pa;
  if (!can_charge) {
    a.side_note = fmt::format(
        "the charging side cannot fill the spring: {} {} abs is at or below the static "
        "pressure {} abs",
        p.reservoir ? "the reservoir's initial pressure" : "the supply", bar(p.supply_pressure_Pa),
        bar(p.pressure_Pa));
  }
  LoopPoles charging, venting;
  try {
    if (can_charge) charging = loop_poles(linearise_loop(setup, ValveSide::kCharging));
    venting = loop_poles(linearise_loop(setup, ValveSide::kVenting));
  } catch (const LinearisationError& e) {
    a.reason = fmt::format("not linearised: {}", e.what());
    if (!can_charge) a.reason += fmt::format(" (venting side; {})", a.side_note);
    return a;
  }
  // The less stable side, as margins' worst poles.
  const bool charging_side = can_charge && charging.spectral_radius >= venting.spectral_radius;
  const LoopPoles& poles = charging_side ? charging : venting;
  a.side = charging_side ? ValveSide::kCharging : ValveSide::kVenting;
  a.linearised = true;
  a.pole_count = static_cast<int>(poles.modes.size());
  a.growing_pole_count =
      static_cast<int>(std::count_if(poles.modes.begin(), poles.modes.end(), grows));
  a.body = nearest(poles.modes, true, passive.body.natural_frequency_Hz);
  a.wheel = nearest(poles.modes, false, passive.wheel.natural_frequency_Hz);
  return a;
}

/// The bump stops' slopes at ζ = 0, ζ' = 0 as a stiffness and a damping (both ≥ 0).
std::pair<double, double> stop_slopes(const std::optional<physics::BumpStopParams>& stops) {
  if (!stops) return {0.0, 0.0};
  const auto d = physics::bump_stop_force_derivatives(*stops, 0.0, 0.0);
  return {0.0 - d.d_travel_N_m, 0.0 - d.d_travel_rate_N_s_m};  // 0, not −0, at rest
}

PassiveCar passive_car(const physics::QuarterCarParams& car, double elastic_N_m, double air_N_m,
                       const std::optional<physics::BumpStopParams>& stops) {
  PassiveCar p;
  const auto [stop_k, stop_c] = stop_slopes(stops);
  p.elastic_stiffness_N_m = elastic_N_m;
  p.air_stiffness_N_m = air_N_m;
  p.stop_stiffness_N_m = stop_k;
  p.stiffness_N_m = elastic_N_m + air_N_m + stop_k;
  p.damping_N_s_m = car.damping_N_s_m + stop_c;
  p.modes = quarter_car_modes(car.sprung_mass_kg, car.unsprung_mass_kg, p.stiffness_N_m,
                              p.damping_N_s_m, car.tyre_stiffness_N_m);
  return p;
}

void warn_low_damping(std::vector<std::string>& warnings, const std::string& car, const char* mode,
                      const VibrationMode& m) {
  if (m.damping_ratio >= kLowDampingRatio) return;
  warnings.push_back(fmt::format(
      "The {} mode of {} at {:.3g} Hz has a damping ratio of {}, "
      "below {:.1f}: it rings.",
      mode, car, m.undamped_frequency_Hz, ratio_text(m.damping_ratio), kLowDampingRatio));
}

/// s = +3.73 ± 58.7i 1/s of a pole, or s = +3.73 1/s of a real one.
std::string pole_text(const VibrationMode& m) {
  const std::complex<double> s = m.eigenvalue_1_s;
  return s.imag() > 0.0 ? fmt::format("s = {:+.3g} ± {:.3g}i 1/s", s.real(), s.imag())
                        : fmt::format("s = {:+.3g} 1/s", s.real());
}

/// The active loop's modes: a growing one is an unstable loop, said so; a slow one rings.
void warn_active_modes(std::vector<std::string>& warnings, const ActiveLoopModes& a) {
  const std::string loop = fmt::format("the linearised {} loop", a.controller);
  int named = 0;
  const auto see = [&](const std::optional<VibrationMode>& m, const char* kind) {
    if (!m) return;
    if (!grows(*m)) {
      warn_low_damping(warnings, loop, kind, *m);
      return;
    }
    ++named;
    warnings.push_back(fmt::format(
        "The linearised active loop ({}, {} side) is unstable: a {} {} at {} Hz grows ({}, "
        "doubling in {:.2g} s).",
        a.controller, to_string(a.side), kind, m->damped_frequency_Hz > 0.0 ? "pole" : "real pole",
        fmt::format("{:.3g}", m->natural_frequency_Hz), pole_text(*m), doubling_time_s(*m)));
  };
  see(a.body, "body-like");
  see(a.wheel, "wheel-like");
  if (a.growing_pole_count > named) {
    warnings.push_back(fmt::format(
        "The linearised active loop ({}, {} side) is unstable: {} of its {} poles grow{}.",
        a.controller, to_string(a.side), a.growing_pole_count, a.pole_count,
        named > 0 ? fmt::format(" ({} of them named above)", named) : std::string()));
  }
}

std::vector<std::string> warnings_of(const CarDescription& d, const CarToDescribe& s) {
  std::vector<std::string> w;
  const StaticPoint& p = d.static_point;
  if (p.pressure_Pa > p.max_pressure_Pa) {
    w.push_back(
        fmt::format("The static pressure {} abs is above the air spring's upper limit "
                    "of {}: at rest it is already outside its working range.",
                    bar(p.pressure_Pa), bar(p.max_pressure_Pa)));
  } else if (p.pressure_Pa >= kUpperPressureWarningFraction * p.max_pressure_Pa) {
    w.push_back(fmt::format(
        "The static pressure {} abs is within {:.0f} % of the air spring's upper limit of {} "
        "({} below it, {:.0f} % of it): a compression soon leaves the working range.",
        bar(p.pressure_Pa), 100.0 * (1.0 - kUpperPressureWarningFraction), bar(p.max_pressure_Pa),
        bar(p.max_pressure_Pa - p.pressure_Pa), 100.0 * p.pressure_Pa / p.max_pressure_Pa));
  }
  if (p.pressure_Pa < p.min_pressure_Pa) {
    w.push_back(
        fmt::format("The static pressure {} abs is below the air spring's lower limit "
                    "of {}: at rest it is already outside its working range.",
                    bar(p.pressure_Pa), bar(p.min_pressure_Pa)));
  }
  if (s.runs_active) {
    const char* supply = p.reservoir ? "the reservoir's initial pressure" : "the supply pressure";
    if (p.pressure_Pa >= p.supply_pressure_Pa) {
      w.push_back(
          fmt::format("The static pressure {} abs is at or above {} of {}: the valve "
                      "cannot fill the spring.",
                      bar(p.pressure_Pa), supply, bar(p.supply_pressure_Pa)));
    } else if (p.pressure_Pa > kSupplyWarningFraction * p.supply_pressure_Pa) {
      w.push_back(fmt::format(
          "The static pressure {} abs is {:.0f} % of {} of {} (warned above {:.0f} %): the "
          "valve can raise it by only {}, and fills slowly.",
          bar(p.pressure_Pa), 100.0 * p.pressure_Pa / p.supply_pressure_Pa, supply,
          bar(p.supply_pressure_Pa), 100.0 * kSupplyWarningFraction,
          bar(p.supply_pressure_Pa - p.pressure_Pa)));
    }
  }
  if (s.runs_active && p.reservoir &&
      p.reservoir_cut_in_Pa <= p.pressure_Pa && p.pressure_Pa < p.supply_pressure_Pa) {
    w.push_back(
        fmt::format("The reservoir's compressor starts only at {}, {} below the static "
                    "pressure {} abs: drawn down that far, the reservoir cannot fill "
                    "the spring.",
                    bar(p.reservoir_cut_in_Pa), bar(p.pressure_Pa - p.reservoir_cut_in_Pa),
                    bar(p.pressure_Pa)));
  }
  warn_low_damping(w, "the passive car (valve closed)", "body", d.closed_valve.modes.body);
  warn_low_damping(w, "the passive car (valve closed)", "wheel", d.closed_valve.modes.wheel);
  if (d.passive_reference) {
    warn_low_damping(w, "the passive reference", "body", d.passive_reference->modes.body);
    warn_low_damping(w, "the passive reference", "wheel", d.passive_reference->modes.wheel);
  }
  if (d.active && d.active->linearised) warn_active_modes(w, *d.active);
  const TravelAtRest& t = d.travel;
  const auto stroke = [&](double travel_m, const char* side) {
    return t.to_bump_stops ? fmt::format("the {:.3f} m to the {} bump stop", travel_m, side)
                           : fmt::format("the {:.3f} m of {} stroke", travel_m, side);
  };
  const double rise = std::max(0.0, t.road_max_height_m);
  const double dip = std::max(0.0, -t.road_min_height_m);
  if (rise > kRoadStrokeWarningFraction * t.compression_m) {
    w.push_back(
        fmt::format("The road rises {:.3f} m, {:.0f} % of {} at rest (warned above "
                    "{:.0f} %).",
                    rise, 100.0 * rise / t.compression_m, stroke(t.compression_m, "compression"),
                    100.0 * kRoadStrokeWarningFraction));
  }
  if (dip > kRoadStrokeWarningFraction * t.extension_m) {
    w.push_back(
        fmt::format("The road dips {:.3f} m, {:.0f} % of {} at rest (warned above "
                    "{:.0f} %).",
                    dip, 100.0 * dip / t.extension_m, stroke(t.extension_m, "extension"),
                    100.0 * kRoadStrokeWarningFraction));
  }
  if (p.volume_at_compression_limit_m3 <= s.setup.min_volume_fraction * p.volume_m3) {
    if (p.zero_volume_travel_m) {
      w.push_back(fmt::format(
          "The air spring's volume V0 + A zeta = {:.3g} m^3 + {:.3g} m^2 zeta reaches zero at "
          "zeta = {:.4f} m, inside {}: the spring collapses before the stroke ends.",
          p.volume_m3, p.effective_area_m2, *p.zero_volume_travel_m,
          stroke(t.compression_m, "compression")));
    } else {
      w.push_back(fmt::format(
          "The air spring's volume falls to {:.3g} m^3 at the compression limit ({:.3f} m), "
          "below {:.0f} % of its static {:.3g} m^3: the spring collapses before the stroke ends.",
          p.volume_at_compression_limit_m3, t.compression_m, 100.0 * s.setup.min_volume_fraction,
          p.volume_m3));
    }
  }
  return w;
}

}  // namespace

double doubling_time_s(const VibrationMode& m) {
  return grows(m) ? std::numbers::ln2 / m.eigenvalue_1_s.real() : 0.0;
}

QuarterCarModes quarter_car_modes(double sprung_mass_kg, double unsprung_mass_kg,
                                  double stiffness_N_m, double damping_N_s_m,
                                  double tyre_stiffness_N_m) {
  const double mb = sprung_mass_kg;
  const double mus = unsprung_mass_kg;
  const double k = stiffness_N_m;
  const double c = damping_N_s_m;
  const double kt = tyre_stiffness_N_m;
  // Undamped: Mb Mus ω⁴ − b ω² + K Kt = 0, the smaller root as 2 K Kt / (b + √disc).
  const double b = k * mus + (k + kt) * mb;
  const double root = std::sqrt(std::max(0.0, b * b - 4.0 * mb * mus * k * kt));
  const double low_rad_s = std::sqrt(2.0 * k * kt / (b + root));
  const double high_rad_s = std::sqrt((b + root) / (2.0 * mb * mus));

  Eigen::Matrix4d a;
  a << 0.0, 1.0, 0.0, 0.0,               //
      -k / mb, -c / mb, k / mb, c / mb,  //
      0.0, 0.0, 0.0, 1.0,                //
      k / mus, c / mus, -(k + kt) / mus, -c / mus;
  const Eigen::EigenSolver<Eigen::Matrix4d> solver(a, true);
  std::vector<VibrationMode> modes;
  std::vector<std::pair<double, double>> reals;  // (λ, body share)
  for (int i = 0; i < 4; ++i) {
    const std::complex<double> lambda = solver.eigenvalues()(i);
    const double share = body_share_of(solver.eigenvectors().col(i));
    if (lambda.imag() > 0.0) modes.push_back(mode_of(lambda, share));
    if (lambda.imag() == 0.0) reals.emplace_back(lambda.real(), share);
  }
  // Overdamped modes: the real eigenvalues paired by the body share of their vectors.
  std::sort(reals.begin(), reals.end(),
            [](const auto& x, const auto& y) { return x.second > y.second; });
  for (std::size_t i = 0; i + 1 < reals.size(); i += 2) {
    modes.push_back(real_pair_mode(reals[i].first, reals[i + 1].first,
                                   0.5 * (reals[i].second + reals[i + 1].second)));
  }
  QuarterCarModes out;
  if (modes.size() == 2) {
    const bool first_is_body = modes[0].body_share >= modes[1].body_share;
    out.body = modes[first_is_body ? 0 : 1];
    out.wheel = modes[first_is_body ? 1 : 0];
  }
  out.body.undamped_frequency_Hz = low_rad_s / (2.0 * kPi);
  out.wheel.undamped_frequency_Hz = high_rad_s / (2.0 * kPi);
  return out;
}

CarDescription describe_car(const CarToDescribe& scenario) {
  const sim::RunSetup& setup = scenario.setup;
  const physics::ActivePlant plant(setup.active);
  const physics::ActivePlantParams& params = setup.active;
  const physics::GasParams& gas = params.gas;

  CarDescription d;
  d.scenario = scenario.name;
  d.source = scenario.source;
  d.preset = scenario.preset;
  d.sprung_mass_kg = params.car.sprung_mass_kg;
  d.unsprung_mass_kg = params.car.unsprung_mass_kg;
  d.tyre_stiffness_N_m = params.car.tyre_stiffness_N_m;

  // Travel at rest: to the bump stops where fitted, else the metrics' stroke.
  TravelAtRest& t = d.travel;
  t.to_bump_stops = params.bump_stops.has_value();
  t.extension_m =
      t.to_bump_stops ? params.bump_stops->extension_clearance_m : scenario.stroke_extension_m;
  t.compression_m =
      t.to_bump_stops ? params.bump_stops->compression_clearance_m : scenario.stroke_compression_m;
  std::tie(t.road_max_height_m, t.road_min_height_m) = road_extremes_m(setup);
  t.road_speed_m_s = road_speed_m_s(*setup.road);

  StaticPoint& p = d.static_point;
  const physics::AirSpringGeometry rest = plant.spring_geometry(0.0);
  p.pressure_Pa = plant.static_pressure();
  p.atmospheric_pressure_Pa = gas.atmospheric_pressure_Pa;
  p.min_pressure_Pa = params.spring.min_pressure_Pa;
  p.max_pressure_Pa = params.spring.max_pressure_Pa;
  p.reservoir = setup.reservoir.has_value();
  p.supply_pressure_Pa =
      p.reservoir ? setup.reservoir->initial_pressure_Pa : params.valve.supply_pressure_Pa;
  p.reservoir_cut_in_Pa = p.reservoir ? setup.reservoir->cut_in_Pa : 0.0;
  p.effective_area_m2 = rest.area_m2;
  p.volume_m3 = rest.volume_m3;
  p.air_mass_kg = p.pressure_Pa * rest.volume_m3 / (gas.gas_constant_J_kgK * gas.temperature_K);
  p.volume_at_compression_limit_m3 = plant.volume_m3(-t.compression_m);
  if (!params.spring_table) {
    p.zero_volume_travel_m = -params.spring.static_volume_m3 / params.spring.effective_area_m2;
  }

  // The closed spring's slope at rest: K_air = k P0 A V' / V − (P0 − Patm) A'.
  const double air_stiffness = gas.polytropic_exponent * p.pressure_Pa * rest.area_m2 *
                                   rest.volume_slope_m3_m / rest.volume_m3 -
                               (p.pressure_Pa - gas.atmospheric_pressure_Pa) * rest.area_slope_m2_m;
  d.closed_valve =
      passive_car(params.car, params.spring.stiffness_N_m, air_stiffness, params.bump_stops);
  if (scenario.runs_passive) {
    d.passive_reference = passive_car(setup.passive.car, setup.passive.spring_stiffness_N_m, 0.0,
                                      setup.passive.bump_stops);
  }
  if (scenario.runs_active) {
    d.active = active_modes(setup, d.closed_valve.modes, d.static_point);
  }
  d.warnings = warnings_of(d, scenario);
  return d;
}

}  // namespace airsusp::analysis
