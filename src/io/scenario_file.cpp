#include "airsusp/io/scenario_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string_view>
#include <type_traits>

#include "airsusp/io/atomic_file.hpp"
#include "airsusp/io/fingerprint.hpp"
#include "airsusp/io/number_text.hpp"
#include "airsusp/io/profile_csv.hpp"
#include "airsusp/physics/iso8608.hpp"
#include "airsusp/physics/road_profiles.hpp"

namespace airsusp::io {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------
// Accepted ranges and the fields of the schema.

struct Range {
  double lo = -kInf;
  double hi = kInf;
  bool lo_open = false;
  bool hi_open = false;

  bool contains(double v) const {
    const bool above = lo_open ? v > lo : v >= lo;
    const bool below = hi_open ? v < hi : v <= hi;
    return above && below;
  }
};

Range positive() { return {0.0, kInf, true, true}; }
Range non_negative() { return {0.0, kInf, false, true}; }
Range closed(double lo, double hi) { return {lo, hi, false, false}; }
Range open_closed(double lo, double hi) { return {lo, hi, true, false}; }
Range open(double lo, double hi) { return {lo, hi, true, true}; }

std::string range_text(const Range& r, const std::string& unit) {
  if (std::isinf(r.lo) && std::isinf(r.hi))
    return unit.empty() ? "any value" : "any value, " + unit;
  std::string text = fmt::format("{}{}, {}{}", r.lo_open ? "(" : "[", number_text(r.lo),
                                 number_text(r.hi), r.hi_open ? ")" : "]");
  if (!unit.empty()) text += " " + unit;
  return text;
}

enum class Kind { kNumber, kInteger, kBool, kText, kChoice };

/// One key of the schema, bound to a place in a target object T.
template <class T>
struct Field {
  std::string key;
  Kind kind = Kind::kNumber;
  std::string unit;  ///< unit of the value in the file
  std::string doc;
  Range range;
  std::vector<std::string> choices;
  std::function<double(const T&)> get_number;
  std::function<void(T&, double)> set_number;
  std::function<std::string(const T&)> get_text;
  std::function<void(T&, const std::string&)> set_text;
};

/// A number in the file; `scale` converts it to SI (1e5 for bar).
template <class T, class Access>
Field<T> number(std::string key, std::string unit, std::string doc, Range range, Access access,
                double scale = 1.0) {
  Field<T> f;
  f.key = std::move(key);
  f.kind = Kind::kNumber;
  f.unit = std::move(unit);
  f.doc = std::move(doc);
  f.range = range;
  f.get_number = [access, scale](const T& t) { return access(const_cast<T&>(t)) / scale; };
  f.set_number = [access, scale](T& t, double v) { access(t) = v * scale; };
  return f;
}

template <class T, class Access>
Field<T> integer(std::string key, std::string unit, std::string doc, Range range, Access access) {
  Field<T> f;
  f.key = std::move(key);
  f.kind = Kind::kInteger;
  f.unit = std::move(unit);
  f.doc = std::move(doc);
  f.range = range;
  f.get_number = [access](const T& t) { return static_cast<double>(access(const_cast<T&>(t))); };
  f.set_number = [access](T& t, double v) {
    auto& place = access(t);
    place = static_cast<std::remove_reference_t<decltype(place)>>(v);
  };
  return f;
}

template <class T, class Access>
Field<T> flag(std::string key, std::string doc, Access access) {
  Field<T> f;
  f.key = std::move(key);
  f.kind = Kind::kBool;
  f.doc = std::move(doc);
  f.get_text = [access](const T& t) {
    return std::string(access(const_cast<T&>(t)) ? "true" : "false");
  };
  f.set_text = [access](T& t, const std::string& v) { access(t) = v == "true"; };
  return f;
}

template <class T, class Access>
Field<T> text(std::string key, std::string doc, Access access) {
  Field<T> f;
  f.key = std::move(key);
  f.kind = Kind::kText;
  f.doc = std::move(doc);
  f.get_text = [access](const T& t) { return std::string(access(const_cast<T&>(t))); };
  f.set_text = [access](T& t, const std::string& v) { access(t) = v; };
  return f;
}

template <class T, class Get, class Set>
Field<T> choice(std::string key, std::string doc, std::vector<std::string> choices, Get get,
                Set set) {
  Field<T> f;
  f.key = std::move(key);
  f.kind = Kind::kChoice;
  f.doc = std::move(doc);
  f.choices = std::move(choices);
  f.get_text = get;
  f.set_text = set;
  return f;
}

/// A mapping of fields and nested sections.
template <class T>
struct Section {
  std::string key;  ///< empty for the root
  std::string doc;
  std::vector<Field<T>> fields;
  std::vector<Section<T>> children;
};

// ---------------------------------------------------------------------------------------
// The parts of a scenario that are built after reading: the road and the body forces.

struct RoadSpec {
  std::string type = "bump";
  double start_s = 0.5;
  double height_m = 0.05;
  double frequency_Hz = 4.0;
  int count = 3;
  double spacing_s = 0.5;
  double rise_time_s = 0.0;
  double depth_m = 0.05;
  double duration_s = 0.1;
  double edge_s = 0.02;
  double amplitude_m = 0.01;
  double end_s = kInf;
  double f_start_Hz = 0.5;
  double f_end_Hz = 20.0;
  bool logarithmic = true;
  std::string road_class = "C";
  double speed_m_s = 20.0;
  double speed_km_h = 72.0;  ///< read as speed_m_s = speed_km_h / 3.6; never written
  double seed = 1.0;
  double n_min_cycles_m = 0.01;
  double n_max_cycles_m = 10.0;
  int wave_count = 200;
  double fade_in_s = 0.5;
  std::string file;
  std::string time_column = "t_s";
  std::string distance_column;
  std::string height_column = "height_m";
  double height_scale = 1.0;
};

struct ForceSpec {
  std::string type = "pulse";
  double start_s = 1.0;
  double end_s = 4.0;
  double force_N = -1920.0;
  double from_N = 0.0;
  double to_N = -1920.0;
  bool hold = true;
  std::string file;
  std::string time_column = "t_s";
  std::string force_column = "force_N";
};

// Function-local, so that loading a scenario during static initialisation (a benchmark's
// registration, say) never meets an unconstructed list.
const std::vector<std::string>& road_types() {
  static const std::vector<std::string> types = {
      "flat", "bump", "bumps", "step", "pothole", "sine", "swept_sine", "iso8608", "profile"};
  return types;
}
const std::vector<std::string>& force_types() {
  static const std::vector<std::string> types = {"pulse", "ramp", "table"};
  return types;
}

/// The keys of each road type, with their defaults for that type.
std::vector<Field<RoadSpec>> road_fields(const std::string& type) {
  using F = Field<RoadSpec>;
  std::vector<F> f;
  // The same speed in km/h, for the roads that have one; the loader turns it into speed_m_s.
  auto speed_km_h = [] {
    return number<RoadSpec>("speed_km_h", "km/h", "vehicle speed in km/h, instead of speed_m_s",
                            positive(), [](RoadSpec& r) -> double& { return r.speed_km_h; });
  };
  auto start = [](std::string doc) {
    return number<RoadSpec>("start_s", "s", std::move(doc), non_negative(),
                            [](RoadSpec& r) -> double& { return r.start_s; });
  };
  if (type == "bump" || type == "bumps") {
    f.push_back(start("time the (first) bump starts"));
    f.push_back(
        number<RoadSpec>("height_m", "m", "bump height 2a of r = a (1 - cos(2 pi f t)) [5.2]",
                         non_negative(), [](RoadSpec& r) -> double& { return r.height_m; }));
    f.push_back(number<RoadSpec>("frequency_Hz", "Hz", "f of [5.2]; the bump lasts 1/f", positive(),
                                 [](RoadSpec& r) -> double& { return r.frequency_Hz; }));
    if (type == "bumps") {
      f.push_back(integer<RoadSpec>("count", "", "number of bumps", closed(1, 100000),
                                    [](RoadSpec& r) -> int& { return r.count; }));
      f.push_back(number<RoadSpec>("spacing_s", "s", "time from one bump's start to the next's",
                                   positive(), [](RoadSpec& r) -> double& { return r.spacing_s; }));
    }
  } else if (type == "step") {
    f.push_back(start("time the step starts"));
    f.push_back(number<RoadSpec>("height_m", "m", "step height (negative: a step down)", Range{},
                                 [](RoadSpec& r) -> double& { return r.height_m; }));
    f.push_back(number<RoadSpec>("rise_time_s", "s", "half-cosine rise; 0 for a sharp step",
                                 non_negative(),
                                 [](RoadSpec& r) -> double& { return r.rise_time_s; }));
  } else if (type == "pothole") {
    f.push_back(start("time the tyre enters the pothole"));
    f.push_back(number<RoadSpec>("depth_m", "m", "depth, positive down", non_negative(),
                                 [](RoadSpec& r) -> double& { return r.depth_m; }));
    f.push_back(number<RoadSpec>("duration_s", "s", "time spent in the pothole", positive(),
                                 [](RoadSpec& r) -> double& { return r.duration_s; }));
    f.push_back(number<RoadSpec>("edge_s", "s", "half-cosine edges; 0 for sharp edges",
                                 non_negative(), [](RoadSpec& r) -> double& { return r.edge_s; }));
  } else if (type == "sine") {
    f.push_back(number<RoadSpec>("amplitude_m", "m", "amplitude a of r = a sin(2 pi f (t - start))",
                                 non_negative(),
                                 [](RoadSpec& r) -> double& { return r.amplitude_m; }));
    f.push_back(number<RoadSpec>("frequency_Hz", "Hz", "frequency f", positive(),
                                 [](RoadSpec& r) -> double& { return r.frequency_Hz; }));
    f.push_back(start("time the sine starts"));
    f.push_back(number<RoadSpec>("end_s", "s", "time it ends (inf: never)", closed(0.0, kInf),
                                 [](RoadSpec& r) -> double& { return r.end_s; }));
  } else if (type == "swept_sine") {
    f.push_back(number<RoadSpec>("amplitude_m", "m", "amplitude of the chirp", non_negative(),
                                 [](RoadSpec& r) -> double& { return r.amplitude_m; }));
    f.push_back(number<RoadSpec>("f_start_Hz", "Hz", "frequency at the start", positive(),
                                 [](RoadSpec& r) -> double& { return r.f_start_Hz; }));
    f.push_back(number<RoadSpec>("f_end_Hz", "Hz", "frequency at the end", positive(),
                                 [](RoadSpec& r) -> double& { return r.f_end_Hz; }));
    f.push_back(start("time the sweep starts"));
    f.push_back(number<RoadSpec>("duration_s", "s", "length of the sweep", positive(),
                                 [](RoadSpec& r) -> double& { return r.duration_s; }));
    f.push_back(flag<RoadSpec>("logarithmic", "logarithmic sweep (false: linear)",
                               [](RoadSpec& r) -> bool& { return r.logarithmic; }));
  } else if (type == "iso8608") {
    f.push_back(choice<RoadSpec>(
        "road_class", "ISO 8608 class, A (best) to H", {"A", "B", "C", "D", "E", "F", "G", "H"},
        [](const RoadSpec& r) { return r.road_class; },
        [](RoadSpec& r, const std::string& v) { r.road_class = v; }));
    f.push_back(number<RoadSpec>("speed_m_s", "m/s",
                                 "vehicle speed v; time frequency f = n v (or speed_km_h)",
                                 positive(), [](RoadSpec& r) -> double& { return r.speed_m_s; }));
    f.push_back(speed_km_h());
    f.push_back(integer<RoadSpec>("seed", "", "random phases; same seed, same road",
                                  closed(0, 9007199254740992.0),
                                  [](RoadSpec& r) -> double& { return r.seed; }));
    f.push_back(number<RoadSpec>("n_min_cycles_m", "cycles/m", "lowest spatial frequency",
                                 positive(),
                                 [](RoadSpec& r) -> double& { return r.n_min_cycles_m; }));
    f.push_back(number<RoadSpec>("n_max_cycles_m", "cycles/m", "highest spatial frequency",
                                 positive(),
                                 [](RoadSpec& r) -> double& { return r.n_max_cycles_m; }));
    f.push_back(integer<RoadSpec>("wave_count", "", "number of sinusoids in the sum",
                                  closed(1, 100000),
                                  [](RoadSpec& r) -> int& { return r.wave_count; }));
    f.push_back(start("time the road starts"));
    f.push_back(number<RoadSpec>("fade_in_s", "s", "half-cosine fade-in from a flat road",
                                 non_negative(),
                                 [](RoadSpec& r) -> double& { return r.fade_in_s; }));
  } else if (type == "profile") {
    f.push_back(text<RoadSpec>("file", "CSV file, relative to this scenario's folder",
                               [](RoadSpec& r) -> std::string& { return r.file; }));
    f.push_back(text<RoadSpec>("time_column", "column of time [s] (used without distance_column)",
                               [](RoadSpec& r) -> std::string& { return r.time_column; }));
    f.push_back(text<RoadSpec>("distance_column",
                               "column of distance [m]; then t = start_s + x / speed_m_s",
                               [](RoadSpec& r) -> std::string& { return r.distance_column; }));
    f.push_back(text<RoadSpec>("height_column", "column of road height",
                               [](RoadSpec& r) -> std::string& { return r.height_column; }));
    f.push_back(number<RoadSpec>("height_scale", "m per unit", "factor on the height column",
                                 Range{}, [](RoadSpec& r) -> double& { return r.height_scale; }));
    f.push_back(number<RoadSpec>("speed_m_s", "m/s",
                                 "speed over a profile given by distance (or speed_km_h)",
                                 positive(), [](RoadSpec& r) -> double& { return r.speed_m_s; }));
    f.push_back(speed_km_h());
    f.push_back(start("time of the profile's first sample (with distance_column)"));
  }
  return f;
}

/// The keys of a road type as written out (`defaults`, resolved scenarios): speed_km_h is
/// only another way in to speed_m_s.
std::vector<Field<RoadSpec>> written_road_fields(const std::string& type) {
  std::vector<Field<RoadSpec>> fields = road_fields(type);
  std::erase_if(fields, [](const Field<RoadSpec>& f) { return f.key == "speed_km_h"; });
  return fields;
}

/// Defaults of each road type, so that `type: X` alone is a sensible road.
RoadSpec road_defaults(const std::string& type) {
  RoadSpec r;
  r.type = type;
  if (type == "step") {
    r.start_s = 0.5;
    r.height_m = 0.05;
    r.rise_time_s = 0.0;
  } else if (type == "sine") {
    r.start_s = 0.0;
    r.frequency_Hz = 1.5;
  } else if (type == "swept_sine") {
    r.start_s = 0.0;
    r.duration_s = 20.0;
  } else if (type == "iso8608") {
    r.start_s = 0.0;
  } else if (type == "profile") {
    r.start_s = 0.0;
  }
  return r;
}

std::vector<Field<ForceSpec>> force_fields(const std::string& type) {
  std::vector<Field<ForceSpec>> f;
  auto at = [](std::string key, std::string doc, double ForceSpec::*m, Range r = non_negative()) {
    return number<ForceSpec>(std::move(key), "s", std::move(doc), r,
                             [m](ForceSpec& s) -> double& { return s.*m; });
  };
  if (type == "pulse") {
    f.push_back(at("start_s", "time the force starts", &ForceSpec::start_s));
    f.push_back(at("end_s", "time it ends", &ForceSpec::end_s));
    f.push_back(number<ForceSpec>("force_N", "N", "force on the body, positive up", Range{},
                                  [](ForceSpec& s) -> double& { return s.force_N; }));
  } else if (type == "ramp") {
    f.push_back(at("start_s", "time the ramp starts", &ForceSpec::start_s));
    f.push_back(at("end_s", "time it reaches to_N", &ForceSpec::end_s));
    f.push_back(number<ForceSpec>("from_N", "N", "force at start_s, positive up", Range{},
                                  [](ForceSpec& s) -> double& { return s.from_N; }));
    f.push_back(number<ForceSpec>("to_N", "N", "force at end_s, positive up", Range{},
                                  [](ForceSpec& s) -> double& { return s.to_N; }));
    f.push_back(flag<ForceSpec>("hold", "keep to_N after end_s (false: drop to 0)",
                                [](ForceSpec& s) -> bool& { return s.hold; }));
  } else if (type == "table") {
    f.push_back(text<ForceSpec>("file", "CSV file, relative to this scenario's folder",
                                [](ForceSpec& s) -> std::string& { return s.file; }));
    f.push_back(text<ForceSpec>("time_column", "column of time [s]",
                                [](ForceSpec& s) -> std::string& { return s.time_column; }));
    f.push_back(text<ForceSpec>("force_column", "column of force [N], positive up",
                                [](ForceSpec& s) -> std::string& { return s.force_column; }));
  }
  return f;
}

// ---------------------------------------------------------------------------------------
// The schema of a scenario.

using sim::RunStatus;
using sim::SuspensionSystem;

const std::vector<std::string>& statuses() {
  static const std::vector<std::string> list = {"ok", "actuator_limit", "non_physical_state",
                                                "solver_failure"};
  return list;
}

RunStatus status_from(const std::string& s) {
  if (s == "actuator_limit") return RunStatus::kActuatorLimit;
  if (s == "non_physical_state") return RunStatus::kNonPhysicalState;
  if (s == "solver_failure") return RunStatus::kSolverFailure;
  return RunStatus::kOk;
}

Section<Scenario> scenario_schema() {
  using S = Scenario;
  Section<S> root;
  root.fields.push_back(choice<S>(
      "preset",
      "defaults the other keys start from: thesis (SPEC, continuous law, unbounded command) or "
      "realistic (+-5 V, 60 Hz spool, 1 kHz ECU, tabulated spring, bump stops, LQR)",
      {"thesis", "realistic"}, [](const S& s) { return s.preset; },
      [](S& s, const std::string& v) { s.preset = v; }));
  root.fields.push_back(text<S>("name", "names the outputs: letters, digits, _ . -",
                                [](S& s) -> std::string& { return s.name; }));
  root.fields.push_back(text<S>("description", "one line for tables; empty: said of the road",
                                [](S& s) -> std::string& { return s.description; }));
  root.fields.push_back(choice<S>(
      "systems", "which suspensions run", {"both", "active", "passive"},
      [](const S& s) {
        if (s.systems.size() == 2) return std::string("both");
        return std::string(sim::to_string(s.systems.front()));
      },
      [](S& s, const std::string& v) {
        if (v == "both") s.systems = {SuspensionSystem::kActive, SuspensionSystem::kPassive};
        if (v == "active") s.systems = {SuspensionSystem::kActive};
        if (v == "passive") s.systems = {SuspensionSystem::kPassive};
      }));
  root.fields.push_back(number<S>("duration_s", "s", "simulated time", open_closed(0, 1e6),
                                  [](S& s) -> double& { return s.setup.duration_s; }));

  Section<S> expected{"expected_status", "the end each run is expected to reach", {}, {}};
  for (auto system : {SuspensionSystem::kActive, SuspensionSystem::kPassive}) {
    expected.fields.push_back(choice<S>(
        sim::to_string(system), std::string("of the ") + sim::to_string(system) + " run",
        statuses(),
        [system](const S& s) { return std::string(sim::to_string(s.expected_status(system))); },
        [system](S& s, const std::string& v) { s.expected[system] = status_from(v); }));
  }

  Section<S> vehicle{"vehicle", "quarter car (Table A.1); shared by both systems", {}, {}};
  vehicle.fields = {
      number<S>("sprung_mass_kg", "kg", "Mb, body mass on this corner", positive(),
                [](S& s) -> double& { return s.setup.active.car.sprung_mass_kg; }),
      number<S>("unsprung_mass_kg", "kg", "Mus, wheel, brake and part of the suspension",
                positive(), [](S& s) -> double& { return s.setup.active.car.unsprung_mass_kg; }),
      number<S>("damping_N_s_m", "N s/m", "Ca, damper of both systems", non_negative(),
                [](S& s) -> double& { return s.setup.active.car.damping_N_s_m; }),
      number<S>("tyre_stiffness_N_m", "N/m", "Kt", positive(),
                [](S& s) -> double& { return s.setup.active.car.tyre_stiffness_N_m; }),
      number<S>("gravity_m_s2", "m/s^2", "g; sets the static pressure", open_closed(0, 100),
                [](S& s) -> double& { return s.setup.active.car.gravity_m_s2; }),
      number<S>("track_width_m", "m", "T_track of the roll angle atan(2 x1 / T) [5.1]", positive(),
                [](S& s) -> double& { return s.setup.track_width_m; }),
      number<S>("stroke_extension_m", "m", "available travel in extension (metrics)", positive(),
                [](S& s) -> double& { return s.stroke_extension_m; }),
      number<S>("stroke_compression_m", "m", "available travel in compression (metrics)",
                positive(), [](S& s) -> double& { return s.stroke_compression_m; }),
  };

  Section<S> spring{
      "air_spring",
      "the air spring: constant effective area (thesis 3.3) or a characteristic over travel",
      {},
      {}};
  spring.fields = {
      number<S>("effective_area_m2", "m^2", "A_eff", positive(),
                [](S& s) -> double& { return s.setup.active.spring.effective_area_m2; }),
      number<S>("static_volume_m3", "m^3", "V0 at the static height; V = V0 + A zeta", positive(),
                [](S& s) -> double& { return s.setup.active.spring.static_volume_m3; }),
      number<S>("stiffness_N_m", "N/m", "Ka, elastic stiffness beside A (P - P0)", non_negative(),
                [](S& s) -> double& { return s.setup.active.spring.stiffness_N_m; }),
      number<S>(
          "min_pressure_bar", "bar", "lower end of the working range, absolute", positive(),
          [](S& s) -> double& { return s.setup.active.spring.min_pressure_Pa; }, 1e5),
      number<S>(
          "max_pressure_bar", "bar", "upper end of the working range, absolute", positive(),
          [](S& s) -> double& { return s.setup.active.spring.max_pressure_Pa; }, 1e5),
      choice<S>(
          "characteristic",
          "constant: A and V = V0 + A zeta (thesis); double_convoluted: an illustrative "
          "datasheet-like table scaled to A and V0; table: the CSV of table_file",
          {"constant", "double_convoluted", "table"},
          [](const S& s) { return s.spring_characteristic; },
          [](S& s, const std::string& v) { s.spring_characteristic = v; }),
      text<S>("table_file", "CSV with columns travel_m, effective_area_m2, volume_m3",
              [](S& s) -> std::string& { return s.spring_table_file; }),
      number<S>("table_stroke_m", "m", "half-range of travel of the double_convoluted table",
                positive(), [](S& s) -> double& { return s.spring_table_stroke_m; }),
  };

  Section<S> stops{"bump_stops", "rubber stops at the stroke ends (both systems)", {}, {}};
  stops.fields = {
      flag<S>("enabled", "fit bump stops (the thesis has none)",
              [](S& s) -> bool& { return s.bump_stops_enabled; }),
      number<S>("extension_clearance_m", "m", "free travel in extension", non_negative(),
                [](S& s) -> double& { return s.bump_stops.extension_clearance_m; }),
      number<S>("compression_clearance_m", "m", "free travel in compression", non_negative(),
                [](S& s) -> double& { return s.bump_stops.compression_clearance_m; }),
      number<S>("stiffness_N_m", "N/m", "k of F = k d + k3 d^3", non_negative(),
                [](S& s) -> double& { return s.bump_stops.stiffness_N_m; }),
      number<S>("progressive_N_m3", "N/m^3", "k3 of F = k d + k3 d^3", non_negative(),
                [](S& s) -> double& { return s.bump_stops.progressive_N_m3; }),
      number<S>("damping_N_s_m", "N s/m", "damping while in contact", non_negative(),
                [](S& s) -> double& { return s.bump_stops.damping_N_s_m; }),
  };

  Section<S> supply{"supply",
                    "what feeds the valve: the thesis' infinite supply at "
                    "valve.supply_pressure_bar, or a finite reservoir with a compressor",
                    {},
                    {}};
  supply.fields = {
      flag<S>("reservoir", "a finite reservoir refilled by a compressor (active system)",
              [](S& s) -> bool& { return s.reservoir_enabled; }),
      number<S>("volume_m3", "m^3", "reservoir volume V_r", positive(),
                [](S& s) -> double& { return s.reservoir.volume_m3; }),
      number<S>(
          "initial_pressure_bar", "bar", "reservoir pressure at t = 0, absolute", positive(),
          [](S& s) -> double& { return s.reservoir.initial_pressure_Pa; }, 1e5),
      number<S>(
          "compressor_flow_g_s", "g/s", "compressor mass flow while it runs", non_negative(),
          [](S& s) -> double& { return s.reservoir.compressor_flow_kg_s; }, 1e-3),
      number<S>(
          "cut_in_bar", "bar", "the compressor starts at or below this pressure, absolute",
          positive(), [](S& s) -> double& { return s.reservoir.cut_in_Pa; }, 1e5),
      number<S>(
          "cut_out_bar", "bar", "it stops at or above this pressure (> cut_in_bar), absolute",
          positive(), [](S& s) -> double& { return s.reservoir.cut_out_Pa; }, 1e5),
  };

  Section<S> gas{"gas", "air as an ideal gas", {}, {}};
  gas.fields = {
      number<S>("polytropic_exponent", "", "k", open_closed(1, 2),
                [](S& s) -> double& { return s.setup.active.gas.polytropic_exponent; }),
      number<S>("gas_constant_J_kgK", "J/(kg K)", "R", positive(),
                [](S& s) -> double& { return s.setup.active.gas.gas_constant_J_kgK; }),
      number<S>("temperature_K", "K", "T", positive(),
                [](S& s) -> double& { return s.setup.active.gas.temperature_K; }),
      number<S>(
          "atmospheric_pressure_bar", "bar", "Patm, absolute", positive(),
          [](S& s) -> double& { return s.setup.active.gas.atmospheric_pressure_Pa; }, 1e5),
  };

  Section<S> valve{"valve", "3/3 proportional valve (thesis 3.4)", {}, {}};
  valve.fields = {
      number<S>("max_area_m2", "m^2", "Amax, orifice area at full command", positive(),
                [](S& s) -> double& { return s.setup.active.valve.max_area_m2; }),
      number<S>("max_command_V", "V", "umax, the command of full opening", positive(),
                [](S& s) -> double& { return s.setup.active.valve.max_command_V; }),
      number<S>(
          "supply_pressure_bar", "bar", "Ps, absolute; must exceed Patm", positive(),
          [](S& s) -> double& { return s.setup.active.valve.supply_pressure_Pa; }, 1e5),
      choice<S>(
          "flow_model",
          "orifice: the thesis' [3.13-3.16]; iso6358: sonic conductance C, critical ratio b and "
          "a laminar region near sigma = 1",
          {"orifice", "iso6358"},
          [](const S& s) {
            return std::string(s.setup.active.valve.iso6358 ? "iso6358" : "orifice");
          },
          [](S& s, const std::string& v) { s.setup.active.valve.iso6358 = v == "iso6358"; }),
      number<S>(
          "sonic_conductance_dm3_s_bar", "dm^3/(s bar)",
          "ISO 6358 C at full opening; 0: the C whose choked flow equals the orifice's",
          non_negative(),
          [](S& s) -> double& { return s.setup.active.valve.iso.sonic_conductance_m3_sPa; }, 1e-8),
      number<S>("critical_ratio", "", "ISO 6358 b", open(0, 1),
                [](S& s) -> double& { return s.setup.active.valve.iso.critical_ratio; }),
      flag<S>("saturate", "limit the command to +-max_command_V (the thesis does not)",
              [](S& s) -> bool& { return s.setup.valve_drive.saturate; }),
      number<S>("dead_band_V", "V", "commands below this do not open the valve", non_negative(),
                [](S& s) -> double& { return s.setup.valve_drive.dead_band_V; }),
      flag<S>("spool_dynamics", "second-order spool lag (needs ecu.sampled)",
              [](S& s) -> bool& { return s.setup.spool_dynamics; }),
      number<S>("spool_natural_frequency_Hz", "Hz", "natural frequency of the spool lag",
                positive(),
                [](S& s) -> double& { return s.setup.valve_drive.natural_frequency_Hz; }),
      number<S>("spool_damping_ratio", "", "damping ratio of the spool lag", positive(),
                [](S& s) -> double& { return s.setup.valve_drive.damping_ratio; }),
  };

  Section<S> controller{"controller", "backstepping law (chapter 4, Table B.1), SI", {}, {}};
  controller.fields = {
      choice<S>(
          "type",
          "control law; all but the thesis backstepping need ecu.sampled (see docs/controllers.md)",
          control::controller_type_names(),
          [](const S& s) { return std::string(control::to_string(s.setup.controller.type)); },
          [](S& s, const std::string& v) {
            s.setup.controller.type = control::controller_type_from(v);
          }),
      number<S>("c1_1_s", "1/s", "c1", positive(),
                [](S& s) -> double& { return s.setup.gains.c1_1_s; }),
      number<S>("c2_1_s", "1/s", "c2", positive(),
                [](S& s) -> double& { return s.setup.gains.c2_1_s; }),
      number<S>("c3_1_s", "1/s", "c3", positive(),
                [](S& s) -> double& { return s.setup.gains.c3_1_s; }),
      number<S>("b3_m2_s_Pa2", "m^2 s/Pa^2",
                "b3 of b3 h3^2 e3; Table B.1's 0.01 is for bar, 1e-12 in Pa", non_negative(),
                [](S& s) -> double& { return s.setup.gains.b3; }),
      number<S>("epsilon0_1_s", "1/s", "filter rate inside the comfort band", positive(),
                [](S& s) -> double& { return s.setup.gains.epsilon0_1_s; }),
      number<S>("kappa1_1_s", "1/s", "gain of phi_m on the filter rate", non_negative(),
                [](S& s) -> double& { return s.setup.gains.kappa1_1_s; }),
      number<S>("inversion_limit_V", "V",
                "|u| at which the valve inversion is singular: ends the run as actuator_limit",
                positive(), [](S& s) -> double& { return s.setup.inversion_limit_V; }),
      number<S>("levelling_time_s", "s",
                "levelling time: the sampled laws (limited_backstepping, skyhook, lqr) learn "
                "the static pressure by integrating the travel; inf: the first measurement",
                open_closed(0, kInf),
                [](S& s) -> double& { return s.setup.controller.levelling_time_s; }),
  };

  Section<S> limited{
      "limited_backstepping", "command-limited backstepping (docs/controllers.md)", {}, {}};
  limited.fields = {
      number<S>("c1_1_s", "1/s", "rate of the body-position error", positive(),
                [](S& s) -> double& { return s.setup.controller.limited.c1_1_s; }),
      number<S>("c2_1_s", "1/s", "rate of the body-velocity error", positive(),
                [](S& s) -> double& { return s.setup.controller.limited.c2_1_s; }),
      number<S>("c3_1_s", "1/s", "rate of the force error", positive(),
                [](S& s) -> double& { return s.setup.controller.limited.c3_1_s; }),
      number<S>("lambda1_1_s2", "1/s^2", "weight of the position error", positive(),
                [](S& s) -> double& { return s.setup.controller.limited.lambda1_1_s2; }),
      number<S>("lambda3_1_s2", "1/s^2", "weight of the force error", positive(),
                [](S& s) -> double& { return s.setup.controller.limited.lambda3_1_s2; }),
      number<S>("kappa1_1_s", "1/s", "gain of phi_m on the filter rate", non_negative(),
                [](S& s) -> double& { return s.setup.controller.limited.kappa1_1_s; }),
      number<S>("filter_natural_frequency_rad_s", "rad/s", "command filter of the virtual control",
                positive(),
                [](S& s) -> double& {
                  return s.setup.controller.limited.filter_natural_frequency_rad_s;
                }),
      number<S>(
          "min_desired_pressure_bar", "bar", "lowest pressure the law plans for", positive(),
          [](S& s) -> double& { return s.setup.controller.limited.min_desired_pressure_Pa; }, 1e5),
      number<S>(
          "max_desired_pressure_bar", "bar", "highest pressure the law plans for", positive(),
          [](S& s) -> double& { return s.setup.controller.limited.max_desired_pressure_Pa; }, 1e5),
      number<S>("max_command_V", "V", "the law keeps |u| within this", positive(),
                [](S& s) -> double& { return s.setup.controller.limited.max_command_V; }),
  };
  Section<S> skyhook{"skyhook", "force-tracking skyhook, clipped (docs/controllers.md)", {}, {}};
  skyhook.fields = {
      number<S>("sky_damping_N_s_m", "N s/m", "c_sky of F = -c_sky x2", non_negative(),
                [](S& s) -> double& { return s.setup.controller.skyhook.sky_damping_N_s_m; }),
      number<S>("pressure_loop_1_s", "1/s", "bandwidth of the pressure-tracking loop", positive(),
                [](S& s) -> double& { return s.setup.controller.skyhook.pressure_loop_1_s; }),
      number<S>(
          "pressure_margin_bar", "bar", "margin from both ends of the pressure range",
          non_negative(),
          [](S& s) -> double& { return s.setup.controller.skyhook.pressure_margin_Pa; }, 1e5),
      number<S>("max_command_V", "V", "the command is clipped to +-this", positive(),
                [](S& s) -> double& { return s.setup.controller.skyhook.max_command_V; }),
  };
  Section<S> lqr{
      "lqr", "LQR on the linearised plant, weights of its cost (docs/controllers.md)", {}, {}};
  lqr.fields = {
      number<S>("body_accel", "1/(m/s^2)^2", "weight of the body acceleration", non_negative(),
                [](S& s) -> double& { return s.setup.controller.lqr.body_accel; }),
      number<S>("travel", "1/m^2", "weight of the travel", non_negative(),
                [](S& s) -> double& { return s.setup.controller.lqr.travel; }),
      number<S>("tyre_deflection", "1/m^2", "weight of the wheel displacement", non_negative(),
                [](S& s) -> double& { return s.setup.controller.lqr.tyre_deflection; }),
      number<S>("body_velocity", "1/(m/s)^2", "weight of the body velocity", non_negative(),
                [](S& s) -> double& { return s.setup.controller.lqr.body_velocity; }),
      number<S>("mass_flow", "1/(kg/s)^2", "weight of the commanded mass flow (the input)",
                positive(), [](S& s) -> double& { return s.setup.controller.lqr.mass_flow; }),
      number<S>("flow_rate", "1/(kg/s^2)^2",
                "weight of the rate of the flow the spool passes (with a spool model)",
                non_negative(), [](S& s) -> double& { return s.setup.controller.lqr.flow_rate; }),
      number<S>("max_command_V", "V", "the command is clipped to +-this", positive(),
                [](S& s) -> double& { return s.setup.controller.lqr_max_command_V; }),
  };
  controller.children = {limited, skyhook, lqr};

  auto band = [](std::string key, bool rough) {
    Section<S> b{std::move(key), rough ? "comfort band on rough roads" : "on smooth roads", {}, {}};
    b.fields = {
        number<S>("m1_m", "m", "half-width of the band", non_negative(),
                  [rough](S& s) -> double& {
                    return rough ? s.setup.adaptation.rough.m1_m : s.setup.adaptation.smooth.m1_m;
                  }),
        number<S>("m2_m", "m", "travel beyond m1 where phi_m = 1", positive(),
                  [rough](S& s) -> double& {
                    return rough ? s.setup.adaptation.rough.m2_m : s.setup.adaptation.smooth.m2_m;
                  }),
    };
    return b;
  };
  Section<S> adaptation{"road_adaptation", "five-state road adaptation (4.2.2)", {}, {}};
  adaptation.fields = {
      flag<S>("enabled", "adapt the band to the road",
              [](S& s) -> bool& { return s.setup.adaptation.enabled; }),
      number<S>("smooth_to_rough_travel_m", "m", "t_SR", positive(),
                [](S& s) -> double& { return s.setup.adaptation.smooth_to_rough_travel_m; }),
      number<S>("rough_to_smooth_travel_m", "m", "t_RS", positive(),
                [](S& s) -> double& { return s.setup.adaptation.rough_to_smooth_travel_m; }),
      number<S>("dwell_s", "s", "T_dwell below t_RS before smooth again", non_negative(),
                [](S& s) -> double& { return s.setup.adaptation.dwell_s; }),
  };
  adaptation.children = {band("smooth", false), band("rough", true)};

  Section<S> ecu{
      "ecu", "the controller in discrete time (false: continuous, as the thesis)", {}, {}};
  ecu.fields = {
      flag<S>("sampled", "run the law at sample_rate_Hz with a zero-order hold",
              [](S& s) -> bool& { return s.setup.ecu.sampled; }),
      number<S>("sample_rate_Hz", "Hz", "ECU rate", closed(10, 1e6),
                [](S& s) -> double& { return s.setup.ecu.sample_rate_Hz; }),
      integer<S>("delay_samples", "", "measurement delay in samples", closed(0, 1000),
                 [](S& s) -> int& { return s.setup.ecu.delay_samples; }),
      number<S>("noise_position_m", "m", "sensor noise (standard deviation) on x1, x3",
                non_negative(), [](S& s) -> double& { return s.setup.ecu.noise_position_m; }),
      number<S>("noise_velocity_m_s", "m/s", "sensor noise on x2, x4", non_negative(),
                [](S& s) -> double& { return s.setup.ecu.noise_velocity_m_s; }),
      number<S>(
          "noise_pressure_bar", "bar", "sensor noise on P", non_negative(),
          [](S& s) -> double& { return s.setup.ecu.noise_pressure_Pa; }, 1e5),
      integer<S>("noise_seed", "", "same seed, same noise", closed(0, 9007199254740992.0),
                 [](S& s) -> std::uint64_t& { return s.setup.ecu.noise_seed; }),
  };

  Section<S> passive{"passive", "the passive reference (2.1, 2.2)", {}, {}};
  passive.fields = {
      number<S>("spring_stiffness_N_m", "N/m", "K_pas; damper and masses from vehicle", positive(),
                [](S& s) -> double& { return s.setup.passive.spring_stiffness_N_m; }),
  };

  Section<S> solver{"solver", "CVODE BDF and the run's budget", {}, {}};
  solver.fields = {
      number<S>("rel_tol", "", "relative tolerance", open(0, 1),
                [](S& s) -> double& { return s.setup.solver.rel_tol; }),
      number<S>("abs_tol_position_m", "m", "absolute tolerance on positions", positive(),
                [](S& s) -> double& { return s.setup.solver.abs_tol_position_m; }),
      number<S>("abs_tol_velocity_m_s", "m/s", "absolute tolerance on velocities", positive(),
                [](S& s) -> double& { return s.setup.solver.abs_tol_velocity_m_s; }),
      number<S>("abs_tol_pressure_Pa", "Pa", "absolute tolerance on the pressure", positive(),
                [](S& s) -> double& { return s.setup.solver.abs_tol_pressure_Pa; }),
      integer<S>("max_order", "", "BDF order limit", closed(1, 5),
                 [](S& s) -> int& { return s.setup.solver.max_order; }),
      integer<S>("max_steps", "", "step budget of the run", closed(1, 1e12),
                 [](S& s) -> long& { return s.setup.solver.max_steps; }),
      number<S>("max_wall_time_s", "s", "wall-time budget of the run", positive(),
                [](S& s) -> double& { return s.setup.solver.max_wall_time_s; }),
      flag<S>("analytic_jacobian",
              "hand-derived Jacobian where the system has one (passive, sampled active); "
              "false: CVODE's difference quotients",
              [](S& s) -> bool& { return s.setup.solver.analytic_jacobian; }),
      number<S>("min_volume_fraction", "", "V / V0 below which the spring has collapsed",
                open(0, 1), [](S& s) -> double& { return s.setup.min_volume_fraction; }),
  };

  Section<S> output{"output", "what is written", {}, {}};
  output.fields = {
      number<S>("sample_rate_Hz", "Hz", "rate of the output grid", closed(250, 1e6),
                [](S& s) -> double& { return s.setup.sample_rate_Hz; }),
      flag<S>("figures", "draw the run's figures (SVG, gnuplot)",
              [](S& s) -> bool& { return s.figures; }),
      number<S>("max_trace_MiB", "MiB",
                "largest memory the run's traces may take; duration_s x sample_rate_Hz beyond "
                "it is refused at load",
                positive(), [](S& s) -> double& { return s.max_trace_MiB; }),
  };

  root.children = {expected,   vehicle,    spring, stops,   supply, gas,   valve,
                   controller, adaptation, ecu,    passive, solver, output};
  return root;
}

// ---------------------------------------------------------------------------------------
// Messages.

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + cost});
      diagonal = up;
    }
  }
  return row[b.size()];
}

