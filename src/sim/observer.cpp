#include "airsusp/sim/observer.hpp"

#include <algorithm>

namespace airsusp::sim {

namespace {
/// The most trace rows a run reserves before it starts: a long run at a high rate grows its
/// trace as it goes instead of asking for terabytes before its first step.
constexpr double kReservedTraceRows = 262144.0;
}  // namespace

void TraceRecorder::on_start(const StateLayout& layout, double samples) {
  std::vector<std::string> names = {"t_s"};
  indices_.clear();
  if (columns_.empty()) {
    for (int i = 0; i < layout.signal_count(); ++i) {
      names.push_back(layout.signals()[static_cast<std::size_t>(i)].name);
      indices_.push_back(i);
    }
  } else {
    for (const std::string& column : columns_) {
      indices_.push_back(layout.signal_index(column));
      names.push_back(column);
    }
  }
  trace_ = Trace(std::move(names));
  trace_.reserve(static_cast<std::size_t>(std::min(samples + 1.0, kReservedTraceRows)));
  row_.assign(indices_.size() + 1, 0.0);
}

void TraceRecorder::on_sample(double t, std::span<const double> signals, long) {
  row_[0] = t;
  for (std::size_t i = 0; i < indices_.size(); ++i) {
    row_[i + 1] = signals[static_cast<std::size_t>(indices_[i])];
  }
  trace_.append(row_);
}

void EventLog::on_event(const RunEvent& event) {
  switch (event.kind) {
    case RunEvent::Kind::kModeSwitch:
      mode_switches.push_back({event.t_s, event.mode});
      break;
    case RunEvent::Kind::kCompressorSwitch:
      compressor_switches.push_back({event.t_s, event.on, event.value});
      break;
    case RunEvent::Kind::kContactChange:
      contact_changes.push_back({event.t_s, event.on});
      break;
    default:
      break;
  }
}

void PressureRangeRecorder::on_event(const RunEvent& event) {
  const double t = event.t_s;
  if (event.kind == RunEvent::Kind::kPressureBelow) {
    if (event.on) {
      if (!record_.first_below_s) record_.first_below_s = t;
      below_since_ = t;
    } else {
      if (below_since_) record_.time_below_s += t - *below_since_;
      below_since_.reset();
    }
  } else if (event.kind == RunEvent::Kind::kPressureAbove) {
    if (event.on) {
      if (!record_.first_above_s) record_.first_above_s = t;
      above_since_ = t;
    } else {
      if (above_since_) record_.time_above_s += t - *above_since_;
      above_since_.reset();
    }
  }
}

void PressureRangeRecorder::on_end(double t) {
  if (below_since_) record_.time_below_s += t - *below_since_;
  below_since_.reset();
  if (above_since_) record_.time_above_s += t - *above_since_;
  above_since_.reset();
}

void ProgressReporter::on_sample(double t, std::span<const double>, long index) {
  if (report_ && index > 0 && index % every_ == 0) report_(t);
}

}  // namespace airsusp::sim
