#include "airsusp/io/controller_list.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "airsusp/control/controller_registry.hpp"
#include "scenario/suggestions.hpp"

namespace airsusp::io {

std::vector<std::string> checked_controllers(const std::vector<std::string>& names,
                                             PassiveInList passive, const std::string& option) {
  const std::vector<std::string>& known = control::controller_type_names();
  std::vector<std::string> accepted = known;
  if (passive == PassiveInList::kDropped) accepted.insert(accepted.begin(), "passive");
  const std::string list = scenario_detail::join(accepted);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string& name = names[i];
    if (name.empty()) {
      throw std::invalid_argument(fmt::format(
          "{}: an empty name (item {} of {}); give each controller once, of {}", option, i + 1,
          names.size(), list));
    }
    if (std::find(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(i), name) !=
        names.begin() + static_cast<std::ptrdiff_t>(i)) {
      throw std::invalid_argument(
          fmt::format("{}: {} is given twice; give each controller once", option, name));
    }
    if (name == "passive" && passive == PassiveInList::kRefused) {
      throw std::invalid_argument(fmt::format(
          "{}: value 'passive' is the reference every controller is measured against, not a "
          "controller; accepted {}",
          option, list));
    }
    if (std::find(accepted.begin(), accepted.end(), name) == accepted.end()) {
      const auto near = scenario_detail::closest(name, accepted);
      throw std::invalid_argument(
          fmt::format("{}: value '{}' is not a controller{}; accepted {}", option, name,
                      near ? fmt::format(" (did you mean '{}'?)", *near) : "", list));
    }
    if (name != "passive") out.push_back(name);
  }
  return out;
}

std::vector<std::string> split_controller_list(const std::string& text) {
  std::vector<std::string> items;
  if (text.empty()) return items;
  std::size_t from = 0;
  for (;;) {
    const std::size_t comma = text.find(',', from);
    items.push_back(text.substr(from, comma == std::string::npos ? comma : comma - from));
    if (comma == std::string::npos) return items;
    from = comma + 1;
  }
}

}  // namespace airsusp::io
