#include "airsusp/physics/road_profiles.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace airsusp::physics {
namespace {

using detail::format_number;

[[noreturn]] void reject(const char* road, const char* name, double value, const char* range) {
  throw std::invalid_argument(std::string(road) + ": " + name + " = " + format_number(value) +
                              " is out of range; expected " + range);
}

void require_finite(const char* road, const char* name, double value, const char* unit) {
  if (!std::isfinite(value)) {
    reject(road, name, value, (std::string("a finite value in ") + unit).c_str());
  }
}

/// Half-cosine ramp from 0 to 1 over s in [0, 1]: (1 − cos(π s))/2.
double half_cosine(double s) { return 0.5 * (1.0 - std::cos(std::numbers::pi * s)); }

std::vector<double> sorted_unique(std::vector<double> times) {
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  return times;
}

}  // namespace

// --------------------------------------------------------------------------------------------
// StepRoad
// --------------------------------------------------------------------------------------------

StepRoad::StepRoad(double start_s, double height_m, double rise_time_s)
    : start_s_(start_s),
      height_m_(height_m),
      rise_time_s_(rise_time_s),
      end_s_(start_s + rise_time_s) {
  require_finite("StepRoad", "start_s", start_s, "s");
  require_finite("StepRoad", "height_m", height_m, "m");
  if (!(rise_time_s >= 0.0) || !std::isfinite(rise_time_s)) {
    reject("StepRoad", "rise_time_s", rise_time_s, "a finite rise time >= 0 s");
  }
}

double StepRoad::height_m(double t_s) const {
  if (t_s < start_s_) return 0.0;
  if (t_s >= end_s_) return height_m_;
  return height_m_ * half_cosine((t_s - start_s_) / rise_time_s_);
}

std::vector<double> StepRoad::breakpoints_s() const { return sorted_unique({start_s_, end_s_}); }

// --------------------------------------------------------------------------------------------
// PotholeRoad
// --------------------------------------------------------------------------------------------

PotholeRoad::PotholeRoad(double start_s, double depth_m, double duration_s, double edge_s)
    : start_s_(start_s),
      depth_m_(depth_m),
      edge_s_(edge_s),
      bottom_start_s_(start_s + edge_s),
      bottom_end_s_(start_s + duration_s - edge_s),
      end_s_(start_s + duration_s) {
  require_finite("PotholeRoad", "start_s", start_s, "s");
  require_finite("PotholeRoad", "depth_m", depth_m, "m");
  if (!(duration_s > 0.0) || !std::isfinite(duration_s)) {
    reject("PotholeRoad", "duration_s", duration_s, "a finite duration > 0 s");
  }
  if (!(edge_s >= 0.0 && edge_s <= 0.5 * duration_s)) {
    reject("PotholeRoad", "edge_s", edge_s,
           ("an edge time in [0, duration_s/2] = [0, " + format_number(0.5 * duration_s) + "] s")
               .c_str());
  }
}

double PotholeRoad::height_m(double t_s) const {
  if (t_s < start_s_ || t_s >= end_s_) return 0.0;
  if (t_s < bottom_start_s_) return -depth_m_ * half_cosine((t_s - start_s_) / edge_s_);
  if (t_s < bottom_end_s_) return -depth_m_;
  return -depth_m_ * half_cosine((end_s_ - t_s) / edge_s_);
}

std::vector<double> PotholeRoad::breakpoints_s() const {
  return sorted_unique({start_s_, bottom_start_s_, bottom_end_s_, end_s_});
}

// --------------------------------------------------------------------------------------------
// SineRoad
// --------------------------------------------------------------------------------------------

SineRoad::SineRoad(double amplitude_m, double frequency_Hz, double start_s, double end_s)
    : amplitude_m_(amplitude_m),
      angular_frequency_rad_s_(2.0 * std::numbers::pi * frequency_Hz),
      start_s_(start_s),
      end_s_(end_s) {
  require_finite("SineRoad", "amplitude_m", amplitude_m, "m");
  if (!(frequency_Hz > 0.0) || !std::isfinite(frequency_Hz)) {
    reject("SineRoad", "frequency_Hz", frequency_Hz, "a finite frequency > 0 Hz");
  }
  require_finite("SineRoad", "start_s", start_s, "s");
  if (!(end_s >= start_s)) {
    reject("SineRoad", "end_s", end_s,
           ("an end time >= start_s = " + format_number(start_s) + " s (may be inf)").c_str());
  }
}

double SineRoad::height_m(double t_s) const {
  if (t_s < start_s_ || t_s >= end_s_) return 0.0;
  return amplitude_m_ * std::sin(angular_frequency_rad_s_ * (t_s - start_s_));
}

std::vector<double> SineRoad::breakpoints_s() const {
  if (std::isfinite(end_s_)) return sorted_unique({start_s_, end_s_});
  return {start_s_};
}

