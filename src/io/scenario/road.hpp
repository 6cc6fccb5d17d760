#pragma once
/// The road of a scenario: its keys per type (with the type's defaults), how it is read and
/// checked, built into a physics::Road, and said in one line.

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "airsusp/physics/road.hpp"
#include "field.hpp"
#include "reader.hpp"

namespace airsusp::io::scenario_detail {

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

// Function-local, so that loading a scenario during static initialisation (a benchmark's
// registration, say) never meets an unconstructed list.
const std::vector<std::string>& road_types();

/// The keys of each road type, with their defaults for that type.
std::vector<Field<RoadSpec>> road_fields(const std::string& type);

/// The keys of a road type as written out (`defaults`, resolved scenarios): speed_km_h is
/// only another way in to speed_m_s.
std::vector<Field<RoadSpec>> written_road_fields(const std::string& type);

/// Defaults of each road type, so that `type: X` alone is a sensible road.
RoadSpec road_defaults(const std::string& type);

/// Reads `road:` (its type first, then that type's keys); speed_km_h becomes speed_m_s.
RoadSpec read_road(Reader& reader, const YAML::Node& node);

/// The road the keys describe; checks that involve two keys (a pothole's edges, a sine's
/// end, ISO 8608's band); a profile's CSV relative to `base`.
std::shared_ptr<const physics::Road> build_road(Reader& reader, const RoadSpec& r,
                                                const std::filesystem::path& base);

/// The road in one line, for a scenario without a description: "single 5 cm cosine bump at
/// 1 Hz from 0.5 s".
std::string said_of(const RoadSpec& r);

}  // namespace airsusp::io::scenario_detail