/// The closest of `options` to `word`, if it is close enough to be a likely typo.
std::optional<std::string> closest(const std::string& word,
                                   const std::vector<std::string>& options) {
  auto lower = [](std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
  };
  for (const auto& o : options) {
    if (lower(o) == lower(word)) return o;
  }
  std::optional<std::string> best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const auto& o : options) {
    std::size_t d = edit_distance(word, o);
    // A key that starts like an option (a missing unit suffix) counts as close.
    if (o.rfind(word, 0) == 0 || word.rfind(o, 0) == 0) d = std::min<std::size_t>(d, 1);
    if (d < best_distance) {
      best_distance = d;
      best = o;
    }
  }
  const std::size_t allowed = word.size() <= 1  ? 0
                              : word.size() < 4 ? 1
                                                : std::max<std::size_t>(2, word.size() / 3);
  if (best && best_distance <= allowed) return best;
  return std::nullopt;
}

std::string join(const std::vector<std::string>& items, const std::string& sep = ", ") {
  std::string out;
  for (const auto& i : items) out += (out.empty() ? "" : sep) + i;
  return out;
}

/// Reads one YAML document into targets, remembering where each key came from.
class Reader {
 public:
  /// `prefix` goes before every key path in messages ("design." for the design model).
  Reader(std::string origin, std::map<std::string, std::string> overridden, std::string prefix = "")
      : origin_(std::move(origin)),
        overridden_(std::move(overridden)),
        prefix_(std::move(prefix)) {}

