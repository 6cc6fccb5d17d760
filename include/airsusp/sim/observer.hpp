#pragma once
/// Observers of a run (in the sense of odeint's and Drake's): they are handed each output
/// sample and each event as the run goes, and keep what they need of it. The trace, the
/// event logs, the pressure-range record and the progress report are four of them.

#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "airsusp/sim/block.hpp"
#include "airsusp/sim/state_layout.hpp"
#include "airsusp/sim/trace.hpp"

namespace airsusp::sim {

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  /// Before the first step: the loop's layout, and how many output samples the run has.
  virtual void on_start(const StateLayout& /*layout*/, double /*samples*/) {}
  /// One output sample: t and every signal of the layout in its order. `index` counts the
  /// samples of the grid from 0 at t = 0; −1 for the sample that closes a run ended early.
  virtual void on_sample(double /*t*/, std::span<const double> /*signals*/, long /*index*/) {}
  virtual void on_event(const RunEvent& /*event*/) {}
  /// The run ended at t.
  virtual void on_end(double /*t*/) {}
};

/// Records the signals as a Trace: t_s, then the columns named (all, in layout order, if none
/// are named). Throws std::out_of_range at the start for a name the loop has no signal for.
class TraceRecorder final : public RunObserver {
 public:
  explicit TraceRecorder(std::vector<std::string> columns = {}) : columns_(std::move(columns)) {}
  void on_start(const StateLayout& layout, double samples) override;
  void on_sample(double t, std::span<const double> signals, long index) override;
  Trace& trace() { return trace_; }

 private:
  std::vector<std::string> columns_;
  std::vector<int> indices_;
  std::vector<double> row_;
  Trace trace_;
};

struct ModeSwitch {
  double t_s;
  int mode;  ///< RoadMode entered, 1..4
};

/// The reservoir's compressor switched on or off (pressure switch with hysteresis).
struct CompressorSwitch {
  double t_s;
  bool on;
  double supply_pressure_Pa;  ///< the reservoir pressure at the switch [Pa, absolute]
};

/// The tyre left the road or touched it again: a zero of its contact force F_c (located as a
/// root of the integration, or brought about by a jump of the road at a restart).
struct ContactChange {
  double t_s;
  bool in_contact;  ///< false: lift-off (F_c falls to zero); true: touch-down
};

/// The run's discrete events in time order: road modes, compressor switches, tyre contact.
class EventLog final : public RunObserver {
 public:
  void on_event(const RunEvent& event) override;
  std::vector<ModeSwitch> mode_switches;
  std::vector<CompressorSwitch> compressor_switches;
  std::vector<ContactChange> contact_changes;
};

/// When and for how long the air-spring pressure left its working range (run goes on).
struct PressureRangeRecord {
  std::optional<double> first_below_s;  ///< first time P < min
  std::optional<double> first_above_s;  ///< first time P > max
  double time_below_s = 0.0;
  double time_above_s = 0.0;
};

class PressureRangeRecorder final : public RunObserver {
 public:
  void on_event(const RunEvent& event) override;
  void on_end(double t) override;
  const PressureRangeRecord& record() const { return record_; }

 private:
  PressureRangeRecord record_;
  std::optional<double> below_since_;
  std::optional<double> above_since_;
};

/// Called with the simulated time now and then (every 100 output samples).
using SampleFn = std::function<void(double t_s)>;

class ProgressReporter final : public RunObserver {
 public:
  explicit ProgressReporter(SampleFn report, long every = 100)
      : report_(std::move(report)), every_(every) {}
  void on_sample(double t, std::span<const double> signals, long index) override;

 private:
  SampleFn report_;
  long every_;
};

}  // namespace airsusp::sim
