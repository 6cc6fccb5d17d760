#include "consistency.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <vector>

#include "airsusp/control/controller_registry.hpp"
#include "airsusp/io/number_text.hpp"

namespace airsusp::io::scenario_detail {

namespace {

/// "key = value unit" of a key in messages, with the reader's prefix ("design.").
std::string given(const Reader& reader, const std::string& key, double value,
                  const std::string& unit) {
  return fmt::format("{}{} = {} {}", reader.prefix(), key, number_text(value), unit);
}

/// A quantity derived from the keys, to four digits.
std::string derived(double v) { return fmt::format("{:.4g}", v); }

/// The first of `keys` that the file or a --set gave (the one to blame), else the first.
std::string blamed(const Reader& reader, std::initializer_list<const char*> keys) {
  for (const char* k : keys) {
    if (reader.was_set(k)) return k;
  }
  return *keys.begin();
}

/// A key of a check of several keys, with its value.
struct Involved {
  std::string key;
  double value;
  std::string unit;
};

/// "value V unit with k1 = v1 u1, k2 = v2 u2 and …": the blamed key's value, then every
/// other key involved.
std::string involving(const Reader& reader, const std::string& blamed_key,
                      const std::vector<Involved>& keys) {
  std::string value, others;
  std::size_t n = 0, count = 0;
  for (const Involved& k : keys) count += k.key != blamed_key;
  for (const Involved& k : keys) {
    if (k.key == blamed_key) {
      value = fmt::format("value {} {}", number_text(k.value), k.unit);
      continue;
    }
    ++n;
    others += n == 1 ? " with " : (n == count ? " and " : ", ");
    others += given(reader, k.key, k.value, k.unit);
  }
  return value + others;
}

}  // namespace

void check_key_combinations(const Reader& reader, const Scenario& scenario,
                            const std::string& prefix) {
  const auto& a = scenario.setup.active;
  if (scenario.name.empty() ||
      scenario.name.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                      "0123456789_.-") != std::string::npos ||
      scenario.name.size() > 100 || scenario.name.front() == '.' || scenario.name.front() == '-') {
    // It names files (NAME_active.csv): short, visible, not an option.
    reader.fail_at("name",
                   fmt::format("value '{}' is not a plain name; accepted 1 to 100 "
                               "letters, digits and _ . -, not starting with . or -",
                               scenario.name.size() > 120 ? scenario.name.substr(0, 100) + "..."
                                                          : scenario.name));
  }
  if (a.valve.supply_pressure_Pa <= a.gas.atmospheric_pressure_Pa) {
    reader.fail_at(
        "valve.supply_pressure_bar",
        fmt::format("value {} is not above {}gas.atmospheric_pressure_bar = {}; "
                    "accepted (Patm, inf) bar",
                    a.valve.supply_pressure_Pa / 1e5, prefix, a.gas.atmospheric_pressure_Pa / 1e5));
  }
  if (a.spring.min_pressure_Pa >= a.spring.max_pressure_Pa) {
    reader.fail_at(
        "air_spring.max_pressure_bar",
        fmt::format("value {} is not above {}air_spring.min_pressure_bar = {}; accepted "
                    "(min_pressure_bar, inf) bar",
                    a.spring.max_pressure_Pa / 1e5, prefix, a.spring.min_pressure_Pa / 1e5));
  }