  std::string location(const std::string& path, const YAML::Node& node) const {
    for (std::string p = path;; p = p.substr(0, p.rfind('.'))) {
      const auto it = overridden_.find(p);
      if (it != overridden_.end()) return "--set " + it->second;
      if (p.find('.') == std::string::npos) break;
    }
    // A section that an override made (--set foo.bar=1 makes foo): that override.
    const auto below = overridden_.lower_bound(path + ".");
    if (below != overridden_.end() && below->first.rfind(path + ".", 0) == 0 &&
        node.Mark().line < 0) {
      return "--set " + below->second;
    }
    const YAML::Mark mark = node.Mark();
    if (mark.line < 0) return origin_;
    return fmt::format("{}:{}:{}", origin_, mark.line + 1, mark.column + 1);
  }

  [[noreturn]] void fail(const std::string& path, const YAML::Node& node,
                         const std::string& what) const {
    throw ScenarioError(fmt::format("{}: {}{}: {}", location(path, node), prefix_, path, what));
  }

  /// Remembers where a key was read, for checks that involve several keys.
  void seen(const std::string& path, const YAML::Node& node) { seen_[path] = location(path, node); }
  std::string where(const std::string& path) const {
    const auto it = seen_.find(path);
    return it == seen_.end() ? origin_ : it->second;
  }
  [[noreturn]] void fail_at(const std::string& path, const std::string& what) const {
    throw ScenarioError(fmt::format("{}: {}{}: {}", where(path), prefix_, path, what));
  }
  bool was_set(const std::string& path) const { return seen_.count(path) != 0; }
  const std::string& prefix() const { return prefix_; }

