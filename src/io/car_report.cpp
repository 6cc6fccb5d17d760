#include "airsusp/io/car_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace airsusp::io {

analysis::CarDescription describe_car(const Scenario& scenario) {
  analysis::CarToDescribe car;
  car.setup = scenario.setup_for(sim::SuspensionSystem::kActive);
  car.name = scenario.name;
  car.source = scenario.source;
  car.preset = scenario.preset;
  car.stroke_extension_m = scenario.stroke_extension_m;
  car.stroke_compression_m = scenario.stroke_compression_m;
  car.runs_active = scenario.runs(sim::SuspensionSystem::kActive);
  car.runs_passive = scenario.runs(sim::SuspensionSystem::kPassive);
  return analysis::describe_car(car);
}


namespace {

using nlohmann::ordered_json;

constexpr double kPa_per_bar = 1.0e5;
constexpr double kKm_h_per_m_s = 3.6;
constexpr double kLitres_per_m3 = 1.0e3;
constexpr double kGrams_per_kg = 1.0e3;
constexpr int kLabelWidth = 23;

double to_bar(double pressure_Pa) { return pressure_Pa / kPa_per_bar; }

ordered_json optional_number(const std::optional<double>& v) {
  return v ? ordered_json(*v) : ordered_json(nullptr);
}

ordered_json mode_json(const analysis::VibrationMode& m) {
  ordered_json j;
  j["undamped_frequency_Hz"] = m.undamped_frequency_Hz;
  j["natural_frequency_Hz"] = m.natural_frequency_Hz;
  j["damped_frequency_Hz"] = m.damped_frequency_Hz;
  j["damping_ratio"] = m.damping_ratio;
  j["eigenvalue_real_1_s"] = m.eigenvalue_1_s.real();
  j["eigenvalue_imag_rad_s"] = m.eigenvalue_1_s.imag();
  j["body_share"] = m.body_share;
  j["grows"] = analysis::grows(m);
  j["doubling_time_s"] = analysis::grows(m) ? ordered_json(analysis::doubling_time_s(m))
                                            : ordered_json(nullptr);
  return j;
}

ordered_json passive_json(const analysis::PassiveCar& p, double tyre_N_m) {
  ordered_json j;
  j["elastic_stiffness_N_m"] = p.elastic_stiffness_N_m;
  j["air_stiffness_N_m"] = p.air_stiffness_N_m;
  j["stop_stiffness_N_m"] = p.stop_stiffness_N_m;
  j["stiffness_N_m"] = p.stiffness_N_m;
  j["damping_N_s_m"] = p.damping_N_s_m;
  j["tyre_stiffness_N_m"] = tyre_N_m;
  j["body"] = mode_json(p.modes.body);
  j["wheel"] = mode_json(p.modes.wheel);
  return j;
}

ordered_json active_json(const analysis::ActiveLoopModes& a) {
  ordered_json j;
  j["linearised"] = a.linearised;
  j["reason"] = a.reason;
  j["controller"] = a.controller;
  j["valve_side"] =
      a.linearised ? ordered_json(analysis::to_string(a.side)) : ordered_json(nullptr);
  j["valve_side_note"] = a.side_note;
  j["sample_rate_Hz"] = a.linearised ? ordered_json(a.sample_rate_Hz) : ordered_json(nullptr);
  j["pole_count"] = a.pole_count;
  j["growing_pole_count"] = a.growing_pole_count;
  j["stable"] = a.linearised ? ordered_json(a.growing_pole_count == 0) : ordered_json(nullptr);
  j["body"] = a.body ? mode_json(*a.body) : ordered_json(nullptr);
  j["wheel"] = a.wheel ? mode_json(*a.wheel) : ordered_json(nullptr);
  return j;
}

/// "  label                 text\n".
std::string line(const std::string& label, const std::string& text) {
  return fmt::format("  {:<{}}{}\n", label, kLabelWidth, text);
}

/// Three significant digits, trailing zeros kept (1.70 Hz), whole numbers from 100 on.
std::string hz(double frequency_Hz) {
  return frequency_Hz >= 100.0 ? fmt::format("{:.0f}", frequency_Hz)
                               : fmt::format("{:#.3g}", frequency_Hz);
}

/// A damping ratio with three decimals; one that rounds to zero is 0.000, not −0.000.
std::string ratio(double damping_ratio) {
  return fmt::format("{:.3f}", std::fabs(damping_ratio) < 5e-4 ? 0.0 : damping_ratio);
}

/// "3.21 bar below the spring's upper limit" or, past it, "21.45 bar above ..." [Pa].
std::string distance(double limit_minus_value_Pa, const char* below, const char* above) {
  return fmt::format("{:.2f} bar {}", std::fabs(to_bar(limit_minus_value_Pa)),
                     limit_minus_value_Pa >= 0.0 ? below : above);
}

std::string kN_m(double stiffness_N_m) { return fmt::format("{:.1f}", stiffness_N_m / 1e3); }

std::string passive_mode_text(const analysis::VibrationMode& m) {
  if (m.damped_frequency_Hz == 0.0) {
    return fmt::format("{} Hz undamped; overdamped, damping ratio {}",
                       hz(m.undamped_frequency_Hz), ratio(m.damping_ratio));
  }
  return fmt::format("{} Hz undamped, {} Hz damped, damping ratio {}",
                     hz(m.undamped_frequency_Hz), hz(m.damped_frequency_Hz),
                     ratio(m.damping_ratio));
}

std::string active_mode_text(const std::optional<analysis::VibrationMode>& m) {
  if (!m) return "none among the poles";
  const std::string pole =
      fmt::format("s = {:+.4g} {} {:.4g}i 1/s", m->eigenvalue_1_s.real(),
                  m->eigenvalue_1_s.imag() < 0.0 ? '-' : '+', std::fabs(m->eigenvalue_1_s.imag()));
  if (analysis::grows(*m)) {
    return fmt::format("{} Hz, UNSTABLE: it grows, doubling in {:.2g} s (damping ratio {}, {})",
                       hz(m->natural_frequency_Hz), analysis::doubling_time_s(*m),
                       ratio(m->damping_ratio), pole);
  }
  return fmt::format("{} Hz, damping ratio {} ({})", hz(m->natural_frequency_Hz),
                     ratio(m->damping_ratio), pole);
}

}  // namespace

