#pragma once
/// The model a controller is designed from, apart from the plant it is then run on: the car
/// it assumes, the valve drive between its command and the orifice, and the ECU it runs on.
/// A controller is built once from a DesignModel; perturbing the plant afterwards (its body
/// mass, its spool, its delay) leaves the controller as designed (docs/controllers.md,
/// "Design model and plant").

#include <optional>

#include "airsusp/physics/quarter_car.hpp"
#include "airsusp/physics/spool.hpp"

namespace airsusp::control {

/// The largest measurement delay a design can assume [samples]: the memory a predictor
/// keeps is sized to it once.
inline constexpr int kMaxDesignDelaySamples = 64;

struct DesignModel {
  /// The car, air spring, valve and gas the law assumes (Table A.1 by default).
  physics::ActivePlantParams plant;
  /// The spool lag behind the command that the design assumes; none: an instantaneous valve.
  std::optional<physics::SpoolParams> spool;
  double sample_rate_Hz = 1000.0;  ///< the ECU rate the law is designed for [Hz]
  int delay_samples = 0;  ///< the measurement delay the design assumes, ≤ kMaxDesignDelaySamples
};

}  // namespace airsusp::control
