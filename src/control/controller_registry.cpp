#include "airsusp/control/controller_registry.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

#include "airsusp/control/backstepping_ecu.hpp"
#include "airsusp/control/limited_backstepping.hpp"
#include "airsusp/control/lqr.hpp"
#include "airsusp/control/skyhook.hpp"

namespace airsusp::control {

namespace {

/// The built-in controllers, one line each, in the order every list shows them.
std::vector<ControllerEntry> built_in_controllers() {
  return {
      backstepping_entry(),
      limited_backstepping_entry(),
      skyhook_entry(),
      lqr_entry(),
  };
}

struct Registry {
  std::deque<ControllerEntry> entries;
  std::vector<std::string> names;
};

void check(const ControllerEntry& entry, const Registry& registry) {
  const std::string& name = entry.name;
  const bool well_formed = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
  if (!well_formed) {
    throw std::invalid_argument("register_controller: name '" + name +
                                "' is not lower case letters, digits and '_'");
  }
  if (std::find(registry.names.begin(), registry.names.end(), name) != registry.names.end()) {
    throw std::invalid_argument("register_controller: a controller '" + name +
                                "' is registered already");
  }
  if (!entry.make) {
    throw std::invalid_argument("register_controller: controller '" + name + "' has no factory");
  }
  if (!entry.parameters.empty() && !entry.defaults.has_value()) {
    throw std::invalid_argument("register_controller: controller '" + name +
                                "' has parameters but no default parameter struct");
  }
  std::set<std::string> keys;
  for (const ControllerParameter& p : entry.parameters) {
    if (p.key.empty() || !p.get || !p.set) {
      throw std::invalid_argument("register_controller: controller '" + name +
                                  "' has a parameter without a key or a place");
    }
    if (!keys.insert(p.key).second) {
      throw std::invalid_argument("register_controller: controller '" + name +
                                  "' lists parameter '" + p.key + "' twice");
    }
  }
}

void add(Registry& registry, ControllerEntry entry) {
  check(entry, registry);
  registry.names.push_back(entry.name);
  registry.entries.push_back(std::move(entry));
}

Registry& registry() {
  static Registry r = [] {
    Registry built;
    for (ControllerEntry& entry : built_in_controllers()) add(built, std::move(entry));
    return built;
  }();
  return r;
}

}  // namespace

const std::deque<ControllerEntry>& controller_entries() { return registry().entries; }

const ControllerEntry* find_controller(const std::string& name) {
  for (const ControllerEntry& entry : registry().entries) {
    if (entry.name == name) return &entry;
  }
  return nullptr;
}

const ControllerEntry& controller_entry(const std::string& name) {
  if (const ControllerEntry* entry = find_controller(name)) return *entry;
  throw std::invalid_argument("unknown controller '" + name + "'");
}

void register_controller(ControllerEntry entry) { add(registry(), std::move(entry)); }

const std::vector<std::string>& controller_type_names() { return registry().names; }

std::vector<std::string> bounded_controller_names() {
  std::vector<std::string> names;
  for (const ControllerEntry& entry : registry().entries) {
    if (entry.bounded_command) names.push_back(entry.name);
  }
  return names;
}

std::vector<std::string> levelling_controller_names() {
  std::vector<std::string> names;
  for (const ControllerEntry& entry : registry().entries) {
    if (!entry.thesis_gains) names.push_back(entry.name);
  }
  return names;
}

}  // namespace airsusp::control
