#pragma once
/// One simulated run of a quarter car, active or passive: what goes in and what comes out.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "airsusp/control/backstepping.hpp"
#include "airsusp/control/controller_choice.hpp"
#include "airsusp/control/design_model.hpp"
#include "airsusp/control/road_adaptation.hpp"
#include "airsusp/physics/body_force.hpp"
#include "airsusp/physics/quarter_car.hpp"
#include "airsusp/physics/reservoir.hpp"
#include "airsusp/physics/road.hpp"
#include "airsusp/physics/spool.hpp"
#include "airsusp/sim/block.hpp"
#include "airsusp/sim/closed_loop.hpp"
#include "airsusp/sim/integrator.hpp"
#include "airsusp/sim/observer.hpp"
#include "airsusp/sim/trace.hpp"

namespace airsusp::sim {

enum class SuspensionSystem { kActive, kPassive };
const char* to_string(SuspensionSystem system);

/// Integration settings and the run's budget (SPEC §5).
struct SolverOptions {
  double rel_tol = 1.0e-8;
  double abs_tol_position_m = 1.0e-10;
  double abs_tol_velocity_m_s = 1.0e-9;
  double abs_tol_pressure_Pa = 1.0e-4;
  /// The integration method; none: the loop's own (default_integration_method).
  std::optional<IntegrationMethod> method;
  int max_order = 5;  ///< the BDF order limit of cvode_bdf (1..5); the others use their own
  long max_steps = 2'000'000;     ///< over the whole run
  double max_wall_time_s = 60.0;  ///< backstop on the whole run
  /// The hand-derived Jacobian where the system has one (the passive car and the sampled
  /// active loop; the continuous thesis loop always uses difference quotients); false: CVODE's
  /// difference quotients everywhere.
  bool analytic_jacobian = true;
};

/// The ECU that runs a controller in discrete time (SPEC §7): rate, zero-order hold on the
/// command, measurement delay and noise.
struct EcuSettings {
  /// false: the thesis law in continuous time, as the thesis ran it (the default preset).
  bool sampled = false;
  double sample_rate_Hz = 1000.0;
  int delay_samples = 0;            ///< the law sees the state this many samples late
  double noise_position_m = 0.0;    ///< standard deviation on x1, x3
  double noise_velocity_m_s = 0.0;  ///< standard deviation on x2, x4
  double noise_pressure_Pa = 0.0;   ///< standard deviation on P
  std::uint64_t noise_seed = 1;     ///< same seed, same noise
};

/// The valve drive of the thesis preset: no saturation, no dead band, no spool dynamics.
inline physics::SpoolParams thesis_valve_drive() {
  physics::SpoolParams spool;
  spool.saturate = false;
  spool.dead_band_V = 0.0;
  return spool;
}

/// Everything one run needs.
struct RunSetup {
  std::string name;
  SuspensionSystem system = SuspensionSystem::kActive;
  physics::ActivePlantParams active;
  physics::PassivePlantParams passive;
  control::BacksteppingGains gains;
  control::RoadAdaptationParams adaptation;
  std::shared_ptr<const physics::Road> road = std::make_shared<physics::FlatRoad>();
  physics::BodyForce body_force;
  double duration_s = 3.0;
  double sample_rate_Hz = 1000.0;
  double track_width_m = 1.5;  ///< T_track of the roll angle [5.1]
  /// |u| at which the valve inversion is taken as singular: the flow it needs has no
  /// pressure difference to drive it (SPEC §5). Ends the run as an actuator limit.
  double inversion_limit_V = 1000.0;
  /// The air spring counts as collapsed (a non-physical state that ends the run) when its
  /// volume falls below this fraction of V0: V = 0 itself is never reached, the pressure
  /// and the solver's step size run away before it.
  double min_volume_fraction = 0.01;
  SolverOptions solver;
  /// Saturation and dead band of the valve command, and the spool's second-order lag.
  physics::SpoolParams valve_drive = thesis_valve_drive();
  bool spool_dynamics = false;  ///< integrate the spool lag (sampled ECU only)
  EcuSettings ecu;
  /// The sampled controller (ecu.sampled); the thesis backstepping by default.
  control::ControllerChoice controller;
  /// A finite supply reservoir with its compressor (active system); none: the thesis'
  /// infinite supply at active.valve.supply_pressure_Pa. Its pressure is a state of the
  /// run, measured by the ECU and used by the controller's valve inversion.
  std::optional<physics::ReservoirParams> reservoir;
  /// The model the controller (the continuous law or the sampled one) is designed from: the
  /// car, spool and ECU it assumes. None: the plant of this set-up itself. A scenario file's
  /// `design:` section and the plant keys given on the command line make the two differ.
  std::optional<control::DesignModel> design;
  /// 16 hex digits that identify the controller's design: its type and parameters and the
  /// design model (io::load_scenario sets it); empty for a set-up built by hand.
  std::string design_fingerprint;
};

/// The controller's design model of a set-up: `design`, or else the plant's car, its spool
/// (when modelled) and its ECU rate and delay.
control::DesignModel design_model_of(const RunSetup& setup);

struct RunResult {
  std::string name;
  SuspensionSystem system = SuspensionSystem::kActive;
  RunStatus status = RunStatus::kOk;
  std::string reason;               ///< empty when ok
  double t_end_s = 0.0;             ///< time reached
  std::vector<double> final_state;  ///< x1, x2, x3, x4 [, P, x̄3] at t_end
  Trace trace;                      ///< samples on the fixed grid up to t_end
  std::vector<ModeSwitch> mode_switches;
  std::vector<CompressorSwitch> compressor_switches;  ///< with a reservoir only
  PressureRangeRecord pressure_range;
  /// Every lift-off and touch-down of the tyre in time order, alternating, starting with a
  /// lift-off (the run starts in contact); a run may end off the road.
  std::vector<ContactChange> contact_changes;
  IntegratorStats solver_stats;
  double wall_time_s = 0.0;
  std::string design_fingerprint;  ///< of the set-up's controller design; active runs only
};

/// Column names of the trace, with units; with a reservoir the active trace ends with
/// supply_Pa_abs and compressor_on (1 while running). tyre_force_N is the dynamic tyre load
/// F_c − F_static (≥ −F_static), tyre_contact_force_N the total contact force F_c (≥ 0).
std::vector<std::string> trace_columns(SuspensionSystem system, bool with_reservoir = false);

/// The closed loop of a set-up, composed of blocks — active: the corner (x1, x2, x3, x4, P),
/// then the continuous law (x̄3) or the held command of the sampled ECU (with the spool's
/// s, s' where modelled), a reservoir (P_r) where there is one, and the ECU; passive: the
/// passive corner (x1, x2, x3, x4). The road adaptation at rest, the inputs of the segment
/// from t = 0 on.
std::unique_ptr<ClosedLoop> make_closed_loop(const RunSetup& setup);

/// The method a set-up's loop is integrated with unless `solver.method` says otherwise:
/// ARKODE's explicit Runge–Kutta method for the sampled loop (restarted at every ECU sample, a
/// one-step method keeps its step size where BDF restarts at order 1: docs/model.md, Speed),
/// CVODE's BDF for the continuous thesis loop (stiff) and the passive car.
IntegrationMethod default_integration_method(const RunSetup& setup);

/// The integrator's settings for a loop: the run's tolerances, one per slot of its layout.
IntegratorOptions integrator_options(const RunSetup& setup, const StateLayout& layout);

/// Runs one simulation. Never throws on a physical limit or a numerical failure: the
/// result's status, reason and t_end say what happened.
RunResult simulate(const RunSetup& setup, const SampleFn& on_sample = {});

}  // namespace airsusp::sim