ordered_json car_json(const analysis::CarDescription& d) {
  const analysis::StaticPoint& p = d.static_point;
  const analysis::TravelAtRest& t = d.travel;
  ordered_json j;
  j["scenario"] = d.scenario;
  j["source"] = d.source;
  j["preset"] = d.preset;
  j["sprung_mass_kg"] = d.sprung_mass_kg;
  j["unsprung_mass_kg"] = d.unsprung_mass_kg;
  ordered_json s;
  s["pressure_bar_abs"] = to_bar(p.pressure_Pa);
  s["pressure_bar_gauge"] = to_bar(p.pressure_Pa - p.atmospheric_pressure_Pa);
  s["atmospheric_pressure_bar"] = to_bar(p.atmospheric_pressure_Pa);
  s["spring_min_pressure_bar_abs"] = to_bar(p.min_pressure_Pa);
  s["spring_max_pressure_bar_abs"] = to_bar(p.max_pressure_Pa);
  s["below_spring_max_bar"] = to_bar(p.max_pressure_Pa - p.pressure_Pa);
  s["above_spring_min_bar"] = to_bar(p.pressure_Pa - p.min_pressure_Pa);
  s["fraction_of_spring_max"] = p.pressure_Pa / p.max_pressure_Pa;
  s["supply"] = p.reservoir ? "reservoir" : "valve";
  s["supply_pressure_bar_abs"] = to_bar(p.supply_pressure_Pa);
  s["reservoir_cut_in_bar_abs"] =
      p.reservoir ? ordered_json(to_bar(p.reservoir_cut_in_Pa)) : ordered_json(nullptr);
  s["below_supply_bar"] = to_bar(p.supply_pressure_Pa - p.pressure_Pa);
  s["fraction_of_supply"] = p.pressure_Pa / p.supply_pressure_Pa;
  s["effective_area_m2"] = p.effective_area_m2;
  s["volume_m3"] = p.volume_m3;
  s["air_mass_g"] = p.air_mass_kg * kGrams_per_kg;
  s["volume_at_compression_limit_m3"] = p.volume_at_compression_limit_m3;
  s["zero_volume_travel_m"] = optional_number(p.zero_volume_travel_m);
  j["static"] = s;
  const double tyre = d.tyre_stiffness_N_m;
  j["passive_closed_valve"] = passive_json(d.closed_valve, tyre);
  j["passive_reference"] =
      d.passive_reference ? passive_json(*d.passive_reference, tyre) : ordered_json(nullptr);
  j["active"] = d.active ? active_json(*d.active) : ordered_json(nullptr);
  ordered_json tr;
  tr["extension_m"] = t.extension_m;
  tr["compression_m"] = t.compression_m;
  tr["limited_by"] = t.to_bump_stops ? "bump_stops" : "stroke";
  tr["road_max_height_m"] = t.road_max_height_m;
  tr["road_min_height_m"] = t.road_min_height_m;
  tr["road_speed_m_s"] = optional_number(t.road_speed_m_s);
  tr["road_speed_km_h"] =
      t.road_speed_m_s ? ordered_json(*t.road_speed_m_s * kKm_h_per_m_s) : ordered_json(nullptr);
  j["travel"] = tr;
  j["warnings"] = d.warnings;
  return j;
}

