#pragma once
/// The static pressure an ECU learns, rather than the one its design model assumes.
///
/// A controller designed for the nominal car assumes the static pressure P0 that carries the
/// nominal body (Patm + Mb g / A). On a loaded car (a heavier body, a payload) the pressure
/// at rest is higher: read against the design's P0 the difference is a pressure error of
/// bars, which a law then fights with its whole authority and, with a force loop without
/// integral action, drives the body onto its bump stop. What a car's levelling does, the
/// law does here: the static pressure P̂0 starts from the first measurement (the car at
/// rest at its ride height, where a levelling system leaves it) and integrates the measured
/// travel, so that it becomes the pressure that holds the ride height:
///
///   P̂0_{k+1} = P̂0_k − g T ζ_k,   g = K / (A(0) τ)   [Pa/(m s)],
///
/// K = Ka + k P0 A(0)² / V(0) the design car's stiffness with the valve closed (its ride
/// stiffness) and τ the levelling time. A law regulating P − P̂0 (or A (P − P̂0)) then has
/// integral action on the ride height: a steady load becomes the new rest at ζ = 0, and
/// with a law whose own position stiffness is K_x the levelling's time constant is
/// τ K_x / K. τ = inf keeps the first measurement for ever.

#include <cmath>

#include "airsusp/physics/quarter_car.hpp"

namespace airsusp::control {

/// g = K / (A(0) τ) for the design model (see the file comment); 0 for τ = inf.
inline double levelling_gain_Pa_m_s(const physics::ActivePlantParams& design, double time_s) {
  if (std::isinf(time_s)) return 0.0;
  const double area = physics::static_area_m2(design);
  const double volume =
      design.spring_table ? design.spring_table->volume_m3(0.0) : design.spring.static_volume_m3;
  const double stiffness = design.spring.stiffness_N_m + design.gas.polytropic_exponent *
                                                             physics::static_pressure_Pa(design) *
                                                             area * area / volume;
  return stiffness / (area * time_s);
}

class StaticPressureEstimate {
 public:
  /// g ≥ 0 [Pa/(m s)] (levelling_gain_Pa_m_s).
  explicit StaticPressureEstimate(double gain_Pa_m_s = 0.0) : gain_Pa_m_s_(gain_Pa_m_s) {}

  /// The estimate to use at this sample: the first measured pressure starts it.
  double value(double measured_pressure_Pa) {
    if (!started_) {
      estimate_Pa_ = measured_pressure_Pa;
      started_ = true;
    }
    return estimate_Pa_;
  }
  /// Advances the estimate over dt with the measured travel ζ [m] held.
  void advance(double travel_m, double dt_s) {
    if (started_ && dt_s > 0.0) estimate_Pa_ -= gain_Pa_m_s_ * dt_s * travel_m;
  }
  void reset() { started_ = false; }

  double estimate_Pa() const { return estimate_Pa_; }
  /// For a linearisation: the estimate, and that it has started.
  void set_estimate_Pa(double p) {
    estimate_Pa_ = p;
    started_ = true;
  }
  double gain_Pa_m_s() const { return gain_Pa_m_s_; }

 private:
  double gain_Pa_m_s_;
  double estimate_Pa_ = 0.0;
  bool started_ = false;
};

}  // namespace airsusp::control
