#pragma once
/// The controllers a scenario can name (`controller.type`), one entry each: its name, one
/// line of what it is, whether it runs in continuous time, the keys of its own section of a
/// scenario file (`controller.<name>.<key>`, bound to its parameter struct) and how it is
/// built. The scenario schema, the command line's lists and defaults, the experiments'
/// defaults and the Python module's docstrings all read this one table.
///
/// A controller is its own files (the law, its parameter struct and a function returning its
/// entry) and one line in the list of src/control/controller_registry.cpp; a program (or a
/// test) can add one at run time with `register_controller`.

#include <any>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "airsusp/control/backstepping.hpp"
#include "airsusp/control/controller.hpp"
#include "airsusp/control/design_model.hpp"
#include "airsusp/control/road_adaptation.hpp"

namespace airsusp::control {

struct ControllerChoice;

/// An interval a parameter is accepted in, in the unit of the file.
struct ParameterRange {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  static ParameterRange positive() {
    return {0.0, std::numeric_limits<double>::infinity(), true, true};
  }
  static ParameterRange non_negative() {
    return {0.0, std::numeric_limits<double>::infinity(), false, true};
  }
  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
};

/// One number of a controller's own section, `controller.<name>.<key>`, bound to a place in
/// its parameter struct (held type-erased, as ControllerEntry::defaults holds it).
struct ControllerParameter {
  std::string key;   ///< with its unit's suffix where it has one: "max_command_V"
  std::string unit;  ///< of the value in the file ("bar" where the struct holds Pa)
  std::string description;
  ParameterRange range;  ///< in the unit of the file
  /// The value in the file's unit, read from / written to a parameter struct.
  std::function<double(const std::any& params)> get;
  std::function<void(std::any& params, double value)> set;
};

/// A parameter of the struct `Params` at `place`: a pointer to a member (`&Params::c1_1_s`)
/// or a callable returning a reference into it (for nested members). The file holds the
/// value divided by `scale` (1e5: bar in the file, Pa in the struct).
template <class Params, class Place>
ControllerParameter parameter(std::string key, std::string unit, std::string description,
                              ParameterRange range, Place place, double scale = 1.0) {
  ControllerParameter p;
  p.key = std::move(key);
  p.unit = std::move(unit);
  p.description = std::move(description);
  p.range = range;
  p.get = [place, scale](const std::any& params) {
    // Read through a non-const reference only to share `place`; nothing is written.
    Params& own = const_cast<Params&>(std::any_cast<const Params&>(params));
    return static_cast<double>(std::invoke(place, own)) / scale;
  };
  p.set = [place, scale](std::any& params, double value) {
    std::invoke(place, std::any_cast<Params&>(params)) = value * scale;
  };
  return p;
}

/// Builds a controller from its design model (the car, spool and ECU it assumes), the choice
/// (ControllerChoice::params<P>() is its own parameter struct, levelling_time_s the levelling
/// of a sampled law) and the thesis backstepping's gains and road adaptation. Throws
/// std::invalid_argument (or std::runtime_error where a design does not converge) naming the
/// parameter at fault.
using ControllerFactory = std::function<std::unique_ptr<Controller>(
    const DesignModel& design, const ControllerChoice& choice, const BacksteppingGains& gains,
    const RoadAdaptationParams& adaptation)>;

struct ControllerEntry {
  /// The `controller.type` value, as the controller's name() gives it: lower case letters,
  /// digits and '_'.
  std::string name;
  /// One line: the heading of its section in a scenario file and of its help.
  std::string description;
  /// It can run without `ecu.sampled` (only the thesis backstepping can).
  bool continuous_time = false;
  /// It is designed from the thesis gains (`controller.c1_1_s`, ..., `road_adaptation`),
  /// not from its own section and `controller.levelling_time_s`.
  bool thesis_gains = false;
  /// It keeps its command within a limit of its own, as a real valve needs: the robustness
  /// study and the valve sizing compare these by default.
  bool bounded_command = true;
  /// Its parameter struct with its default values (empty: it has none); the scenario's
  /// values start from a copy.
  std::any defaults;
  /// The keys of its own section, in the order a scenario file lists them.
  std::vector<ControllerParameter> parameters;
  ControllerFactory make;
};

/// Every controller: the built-in ones in the order of controller_registry.cpp, then those
/// registered since. References stay valid as controllers are added.
const std::deque<ControllerEntry>& controller_entries();

/// The entry of `name`, or nullptr.
const ControllerEntry* find_controller(const std::string& name);
/// The entry of `name`; throws std::invalid_argument for an unknown name.
const ControllerEntry& controller_entry(const std::string& name);

/// Adds a controller after the others. Throws std::invalid_argument for a name that is
/// empty, not lower case letters, digits and '_' or already taken, for an entry without a
/// factory, and for parameters without defaults or with keys that are empty or repeated.
/// Not synchronised: register before runs start on other threads.
void register_controller(ControllerEntry entry);

/// The names of every controller, in the registry's order.
const std::vector<std::string>& controller_type_names();
/// The names of the controllers with a bounded command (ControllerEntry::bounded_command).
std::vector<std::string> bounded_controller_names();
/// The names of the controllers designed from their own section and the levelling
/// (ControllerEntry::thesis_gains false).
std::vector<std::string> levelling_controller_names();

}  // namespace airsusp::control
