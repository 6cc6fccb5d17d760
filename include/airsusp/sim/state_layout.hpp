#pragma once
/// The layout of a closed loop, built once from its blocks: which state slot, root function,
/// port and signal belongs to which block, with names, units and tolerances. Names, the
/// integrator's absolute tolerances and the trace's columns all come from here.

#include <string>
#include <string_view>
#include <vector>

namespace airsusp::sim {

/// One component of the loop's state vector.
struct StateSlot {
  std::string name;  ///< e.g. "body_m", "pressure_Pa_abs"; unique in the loop
  std::string unit;  ///< SI unit, e.g. "m", "m/s", "Pa"
  double abs_tol;    ///< the integrator's absolute tolerance for it [unit]
};

/// A signal the loop can record at each output sample (a trace column).
struct SignalInfo {
  std::string name;  ///< the trace column's name, its unit as its suffix
  std::string unit;
};

/// A block's name for one of its slots, roots, ports or signals: `name`, or `prefix.name`
/// (a block of a loop with several of its kind: "left.body_m").
std::string prefixed(const std::string& prefix, std::string_view name);

class StateLayout {
 public:
  /// Appends a block's state slots; returns the index of the first.
  int add_slots(std::vector<StateSlot> slots);
  /// Appends a block's root functions (by name); returns the index of the first.
  int add_roots(std::vector<std::string> names);
  /// Appends a port: a value one block computes at each evaluation for others to read.
  int add_port(std::string name);
  /// Appends a block's signals; returns the index of the first.
  int add_signals(std::vector<SignalInfo> signals);

  int size() const { return static_cast<int>(slots_.size()); }
  int root_count() const { return static_cast<int>(roots_.size()); }
  int port_count() const { return static_cast<int>(ports_.size()); }
  int signal_count() const { return static_cast<int>(signals_.size()); }

  const std::vector<StateSlot>& slots() const { return slots_; }
  const std::vector<std::string>& roots() const { return roots_; }
  const std::vector<std::string>& ports() const { return ports_; }
  const std::vector<SignalInfo>& signals() const { return signals_; }

  /// The integrator's absolute tolerance of each slot, in slot order.
  std::vector<double> abs_tol() const;
  /// The index of the slot or signal called `name`; throws std::out_of_range naming it and
  /// what there is.
  int slot_index(std::string_view name) const;
  int signal_index(std::string_view name) const;

 private:
  std::vector<StateSlot> slots_;
  std::vector<std::string> roots_;
  std::vector<std::string> ports_;
  std::vector<SignalInfo> signals_;
};

}  // namespace airsusp::sim