 private:
  std::string origin_;
  std::map<std::string, std::string> overridden_;
  std::string prefix_;
  std::map<std::string, std::string> seen_;
};

std::string scalar_text(const YAML::Node& node) {
  if (!node || node.IsNull()) return "nothing (an empty value)";
  return node.IsScalar() ? node.Scalar() : std::string("a ") + (node.IsMap() ? "mapping" : "list");
}

std::optional<bool> parse_bool(const std::string& s) {
  if (s == "true" || s == "True" || s == "TRUE" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "False" || s == "FALSE" || s == "no" || s == "off") return false;
  return std::nullopt;
}

template <class T>
void read_field(Reader& reader, const Field<T>& field, const YAML::Node& node,
                const std::string& path, T& target) {
  reader.seen(path, node);
  if (!node.IsScalar()) {
    reader.fail(path, node, fmt::format("expects a single value, not {}", scalar_text(node)));
  }
  const std::string value = node.Scalar();
  switch (field.kind) {
    case Kind::kNumber:
    case Kind::kInteger: {
      const std::string accepted = range_text(field.range, field.unit);
      const auto v = parse_number(value, Infinity::kAccepted);
      if (!v) {
        reader.fail(path, node,
                    fmt::format("value '{}' is not a number; accepted {}", value, accepted));
      }
      if (field.kind == Kind::kInteger && (std::isinf(*v) || std::floor(*v) != *v)) {
        reader.fail(path, node,
                    fmt::format("value {} is not a whole number; accepted {}", value, accepted));
      }
      if (!field.range.contains(*v)) {
        reader.fail(path, node,
                    fmt::format("value {} is out of range; accepted {}", value, accepted));
      }
      field.set_number(target, *v);
      break;
    }
    case Kind::kBool: {
      const auto v = parse_bool(value);
      if (!v) reader.fail(path, node, fmt::format("value '{}' is not true or false", value));
      field.set_text(target, *v ? "true" : "false");
      break;
    }
    case Kind::kChoice: {
      if (std::find(field.choices.begin(), field.choices.end(), value) == field.choices.end()) {
        const auto near = closest(value, field.choices);
        reader.fail(path, node,
                    fmt::format("value '{}' is not one of {}{}", value, join(field.choices),
                                near ? fmt::format("; did you mean '{}'?", *near) : ""));
      }
      field.set_text(target, value);
      break;
    }
    case Kind::kText:
      field.set_text(target, value);
      break;
  }
}

std::string child_path(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

[[noreturn]] void unknown_key(Reader& reader, const std::string& path, const YAML::Node& key,
                              const std::vector<std::string>& known) {
  const auto near = closest(key.Scalar(), known);
  reader.fail(path, key,
              fmt::format("unknown key{}", near ? fmt::format("; did you mean '{}'?", *near)
                                                : "; known keys here: " + join(known)));
}

/// Refuses a key given twice in one mapping, anywhere in the tree: YAML leaves which copy
/// counts to the reader, and the plant and the design model would each read one.
void reject_duplicate_keys(const Reader& reader, const YAML::Node& node, const std::string& path) {
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      reject_duplicate_keys(reader, node[i], fmt::format("{}[{}]", path, i));
    }
    return;
  }
  if (!node.IsMap()) return;
  std::map<std::string, YAML::Mark> seen;
  for (const auto& item : node) {
    if (!item.first.IsScalar()) continue;
    const std::string key = item.first.Scalar();
    const std::string child = path.empty() ? key : path + "." + key;
    const auto [it, fresh] = seen.emplace(key, item.first.Mark());
    if (!fresh) {
      reader.fail(child, item.first,
                  fmt::format("key given twice in one mapping (first at line {}); give each key "
                              "once",
                              it->second.line + 1));
    }
    reject_duplicate_keys(reader, item.second, child);
  }
}

/// Reads a mapping into fields of T; `extra` handles keys outside the schema (returns
/// false when it does not know the key either).
template <class T>
void read_section(Reader& reader, const Section<T>& section, const YAML::Node& node,
                  const std::string& prefix, T& target,
                  const std::function<bool(const std::string&, const YAML::Node&)>& extra = {},
                  const std::vector<std::string>& extra_keys = {}) {
  if (!node.IsMap()) {
    reader.fail(prefix.empty() ? "(top level)" : prefix, node,
                fmt::format("expects a mapping of keys, not {}",
                            node.IsScalar() ? "'" + node.Scalar() + "'" : scalar_text(node)));
  }
  std::vector<std::string> known;
  for (const auto& f : section.fields) known.push_back(f.key);
  for (const auto& c : section.children) known.push_back(c.key);
  known.insert(known.end(), extra_keys.begin(), extra_keys.end());
  for (const auto& item : node) {
    if (!item.first.IsScalar()) reader.fail(prefix, item.first, "a key must be a plain name");
    const std::string key = item.first.Scalar();
    const std::string path = child_path(prefix, key);
    const auto field = std::find_if(section.fields.begin(), section.fields.end(),
                                    [&](const Field<T>& f) { return f.key == key; });
    if (field != section.fields.end()) {
      read_field(reader, *field, item.second, path, target);
      continue;
    }
    const auto child = std::find_if(section.children.begin(), section.children.end(),
                                    [&](const Section<T>& c) { return c.key == key; });
    if (child != section.children.end()) {
      read_section(reader, *child, item.second, path, target);
      continue;
    }
    if (extra && extra(key, item.second)) continue;
    unknown_key(reader, path, item.first, known);
  }
}

// ---------------------------------------------------------------------------------------
// Roads and forces.

/// A length in cm as a table would write it: "5 cm", "2.5 cm".
std::string cm_text(double m) { return fmt::format("{:g} cm", 100.0 * m); }

/// The one-line description of a scenario that gives none: its road and body forces.
std::string said_of(const RoadSpec& r, const std::vector<ForceSpec>& forces) {
  std::string text;
  const std::string from = fmt::format("from {:g} s", r.start_s);
  if (r.type == "flat") {
    text = "flat road";
  } else if (r.type == "bump") {
    text = fmt::format("single {} cosine bump at {:g} Hz {}", cm_text(r.height_m), r.frequency_Hz,
                       from);
  } else if (r.type == "bumps") {
    text = fmt::format("{} cosine bumps of {} at {:g} Hz, {:g} s apart, {}", r.count,
                       cm_text(r.height_m), r.frequency_Hz, r.spacing_s, from);
  } else if (r.type == "step") {
    text = fmt::format("{} step {} at {:g} s", cm_text(std::abs(r.height_m)),
                       r.height_m < 0 ? "down" : "up", r.start_s);
  } else if (r.type == "pothole") {
    text = fmt::format("{} deep pothole of {:g} s at {:g} s", cm_text(r.depth_m), r.duration_s,
                       r.start_s);
  } else if (r.type == "sine") {
    text = fmt::format("sine road of {} amplitude at {:g} Hz {}", cm_text(r.amplitude_m),
                       r.frequency_Hz, from);
  } else if (r.type == "swept_sine") {
    text = fmt::format("{} swept sine of {} from {:g} to {:g} Hz in {:g} s",
                       r.logarithmic ? "logarithmic" : "linear", cm_text(r.amplitude_m),
                       r.f_start_Hz, r.f_end_Hz, r.duration_s);
  } else if (r.type == "iso8608") {
    text = fmt::format("ISO 8608 class {} road at {:g} m/s ({:.4g} km/h), seed {:g}", r.road_class,
                       r.speed_m_s, 3.6 * r.speed_m_s, r.seed);
  } else if (r.type == "profile") {
    text = "measured road profile " + std::filesystem::path(r.file).filename().string();
  } else {
    text = r.type + " road";
  }
  for (const ForceSpec& f : forces) {
    if (f.type == "pulse") {
      text += fmt::format("; body force {:g} N from {:g} to {:g} s", f.force_N, f.start_s, f.end_s);
    } else if (f.type == "ramp") {
      text += fmt::format("; body force ramp {:g} to {:g} N from {:g} to {:g} s", f.from_N, f.to_N,
                          f.start_s, f.end_s);
    } else {
      text += "; body force from " + std::filesystem::path(f.file).filename().string();
    }
  }
  return text;
}

