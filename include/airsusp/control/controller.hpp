#pragma once
/// The interface every sampled suspension controller implements, so that an ECU loop (the
/// simulator's, or a user's own) can run any of them: backstepping, skyhook, LQR, ...
///
/// An implementation is constructed once with the nominal plant it is designed for, then
/// `step` is called once per sample period with the measured state; the command it returns
/// is held (zero-order hold) until the next call. `step` must not allocate.

#include <cmath>
#include <limits>
#include <string>

#include "airsusp/physics/quarter_car.hpp"

namespace airsusp::control {

/// What the ECU measures at one sample: the plant state as its sensors see it (they may be
/// noisy and late), and the time. Positions and velocities are deviations from static
/// equilibrium (SI, z up); the pressure is absolute [Pa].
struct Measurement {
  double t_s = 0.0;
  physics::ActiveState
      x{};  ///< x1 body [m], x2 body velocity [m/s], x3 wheel [m], x4 [m/s], P [Pa]
  /// The supply (reservoir) pressure where the ECU measures it [Pa, absolute]; NaN: not
  /// measured, the controller inverts its valve at the model's fixed Ps.
  double supply_pressure_Pa = std::numeric_limits<double>::quiet_NaN();
};

/// The largest readings a measurement may hold (a sensor fault beyond): positions from
/// static equilibrium, velocities, and the absolute pressures.
inline constexpr double kMaxMeasuredPosition_m = 10.0;
inline constexpr double kMaxMeasuredVelocity_m_s = 100.0;
inline constexpr double kMaxMeasuredPressure_Pa = 1.0e8;

/// What makes a measurement unusable, in words ("x[4] P (spring pressure): value -1 Pa is
/// not positive; …"), or "" when it is usable: every entry finite and within the
/// kMaxMeasured… bounds, the pressures positive, the time finite.
/// `Controller::step` assumes a usable one: a law that integrates its measurements would
/// carry a NaN in its state from then on, so a caller whose sensors can fail checks here
/// first (the simulator's states are checked finite before they are measured).
std::string measurement_problem(const Measurement& measured);

/// Makes `valve` (a controller's copy of the model's) invert at the measured supply
/// pressure, where there is one; leaves it unchanged otherwise.
inline void follow_supply_pressure(physics::ValveParams& valve, const Measurement& measured) {
  if (!std::isnan(measured.supply_pressure_Pa))
    valve.supply_pressure_Pa = measured.supply_pressure_Pa;
}

/// What a controller decided at one sample.
struct ControlDecision {
  double command_V = 0.0;  ///< valve command to hold, within ±max_command_V of the valve
  double desired_mass_flow_kg_s = 0.0;  ///< the flow the law asked for (before any limit)
  bool saturated = false;               ///< the command was limited
  int road_mode = 1;                    ///< road-adaptation state, where the law has one
  double comfort_band_m1_m = 0.0;       ///< m1 in force, where the law has one
  double comfort_band_m2_m = 0.0;       ///< m2 in force, where the law has one
  double filter_m = 0.0;  ///< the law's road filter x̄3 after the sample, where it has one
};

class Controller {
 public:
  virtual ~Controller() = default;
  /// Short name for tables: "backstepping", "skyhook", "lqr", ...
  virtual std::string name() const = 0;
  /// Back to the state at t = 0 (static equilibrium, filters at rest).
  virtual void reset() = 0;
  /// One sample: the command to hold for the next `dt_s` seconds.
  virtual ControlDecision step(const Measurement& measured, double dt_s) = 0;

  // The law's own state, for the linearisation of a sampled loop (analysis/linear_loop):
  // filters, estimates and models the law carries from one sample to the next, as
  // `state_size()` numbers in SI. A memoryless law has none. `step` must depend on the past
  // only through this state (and through discrete modes such as the road adaptation, which
  // small perturbations do not switch), and must update it from the measurement and the
  // mass flow it commands (desired_mass_flow_kg_s, limited as the valve limits it), not from
  // the command in volts: the flow is smooth through zero where the valve inversion is not.
  virtual int state_size() const { return 0; }
  virtual void get_state(double* /*out*/) const {}
  virtual void set_state(const double* /*in*/) {}
  /// A typical magnitude of each state entry (its unit), for finite-difference steps.
  virtual void state_scales(double* /*out*/) const {}
};

/// Limits a command to ±limit [V].
inline double clip_command(double command_V, double limit_V) {
  return command_V > limit_V ? limit_V : (command_V < -limit_V ? -limit_V : command_V);
}

}  // namespace airsusp::control
