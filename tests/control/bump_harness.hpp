#pragma once
// A closed-loop harness for controller tests: test 2's bump on the nonlinear plant,
// integrated by fixed-step RK4 at 0.1 ms between 1 ms controller samples (zero-order hold),
// independent of the simulator so that each law is checked on its own.

#include <algorithm>
#include <cmath>
#include <numbers>

#include "airsusp/control/controller.hpp"
#include "airsusp/physics/quarter_car.hpp"

namespace airsusp::control::bump_harness {

using physics::ActivePlant;
using physics::ActivePlantParams;
using physics::ActiveState;
using physics::kBodyPosition;
using physics::kBodyVelocity;
using physics::kPressure;
using physics::kWheelPosition;
using physics::kWheelVelocity;
using physics::PlantInputs;

inline constexpr double kSamplePeriod_s = 1.0e-3;

// ---- Closed loop on test 2 ----------------------------------------------------------------

/// Test 2's road (SPEC §3): r = a (1 − cos(2π f (t − t0))) for t0 ≤ t ≤ t0 + 1/f.
inline double bump_road_m(double t_s) {
  constexpr double kAmplitude_m = 0.025, kFrequency_Hz = 4.0, kStart_s = 0.5;
  if (t_s < kStart_s || t_s > kStart_s + 1.0 / kFrequency_Hz) return 0.0;
  return kAmplitude_m * (1.0 - std::cos(2.0 * std::numbers::pi * kFrequency_Hz * (t_s - kStart_s)));
}

struct BumpFigures {
  double peak_accel_m_s2 = 0.0;
  double peak_extension_m = 0.0;
  double peak_compression_m = 0.0;      ///< most negative travel
  double peak_tyre_deflection_m = 0.0;  ///< max |x3 − r|
  double min_command_V = 0.0;
  double max_command_V = 0.0;
  double min_pressure_Pa = HUGE_VAL;
  double max_pressure_Pa = 0.0;
  double final_travel_m = 0.0;
  int saturated_samples = 0;
};

template <typename State, typename Rate>
inline State rk4(const State& x, double t, double h, Rate&& f) {
  auto along = [](const State& a, const State& b, double s) {
    State out = a;
    for (std::size_t i = 0; i < out.size(); ++i) out[i] += s * b[i];
    return out;
  };
  const State k1 = f(x, t);
  const State k2 = f(along(x, k1, 0.5 * h), t + 0.5 * h);
  const State k3 = f(along(x, k2, 0.5 * h), t + 0.5 * h);
  const State k4 = f(along(x, k3, h), t + h);
  State out = x;
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  return out;
}

inline constexpr double kRunLength_s = 3.0;
inline constexpr int kSubsteps = 10;  // RK4 at 0.1 ms between 1 ms samples

inline BumpFigures run_bump(const ActivePlantParams& model, Controller& law) {
  const ActivePlant plant(model);
  ActiveState x{0.0, 0.0, 0.0, 0.0, plant.static_pressure()};
  BumpFigures f;
  const double h = kSamplePeriod_s / kSubsteps;
  const int samples = static_cast<int>(std::lround(kRunLength_s / kSamplePeriod_s));
  for (int k = 0; k < samples; ++k) {
    const double t_k = k * kSamplePeriod_s;
    const ControlDecision d = law.step(Measurement{t_k, x}, kSamplePeriod_s);
    f.min_command_V = std::min(f.min_command_V, d.command_V);
    f.max_command_V = std::max(f.max_command_V, d.command_V);
    f.saturated_samples += d.saturated;
    for (int i = 0; i < kSubsteps; ++i) {
      const double t = t_k + i * h;
      x = rk4(x, t, h, [&](const ActiveState& s, double tt) {
        return plant.derivatives(s, d.command_V, PlantInputs{bump_road_m(tt), 0.0});
      });
      const ActiveState rate =
          plant.derivatives(x, d.command_V, PlantInputs{bump_road_m(t + h), 0.0});
      const double travel = x[kBodyPosition] - x[kWheelPosition];
      f.peak_accel_m_s2 = std::max(f.peak_accel_m_s2, std::fabs(rate[kBodyVelocity]));
      f.peak_extension_m = std::max(f.peak_extension_m, travel);
      f.peak_compression_m = std::min(f.peak_compression_m, travel);
      f.peak_tyre_deflection_m =
          std::max(f.peak_tyre_deflection_m, std::fabs(x[kWheelPosition] - bump_road_m(t + h)));
      f.min_pressure_Pa = std::min(f.min_pressure_Pa, x[kPressure]);
      f.max_pressure_Pa = std::max(f.max_pressure_Pa, x[kPressure]);
    }
  }
  f.final_travel_m = x[kBodyPosition] - x[kWheelPosition];
  return f;
}

inline BumpFigures run_passive_bump() {
  const physics::PassivePlant plant(physics::PassivePlantParams{});
  physics::PassiveState x{};
  BumpFigures f;
  const double h = kSamplePeriod_s / kSubsteps;
  const int steps = static_cast<int>(std::lround(kRunLength_s / h));
  for (int i = 0; i < steps; ++i) {
    const double t = i * h;
    x = rk4(x, t, h, [&](const physics::PassiveState& s, double tt) {
      return plant.derivatives(s, PlantInputs{bump_road_m(tt), 0.0});
    });
    const physics::PassiveState rate = plant.derivatives(x, PlantInputs{bump_road_m(t + h), 0.0});
    const double travel = x[kBodyPosition] - x[kWheelPosition];
    f.peak_accel_m_s2 = std::max(f.peak_accel_m_s2, std::fabs(rate[kBodyVelocity]));
    f.peak_extension_m = std::max(f.peak_extension_m, travel);
    f.peak_compression_m = std::min(f.peak_compression_m, travel);
    f.peak_tyre_deflection_m =
        std::max(f.peak_tyre_deflection_m, std::fabs(x[kWheelPosition] - bump_road_m(t + h)));
  }
  return f;
}

}  // namespace airsusp::control::bump_harness
