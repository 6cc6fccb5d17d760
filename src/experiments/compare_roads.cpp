// The roads of `airsusp compare`: the built-in set (the thesis' bumps and ISO 8608 classes B
// to D at 50 and 90 km/h) or the user's scenario files, each a scenario that loads again
// with the overrides of one cell of the comparison.
#include "airsusp/experiments/compare.hpp"

#include <fmt/format.h>

#include <utility>

#include "airsusp/experiments/thesis_tests.hpp"
#include "airsusp/io/scenario_file.hpp"

namespace airsusp::experiments {

std::vector<CompareRoad> builtin_roads(const std::string& preset, double iso_duration_s,
                                       const std::vector<io::Override>& overrides) {
  // The options themselves, before they reach a scenario of the built-in roads (whose text
  // the user never wrote).
  if (preset != "thesis" && preset != "realistic") {
    throw io::ScenarioError(
        fmt::format("--preset: value '{}' is not one of thesis, realistic", preset));
  }
  if (!(iso_duration_s > 0.0 && iso_duration_s <= 1e6)) {
    throw io::ScenarioError(fmt::format(
        "--iso-duration: value {} is out of range; accepted (0, 1e6] s", iso_duration_s));
  }
  std::vector<std::pair<std::string, std::string>> texts = {
      {"test2_bump_5cm", thesis_scenario_text("test2_bump_5cm.yaml")},
      {"test3a_bump_10cm", thesis_scenario_text("test3a_bump_10cm.yaml")}};
  for (char road_class : {'B', 'C', 'D'}) {
    for (int kmh : {50, 90}) {
      const std::string name = fmt::format("iso8608_{}_{}kmh", road_class, kmh);
      texts.emplace_back(
          name, fmt::format("name: {}\ndescription: ISO 8608 class {} at {} km/h\nduration_s: {}\n"
                            "road: {{type: iso8608, road_class: {}, speed_m_s: {}, seed: 1}}\n",
                            name, road_class, kmh, iso_duration_s, road_class, kmh / 3.6));
    }
  }
  std::vector<io::Override> common = {{"preset", preset}};
  common.insert(common.end(), overrides.begin(), overrides.end());
  std::vector<CompareRoad> roads;
  for (auto& [name, text] : texts) {
    const std::string origin = "compare:" + name;
    roads.push_back({name, origin, [text = text, origin, common](const auto& extra) {
                       std::vector<io::Override> all = common;
                       all.insert(all.end(), extra.begin(), extra.end());
                       return io::load_scenario_text(text, origin, ".", all);
                     }});
  }
  return roads;
}

CompareRoad file_road(const std::filesystem::path& file,
                      const std::vector<io::Override>& overrides) {
  const io::Scenario scenario = io::load_scenario_file(file, overrides);
  return {scenario.name, file.string(), [file, overrides](const auto& extra) {
            std::vector<io::Override> all = overrides;
            all.insert(all.end(), extra.begin(), extra.end());
            return io::load_scenario_file(file, all);
          }};
}

std::vector<CompareRoad> comparison_roads(const CompareOptions& options) {
  std::vector<io::Override> overrides;
  for (const auto& o : options.overrides) overrides.push_back(io::parse_override(o));
  if (options.files.empty()) {
    return builtin_roads(options.preset, options.iso_duration_s, overrides);
  }
  std::vector<CompareRoad> roads;
  for (const auto& file : options.files) roads.push_back(file_road(file, overrides));
  return roads;
}

}  // namespace airsusp::experiments
