#include "road.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>

#include "airsusp/physics/iso8608.hpp"
#include "airsusp/physics/road_profiles.hpp"

namespace airsusp::io::scenario_detail {

const std::vector<std::string>& road_types() {
  static const std::vector<std::string> types = {
      "flat", "bump", "bumps", "step", "pothole", "sine", "swept_sine", "iso8608", "profile"};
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

namespace {

/// A length in cm as a table would write it: "5 cm", "2.5 cm".
std::string cm_text(double m) { return fmt::format("{:g} cm", 100.0 * m); }

}  // namespace

std::string said_of(const RoadSpec& r) {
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
  return text;
}

RoadSpec read_road(Reader& reader, const YAML::Node& node) {
  if (!node.IsMap()) reader.fail("road", node, "expects a mapping with a 'type' key");
  std::string type = "bump";
  if (node["type"]) {
    const YAML::Node t = node["type"];
    reader.seen("road.type", t);
    require_one_of(reader, "road.type", t, road_types());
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

}  // namespace airsusp::io::scenario_detail