RoadSpec read_road(Reader& reader, const YAML::Node& node) {
  if (!node.IsMap()) reader.fail("road", node, "expects a mapping with a 'type' key");
  std::string type = "bump";
  if (node["type"]) {
    const YAML::Node t = node["type"];
    reader.seen("road.type", t);
    if (!t.IsScalar() ||
        std::find(road_types().begin(), road_types().end(), t.Scalar()) == road_types().end()) {
      const auto near = t.IsScalar() ? closest(t.Scalar(), road_types()) : std::nullopt;
      reader.fail("road.type", t,
                  fmt::format("value '{}' is not one of {}{}", scalar_text(t), join(road_types()),
                              near ? fmt::format("; did you mean '{}'?", *near) : ""));
    }
    type = t.Scalar();
  }
  RoadSpec road = road_defaults(type);
  Section<RoadSpec> section{"road", "", road_fields(type), {}};
  read_section<RoadSpec>(reader, section, node, "road", road,
                         [](const std::string& key, const YAML::Node&) { return key == "type"; },
                         {"type"});
  if (const YAML::Node km_h = node["speed_km_h"]) {
    if (const YAML::Node m_s = node["speed_m_s"]) {
      reader.fail("road.speed_km_h", km_h,
                  fmt::format("give the speed once: road.speed_km_h ({} km/h) and road.speed_m_s "
                              "({} m/s, line {}) are both set",
                              scalar_text(km_h), scalar_text(m_s), m_s.Mark().line + 1));
    }
    road.speed_m_s = road.speed_km_h / 3.6;
  }
  return road;
}

ForceSpec read_force(Reader& reader, const YAML::Node& node, const std::string& path) {
  if (!node.IsMap()) reader.fail(path, node, "expects a mapping with a 'type' key");
  std::string type = "pulse";
  if (node["type"]) {
    const YAML::Node t = node["type"];
    if (!t.IsScalar() ||
        std::find(force_types().begin(), force_types().end(), t.Scalar()) == force_types().end()) {
      const auto near = t.IsScalar() ? closest(t.Scalar(), force_types()) : std::nullopt;
      reader.fail(path + ".type", t,
                  fmt::format("value '{}' is not one of {}{}", scalar_text(t), join(force_types()),
                              near ? fmt::format("; did you mean '{}'?", *near) : ""));
    }
    type = t.Scalar();
  }
  ForceSpec force;
  force.type = type;
  Section<ForceSpec> section{path, "", force_fields(type), {}};
  read_section<ForceSpec>(reader, section, node, path, force,
                          [](const std::string& key, const YAML::Node&) { return key == "type"; },
                          {"type"});
  if (type != "table" && force.end_s < force.start_s) {
    reader.fail_at(path + ".end_s", fmt::format("value {} is before start_s = {}; accepted "
                                                "[start_s, inf) s",
                                                force.end_s, force.start_s));
  }
  return force;
}

std::filesystem::path resolve(const std::filesystem::path& base, const std::string& file) {
  const std::filesystem::path p(file);
  return p.is_absolute() ? p : base / p;
}

ProfileTable read_table(Reader& reader, const std::string& path, const std::filesystem::path& file,
                        const std::string& x, const std::string& y) {
  std::error_code ec;
  if (std::filesystem::exists(file, ec) && !std::filesystem::is_regular_file(file, ec)) {
    reader.fail_at(path, fmt::format("{} is not a regular file", file.string()));
  }
  try {
    return read_profile_csv(file, x, y);
  } catch (const std::exception& e) {
    reader.fail_at(path, e.what());
  }
}

std::shared_ptr<const physics::Road> build_road(Reader& reader, const RoadSpec& r,
                                                const std::filesystem::path& base) {
  const std::string& t = r.type;
  if (t == "flat") return std::make_shared<physics::FlatRoad>();
  if (t == "bump") {
    return std::make_shared<physics::CosineBumpRoad>(
        std::vector<physics::CosineBump>{{r.start_s, r.height_m / 2.0, r.frequency_Hz}});
  }
  if (t == "bumps") {
    return physics::make_bump_train(r.start_s, r.height_m / 2.0, r.frequency_Hz, r.count,
                                    r.spacing_s);
  }
  if (t == "step") return std::make_shared<physics::StepRoad>(r.start_s, r.height_m, r.rise_time_s);
  if (t == "pothole") {
    if (2.0 * r.edge_s > r.duration_s) {
      reader.fail_at("road.edge_s", fmt::format("value {} is more than half of duration_s = {}; "
                                                "accepted [0, duration_s / 2] s",
                                                r.edge_s, r.duration_s));
    }
    return std::make_shared<physics::PotholeRoad>(r.start_s, r.depth_m, r.duration_s, r.edge_s);
  }
  if (t == "sine") {
    if (r.end_s < r.start_s) {
      reader.fail_at("road.end_s", fmt::format("value {} is before start_s = {}; accepted "
                                               "[start_s, inf] s",
                                               r.end_s, r.start_s));
    }
    return std::make_shared<physics::SineRoad>(r.amplitude_m, r.frequency_Hz, r.start_s, r.end_s);
  }
  if (t == "swept_sine") {
    return std::make_shared<physics::SweptSineRoad>(r.amplitude_m, r.f_start_Hz, r.f_end_Hz,
                                                    r.start_s, r.duration_s, r.logarithmic);
  }
  if (t == "iso8608") {
    if (r.n_max_cycles_m <= r.n_min_cycles_m) {
      reader.fail_at("road.n_max_cycles_m",
                     fmt::format("value {} is not above n_min_cycles_m = {}; accepted "
                                 "(n_min_cycles_m, inf) cycles/m",
                                 r.n_max_cycles_m, r.n_min_cycles_m));
    }
    physics::Iso8608Params p;
    p.road_class = r.road_class.front();
    p.speed_m_s = r.speed_m_s;
    p.seed = static_cast<std::uint64_t>(r.seed);
    p.n_min_cycles_m = r.n_min_cycles_m;
    p.n_max_cycles_m = r.n_max_cycles_m;
    p.wave_count = r.wave_count;
    p.start_s = r.start_s;
    p.fade_in_s = r.fade_in_s;
    return std::make_shared<physics::Iso8608Road>(p);
  }
  // profile
  if (r.file.empty()) reader.fail_at("road", "a profile road needs 'file', a CSV of the profile");
  const bool by_distance = !r.distance_column.empty();
  ProfileTable table = read_table(reader, "road.file", resolve(base, r.file),
                                  by_distance ? r.distance_column : r.time_column, r.height_column);
  for (double& x : table.x) x = by_distance ? r.start_s + x / r.speed_m_s : x;
  for (double& y : table.y) y *= r.height_scale;
  return std::make_shared<physics::TabulatedRoad>(std::move(table.x), std::move(table.y));
}

physics::BodyForce build_forces(Reader& reader, const std::vector<ForceSpec>& specs,
                                const std::filesystem::path& base) {
  std::vector<physics::ForcePulse> pulses;
  for (const ForceSpec& f : specs) {
    if (f.type == "pulse") pulses.push_back({f.start_s, f.end_s, f.force_N});
  }
  physics::BodyForce force(pulses);
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const ForceSpec& f = specs[i];
    const std::string path = fmt::format("body_force[{}]", i);
    if (f.type == "ramp") force.add_ramp({f.start_s, f.end_s, f.from_N, f.to_N, f.hold});
    if (f.type == "table") {
      if (f.file.empty()) reader.fail_at(path, "a table force needs 'file', a CSV of the force");
      ProfileTable table =
          read_table(reader, path + ".file", resolve(base, f.file), f.time_column, f.force_column);
      force.set_table(std::move(table.x), std::move(table.y));
    }
  }
  return force;
}

// ---------------------------------------------------------------------------------------
// The defaults, written out.

/// The `realistic` preset (issue 4): a real valve (±5 V, 60 Hz spool with damping 0.7), a
/// 1 kHz ECU with zero-order hold, a height-dependent air spring, bump stops at ±0.1 m, and
/// the controller that beats the passive car on test 2 within 110 % of its stroke (LQR;
/// docs/controllers.md).
void apply_preset(Scenario& s, const std::string& preset) {
  s.preset = preset;
  if (preset != "realistic") return;
  s.setup.valve_drive.saturate = true;
  s.setup.valve_drive.max_command_V = s.setup.active.valve.max_command_V;
  s.setup.valve_drive.natural_frequency_Hz = 60.0;
  s.setup.valve_drive.damping_ratio = 0.7;
  s.setup.spool_dynamics = true;
  s.setup.ecu.sampled = true;
  s.setup.ecu.sample_rate_Hz = 1000.0;
  s.spring_characteristic = "double_convoluted";
  s.bump_stops_enabled = true;
  s.setup.controller.type = control::ControllerType::kLqr;
}

/// The thesis' test 2 as a scenario.
Scenario default_scenario() {
  Scenario s;
  s.name = "test2_bump_5cm";
  s.description = "";  // said of the road when the file gives none
  s.setup.duration_s = 3.0;
  return s;
}

template <class T>
std::string value_text(const Field<T>& f, const T& t) {
  if (f.kind == Kind::kNumber || f.kind == Kind::kInteger) return number_text(f.get_number(t));
  const std::string v = f.get_text(t);
  if (f.kind == Kind::kText) {
    const bool plain = !v.empty() && v.find_first_of(":#{}[],&*!|>'\"%@`") == std::string::npos;
    return plain ? v : fmt::format("\"{}\"", v);
  }
  return v;
}

template <class T>
std::string field_comment(const Field<T>& f) {
  std::string c = f.doc;
  if (f.kind == Kind::kNumber || f.kind == Kind::kInteger) {
    c += fmt::format("; {}", range_text(f.range, f.unit));
  } else if (f.kind == Kind::kChoice) {
    c += fmt::format("; one of {}", join(f.choices));
  } else if (f.kind == Kind::kBool) {
    c += "; true or false";
  }
  return c;
}

template <class T>
void write_fields(std::string& out, const std::vector<Field<T>>& fields, const T& t,
                  const std::string& indent, const std::string& lead = "") {
  for (const auto& f : fields) {
    const std::string line = fmt::format("{}{}{}: {}", lead, indent, f.key, value_text(f, t));
    out += fmt::format("{:<44} # {}\n", line, field_comment(f));
  }
}

template <class T>
void write_section(std::string& out, const Section<T>& s, const T& t, const std::string& indent) {
  write_fields(out, s.fields, t, indent);
  for (const auto& c : s.children) {
    out += fmt::format("{:<44} # {}\n", fmt::format("{}{}:", indent, c.key), c.doc);
    write_section(out, c, t, indent + "  ");
  }
}

template <class T>
void collect_paths(std::vector<std::string>& out, const Section<T>& s, const std::string& prefix) {
  for (const auto& f : s.fields) out.push_back(child_path(prefix, f.key));
  for (const auto& c : s.children) collect_paths(out, c, child_path(prefix, c.key));
}

/// The type key of a typed section: `road.type` or `body_force[i].type`.
bool is_type_key(const std::string& path) {
  if (path == "road.type") return true;
  return path.rfind("body_force[", 0) == 0 && path.size() > 5 &&
         path.compare(path.size() - 5, 5, ".type") == 0 && path.find('.') == path.size() - 5;
}

/// A file name as a resolved scenario writes it: absolute.
std::string absolute_file(const std::string& base_dir, const std::string& file) {
  if (file.empty()) return file;
  return resolve(base_dir, file).lexically_normal().string();
}

