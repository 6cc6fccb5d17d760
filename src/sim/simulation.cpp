#include "airsusp/sim/simulation.hpp"

#include <array>

#include "airsusp/sim/blocks/continuous_law.hpp"
#include "airsusp/sim/blocks/corner.hpp"
#include "airsusp/sim/blocks/ecu.hpp"
#include "airsusp/sim/blocks/held_command.hpp"
#include "airsusp/sim/blocks/reservoir.hpp"
#include "airsusp/sim/detail/loop_system.hpp"
#include "airsusp/sim/run_driver.hpp"

namespace airsusp::sim {

const char* to_string(SuspensionSystem system) {
  return system == SuspensionSystem::kActive ? "active" : "passive";
}

const char* to_string(RunStatus status) {
  switch (status) {
    case RunStatus::kOk:
      return "ok";
    case RunStatus::kActuatorLimit:
      return "actuator_limit";
    case RunStatus::kNonPhysicalState:
      return "non_physical_state";
    case RunStatus::kSolverFailure:
      return "solver_failure";
  }
  return "unknown";
}

control::DesignModel design_model_of(const RunSetup& setup) {
  if (setup.design) return *setup.design;
  control::DesignModel design;
  design.plant = setup.active;
  if (setup.ecu.sampled && setup.spool_dynamics) design.spool = setup.valve_drive;
  design.sample_rate_Hz = setup.ecu.sample_rate_Hz;
  design.delay_samples = setup.ecu.delay_samples;
  return design;
}

std::vector<std::string> trace_columns(SuspensionSystem system, bool with_reservoir) {
  std::vector<std::string> names = {
      "t_s",           "road_m",   "body_m",          "body_vel_m_s", "wheel_m",
      "wheel_vel_m_s", "travel_m", "body_accel_m_s2", "tyre_force_N", "tyre_contact_force_N",
      "body_force_N",  "roll_deg"};
  if (system == SuspensionSystem::kActive) {
    for (const char* n : {"pressure_Pa_abs", "u_V", "valve_V", "u_request_V", "mass_flow_kg_s",
                          "filter_m", "road_mode", "m1_m", "m2_m"}) {
      names.emplace_back(n);
    }
    if (with_reservoir) {
      names.emplace_back("supply_Pa_abs");
      names.emplace_back("compressor_on");
    }
  }
  return names;
}

std::unique_ptr<ClosedLoop> make_closed_loop(const RunSetup& setup) {
  const SolverOptions& solver = setup.solver;
  blocks::SegmentInputs inputs{setup.road, setup.body_force};
  blocks::CornerSettings corner_settings;
  corner_settings.tolerances = {solver.abs_tol_position_m, solver.abs_tol_velocity_m_s,
                                solver.abs_tol_pressure_Pa};
  corner_settings.track_width_m = setup.track_width_m;
  corner_settings.min_volume_fraction = setup.min_volume_fraction;

  std::vector<std::unique_ptr<Block>> parts;
  if (setup.system == SuspensionSystem::kPassive) {
    parts.push_back(std::make_unique<blocks::PassiveCorner>(setup.passive, std::move(inputs),
                                                            corner_settings));
    return std::make_unique<ClosedLoop>(std::move(parts));
  }

  auto corner =
      std::make_unique<blocks::ActiveCorner>(setup.active, std::move(inputs), corner_settings);
  std::unique_ptr<blocks::ReservoirBlock> reservoir;
  if (setup.reservoir) {
    reservoir = std::make_unique<blocks::ReservoirBlock>(
        *setup.reservoir, setup.active.gas, blocks::ReservoirSettings{"", solver.abs_tol_pressure_Pa});
  }
  const control::DesignModel design = design_model_of(setup);
  if (!setup.ecu.sampled) {
    blocks::ContinuousLawSettings law_settings;
    law_settings.filter_abs_tol_m = solver.abs_tol_position_m;
    law_settings.drive = setup.valve_drive;
    law_settings.inversion_limit_V = setup.inversion_limit_V;
    auto law = std::make_unique<blocks::ContinuousLaw>(design.plant, setup.gains, setup.adaptation,
                                                       law_settings);
    law->connect(*corner, reservoir.get());
    corner->connect(*law, reservoir.get());
    parts.push_back(std::move(corner));
    parts.push_back(std::move(law));
    if (reservoir) parts.push_back(std::move(reservoir));
    return std::make_unique<ClosedLoop>(std::move(parts));
  }

  blocks::HeldCommandSettings held_settings;
  held_settings.drive = setup.valve_drive;
  held_settings.spool = setup.spool_dynamics;
  held_settings.inversion_limit_V = setup.inversion_limit_V;
  auto held = std::make_unique<blocks::HeldCommand>(held_settings);
  const EcuSettings& e = setup.ecu;
  blocks::EcuBlockSettings ecu_settings{"",
                                        e.sample_rate_Hz,
                                        e.delay_samples,
                                        e.noise_position_m,
                                        e.noise_velocity_m_s,
                                        e.noise_pressure_Pa,
                                        e.noise_seed,
                                        setup.inversion_limit_V};
  auto ecu = std::make_unique<blocks::EcuBlock>(
      control::make_controller(setup.controller, design, setup.gains, setup.adaptation),
      ecu_settings);
  corner->connect(*held, reservoir.get());
  ecu->connect(*corner, *held, reservoir.get());
  parts.push_back(std::move(corner));
  parts.push_back(std::move(held));
  if (reservoir) parts.push_back(std::move(reservoir));
  parts.push_back(std::move(ecu));
  return std::make_unique<ClosedLoop>(std::move(parts));
}

IntegrationMethod default_integration_method(const RunSetup& setup) {
  const bool sampled = setup.system == SuspensionSystem::kActive && setup.ecu.sampled;
  return sampled ? IntegrationMethod::kArkodeExplicit : IntegrationMethod::kCvodeBdf;
}

IntegratorOptions integrator_options(const RunSetup& setup, const StateLayout& layout) {
  const SolverOptions& solver = setup.solver;
  IntegratorOptions o;
  o.method = solver.method.value_or(default_integration_method(setup));
  o.rel_tol = solver.rel_tol;
  o.max_order = o.method == IntegrationMethod::kCvodeBdf ? solver.max_order : 0;
  o.analytic_jacobian = solver.analytic_jacobian;
  o.abs_tol = layout.abs_tol();
  return o;
}

RunResult simulate(const RunSetup& setup, const SampleFn& on_sample) {
  const std::unique_ptr<ClosedLoop> loop = make_closed_loop(setup);
  const std::unique_ptr<Integrator> integrator =
      make_integrator(*loop, integrator_options(setup, loop->layout()));

  const bool active = setup.system == SuspensionSystem::kActive;
  std::vector<std::string> columns = trace_columns(setup.system, active && setup.reservoir);
  columns.erase(columns.begin());  // t_s: the recorder's own first column
  TraceRecorder trace(std::move(columns));
  EventLog events;
  PressureRangeRecorder pressure_range;
  ProgressReporter progress(on_sample);
  const std::array<RunObserver*, 4> observers = {&trace, &events, &pressure_range, &progress};

  const DriveSettings settings{setup.duration_s, setup.sample_rate_Hz, setup.solver.max_steps,
                               setup.solver.max_wall_time_s};
  DriveOutcome outcome = drive(*loop, *integrator, settings, observers);

  RunResult result;
  result.name = setup.name;
  result.system = setup.system;
  result.status = outcome.status;
  result.reason = std::move(outcome.reason);
  result.t_end_s = outcome.t_end_s;
  result.final_state = std::move(outcome.final_state);
  result.trace = std::move(trace.trace());
  result.mode_switches = std::move(events.mode_switches);
  result.compressor_switches = std::move(events.compressor_switches);
  result.contact_changes = std::move(events.contact_changes);
  result.pressure_range = pressure_range.record();
  result.solver_stats = outcome.solver_stats;
  result.wall_time_s = outcome.wall_time_s;
  if (active) result.design_fingerprint = setup.design_fingerprint;
  return result;
}

namespace detail {

std::unique_ptr<OdeSystem> make_loop_system(const RunSetup& setup,
                                            const LoopConditions& conditions) {
  std::unique_ptr<ClosedLoop> loop = make_closed_loop(setup);
  for (const auto& block : loop->blocks()) {
    if (auto* held = dynamic_cast<blocks::HeldCommand*>(block.get())) {
      held->hold(conditions.held_command_V);
    }
    if (auto* reservoir = dynamic_cast<blocks::ReservoirBlock*>(block.get())) {
      reservoir->set_compressor_on(conditions.compressor_on);
    }
  }
  return loop;
}

}  // namespace detail

}  // namespace airsusp::sim
