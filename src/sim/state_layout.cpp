#include "airsusp/sim/state_layout.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace airsusp::sim {

namespace {

template <typename Named>
void refuse_duplicates(const std::vector<Named>& existing, const std::string& name,
                       const char* what) {
  const auto same = [&](const Named& item) {
    if constexpr (std::is_same_v<Named, std::string>) {
      return item == name;
    } else {
      return item.name == name;
    }
  };
  if (std::any_of(existing.begin(), existing.end(), same)) {
    throw std::logic_error(fmt::format("the loop has two {} called '{}'", what, name));
  }
}

template <typename Named>
std::string names_of(const std::vector<Named>& items) {
  std::string out;
  for (const Named& item : items) {
    if (!out.empty()) out += ", ";
    out += item.name;
  }
  return out;
}

}  // namespace

std::string prefixed(const std::string& prefix, std::string_view name) {
  return prefix.empty() ? std::string(name) : fmt::format("{}.{}", prefix, name);
}

int StateLayout::add_slots(std::vector<StateSlot> slots) {
  const int first = size();
  for (StateSlot& slot : slots) {
    refuse_duplicates(slots_, slot.name, "state slots");
    slots_.push_back(std::move(slot));
  }
  return first;
}

int StateLayout::add_roots(std::vector<std::string> names) {
  const int first = root_count();
  for (std::string& name : names) {
    refuse_duplicates(roots_, name, "root functions");
    roots_.push_back(std::move(name));
  }
  return first;
}

int StateLayout::add_port(std::string name) {
  refuse_duplicates(ports_, name, "ports");
  ports_.push_back(std::move(name));
  return port_count() - 1;
}

int StateLayout::add_signals(std::vector<SignalInfo> signals) {
  const int first = signal_count();
  for (SignalInfo& signal : signals) {
    refuse_duplicates(signals_, signal.name, "signals");
    signals_.push_back(std::move(signal));
  }
  return first;
}

std::vector<double> StateLayout::abs_tol() const {
  std::vector<double> tolerances;
  tolerances.reserve(slots_.size());
  for (const StateSlot& slot : slots_) tolerances.push_back(slot.abs_tol);
  return tolerances;
}

int StateLayout::slot_index(std::string_view name) const {
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    if (slots_[i].name == name) return static_cast<int>(i);
  }
  throw std::out_of_range(
      fmt::format("no state slot '{}' in the loop; it has {}", name, names_of(slots_)));
}

int StateLayout::signal_index(std::string_view name) const {
  for (std::size_t i = 0; i < signals_.size(); ++i) {
    if (signals_[i].name == name) return static_cast<int>(i);
  }
  throw std::out_of_range(
      fmt::format("no signal '{}' in the loop; it has {}", name, names_of(signals_)));
}

}  // namespace airsusp::sim