/// The `road:` and `body_force:` blocks of a resolved scenario.
std::string road_and_forces_yaml(RoadSpec road, std::vector<ForceSpec> forces,
                                 const std::string& base_dir) {
  std::string out = fmt::format("\n{:<44} # one of {}\n", "road:", join(road_types()));
  out += "  type: " + road.type + "\n";
  road.file = absolute_file(base_dir, road.file);
  write_fields(out, written_road_fields(road.type), road, "  ");
  if (forces.empty()) {
    out += fmt::format("\n{:<44} # list of forces on the body, summed\n", "body_force: []");
    return out;
  }
  out += fmt::format("\n{:<44} # list of forces on the body, summed\n", "body_force:");
  for (ForceSpec& f : forces) {
    f.file = absolute_file(base_dir, f.file);
    out += "  - type: " + f.type + "\n";
    write_fields(out, force_fields(f.type), f, "    ");
  }
  return out;
}

/// A `--set` to write into a tree, and the text that names it in messages.
struct TreeOverride {
  Override set;
  std::string text;  ///< as the user gave it: "design.vehicle.sprung_mass_kg=450"
};

// ---------------------------------------------------------------------------------------
// Checks of values each valid alone that do not fit together: refused at load, naming every
// key involved with its value.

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

/// The static equilibrium the run starts from: the air spring carries the body at its
/// static height, P0 = Patm + Mb g / A(0), within the spring's working range and below the
/// supply that fills it (when the active system runs); the static wheel load is finite.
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

/// The traces a run holds: duration x output rate rows of every system, 8 bytes a value.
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

/// Reads one tree (the plant's, or the design model's) with its overrides; `prefix` goes
/// before every key path in messages. `active_runs`: whether the active system runs (for the design
/// model: in the plant), which is when the air spring must carry the body.
Scenario read_tree(YAML::Node root, const std::string& origin,
                   const std::filesystem::path& base_dir,
                   const std::vector<TreeOverride>& overrides, const std::string& prefix,
                   bool active_runs = true) {
  std::map<std::string, std::string> overridden;
  if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  // A typed section (the road, a body force) switched to another type starts from that
  // type's defaults: its old keys are dropped, so the type's `--set` goes first and the
  // section's other `--set`s, in any order on the command line, apply to the new type.
  std::vector<TreeOverride> ordered;
  const TreeOverride* speed_m_s = nullptr;
  const TreeOverride* speed_km_h = nullptr;
  for (const TreeOverride& given : overrides) {
    if (is_type_key(given.set.path)) ordered.push_back(given);
    if (given.set.path == "road.speed_m_s") speed_m_s = &given;
    if (given.set.path == "road.speed_km_h") speed_km_h = &given;
  }
  if (speed_m_s != nullptr && speed_km_h != nullptr) {
    throw ScenarioError(
        fmt::format("--set {} and --set {}: give the road's speed once, in m/s "
                    "or in km/h",
                    speed_km_h->text, speed_m_s->text));
  }
  for (const TreeOverride& given : overrides) {
    if (!is_type_key(given.set.path)) ordered.push_back(given);
  }
  for (const TreeOverride& given : ordered) {
    const Override& o = given.set;
    const std::string& text = given.text;
    overridden[o.path] = text;
    YAML::Node value;
    try {
      value = YAML::Load(o.value);
    } catch (const YAML::DeepRecursion& e) {
      throw ScenarioError(
          fmt::format("--set {}: a value nested {} levels deep is more than the "
                      "parser takes; give a number, a word or a short list",
                      text.substr(0, text.find('=') + 1) + "...", e.depth()));
    } catch (const YAML::Exception& e) {
      throw ScenarioError(fmt::format("--set {}: malformed value: {}", text, e.msg));
    }
    reject_duplicate_keys(Reader("--set " + text, {}), value, o.path);
    if (!root.IsMap()) break;
    // Walk the key path; body_force[i] indexes the list of forces.
    YAML::Node node = root;
    std::stringstream segments(o.path);
    std::string segment;
    std::vector<std::string> parts;
    while (std::getline(segments, segment, '.')) parts.push_back(segment);
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
      const std::string& p = parts[i];
      const auto bracket = p.find('[');
      if (bracket != std::string::npos) {
        const std::string list = p.substr(0, bracket);
        const std::size_t index = std::strtoul(p.c_str() + bracket + 1, nullptr, 10);
        if (!node[list] || !node[list].IsSequence() || index >= node[list].size()) {
          throw ScenarioError(fmt::format("--set {}: {} has no element {}", text, list, index));
        }
        node.reset(node[list][index]);
        continue;
      }
      if (!node[p]) node[p] = YAML::Node(YAML::NodeType::Map);
      if (!node[p].IsMap()) {
        throw ScenarioError(fmt::format("--set {}: '{}' is a value, not a section", text, p));
      }
      node.reset(node[p]);
    }
    // The road's speed is given once, in m/s or km/h: a `--set` of one drops the other.
    if (node.IsMap() && (o.path == "road.speed_km_h" || o.path == "road.speed_m_s")) {
      node.remove(o.path == "road.speed_km_h" ? "speed_m_s" : "speed_km_h");
    }
    if (is_type_key(o.path) && node.IsMap()) {
      // The road's type defaults to bump; a force's has no default (the file gives it).
      const std::string old_type = node["type"] && node["type"].IsScalar()
                                       ? node["type"].Scalar()
                                       : (o.path == "road.type" ? "bump" : "");
      if (!value.IsScalar() || value.Scalar() != old_type) {
        std::vector<std::string> keys;
        for (const auto& item : node) {
          if (item.first.IsScalar()) keys.push_back(item.first.Scalar());
        }
        for (const std::string& key : keys) node.remove(key);
      }
    }
    node[parts.back()] = value;
  }

  Reader reader(origin, overridden, prefix);
  Scenario scenario = default_scenario();
  // The preset sets the defaults every other key starts from, wherever it stands.
  if (root.IsMap() && root["preset"]) {
    const YAML::Node node = root["preset"];
    const Section<Scenario> schema = scenario_schema();
    read_field(reader, schema.fields.front(), node, "preset", scenario);
    apply_preset(scenario, scenario.preset);
  }
  scenario.source = origin;
  RoadSpec road = road_defaults("bump");
  std::vector<ForceSpec> forces;
  const Section<Scenario> schema = scenario_schema();
  read_section<Scenario>(
      reader, schema, root, "", scenario,
      [&](const std::string& key, const YAML::Node& node) {
        if (key == "road") {
          road = read_road(reader, node);
          return true;
        }
        if (key == "body_force") {
          if (node.IsNull()) return true;
          if (!node.IsSequence()) {
            reader.fail("body_force", node, "expects a list of forces, e.g. [{type: pulse, ...}]");
          }
          for (std::size_t i = 0; i < node.size(); ++i) {
            forces.push_back(read_force(reader, node[i], fmt::format("body_force[{}]", i)));
          }
          return true;
        }
        // The design model is read apart (read_scenario).
        return key == "design";
      },
      {"road", "body_force", "design"});

  // Checks that involve several keys.
  auto& a = scenario.setup.active;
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

  if (scenario.setup.controller.type != control::ControllerType::kBackstepping &&
      !scenario.setup.ecu.sampled) {
    reader.fail_at("controller.type",
                   fmt::format("value '{}' needs ecu.sampled: true (only the thesis backstepping "
                               "runs in continuous time)",
                               control::to_string(scenario.setup.controller.type)));
  }
  // A design that assumes a delay carries a predictor whose memory is sized once.
  if (!prefix.empty() && scenario.setup.ecu.delay_samples > control::kMaxDesignDelaySamples) {
    reader.fail_at("ecu.delay_samples",
                   fmt::format("value {} is out of range for a design model; accepted [0, {}] "
                               "(the memory of the predictor a designed delay needs)",
                               scenario.setup.ecu.delay_samples, control::kMaxDesignDelaySamples));
  }
  if (scenario.setup.spool_dynamics && !scenario.setup.ecu.sampled) {
    reader.fail_at("valve.spool_dynamics",
                   "value true needs ecu.sampled: true (the spool lag is integrated between "
                   "ECU samples)");
  }

  if (scenario.spring_characteristic == "double_convoluted") {
    try {
      a.spring_table =
          std::make_shared<physics::TabulatedAirSpring>(physics::default_double_convoluted_table(
              a.spring.effective_area_m2, a.spring.static_volume_m3,
              scenario.spring_table_stroke_m));
    } catch (const std::invalid_argument& e) {
      reader.fail_at(
          "air_spring.static_volume_m3",
          fmt::format("the double_convoluted table of air_spring.effective_area_m2 = {} m^2, "
                      "static_volume_m3 = {} m^3 and table_stroke_m = {} m cannot be built: {}",
                      a.spring.effective_area_m2, a.spring.static_volume_m3,
                      scenario.spring_table_stroke_m, e.what()));
    }
  } else if (scenario.spring_characteristic == "table") {
    if (scenario.spring_table_file.empty()) {
      reader.fail_at("air_spring.characteristic",
                     "value 'table' needs air_spring.table_file, a CSV of travel_m, "
                     "effective_area_m2 and volume_m3");
    }
    const auto file = resolve(base_dir, scenario.spring_table_file);
    ProfileTable area =
        read_table(reader, "air_spring.table_file", file, "travel_m", "effective_area_m2");
    ProfileTable volume =
        read_table(reader, "air_spring.table_file", file, "travel_m", "volume_m3");
    try {
      a.spring_table = std::make_shared<physics::TabulatedAirSpring>(
          physics::AirSpringTable{area.x, area.y, volume.y});
    } catch (const std::exception& e) {
      reader.fail_at("air_spring.table_file", e.what());
    }
  }
  if (scenario.bump_stops_enabled) {
    try {
      physics::validate_bump_stop_params(scenario.bump_stops);
    } catch (const std::exception& e) {
      reader.fail_at("bump_stops", e.what());
    }
    a.bump_stops = scenario.bump_stops;
    scenario.setup.passive.bump_stops = scenario.bump_stops;
  }

  if (scenario.reservoir_enabled) {
    const auto& r = scenario.reservoir;
    if (!(r.cut_out_Pa > r.cut_in_Pa)) {
      reader.fail_at("supply.cut_out_bar",
                     fmt::format("value {} is not above supply.cut_in_bar = {}; accepted: "
                                 "cut_out_bar > cut_in_bar [bar]",
                                 r.cut_out_Pa / 1e5, r.cut_in_Pa / 1e5));
    }
    scenario.setup.reservoir = r;
  }

  if (a.valve.iso6358 && a.valve.iso.sonic_conductance_m3_sPa == 0.0) {
    // The ISO 6358 valve of the same size as the orifice: equal choked flow.
    const double b = a.valve.iso.critical_ratio;
    a.valve.iso = physics::iso6358_equivalent_to_orifice(a.valve.max_area_m2, a.gas);
    if (reader.was_set("valve.critical_ratio")) a.valve.iso.critical_ratio = b;
  }
  // The valve driver saturates at the valve's full-opening command.
  scenario.setup.valve_drive.max_command_V = a.valve.max_command_V;

  const bool active = prefix.empty()
                          ? std::find(scenario.systems.begin(), scenario.systems.end(),
                                      SuspensionSystem::kActive) != scenario.systems.end()
                          : active_runs;
  check_static_equilibrium(reader, scenario, active);
  if (prefix.empty()) check_trace_memory(reader, scenario);

  // The passive reference shares the vehicle.
  scenario.setup.passive.car = a.car;
  scenario.setup.road = build_road(reader, road, base_dir);
  if (scenario.description.empty()) {
    scenario.description = said_of(road, forces);
    scenario.description_given = false;
  }
  scenario.setup.body_force = build_forces(reader, forces, base_dir);
  scenario.base_dir =
      std::filesystem::absolute(base_dir.empty() ? std::filesystem::path(".") : base_dir)
          .lexically_normal()
          .string();
  scenario.resolved_road_yaml = road_and_forces_yaml(road, forces, scenario.base_dir);
  scenario.setup.name = scenario.name;
  return scenario;
}

// ---------------------------------------------------------------------------------------
// The design model: `design:` and `--set design.*`.

/// The keys a design model takes, per section: those of the plant's sections that a
/// controller's design uses. Bump stops, the supply, the valve driver's saturation and dead
/// band, the ECU's noise and the metrics' strokes are the plant's alone.
const std::vector<std::pair<std::string, std::vector<std::string>>>& design_keys() {
  static const std::vector<std::pair<std::string, std::vector<std::string>>> keys = [] {
    const std::map<std::string, std::vector<std::string>> excluded = {
        {"vehicle", {"track_width_m", "stroke_extension_m", "stroke_compression_m"}},
        {"valve", {"saturate", "dead_band_V"}},
        {"ecu",
         {"sampled", "noise_position_m", "noise_velocity_m_s", "noise_pressure_bar", "noise_seed"}},
    };
    std::vector<std::pair<std::string, std::vector<std::string>>> out;
    const Section<Scenario> schema = scenario_schema();
    for (const char* name : {"vehicle", "air_spring", "gas", "valve", "ecu"}) {
      const auto section = std::find_if(schema.children.begin(), schema.children.end(),
                                        [&](const auto& c) { return c.key == name; });
      std::vector<std::string> fields;
      const auto skip = excluded.find(name);
      for (const auto& f : section->fields) {
        if (skip != excluded.end() &&
            std::find(skip->second.begin(), skip->second.end(), f.key) != skip->second.end()) {
          continue;
        }
        fields.push_back(f.key);
      }
      out.emplace_back(name, std::move(fields));
    }
    return out;
  }();
  return keys;
}

