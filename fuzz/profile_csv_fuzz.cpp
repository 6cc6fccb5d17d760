// Fuzz target of the CSV tables (road profiles, force tables, air spring tables): the input
// is one CSV file, read by io::read_profile_csv and by the scenario loader as a road profile
// by time (t_s, z_m) and by distance (x_m, z_m), as a force table (t_s, z_m) and as an air
// spring table (travel_m, effective_area_m2, volume_m3); what loads is evaluated on and
// between its samples. Any input either reads or is refused with the documented exception
// (std::runtime_error from the reader, ScenarioError from the loader); anything else (another
// exception, a crash, a sanitizer report, a hang) is a bug.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "airsusp/io/profile_csv.hpp"
#include "airsusp/io/scenario_file.hpp"
#include "fuzz_scratch.hpp"

namespace {

using airsusp::io::ScenarioError;

volatile double g_sink = 0.0;  // keeps the evaluations

/// Loads the scenario text and evaluates its road, body force and air spring.
void load_and_evaluate(const std::string& yaml) {
  try {
    const auto scenario = airsusp::io::load_scenario_text(
        yaml, "fuzz.yaml", airsusp::fuzz::scratch_folder());
    const auto& road = *scenario.setup.road;
    const auto& force = scenario.setup.body_force;
    std::vector<double> times = road.breakpoints_s();
    const std::vector<double> force_times = force.breakpoints_s();
    times.insert(times.end(), force_times.begin(), force_times.end());
    double sum = 0.0;
    for (std::size_t i = 0; i < times.size(); ++i) {
      const double t = times[i];
      const double next = i + 1 < times.size() ? times[i + 1] : t + 1.0;
      for (const double at : {t - 1.0, t, 0.5 * (t + next)}) {
        sum += road.height_m(at) + force.force_N(at) + force.force_in_segment_N(at, t);
      }
    }
    if (const auto& spring = scenario.setup.active.spring_table) {
      for (const double travel : {-1.0, -0.05, 0.0, 0.01, 0.05, 1.0}) {
        const auto g = spring->geometry(travel);
        sum += g.area_m2 + g.volume_m3 + spring->volume_curvature_m3_m2(travel);
      }
    }
    g_sink = sum;
  } catch (const ScenarioError&) {
    // Refused with a message: fine.
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = airsusp::fuzz::write_scratch("table.csv", airsusp::fuzz::as_text(data, size));
  try {
    const auto table = airsusp::io::read_profile_csv(file, "t_s", "z_m");
    if (table.x.size() < 2 || table.x.size() != table.y.size()) std::abort();
    for (std::size_t i = 1; i < table.x.size(); ++i) {
      if (!(table.x[i] > table.x[i - 1])) std::abort();  // promised strictly increasing
    }
  } catch (const std::runtime_error&) {
    // Refused with a message: fine.
  }
  load_and_evaluate(
      "name: by_time\n"
      "road: {type: profile, file: table.csv, time_column: t_s, height_column: z_m}\n");
  load_and_evaluate(
      "name: by_distance\n"
      "road: {type: profile, file: table.csv, distance_column: x_m, height_column: z_m, "
      "speed_m_s: 8, start_s: 0.5}\n"
      "body_force:\n"
      "  - {type: table, file: table.csv, time_column: t_s, force_column: z_m}\n");
  load_and_evaluate(
      "name: spring_table\n"
      "air_spring: {characteristic: table, table_file: table.csv}\n");
  return 0;
}