  if (!control::controller_entry(scenario.setup.controller.type).continuous_time &&
      !scenario.setup.ecu.sampled) {
    reader.fail_at("controller.type",
                   fmt::format("value '{}' needs ecu.sampled: true (only the thesis backstepping "
                               "runs in continuous time)",
                               scenario.setup.controller.type));
  }
  // A design that assumes a delay carries a predictor whose memory is sized once.
  if (!prefix.empty() && scenario.setup.ecu.delay_samples > control::kMaxDesignDelaySamples) {
    reader.fail_at("ecu.delay_samples",
                   fmt::format("value {} is out of range for a design model; accepted [0, {}] "
                               "(the memory of the predictor a designed delay needs)",
                               scenario.setup.ecu.delay_samples, control::kMaxDesignDelaySamples));
  }
  // The BDF order limit is CVODE's BDF's alone: refused where a run would ignore it.
  const sim::SolverOptions& solver = scenario.setup.solver;
  if (prefix.empty() && solver.max_order != sim::SolverOptions{}.max_order) {
    for (const sim::SuspensionSystem system : scenario.systems) {
      const sim::IntegrationMethod method =
          solver.method.value_or(sim::default_integration_method(scenario.setup_for(system)));
      if (method == sim::IntegrationMethod::kCvodeBdf) continue;
      reader.fail_at(
          "solver.max_order",
          fmt::format("value {} applies to cvode_bdf only, and with {}solver.method: {} the {} "
                      "run integrates with {}; set solver.method: cvode_bdf, or leave max_order "
                      "at {}",
                      solver.max_order, prefix, solver.method ? sim::to_string(*solver.method) : "auto",
                      sim::to_string(system), sim::to_string(method), sim::SolverOptions{}.max_order));
    }
  }
  if (scenario.setup.spool_dynamics && !scenario.setup.ecu.sampled) {
    reader.fail_at("valve.spool_dynamics",
                   "value true needs ecu.sampled: true (the spool lag is integrated between "
                   "ECU samples)");
  }
}

void check_static_equilibrium(const Reader& reader, const Scenario& s, bool active_runs) {
  const auto& a = s.setup.active;
  const auto& car = a.car;
  const double patm = a.gas.atmospheric_pressure_Pa;
  const double area = physics::static_area_m2(a);
  const double p0 = physics::static_pressure_Pa(a);
  const double p_min = a.spring.min_pressure_Pa;
  const double p_max = a.spring.max_pressure_Pa;
  const bool table = s.spring_characteristic == "table";
  const char* area_key = table ? "air_spring.table_file" : "air_spring.effective_area_m2";
  const std::vector<Involved> weight_keys = {
      {"vehicle.sprung_mass_kg", car.sprung_mass_kg, "kg"},
      {"vehicle.gravity_m_s2", car.gravity_m_s2, "m/s^2"},
      {area_key, area, table ? "m^2 (its A at the static height)" : "m^2"},
      {"gas.atmospheric_pressure_bar", patm / 1e5, "bar"}};

  const double load = physics::static_wheel_load_N(car);
  if (!std::isfinite(load)) {
    const std::string key = blamed(
        reader, {"vehicle.sprung_mass_kg", "vehicle.unsprung_mass_kg", "vehicle.gravity_m_s2"});
    reader.fail_at(key,
                   fmt::format("{} gives a static wheel load (Mb + Mus) g that is not "
                               "finite; accepted masses and gravity whose product is a "
                               "finite force [N]",
                               involving(reader, key,
                                         {{"vehicle.sprung_mass_kg", car.sprung_mass_kg, "kg"},
                                          {"vehicle.unsprung_mass_kg", car.unsprung_mass_kg, "kg"},
                                          {"vehicle.gravity_m_s2", car.gravity_m_s2, "m/s^2"}})));
  }
  if (!active_runs) return;
  // Mb g / A(0) [Pa] the range asks of the body: (p_min - Patm, p_max - Patm).
  const double weight = car.sprung_mass_kg * car.gravity_m_s2;
  const double mb_low = (p_min - patm) * area / car.gravity_m_s2;
  const double mb_high = (p_max - patm) * area / car.gravity_m_s2;
  if (!std::isfinite(p0) || !(p0 > p_min) || !(p0 < p_max)) {
    const bool high = !(p0 < p_max);
    std::vector<Involved> keys = weight_keys;
    keys.push_back({high ? "air_spring.max_pressure_bar" : "air_spring.min_pressure_bar",
                    (high ? p_max : p_min) / 1e5, "bar"});
    const std::string key =
        blamed(reader, high ? std::initializer_list<const char*>{"vehicle.sprung_mass_kg", area_key,
                                                                 "air_spring.max_pressure_bar",
                                                                 "vehicle.gravity_m_s2"}
                            : std::initializer_list<const char*>{area_key, "vehicle.sprung_mass_kg",
                                                                 "air_spring.min_pressure_bar",
                                                                 "gas.atmospheric_pressure_bar"});
    const std::string accepted =
        mb_high > 0.0
            ? fmt::format(
                  "with the other values as they are, {}vehicle.sprung_mass_kg in ({}, {}) "
                  "kg or {}{} in ({}, {}) m^2",
                  reader.prefix(), derived(std::max(0.0, mb_low)), derived(mb_high),
                  reader.prefix(), area_key, derived(weight / (p_max - patm)),
                  p_min > patm ? derived(weight / (p_min - patm)) : "inf")
            : "a working range above the atmosphere";
    reader.fail_at(
        key,
        fmt::format("{} gives the static pressure that carries the body P0 = Patm + Mb g / "
                    "A(0) = {} bar, {} the spring's working range [{}, {}] bar; accepted: P0 "
                    "inside that range, i.e. {}",
                    involving(reader, key, keys), derived(p0 / 1e5), high ? "above" : "not above",
                    number_text(p_min / 1e5), number_text(p_max / 1e5), accepted));
  }
  // The supply must be able to fill the spring at its static height.
  const bool reservoir = s.reservoir_enabled;
  const char* supply_key = reservoir ? "supply.cut_out_bar" : "valve.supply_pressure_bar";
  const double supply = reservoir ? s.reservoir.cut_out_Pa : a.valve.supply_pressure_Pa;
  if (!(supply > p0)) {
    std::vector<Involved> keys = {{supply_key, supply / 1e5, "bar"}};
    keys.insert(keys.end(), weight_keys.begin(), weight_keys.end());
    const std::string key = blamed(reader, {supply_key, "vehicle.sprung_mass_kg", area_key});
    reader.fail_at(
        key, fmt::format("{} puts the supply at or below the static pressure P0 = Patm + Mb g / "
                         "A(0) = {} bar: {}; accepted {}{} > {} bar",
                         involving(reader, key, keys), derived(p0 / 1e5),
                         reservoir ? "the compressor would stop before the reservoir could fill "
                                     "the spring"
                                   : "the valve could not fill the spring at its static height",
                         reader.prefix(), supply_key, derived(p0 / 1e5)));
  }
}

