#include "airsusp/physics/body_force.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <utility>

namespace airsusp::physics {
namespace {

using detail::format_number;

void check_interval(const char* what, double start_s, double end_s,
                    std::initializer_list<std::pair<const char*, double>> values) {
  for (const auto& [name, value] : values) {
    if (!std::isfinite(value)) {
      throw std::invalid_argument(std::string(what) + "." + name + " = " + format_number(value) +
                                  " is not finite");
    }
  }
  if (!(end_s >= start_s)) {
    throw std::invalid_argument(std::string(what) + ".end_s = " + format_number(end_s) +
                                " s is before start_s = " + format_number(start_s) + " s");
  }
}

/// The three pieces of a ramp: before t0, ramping on [t0, t1), after t1.
enum class RampPiece { kBefore, kRamping, kAfter };

RampPiece piece_at(const ForceRamp& ramp, double t_s) {
  if (t_s < ramp.start_s) return RampPiece::kBefore;
  if (t_s < ramp.end_s) return RampPiece::kRamping;
  return RampPiece::kAfter;
}

/// The formula of `piece` evaluated at t (which may lie outside the piece by the rounding of
/// a segment's end point).
double ramp_piece_N(const ForceRamp& ramp, RampPiece piece, double t_s) {
  switch (piece) {
    case RampPiece::kBefore:
      return 0.0;
    case RampPiece::kRamping:
      return ramp.from_N +
             (ramp.to_N - ramp.from_N) * (t_s - ramp.start_s) / (ramp.end_s - ramp.start_s);
    case RampPiece::kAfter:
      return ramp.hold ? ramp.to_N : 0.0;
  }
  return 0.0;
}

}  // namespace

void BodyForce::add_pulse(const ForcePulse& pulse) {
  check_interval("ForcePulse", pulse.start_s, pulse.end_s,
                 {{"start_s", pulse.start_s}, {"end_s", pulse.end_s}, {"force_N", pulse.force_N}});
  pulses_.push_back(pulse);
}

void BodyForce::add_ramp(const ForceRamp& ramp) {
  check_interval("ForceRamp", ramp.start_s, ramp.end_s,
                 {{"start_s", ramp.start_s},
                  {"end_s", ramp.end_s},
                  {"from_N", ramp.from_N},
                  {"to_N", ramp.to_N}});
  ramps_.push_back(ramp);
}

void BodyForce::set_table(std::vector<double> t_s, std::vector<double> force_N) {
  table_.emplace(std::move(t_s), std::move(force_N), "BodyForce table", "t_s", "force_N");
}

double BodyForce::force_N(double t_s) const {
  double force = 0.0;
  for (const ForcePulse& pulse : pulses_) {
    if (t_s >= pulse.start_s && t_s < pulse.end_s) force += pulse.force_N;
  }
  for (const ForceRamp& ramp : ramps_) force += ramp_piece_N(ramp, piece_at(ramp, t_s), t_s);
  if (table_) force += table_->value(t_s);
  return force;
}

double BodyForce::force_in_segment_N(double t_s, double segment_start_s) const {
  double force = 0.0;
  for (const ForcePulse& pulse : pulses_) {
    if (segment_start_s >= pulse.start_s && segment_start_s < pulse.end_s) force += pulse.force_N;
  }
  for (const ForceRamp& ramp : ramps_) {
    force += ramp_piece_N(ramp, piece_at(ramp, segment_start_s), t_s);
  }
  if (table_) force += table_->value(t_s);
  return force;
}

std::vector<double> BodyForce::breakpoints_s() const {
  std::vector<double> times;
  for (const ForcePulse& pulse : pulses_) {
    times.push_back(pulse.start_s);
    times.push_back(pulse.end_s);
  }
  for (const ForceRamp& ramp : ramps_) {
    times.push_back(ramp.start_s);
    times.push_back(ramp.end_s);
  }
  if (table_) {
    times.push_back(table_->x_front());
    times.push_back(table_->x_back());
  }
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  return times;
}

}  // namespace airsusp::physics