const std::vector<std::string>* design_section_keys(const std::string& section) {
  for (const auto& [name, keys] : design_keys()) {
    if (name == section) return &keys;
  }
  return nullptr;
}

std::vector<std::string> design_section_names() {
  std::vector<std::string> names;
  for (const auto& [name, keys] : design_keys()) names.push_back(name);
  return names;
}

/// Whether an override of `path` reaches the design model as well as the plant: the
/// defaults (preset), the controller's own sections, and the keys of the plant's sections
/// that the design model does not take (ecu.sampled, valve.saturate, ...). An override of
/// a key the design model takes perturbs the plant alone.
bool shared_with_design(const std::string& path) {
  const std::string head = path.substr(0, path.find_first_of(".["));
  if (head == "preset" || head == "controller" || head == "road_adaptation") return true;
  const std::vector<std::string>* keys = design_section_keys(head);
  if (!keys || path.size() <= head.size() + 1) return false;
  const std::string key = path.substr(head.size() + 1);
  return std::find(keys->begin(), keys->end(), key) == keys->end();
}

/// What a key path of the design model is not, or nothing when it is one.
std::optional<std::string> design_key_problem(const std::string& section, const std::string& key) {
  const std::vector<std::string>* keys = design_section_keys(section);
  if (!keys) {
    const auto near = closest(section, design_section_names());
    return fmt::format("unknown section of the design model{}; it has {}",
                       near ? fmt::format(" (did you mean '{}'?)", *near) : "",
                       join(design_section_names()));
  }
  if (std::find(keys->begin(), keys->end(), key) != keys->end()) return std::nullopt;
  const auto near = closest(key, *keys);
  return fmt::format("not a key of the design model{}; design.{} takes {}",
                     near ? fmt::format(" (did you mean '{}'?)", *near) : "", section, join(*keys));
}

/// The canonical text of a design (its model and the controller's type and parameters),
/// key=value a line, that its fingerprint hashes.
std::string design_text(const Scenario& design) {
  const Section<Scenario> schema = scenario_schema();
  std::string out = "airsusp controller design v1\n";
  auto section_of = [&](const std::string& key) -> const Section<Scenario>& {
    return *std::find_if(schema.children.begin(), schema.children.end(),
                         [&](const auto& c) { return c.key == key; });
  };
  auto fields = [&](const Section<Scenario>& section, const std::string& prefix,
                    const std::vector<std::string>* only) {
    for (const auto& f : section.fields) {
      if (only && std::find(only->begin(), only->end(), f.key) == only->end()) continue;
      out += prefix + f.key + "=" + value_text(f, design) + "\n";
    }
  };
  out += "preset=" + design.preset + "\n";
  for (const auto& [name, keys] : design_keys()) fields(section_of(name), name + ".", &keys);
  if (design.setup.active.spring_table) {
    // A datasheet's table: its points, not its file name.
    const physics::AirSpringTable& t = design.setup.active.spring_table->table();
    for (std::size_t i = 0; i < t.travel_m.size(); ++i) {
      out += fmt::format("air_spring.table[{}]={},{},{}\n", i, t.travel_m[i],
                         t.effective_area_m2[i], t.volume_m3[i]);
    }
  }
  const Section<Scenario>& controller = section_of("controller");
  const control::ControllerType type = design.setup.controller.type;
  const std::vector<std::string> type_only = {"type", "levelling_time_s"};
  if (type == control::ControllerType::kBackstepping) {
    std::vector<std::string> own;
    for (const auto& f : controller.fields) {
      if (f.key != "levelling_time_s") own.push_back(f.key);
    }
    fields(controller, "controller.", &own);
    const Section<Scenario>& adaptation = section_of("road_adaptation");
    fields(adaptation, "road_adaptation.", nullptr);
    for (const auto& band : adaptation.children) {
      fields(band, "road_adaptation." + band.key + ".", nullptr);
    }
  } else {
    fields(controller, "controller.", &type_only);
    const std::string own = control::to_string(type);
    for (const auto& child : controller.children) {
      if (child.key == own) fields(child, "controller." + own + ".", nullptr);
    }
  }
  return out;
}

std::string design_fingerprint(const Scenario& design) {
  Fnv1a hash;
  hash.add(design_text(design));
  return fmt::format("{:016x}", hash.value());
}

/// The `design:` block of a resolved scenario: the design model's keys whose values differ
/// from the plant's (a key left out is the plant's), or nothing when the design is the plant.
std::string design_differences_yaml(const Scenario& plant, const Scenario& design) {
  const Section<Scenario> schema = scenario_schema();
  std::string out;
  for (const auto& [section_name, keys] : design_keys()) {
    const std::string& name = section_name;  // a structured binding cannot be captured (Clang 14)
    const auto section = std::find_if(schema.children.begin(), schema.children.end(),
                                      [&](const auto& c) { return c.key == name; });
    std::string lines;
    for (const auto& f : section->fields) {
      if (std::find(keys.begin(), keys.end(), f.key) == keys.end()) continue;
      std::string theirs = value_text(f, design);
      std::string ours = value_text(f, plant);
      if (f.key == "table_file") {
        theirs = absolute_file(plant.base_dir, design.spring_table_file);
        ours = absolute_file(plant.base_dir, plant.spring_table_file);
      }
      if (theirs == ours) continue;
      lines +=
          fmt::format("{:<44} # {}\n", fmt::format("    {}: {}", f.key, theirs), field_comment(f));
    }
    if (!lines.empty()) out += "  " + name + ":\n" + lines;
  }
  if (out.empty()) return out;
  return fmt::format("\n{:<44} # the model the controller is designed from\n", "design:") + out;
}

/// What is wrong with the key path of a `--set`, if anything: an empty part
/// ("vehicle..sprung_mass_kg", "."), or an index that is not a whole number
/// ("body_force[abc]", "body_force[-1]").
std::optional<std::string> key_path_problem(const std::string& path) {
  const std::string example = "; write section.key, e.g. vehicle.sprung_mass_kg";
  std::stringstream parts(path);
  std::string part;
  std::size_t count = 0;
  while (std::getline(parts, part, '.')) {
    ++count;
    if (part.empty()) return fmt::format("key path '{}' has an empty part{}", path, example);
    const auto open = part.find('[');
    if (open == std::string::npos) {
      if (part.find(']') != std::string::npos) {
        return fmt::format("key path '{}': ']' without '['", path);
      }
      continue;
    }
    const std::string index = part.substr(open + 1, part.size() - open - 2);
    if (open == 0 || part.back() != ']' || index.empty() ||
        index.find_first_not_of("0123456789") != std::string::npos || index.size() > 9) {
      return fmt::format(
          "key path '{}': '{}' is not list[index] with a whole index from 0, "
          "e.g. body_force[0]",
          path, part);
    }
  }
  if (count == 0 || path.back() == '.') {
    return fmt::format("key path '{}' has an empty part{}", path, example);
  }
  return std::nullopt;
}

/// Reads the scenario: the plant from the file and every override, the controller's design
/// model from the file's plant sections with its `design:` section on top and only the
/// overrides of the design (`design.*`) and of what both share (preset, controller). `root`
/// and `design_root` are two parses of the same text.
Scenario read_scenario(YAML::Node root, YAML::Node design_root, const std::string& origin,
                       const std::filesystem::path& base_dir,
                       const std::vector<Override>& overrides) {
  if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!design_root || design_root.IsNull()) design_root = YAML::Node(YAML::NodeType::Map);
  reject_duplicate_keys(Reader(origin, {}), root, "");
  std::vector<TreeOverride> plant_overrides;
  std::vector<TreeOverride> design_overrides;
  for (const Override& o : overrides) {
    const std::string text = o.path + "=" + o.value;
    if (const auto problem = key_path_problem(o.path)) {
      throw ScenarioError(fmt::format("--set {}: {}", text, *problem));
    }
    const std::string head = o.path.substr(0, o.path.find_first_of(".["));
    if (head != "design") {
      plant_overrides.push_back({o, text});
      if (shared_with_design(o.path)) design_overrides.push_back({o, text});
      continue;
    }
    const std::string rest = o.path.size() > 7 && o.path[6] == '.' ? o.path.substr(7) : "";
    const auto dot = rest.find('.');
    if (dot == std::string::npos || rest.find('.', dot + 1) != std::string::npos) {
      throw ScenarioError(
          fmt::format("--set {}: expected design.<section>.<key>=value, e.g. "
                      "design.vehicle.sprung_mass_kg=290; the design model has {}",
                      text, join(design_section_names())));
    }
    if (const auto problem = design_key_problem(rest.substr(0, dot), rest.substr(dot + 1))) {
      throw ScenarioError(fmt::format("--set {}: {}", text, *problem));
    }
    design_overrides.push_back({{rest, o.value}, text});
  }

  // The plant.
  YAML::Node design_section;
  if (root.IsMap() && root["design"]) {
    design_section = root["design"];
    root.remove("design");
  }
  Scenario scenario = read_tree(root, origin, base_dir, plant_overrides, "");

  // The design section: each of its sections a mapping of the design model's keys.
  Reader reader(origin, {}, "");
  if (design_section && !design_section.IsNull()) {
    if (!design_section.IsMap()) {
      reader.fail("design", design_section,
                  fmt::format("expects a mapping of sections ({}), not {}",
                              join(design_section_names()), scalar_text(design_section)));
    }
    for (const auto& item : design_section) {
      const std::string section = item.first.IsScalar() ? item.first.Scalar() : "";
      if (!design_section_keys(section)) {
        reader.fail("design." + section, item.first, *design_key_problem(section, ""));
      }
      if (item.second.IsNull()) continue;
      if (!item.second.IsMap()) {
        reader.fail("design." + section, item.second,
                    fmt::format("expects a mapping of keys, not {}", scalar_text(item.second)));
      }
      for (const auto& key : item.second) {
        const std::string name = key.first.IsScalar() ? key.first.Scalar() : "";
        if (const auto problem = design_key_problem(section, name)) {
          reader.fail("design." + section + "." + name, key.first, *problem);
        }
      }
    }
  }

  // The design tree: the file's own controller and plant sections (their keys outside the
  // design model stay the plant's), the design section over them (its nodes keep their
  // place in the file for messages), then the overrides that reach the design.
  YAML::Node tree(YAML::NodeType::Map);
  if (design_root.IsMap()) {
    for (const char* key : {"preset", "controller", "road_adaptation"}) {
      if (design_root[key]) tree[key] = design_root[key];
    }
    for (const auto& [name, keys] : design_keys()) {
      if (design_root[name]) tree[name] = design_root[name];
    }
    const YAML::Node given = design_root["design"];
    if (given && given.IsMap()) {
      for (const auto& item : given) {
        if (!item.second.IsMap()) continue;
        const std::string name = item.first.Scalar();
        if (!tree[name]) tree[name] = YAML::Node(YAML::NodeType::Map);
        for (const auto& key : item.second) tree[name][key.first.Scalar()] = key.second;
      }
    }
  }
  const bool active_runs = std::find(scenario.systems.begin(), scenario.systems.end(),
                                     SuspensionSystem::kActive) != scenario.systems.end();
  const Scenario design =
      read_tree(tree, origin, base_dir, design_overrides, "design.", active_runs);

  control::DesignModel model;
  model.plant = design.setup.active;
  if (design.setup.ecu.sampled && design.setup.spool_dynamics) {
    model.spool = design.setup.valve_drive;
  }
  model.sample_rate_Hz = design.setup.ecu.sample_rate_Hz;
  model.delay_samples = design.setup.ecu.delay_samples;
  scenario.setup.design = model;
  scenario.setup.design_fingerprint = design_fingerprint(design);
  scenario.resolved_design_yaml = design_differences_yaml(scenario, design);

  // A controller that cannot be designed for its model is refused here, not at t = 0.
  if (scenario.setup.ecu.sampled) {
    try {
      (void)control::make_controller(scenario.setup.controller, model, scenario.setup.gains,
                                     scenario.setup.adaptation);
    } catch (const std::exception& e) {
      throw ScenarioError(fmt::format(
          "{}: controller.type: the {} controller cannot be designed for its design model "
          "(the plant's keys with design.* over them): {}",
          origin, control::to_string(scenario.setup.controller.type), e.what()));
    }
  }
  return scenario;
}

}  // namespace