std::string car_text(const analysis::CarDescription& d) {
  const analysis::StaticPoint& p = d.static_point;
  const analysis::TravelAtRest& t = d.travel;
  std::string out;
  out += line("static pressure",
              fmt::format("{:.2f} bar abs ({:.2f} bar gauge) for {:g} kg on {:.4g} m^2",
                          to_bar(p.pressure_Pa), to_bar(p.pressure_Pa - p.atmospheric_pressure_Pa),
                          d.sprung_mass_kg, p.effective_area_m2));
  out += line("pressure range",
              fmt::format("{} the spring's upper limit ({:g} bar), {} its lower ({:g} bar)",
                          distance(p.max_pressure_Pa - p.pressure_Pa, "below", "above"),
                          to_bar(p.max_pressure_Pa),
                          distance(p.pressure_Pa - p.min_pressure_Pa, "above", "below"),
                          to_bar(p.min_pressure_Pa)));
  const std::string cut_in = p.reservoir ? fmt::format(", its compressor starts at {:g} bar",
                                                       to_bar(p.reservoir_cut_in_Pa))
                                         : std::string();
  out += line("supply", fmt::format("{} the {} ({:g} bar{})",
                                    distance(p.supply_pressure_Pa - p.pressure_Pa, "below", "above"),
                                    p.reservoir ? "reservoir's initial pressure" : "valve's supply",
                                    to_bar(p.supply_pressure_Pa), cut_in));
  std::string spring =
      fmt::format("{:#.3g} L and {:#.3g} g of air at rest; {:#.3g} L at the compression limit",
                  p.volume_m3 * kLitres_per_m3, p.air_mass_kg * kGrams_per_kg,
                  p.volume_at_compression_limit_m3 * kLitres_per_m3);
  if (p.zero_volume_travel_m) {
    spring += fmt::format("; V0 + A zeta = 0 at zeta = {:.4f} m", *p.zero_volume_travel_m);
  }
  out += line("air spring", spring);

  const auto passive = [&](const std::string& label, const analysis::PassiveCar& car,
                           const std::string& parts) {
    out +=
        line(label, fmt::format("K {} kN/m ({}), C {:g} N s/m, Kt {} kN/m", kN_m(car.stiffness_N_m),
                                parts, car.damping_N_s_m, kN_m(d.tyre_stiffness_N_m)));
    out += line("  body mode", passive_mode_text(car.modes.body));
    out += line("  wheel mode", passive_mode_text(car.modes.wheel));
  };
  const analysis::PassiveCar& closed = d.closed_valve;
  std::string parts = fmt::format("Ka {} + air {}", kN_m(closed.elastic_stiffness_N_m),
                                  kN_m(closed.air_stiffness_N_m));
  if (closed.stop_stiffness_N_m != 0.0) parts += " + stops " + kN_m(closed.stop_stiffness_N_m);
  passive("passive, valve closed", closed, parts);
  if (d.passive_reference) {
    std::string ref = "K_pas " + kN_m(d.passive_reference->elastic_stiffness_N_m);
    if (d.passive_reference->stop_stiffness_N_m != 0.0) {
      ref += " + stops " + kN_m(d.passive_reference->stop_stiffness_N_m);
    }
    passive("passive reference", *d.passive_reference, ref);
  }
  if (d.active) {
    const analysis::ActiveLoopModes& a = *d.active;
    if (!a.linearised) {
      out += line("active", a.reason);
    } else {
      out += line(
          "active, linearised",
          fmt::format("{} at {:g} Hz, {} side of the valve{}; of its {} poles the body-like "
                      "(|x1| >= |x3|) and wheel-like nearest the passive modes{}",
                      a.controller, a.sample_rate_Hz, analysis::to_string(a.side),
                      a.side_note.empty() ? std::string() : " (" + a.side_note + ")", a.pole_count,
                      a.growing_pole_count > 0
                          ? fmt::format("; UNSTABLE: {} of them grow{}", a.growing_pole_count,
                                        a.growing_pole_count == 1 ? "s" : "")
                          : std::string()));
      out += line("  body-like mode", active_mode_text(a.body));
      out += line("  wheel-like mode", active_mode_text(a.wheel));
    }
  }
  out += line(
      "stroke at rest",
      fmt::format("{:.3f} m in extension, {:.3f} m in compression ({})", t.extension_m,
                  t.compression_m, t.to_bump_stops ? "to the bump stops" : "vehicle.stroke_*_m"));
  std::string road =
      fmt::format("rises {:.3f} m, dips {:.3f} m", std::max(0.0, t.road_max_height_m),
                  std::max(0.0, -t.road_min_height_m));
  road += t.road_speed_m_s ? fmt::format("; speed {:.3g} m/s ({:.3g} km/h)", *t.road_speed_m_s,
                                         *t.road_speed_m_s * kKm_h_per_m_s)
                           : std::string("; no speed (a road in time)");
  out += line("road", road);
  if (d.warnings.empty()) out += line("warnings", "none");
  for (const std::string& w : d.warnings) out += line("warning", w);
  return out;
}

}  // namespace airsusp::io
