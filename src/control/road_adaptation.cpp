#include "airsusp/control/road_adaptation.hpp"

#include <cmath>
#include <limits>

namespace airsusp::control {

double RoadAdaptation::threshold_function(double travel_m) const noexcept {
  const double magnitude = std::fabs(travel_m);
  switch (mode_) {
    case RoadMode::kSmooth:
      return magnitude - params_.smooth_to_rough_travel_m;
    case RoadMode::kLeavingSmooth:
      return magnitude - params_.smooth.m1_m;
    case RoadMode::kRough:
    case RoadMode::kCalming:
      return magnitude - params_.rough_to_smooth_travel_m;
    case RoadMode::kBackToSmooth:
      return 1.0;
  }
  return 1.0;
}

int RoadAdaptation::threshold_direction() const noexcept {
  if (!params_.enabled) return 0;
  switch (mode_) {
    case RoadMode::kSmooth:
      return +1;
    case RoadMode::kLeavingSmooth:
      return -1;
    case RoadMode::kRough:
      return -1;
    case RoadMode::kCalming:
      return +1;
    case RoadMode::kBackToSmooth:
      return 0;
  }
  return 0;
}

double RoadAdaptation::deadline_s() const noexcept {
  if (params_.enabled && mode_ == RoadMode::kCalming) return calm_since_s_ + params_.dwell_s;
  return std::numeric_limits<double>::infinity();
}

void RoadAdaptation::enter(RoadMode mode, double t_s) noexcept {
  mode_ = mode;
  if (mode == RoadMode::kCalming) calm_since_s_ = t_s;
}

void RoadAdaptation::settle(double travel_m, double t_s) noexcept {
  const double magnitude = std::fabs(travel_m);
  for (int guard = 0; guard < 5; ++guard) {
    if (mode_ == RoadMode::kBackToSmooth) {
      enter(RoadMode::kSmooth, t_s);
    } else if (mode_ == RoadMode::kLeavingSmooth && magnitude <= params_.smooth.m1_m &&
               params_.smooth_to_rough_travel_m <= params_.smooth.m1_m) {
      // Entered already inside the band (t_SR ≤ m1): the nonlinearity is quiet now.
      enter(RoadMode::kRough, t_s);
    } else if (mode_ == RoadMode::kRough && magnitude < params_.rough_to_smooth_travel_m) {
      enter(RoadMode::kCalming, t_s);
    } else {
      return;
    }
  }
}

bool RoadAdaptation::on_threshold_crossed(double travel_m, double t_s) noexcept {
  if (!params_.enabled) return false;
  const RoadMode before = mode_;
  switch (mode_) {
    case RoadMode::kSmooth:
      enter(RoadMode::kLeavingSmooth, t_s);
      break;
    case RoadMode::kLeavingSmooth:
      enter(RoadMode::kRough, t_s);
      break;
    case RoadMode::kRough:
      enter(RoadMode::kCalming, t_s);
      break;
    case RoadMode::kCalming:
      enter(RoadMode::kRough, t_s);
      break;
    case RoadMode::kBackToSmooth:
      break;
  }
  // A crossing lands exactly on the threshold: only transitions that hold strictly follow.
  if (mode_ == RoadMode::kLeavingSmooth && std::fabs(travel_m) < params_.smooth.m1_m) {
    enter(RoadMode::kRough, t_s);
  }
  // Entering 3 already below t_RS (t_RS above m1): the calm has begun at once.
  if (mode_ == RoadMode::kRough && before != RoadMode::kCalming &&
      std::fabs(travel_m) < params_.rough_to_smooth_travel_m) {
    enter(RoadMode::kCalming, t_s);
  }
  return mode_ != before;
}

bool RoadAdaptation::on_deadline(double travel_m, double t_s) noexcept {
  if (!params_.enabled || mode_ != RoadMode::kCalming) return false;
  enter(RoadMode::kBackToSmooth, t_s);
  settle(travel_m, t_s);
  return true;
}

bool RoadAdaptation::update(double travel_m, double t_s) noexcept {
  if (!params_.enabled) return false;
  const RoadMode before = mode_;
  const double magnitude = std::fabs(travel_m);
  switch (mode_) {
    case RoadMode::kSmooth:
      if (magnitude > params_.smooth_to_rough_travel_m) enter(RoadMode::kLeavingSmooth, t_s);
      break;
    case RoadMode::kLeavingSmooth:
      if (magnitude <= params_.smooth.m1_m) enter(RoadMode::kRough, t_s);
      break;
    case RoadMode::kRough:
      if (magnitude < params_.rough_to_smooth_travel_m) enter(RoadMode::kCalming, t_s);
      break;
    case RoadMode::kCalming:
      if (magnitude >= params_.rough_to_smooth_travel_m) {
        enter(RoadMode::kRough, t_s);
      } else if (t_s >= calm_since_s_ + params_.dwell_s) {
        enter(RoadMode::kBackToSmooth, t_s);
      }
      break;
    case RoadMode::kBackToSmooth:
      break;
  }
  settle(travel_m, t_s);
  return mode_ != before;
}

}  // namespace airsusp::control