// --------------------------------------------------------------------------------------------
// SweptSineRoad
// --------------------------------------------------------------------------------------------

SweptSineRoad::SweptSineRoad(double amplitude_m, double f_start_Hz, double f_end_Hz, double start_s,
                             double duration_s, bool logarithmic)
    : amplitude_m_(amplitude_m),
      f_start_Hz_(f_start_Hz),
      f_end_Hz_(f_end_Hz),
      start_s_(start_s),
      duration_s_(duration_s),
      end_s_(start_s + duration_s),
      logarithmic_(logarithmic),
      log_ratio_(0.0) {
  require_finite("SweptSineRoad", "amplitude_m", amplitude_m, "m");
  if (!(f_start_Hz > 0.0) || !std::isfinite(f_start_Hz)) {
    reject("SweptSineRoad", "f_start_Hz", f_start_Hz, "a finite frequency > 0 Hz");
  }
  if (!(f_end_Hz > 0.0) || !std::isfinite(f_end_Hz)) {
    reject("SweptSineRoad", "f_end_Hz", f_end_Hz, "a finite frequency > 0 Hz");
  }
  require_finite("SweptSineRoad", "start_s", start_s, "s");
  if (!(duration_s > 0.0) || !std::isfinite(duration_s)) {
    reject("SweptSineRoad", "duration_s", duration_s, "a finite duration > 0 s");
  }
  if (logarithmic_) log_ratio_ = std::log(f_end_Hz / f_start_Hz);
}

double SweptSineRoad::height_m(double t_s) const {
  if (t_s < start_s_ || t_s >= end_s_) return 0.0;
  const double tau = t_s - start_s_;
  double cycles;  // φ / 2π
  if (log_ratio_ != 0.0) {
    cycles = f_start_Hz_ * duration_s_ * std::expm1(log_ratio_ * tau / duration_s_) / log_ratio_;
  } else {
    cycles = f_start_Hz_ * tau + (f_end_Hz_ - f_start_Hz_) * tau * tau / (2.0 * duration_s_);
  }
  return amplitude_m_ * std::sin(2.0 * std::numbers::pi * cycles);
}

double SweptSineRoad::frequency_Hz(double t_s) const {
  const double tau = std::clamp(t_s - start_s_, 0.0, duration_s_);
  if (log_ratio_ != 0.0) return f_start_Hz_ * std::exp(log_ratio_ * tau / duration_s_);
  return f_start_Hz_ + (f_end_Hz_ - f_start_Hz_) * tau / duration_s_;
}

std::vector<double> SweptSineRoad::breakpoints_s() const { return {start_s_, end_s_}; }

// --------------------------------------------------------------------------------------------
// TabulatedRoad, SumRoad, bump train
// --------------------------------------------------------------------------------------------

TabulatedRoad::TabulatedRoad(std::vector<double> t_s, std::vector<double> height_m)
    : curve_(std::move(t_s), std::move(height_m), "TabulatedRoad", "t_s", "height_m") {}

SumRoad::SumRoad(std::vector<std::shared_ptr<const Road>> parts) : parts_(std::move(parts)) {
  for (std::size_t i = 0; i < parts_.size(); ++i) {
    if (!parts_[i]) {
      throw std::invalid_argument("SumRoad: part " + std::to_string(i) + " is null");
    }
  }
}

double SumRoad::height_m(double t_s) const {
  double height = 0.0;
  for (const auto& part : parts_) height += part->height_m(t_s);
  return height;
}

std::vector<double> SumRoad::breakpoints_s() const {
  std::vector<double> times;
  for (const auto& part : parts_) {
    const std::vector<double> own = part->breakpoints_s();
    times.insert(times.end(), own.begin(), own.end());
  }
  return sorted_unique(std::move(times));
}

std::shared_ptr<const Road> make_bump_train(double start_s, double amplitude_m, double frequency_Hz,
                                            int count, double spacing_s) {
  constexpr const char* kName = "make_bump_train";
  require_finite(kName, "start_s", start_s, "s");
  require_finite(kName, "amplitude_m", amplitude_m, "m");
  if (!(frequency_Hz > 0.0) || !std::isfinite(frequency_Hz)) {
    reject(kName, "frequency_Hz", frequency_Hz, "a finite frequency > 0 Hz");
  }
  if (count < 0) reject(kName, "count", count, "a bump count >= 0");
  if (!(spacing_s >= 0.0) || !std::isfinite(spacing_s)) {
    reject(kName, "spacing_s", spacing_s, "a finite spacing >= 0 s");
  }
  std::vector<CosineBump> bumps;
  bumps.reserve(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    bumps.push_back({start_s + k * spacing_s, amplitude_m, frequency_Hz});
  }
  return std::make_shared<CosineBumpRoad>(std::move(bumps));
}

}  // namespace airsusp::physics