namespace {

/// The largest scenario file read [bytes].
constexpr std::size_t kMaxScenarioBytes = std::size_t{16} << 20;

/// The bytes of a scenario file: a regular file, or a pipe or FIFO (`<(airsusp defaults)`),
/// never a folder or a device, and at most kMaxScenarioBytes. A FIFO without a writer reads
/// as empty rather than waiting for one.
std::string read_scenario_bytes(const std::filesystem::path& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) {
    throw ScenarioError(
        fmt::format("{}: cannot read the scenario file: no such file", path.string()));
  }
  if (std::filesystem::is_directory(status)) {
    throw ScenarioError(fmt::format("{}: is a folder, not a scenario file", path.string()));
  }
  if (!std::filesystem::is_regular_file(status) && !std::filesystem::is_fifo(status)) {
    throw ScenarioError(
        fmt::format("{}: is not a regular file (a device or socket), not a "
                    "scenario file",
                    path.string()));
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    throw ScenarioError(
        fmt::format("{}: cannot read the scenario file: {}", path.string(), std::strerror(errno)));
  }
  // Blocking reads from here on: a pipe's writer is waited for, a FIFO without one is EOF.
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  std::string text;
  char buffer[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      ::close(fd);
      throw ScenarioError(fmt::format("{}: cannot read the scenario file: {}", path.string(),
                                      std::strerror(error)));
    }
    if (n == 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
    if (text.size() > kMaxScenarioBytes) {
      ::close(fd);
      throw ScenarioError(fmt::format("{}: more than {} MiB; a scenario file is a page of keys",
                                      path.string(), kMaxScenarioBytes >> 20));
    }
  }
  ::close(fd);
  return text;
}

/// Offset of the first byte of `text` that is not part of well-formed UTF-8 (RFC 3629: no
/// overlong forms, no surrogates, nothing above U+10FFFF), or npos.
std::size_t first_invalid_utf8(std::string_view text) {
  const auto* b = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned c = b[i];
    std::size_t len = 0;
    unsigned lo = 0x80, hi = 0xBF;  // the second byte's range
    if (c < 0x80) {
      ++i;
      continue;
    } else if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return i;
    }
    if (i + len > n) return i;
    if (b[i + 1] < lo || b[i + 1] > hi) return i;
    for (std::size_t k = 2; k < len; ++k) {
      if (b[i + k] < 0x80 || b[i + k] > 0xBF) return i;
    }
    i += len;
  }
  return std::string_view::npos;
}

/// Refuses text that is not UTF-8 (YAML's encoding, and that of every output): `where` and
/// the line and column of the first bad byte.
void require_utf8(std::string_view text, const std::string& where, bool lines) {
  std::size_t at = first_invalid_utf8(text);
  // Control characters other than tab, line feed and carriage return: a NUL cuts messages
  // short, an escape sequence rewrites the terminal.
  std::size_t control = std::string_view::npos;
  for (std::size_t i = 0; i < text.size() && i < at; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f) {
      control = i;
      break;
    }
  }
  if (control != std::string_view::npos) at = control;
  if (at == std::string_view::npos) return;
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < at; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  // Never the bad bytes themselves in the message: what comes before them.
  const std::string position =
      lines ? fmt::format("{}:{}:{}", where, line, column)
            : fmt::format("{} {}... (byte {})", where, text.substr(0, at), at + 1);
  if (control != std::string_view::npos) {
    throw ScenarioError(fmt::format(
        "{}: control character 0x{:02X} is not accepted; accepted: printable text, tabs and "
        "line breaks",
        position, static_cast<unsigned>(static_cast<unsigned char>(text[at]))));
  }
  throw ScenarioError(fmt::format(
      "{}: byte 0x{:02X} is not UTF-8; accepted: text in UTF-8 (re-save the file as UTF-8)",
      position, static_cast<unsigned>(static_cast<unsigned char>(text[at]))));
}

/// What a scenario's YAML may not hold, found in one pass over its parse events (before any
/// tree is walked): an alias (`*name`), whose nesting can make a few lines stand for billions
/// of nodes, and a second document, which would be ignored.
class ShapeCheck final : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    if (!alias) alias = mark;
  }
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
  std::optional<YAML::Mark> alias;
};

/// Refuses aliases and more than one document in `yaml` (a file's text, or a --set value
/// when `set` names it). Malformed YAML is left to the loader's own message.
void check_shape(const std::string& yaml, const std::string& origin, const std::string& set) {
  std::istringstream in(yaml);
  ShapeCheck check;
  int documents = 0;
  try {
    YAML::Parser parser(in);
    while (parser.HandleNextDocument(check)) {
      if (check.alias) break;
      if (++documents > 1) break;
    }
  } catch (const YAML::Exception&) {
    return;
  }
  if (check.alias) {
    const std::string where = set.empty() ? fmt::format("{}:{}:{}", origin, check.alias->line + 1,
                                                        check.alias->column + 1)
                                          : "--set " + set;
    throw ScenarioError(fmt::format(
        "{}: a YAML alias (*name) is not accepted in a scenario; write the value out where it "
        "is used",
        where));
  }
  if (documents > 1) {
    throw ScenarioError(fmt::format(
        "{}: holds more than one YAML document ('---' after the first); a scenario file holds "
        "one scenario: give each its own file",
        set.empty() ? origin : "--set " + set));
  }
}

}  // namespace

Override parse_override(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ScenarioError(
        fmt::format("--set {}: expected key.path=value, e.g. "
                    "vehicle.sprung_mass_kg=320",
                    text));
  }
  return {text.substr(0, eq), text.substr(eq + 1)};
}

Scenario load_scenario_text(const std::string& yaml, const std::string& origin,
                                 const std::filesystem::path& base_dir,
                                 const std::vector<Override>& overrides) {
  require_utf8(yaml, origin, true);
  for (const Override& o : overrides) require_utf8(o.path + "=" + o.value, "--set", false);
  check_shape(yaml, origin, "");
  for (const Override& o : overrides) check_shape(o.value, origin, o.path + "=...");
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::DeepRecursion& e) {
    // yaml-cpp stops at 2000 levels and says only "bad file".
    throw ScenarioError(fmt::format(
        "{}:{}:{}: nesting {} levels deep is more than the parser takes; a scenario nests a "
        "few levels (section, key), e.g. 'vehicle: {{sprung_mass_kg: 290}}'",
        origin, e.mark.line + 1, e.mark.column + 1, e.depth()));
  } catch (const YAML::Exception& e) {
    throw ScenarioError(fmt::format("{}:{}:{}: malformed YAML: {}", origin, e.mark.line + 1,
                                    e.mark.column + 1, e.msg));
  }
  if (root && !root.IsNull() && !root.IsMap()) {
    throw ScenarioError(
        fmt::format("{}:1:1: (top level): expects a mapping of keys, e.g. "
                    "'vehicle: {{sprung_mass_kg: 290}}'",
                    origin));
  }
  // A second, independent parse of the same text for the controller's design model, so
  // that the plant's overrides never reach it.
  return read_scenario(root, YAML::Load(yaml), origin, base_dir, overrides);
}

Scenario load_scenario_file(const std::filesystem::path& path,
                                 const std::vector<Override>& overrides) {
  const std::string text = read_scenario_bytes(path);
  // Only blanks and comments: nothing a scenario could start from.
  bool blank = true;
  std::istringstream lines(text);
  for (std::string line; blank && std::getline(lines, line);) {
    const auto first = line.find_first_not_of(" \t\r");
    blank = first == std::string::npos || line[first] == '#';
  }
  if (blank) {
    throw ScenarioError(
        fmt::format("{}: the scenario file is empty; start from `airsusp defaults > {}`",
                    path.string(), path.filename().string()));
  }
  return load_scenario_text(text, path.string(), path.parent_path(), overrides);
}

std::string default_scenario_yaml(const std::string& preset) {
  if (preset != "thesis" && preset != "realistic") {
    throw ScenarioError(
        fmt::format("--preset: value '{}' is not one of thesis, realistic", preset));
  }
  Scenario s = default_scenario();
  apply_preset(s, preset);
  const Section<Scenario> schema = scenario_schema();
  std::string out;
  out += "# airsusp scenario: every key with its default, unit and accepted range.\n";
  out += "# Units are in the key names; pressures in bar, absolute. As it stands this is\n";
  if (preset == "realistic") {
    out += "# test 2 of the thesis (the 5 cm bump), active and passive, on the realistic preset:\n";
    out += "# a real valve (+-5 V, 60 Hz spool), a 1 kHz ECU, a height-dependent spring, bump\n";
    out += "# stops and the LQR. The preset's values are written out below; keep `preset`.\n";
    out += "#   airsusp defaults --preset realistic > my.yaml && airsusp run my.yaml\n\n";
  } else {
    out += "# test 2 of the thesis (the 5 cm bump), active and passive:\n";
    out += "#   airsusp defaults > my.yaml && airsusp run my.yaml\n\n";
  }
  write_fields(out, schema.fields, s, "");
  for (const auto& c : schema.children) {
    out += fmt::format("\n{:<44} # {}\n", c.key + ":", c.doc);
    write_section(out, c, s, "  ");
  }
  out +=
      "\n# design:                                    # the model the controller is designed "
      "from\n";
  out += "#   A key left out is the plant's own value; --set, --vary and --distribution on the\n";
  out += "#   plant's keys perturb the plant alone and leave the controller as designed\n";
  out += "#   (--set design.<section>.<key>=value changes the design). Its sections and keys:\n";
  for (const auto& [name, keys] : design_keys()) {
    std::string line = "#   " + name + ": ";
    for (std::size_t i = 0; i < keys.size(); ++i) {
      const std::string item = keys[i] + (i + 1 < keys.size() ? ", " : "");
      if (line.size() + item.size() > 92) {
        out += line + "\n";
        line = "#     ";
      }
      line += item;
    }
    out += line + "\n";
  }
  const RoadSpec road = road_defaults("bump");
  out += fmt::format("\n{:<44} # one of {}\n", "road:", join(road_types()));
  out += "  type: bump\n";
  write_fields(out, written_road_fields("bump"), road, "  ");
  out += "# The other road types and their keys, with their defaults:\n";
  for (const auto& type : road_types()) {
    if (type == "bump") continue;
    out += fmt::format("# road:\n#   type: {}\n", type);
    write_fields(out, road_fields(type), road_defaults(type), "   ", "#");
  }
  out += fmt::format("\n{:<44} # list of forces on the body, summed\n", "body_force: []");
  out += "# Each item is one of these (test 1 of the thesis is the pulse):\n";
  for (const auto& type : force_types()) {
    ForceSpec f;
    f.type = type;
    out += fmt::format("#   - type: {}\n", type);
    write_fields(out, force_fields(type), f, "     ", "#");
  }
  return out;
}

std::string resolved_scenario_yaml(const Scenario& scenario,
                                   const std::vector<std::string>& header) {
  Scenario s = scenario;
  s.spring_table_file = absolute_file(s.base_dir, s.spring_table_file);
  // A description said of the road stays so: the file's road may be edited.
  if (!s.description_given) s.description.clear();
  const Section<Scenario> schema = scenario_schema();
  std::string out;
  for (const std::string& line : header) {
    // Every line of a header line a comment (a --set value can hold a newline).
    std::istringstream pieces(line);
    for (std::string piece; std::getline(pieces, piece);) out += "# " + piece + "\n";
  }
  out += "# airsusp scenario as run: every key with its value, unit and accepted range.\n";
  out += "# Run it again with: airsusp run <this file>\n\n";
  write_fields(out, schema.fields, s, "");
  for (const auto& c : schema.children) {
    out += fmt::format("\n{:<44} # {}\n", c.key + ":", c.doc);
    write_section(out, c, s, "  ");
  }
  out += scenario.resolved_road_yaml;
  out += scenario.resolved_design_yaml;
  return out;
}

void write_resolved_scenario(const std::filesystem::path& file, const Scenario& scenario,
                             const std::vector<std::string>& header) {
  write_file_atomically(file, resolved_scenario_yaml(scenario, header));
}

std::vector<std::string> scenario_key_paths() {
  std::vector<std::string> paths;
  collect_paths(paths, scenario_schema(), "");
  for (const auto& [name, keys] : design_keys()) {
    for (const auto& key : keys) paths.push_back("design." + name + "." + key);
  }
  for (const auto& type : road_types()) {
    paths.push_back("road." + type + ".type");
    for (const auto& f : road_fields(type)) paths.push_back("road." + type + "." + f.key);
  }
  for (const auto& type : force_types()) {
    for (const auto& f : force_fields(type)) paths.push_back("body_force." + type + "." + f.key);
  }
  return paths;
}

}  // namespace airsusp::io