void check_trace_memory(const Reader& reader, const Scenario& s) {
  constexpr double kColumns = 23.0;  // the widest row (active, with a reservoir)
  const double rows = s.setup.duration_s * s.setup.sample_rate_Hz + 1.0;
  if (s.setup.duration_s * s.setup.sample_rate_Hz < 1.0) {
    const std::string key = blamed(reader, {"duration_s", "output.sample_rate_Hz"});
    reader.fail_at(key,
                   fmt::format("{} gives no output sample after t = 0; accepted duration_s "
                               ">= 1 / sample_rate_Hz = {} s",
                               involving(reader, key,
                                         {{"duration_s", s.setup.duration_s, "s"},
                                          {"output.sample_rate_Hz", s.setup.sample_rate_Hz, "Hz"}}),
                               derived(1.0 / s.setup.sample_rate_Hz)));
  }
  const double mib = rows * kColumns * 8.0 * static_cast<double>(s.systems.size()) / 1048576.0;
  if (mib > s.max_trace_MiB) {
    const std::string key =
        blamed(reader, {"duration_s", "output.sample_rate_Hz", "output.max_trace_MiB"});
    reader.fail_at(
        key, fmt::format("{} makes {:.4g} trace rows per system, {:.4g} MiB for {} system{}; "
                         "accepted: duration_s x sample_rate_Hz up to {:.4g} rows, or a larger "
                         "output.max_trace_MiB if the machine has the memory",
                         involving(reader, key,
                                   {{"duration_s", s.setup.duration_s, "s"},
                                    {"output.sample_rate_Hz", s.setup.sample_rate_Hz, "Hz"},
                                    {"output.max_trace_MiB", s.max_trace_MiB, "MiB"}}),
                         rows, mib, s.systems.size(), s.systems.size() == 1 ? "" : "s",
                         s.max_trace_MiB * 1048576.0 /
                             (kColumns * 8.0 * static_cast<double>(s.systems.size()))));
  }
}

}  // namespace airsusp::io::scenario_detail
