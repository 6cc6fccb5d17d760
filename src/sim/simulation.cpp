#include "airsusp/sim/simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "airsusp/control/backstepping_ecu.hpp"
#include "airsusp/physics/air_spring.hpp"
#include "airsusp/sim/detail/loop_system.hpp"

namespace airsusp::sim {

namespace {
/// The most trace rows a run reserves before it starts (see Runner::run).
constexpr double kReservedTraceRows = 262144.0;
}  // namespace

using physics::ActiveState;
using physics::kBodyPosition;
using physics::kBodyVelocity;
using physics::kPressure;
using physics::kWheelPosition;
using physics::kWheelVelocity;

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

namespace {

constexpr int kActiveStates = 6;  // x1..x4, P, x̄3
constexpr int kFilter = 5;
constexpr int kSpoolSlot = 5;  // sampled with spool dynamics: s [V], s' [V/s]
constexpr int kSpoolRateSlot = 6;

enum ActiveRoot : int {
  kRootAdaptation = 0,
  kRootPressureLow = 1,
  kRootPressureHigh = 2,
  kRootInversion = 3,
  kRootVolume = 4,
  kRootPressureZero = 5,
  kRootCompressor = 6,  // the reservoir's pressure switch
  kRootContact = 7,     // the tyre's contact force: lift-off and touch-down
  kActiveRootCount = 8,
};

/// The passive car's one root function: the tyre's contact force.
constexpr int kPassiveRootContact = 0;

bool all_finite(const double* y, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(y[i])) return false;
  }
  return true;
}

/// Inputs held by a system within one integration segment.
/// A road or force that jumps at a breakpoint takes, inside the segment that ends there,
/// its value from just before the jump, and from the jump on in the next segment.
struct SegmentInputs {
  const physics::Road* road = nullptr;
  const physics::BodyForce* force = nullptr;
  double segment_start_s = 0.0;
  double segment_end_s = HUGE_VAL;

  physics::PlantInputs at(double t) const {
    return {road_at(t), force->force_in_segment_N(t, segment_start_s)};
  }

  double road_at(double t) const {
    const double t_road = t < segment_end_s ? t : std::nextafter(segment_end_s, -HUGE_VAL);
    return road->height_m(t_road);
  }
};

/// The active plant with its command source. Continuous (the thesis preset): law and filter
/// in closed loop, y = (x1, x2, x3, x4, P, x̄3). Sampled: the command is held between ECU
/// samples, y = (x1, x2, x3, x4, P[, s, s']) with the spool's position s [V] and rate.
/// With a finite reservoir its pressure P_r is the last state.
class ActiveClosedLoop final : public OdeSystem {
 public:
  ActiveClosedLoop(const RunSetup& setup, const control::RoadAdaptation& adaptation)
      : plant_(setup.active),
        law_(design_model_of(setup).plant, setup.gains),
        adaptation_(adaptation),
        drive_(setup.valve_drive),
        reservoir_(setup.reservoir),
        sampled_(setup.ecu.sampled),
        spool_(setup.ecu.sampled && setup.spool_dynamics),
        supply_slot_(sampled_ ? (spool_ ? 7 : 5) : kActiveStates),
        inversion_limit_V_(setup.inversion_limit_V),
        min_volume_m3_(setup.min_volume_fraction * setup.active.spring.static_volume_m3) {
    inputs.road = setup.road.get();
    inputs.force = &setup.body_force;
  }

  int size() const override { return supply_slot_ + (reservoir_ ? 1 : 0); }
  int root_count() const override { return kActiveRootCount; }
  bool sampled() const { return sampled_; }
  bool spool() const { return spool_; }
  bool has_reservoir() const { return reservoir_.has_value(); }
  int supply_slot() const { return supply_slot_; }

  /// The pressure at the valve's supply port [Pa]: the reservoir's, or NaN (fixed Ps).
  double supply_pressure(const double* y) const {
    return reservoir_ ? y[supply_slot_] : std::numeric_limits<double>::quiet_NaN();
  }

  /// The plant's inputs at t and state y.
  physics::PlantInputs plant_inputs(double t, const double* y) const {
    physics::PlantInputs in = inputs.at(t);
    in.supply_pressure_Pa = supply_pressure(y);
    return in;
  }

  /// The continuous law, inverting its valve at the supply pressure of state y.
  const control::BacksteppingController& law_at(const double* y) const {
    if (reservoir_) law_.set_supply_pressure_Pa(y[supply_slot_]);
    return law_;
  }

  /// The command that reaches the valve's orifice at state y [V]: the law's (continuous) or
  /// the held one (sampled), through saturation and dead band, or the spool's position.
  /// NaN where the continuous law has no command and nothing limits it.
  double valve_command(const double* y) const {
    if (spool_) return physics::clip_opening_V(drive_, y[kSpoolSlot]);
    if (sampled_) return physics::effective_command_V(drive_, held_command_V);
    return law_command(law_at(y).evaluate(plant_state(y), y[kFilter], adaptation_.band()));
  }

  /// The continuous law's command through the valve drive; NaN where it has none and
  /// nothing limits it.
  double law_command(const control::BacksteppingOutput& law) const {
    if (!law.feasible || !std::isfinite(law.command_V)) {
      if (!drive_.saturate) return std::numeric_limits<double>::quiet_NaN();
      return physics::effective_command_V(drive_, law.command_V > 0 ? HUGE_VAL : -HUGE_VAL);
    }
    return physics::effective_command_V(drive_, law.command_V);
  }

  /// The spring's geometry at state y; nothing (a recoverable error for the integrator) at a
  /// non-physical or non-finite state.
  std::optional<physics::AirSpringGeometry> admissible_geometry(const double* y) const {
    if (!all_finite(y, size()) || !(y[kPressure] > 0.0)) return std::nullopt;
    const physics::AirSpringGeometry g =
        plant_.spring_geometry(y[kBodyPosition] - y[kWheelPosition]);
    if (!(g.volume_m3 > 0.0)) return std::nullopt;
    return g;
  }

  int rhs(double t, const double* y, double* ydot) const override {
    const int n = size();
    const std::optional<physics::AirSpringGeometry> geometry = admissible_geometry(y);
    if (!geometry) return 1;
    const ActiveState x = plant_state(y);
    double command = 0.0;
    if (sampled_) {
      command = valve_command(y);
    } else {
      // The law once, for both its command and its filter rate.
      const control::BacksteppingOutput law = law_at(y).evaluate(x, y[kFilter], adaptation_.band());
      command = law_command(law);
      ydot[kFilter] = law.filter_rate_m_s;
    }
    if (!std::isfinite(command)) return 1;
    const physics::PlantInputs in = plant_inputs(t, y);
    const ActiveState dx = plant_.derivatives(x, command, in, *geometry);
    for (int i = 0; i < 5; ++i) ydot[i] = dx[static_cast<std::size_t>(i)];
    if (reservoir_) {
      // Only a positive command connects the spring with the reservoir (u < 0 vents to the
      // atmosphere); air flows back into it when the spring's pressure is the higher.
      const double drawn = command > 0.0 ? plant_.mass_flow_kg_s(x, command, in) : 0.0;
      ydot[supply_slot_] = physics::reservoir_pressure_rate_Pa_s(
          *reservoir_, plant_.params().gas, y[supply_slot_], drawn, compressor_on);
    }
    if (spool_) {
      const auto ds =
          physics::spool_derivatives(drive_, y[kSpoolSlot], y[kSpoolRateSlot], held_command_V);
      ydot[kSpoolSlot] = ds[0];
      ydot[kSpoolRateSlot] = ds[1];
    }
    return all_finite(ydot, n) ? 0 : 1;
  }

  /// Analytic for the sampled loop only: there the command is held (a constant) or the
  /// spool's clipped position (a state). The continuous law's command depends on the state
  /// through the backstepping law and its own derivatives; its Jacobian is left to
  /// difference quotients (docs/model.md, "Speed").
  bool has_jacobian() const override { return sampled_; }

  /// The sampled loop's Jacobian: the plant's (ActivePlant::jacobian) in x1..x4, P; the
  /// valve command's column through the spool's clip (∂u/∂s = clip_opening_slope: 1 inside
  /// ±umax, 0 beyond); the spool's constant rows; the reservoir's column through the supply
  /// pressure and its row −(k R T / V_r) ∂ṁ while u > 0 connects it.
  int jacobian(double t, const double* y, const double* /*f*/, double* J) const override {
    const int n = size();
    std::fill(J, J + n * n, 0.0);
    if (!sampled_) return -1;
    if (!admissible_geometry(y)) return 1;
    const ActiveState x = plant_state(y);
    const double command = valve_command(y);
    const physics::PlantInputs in = plant_inputs(t, y);
    const physics::ActivePlantJacobian plant = plant_.jacobian(x, command, in);
    const auto at = [&](int row, int column) -> double& { return J[row + column * n]; };
    for (int i = 0; i < 5; ++i) {
      for (int j = 0; j < 5; ++j) {
        at(i, j) = plant.d_state[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
      }
    }
    const double clip_slope = spool_ ? physics::clip_opening_slope(drive_, y[kSpoolSlot]) : 0.0;
    if (spool_) {
      for (int i = 0; i < 5; ++i) {
        at(i, kSpoolSlot) = plant.d_command[static_cast<std::size_t>(i)] * clip_slope;
      }
      const auto ds = physics::spool_jacobian(drive_);
      at(kSpoolSlot, kSpoolSlot) = ds[0][0];
      at(kSpoolSlot, kSpoolRateSlot) = ds[0][1];
      at(kSpoolRateSlot, kSpoolSlot) = ds[1][0];
      at(kSpoolRateSlot, kSpoolRateSlot) = ds[1][1];
    }
    if (reservoir_) {
      const int r = supply_slot_;
      for (int i = 0; i < 5; ++i) {
        at(i, r) = plant.d_supply_pressure[static_cast<std::size_t>(i)];
      }
      if (command > 0.0) {
        const double per_flow =
            physics::reservoir_rate_per_flow_Pa_kg(*reservoir_, plant_.params().gas);
        at(r, kPressure) = per_flow * plant.mass_flow.d_spring_pressure_kg_sPa;
        at(r, r) = per_flow * plant.mass_flow.d_supply_pressure_kg_sPa;
        if (spool_) at(r, kSpoolSlot) = per_flow * plant.mass_flow.d_command_kg_sV * clip_slope;
      }
    }
    return all_finite(J, n * n) ? 0 : 1;
  }

  int roots(double t, const double* y, double* g) const override {
    const ActiveState x = plant_state(y);
    const double travel = x[kBodyPosition] - x[kWheelPosition];
    const auto& spring = plant_.params().spring;
    g[kRootAdaptation] = sampled_ ? 1.0 : adaptation_.threshold_function(travel);
    g[kRootPressureLow] = x[kPressure] - spring.min_pressure_Pa;
    g[kRootPressureHigh] = x[kPressure] - spring.max_pressure_Pa;
    g[kRootInversion] = 1.0;
    if (!sampled_ && !drive_.saturate) {
      // Unlimited, the law's command runs away where its flow has no pressure drop.
      const control::BacksteppingOutput law = law_at(y).evaluate(x, y[kFilter], adaptation_.band());
      const double command = law.feasible ? std::fabs(law.command_V) : HUGE_VAL;
      g[kRootInversion] = inversion_limit_V_ - command;
    }
    g[kRootVolume] = plant_.volume_m3(travel) - min_volume_m3_;
    g[kRootPressureZero] = x[kPressure];
    g[kRootCompressor] = 1.0;
    if (reservoir_) {
      // Off: it starts when P_r falls to cut-in; on: it stops when P_r reaches cut-out.
      const double threshold = compressor_on ? reservoir_->cut_out_Pa : reservoir_->cut_in_Pa;
      g[kRootCompressor] = y[supply_slot_] - threshold;
    }
    // Lift-off and touch-down: the right-hand side's derivative jumps there (restart).
    g[kRootContact] = plant_.tyre(x, inputs.road_at(t)).contact_margin_N;
    return 0;
  }

  static ActiveState plant_state(const double* y) { return {y[0], y[1], y[2], y[3], y[4]}; }

  const physics::ActivePlant& plant() const { return plant_; }

  SegmentInputs inputs;
  double held_command_V = 0.0;  ///< sampled: the command the ECU holds [V]
  bool compressor_on = false;   ///< the reservoir's compressor runs (between switch events)

 private:
  physics::ActivePlant plant_;
  // Mutable only for the supply pressure its inversion uses, set from the state evaluated.
  mutable control::BacksteppingController law_;
  const control::RoadAdaptation& adaptation_;
  physics::SpoolParams drive_;
  std::optional<physics::ReservoirParams> reservoir_;
  bool sampled_;
  bool spool_;
  int supply_slot_;
  double inversion_limit_V_;
  double min_volume_m3_;
};

/// The passive reference: y = (x1, x2, x3, x4).
class PassiveLoop final : public OdeSystem {
 public:
  explicit PassiveLoop(const RunSetup& setup) : plant_(setup.passive) {
    inputs.road = setup.road.get();
    inputs.force = &setup.body_force;
  }
  int size() const override { return 4; }
  int root_count() const override { return 1; }
  /// The tyre's contact force: lift-off and touch-down, where the derivative jumps.
  int roots(double t, const double* y, double* g) const override {
    g[kPassiveRootContact] =
        plant_.tyre({y[0], y[1], y[2], y[3]}, inputs.road_at(t)).contact_margin_N;
    return 0;
  }
  int rhs(double t, const double* y, double* ydot) const override {
    const physics::PassiveState x{y[0], y[1], y[2], y[3]};
    const physics::PassiveState dx = plant_.derivatives(x, inputs.at(t));
    for (int i = 0; i < 4; ++i) ydot[i] = dx[static_cast<std::size_t>(i)];
    return all_finite(ydot, 4) ? 0 : 1;
  }
  bool has_jacobian() const override { return true; }
  /// PassivePlant::jacobian: constant, but for the bump stops' force while touched and the
  /// tyre's stiffness while the wheel is off the road.
  int jacobian(double t, const double* y, const double*, double* J) const override {
    const physics::PassivePlantJacobian j = plant_.jacobian({y[0], y[1], y[2], y[3]}, inputs.at(t));
    for (std::size_t row = 0; row < 4; ++row) {
      for (std::size_t column = 0; column < 4; ++column) J[row + 4 * column] = j[row][column];
    }
    return all_finite(J, 16) ? 0 : 1;
  }
  const physics::PassivePlant& plant() const { return plant_; }
  SegmentInputs inputs;

 private:
  physics::PassivePlant plant_;
};

double roll_deg(double body_m, double track_m) {
  return std::atan(2.0 * body_m / track_m) * 180.0 / std::numbers::pi;
}

/// Times in (0, duration) at which the inputs are not smooth, ascending, unique.
std::vector<double> input_breakpoints(const RunSetup& setup) {
  std::vector<double> times = setup.road->breakpoints_s();
  for (double t : setup.body_force.breakpoints_s()) times.push_back(t);
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  std::erase_if(times, [&](double t) { return t <= 0.0 || t >= setup.duration_s; });
  return times;
}

IntegratorOptions integrator_options(const SolverOptions& s, const ActiveClosedLoop* active) {
  IntegratorOptions o;
  o.rel_tol = s.rel_tol;
  o.max_order = s.max_order;
  o.analytic_jacobian = s.analytic_jacobian;
  o.abs_tol = {s.abs_tol_position_m, s.abs_tol_velocity_m_s, s.abs_tol_position_m,
               s.abs_tol_velocity_m_s};
  if (!active) return o;
  o.abs_tol.push_back(s.abs_tol_pressure_Pa);
  if (!active->sampled()) {
    o.abs_tol.push_back(s.abs_tol_position_m);  // filter
  } else if (active->spool()) {
    o.abs_tol.push_back(1e-6);  // spool position [V]
    o.abs_tol.push_back(1e-3);  // spool rate [V/s]
  }
  if (active->has_reservoir()) o.abs_tol.push_back(s.abs_tol_pressure_Pa);
  return o;
}

/// The driver shared by both systems: segments between known discontinuities, a fixed
/// output grid, events, budget.
class Runner {
 public:
  Runner(const RunSetup& setup, const SampleFn& on_sample)
      : setup_(setup),
        on_sample_(on_sample),
        adaptation_(setup.adaptation),
        started_(std::chrono::steady_clock::now()) {
    result_.name = setup.name;
    result_.system = setup.system;
    if (setup.system == SuspensionSystem::kActive)
      result_.design_fingerprint = setup.design_fingerprint;
    const bool reservoir = setup.system == SuspensionSystem::kActive && setup.reservoir;
    result_.trace = Trace(trace_columns(setup.system, reservoir));
    if (setup.system == SuspensionSystem::kActive) {
      active_ = std::make_unique<ActiveClosedLoop>(setup, adaptation_);
      system_ = active_.get();
    } else {
      passive_ = std::make_unique<PassiveLoop>(setup);
      system_ = passive_.get();
    }
    integrator_ = std::make_unique<CvodeIntegrator>(
        *system_, integrator_options(setup.solver, active_.get()));
    if (active_ && active_->sampled()) {
      controller_ = control::make_controller(setup.controller, design_model_of(setup), setup.gains,
                                             setup.adaptation);
      ecu_period_s_ = 1.0 / setup.ecu.sample_rate_Hz;
      delayed_.assign(static_cast<std::size_t>(setup.ecu.delay_samples) + 1, ActiveState{});
      noise_.seed(setup.ecu.noise_seed);
    }
  }

  RunResult run() {
    const double duration = setup_.duration_s;
    const double rate = setup_.sample_rate_Hz;
    // The trace's rows up front, but not beyond kReservedTraceRows: a long run at a high
    // rate grows its trace as it goes instead of asking for terabytes before its first step
    // (1e6 s at 1 MHz was 10^12 rows reserved, an abort).
    const auto samples = static_cast<long>(std::floor(duration * rate + 1e-9)) + 1;
    const double rows = std::floor(duration * rate + 1e-9) + 2.0;
    result_.trace.reserve(static_cast<std::size_t>(std::min(rows, kReservedTraceRows)));
    const std::vector<double> breakpoints = input_breakpoints(setup_);

    std::vector<double> y(static_cast<std::size_t>(system_->size()), 0.0);
    if (active_) y[kPressure] = active_->plant().static_pressure();
    if (active_) {
      const double p = y[kPressure];
      const auto& spring = setup_.active.spring;
      if (p < spring.min_pressure_Pa) enter_low(0.0);
      if (p > spring.max_pressure_Pa) enter_high(0.0);
      if (active_->has_reservoir()) {
        const double supply = setup_.reservoir->initial_pressure_Pa;
        y[static_cast<std::size_t>(active_->supply_slot())] = supply;
        active_->compressor_on = physics::compressor_state(*setup_.reservoir, supply, false);
        if (active_->compressor_on) result_.compressor_switches.push_back({0.0, true, supply});
      }
    }

    double t = 0.0;
    const bool sampled = controller_ != nullptr;
    long next_ecu = 0;
    if (sampled) {
      std::fill(delayed_.begin(), delayed_.end(), ActiveClosedLoop::plant_state(y.data()));
      bool changed = false;
      if (!ecu_update(t, y, changed)) return finish(t);
      next_ecu = 1;
    }
    restart(t, y);
    if (!record_sample(t, y)) return finish(t);
    long next_sample = 1;
    std::size_t next_break = 0;

    while (t < duration) {
      const double deadline = active_ && !sampled ? adaptation_.deadline_s() : HUGE_VAL;
      const double t_ecu =
          sampled ? static_cast<double>(next_ecu) / setup_.ecu.sample_rate_Hz : HUGE_VAL;
      double t_stop = next_break < breakpoints.size() ? breakpoints[next_break] : duration;
      t_stop = std::min({t_stop, duration, std::max(deadline, t), t_ecu});
      const double t_sample =
          next_sample < samples ? static_cast<double>(next_sample) / rate : HUGE_VAL;
      const double t_out = std::min(t_sample, t_stop);

      if (active_) active_->inputs.segment_end_s = t_stop;
      if (passive_) passive_->inputs.segment_end_s = t_stop;
      const AdvanceResult step = integrator_->advance(t_out, t_stop);
      t = step.t;
      const auto state = integrator_->state();
      y.assign(state.begin(), state.end());

      if (step.outcome == AdvanceOutcome::kFailure) {
        const IntegratorStats s = integrator_->stats();
        fail(RunStatus::kSolverFailure, t,
             fmt::format("integrator failed at t = {:.6f} s (last step {:.3g} s) {}: {}", t,
                         s.last_step_s, describe_state(y), step.message));
        return finish(t);
      }
      if (!within_budget(t)) return finish(t);

      if (step.outcome == AdvanceOutcome::kRoot) {
        if (!handle_roots(t, y)) return finish(t);
        continue;
      }
      bool command_changed = false;
      if (t == t_ecu && t < duration) {
        // The new command holds from this instant: decide it before recording the sample.
        if (!ecu_update(t, y, command_changed)) return finish(t);
        ++next_ecu;
      }
      if (t == t_sample) {
        if (!record_sample(t, y)) return finish(t);
        if (on_sample_ && next_sample % 100 == 0) on_sample_(t);
        ++next_sample;
      }
      if (t == t_stop && t < duration) {
        // A stop that is only an ECU sample whose command reaches the valve unchanged (e.g.
        // held at the saturation) is no discontinuity: integrate on without a restart.
        bool discontinuity = t != t_ecu || command_changed;
        if (next_break < breakpoints.size() && t == breakpoints[next_break]) {
          ++next_break;
          discontinuity = true;
        }
        if (t == deadline) {
          const double travel = y[kBodyPosition] - y[kWheelPosition];
          if (adaptation_.on_deadline(travel, t)) log_mode(t);
          discontinuity = true;
        }
        if (discontinuity) restart(t, y);
      }
    }
    return finish(t);
  }

 private:
  void restart(double t, const std::vector<double>& y) {
    if (active_) active_->inputs.segment_start_s = t;
    if (passive_) passive_->inputs.segment_start_s = t;
    track_contact(t, y);
    std::array<int, kActiveRootCount> directions{};
    if (active_) {
      directions[kRootAdaptation] = adaptation_.threshold_direction();
      directions[kRootInversion] = -1;
      directions[kRootVolume] = -1;
      directions[kRootPressureZero] = -1;
    }
    integrator_->start(t, y, directions);
  }

  bool within_budget(double t) {
    if (integrator_->steps() > setup_.solver.max_steps) {
      const IntegratorStats s = integrator_->stats();
      fail(RunStatus::kSolverFailure, t,
           fmt::format("step budget of {} steps exhausted at t = {:.6f} s (step {:.3g} s)",
                       setup_.solver.max_steps, t, s.last_step_s));
      return false;
    }
    const double elapsed = seconds_since_start();
    if (elapsed > setup_.solver.max_wall_time_s) {
      const IntegratorStats s = integrator_->stats();
      fail(RunStatus::kSolverFailure, t,
           fmt::format("wall-time budget of {:.3g} s exhausted at t = {:.6f} s (step {:.3g} s)",
                       setup_.solver.max_wall_time_s, t, s.last_step_s));
      return false;
    }
    return true;
  }

  /// The unilateral tyre's load at (t, y), over the road from t on (a jump at t included).
  physics::TyreLoad tyre_at(double t, const std::vector<double>& y) const {
    const double road = setup_.road->height_m(t);
    if (active_) return active_->plant().tyre(ActiveClosedLoop::plant_state(y.data()), road);
    return passive_->plant().tyre({y[0], y[1], y[2], y[3]}, road);
  }

  /// Records a change of the tyre's contact at t: a lift-off or touch-down located as a root,
  /// or one that a jump of the road at a restart brings about (a step down the wheel cannot
  /// follow). At a contact force of exactly zero the contact stays as it was.
  void set_contact(double t, bool in_contact) {
    if (in_contact == in_contact_) return;
    in_contact_ = in_contact;
    result_.contact_changes.push_back({t, in_contact});
  }
  void track_contact(double t, const std::vector<double>& y) {
    const double margin = tyre_at(t, y).contact_margin_N;
    if (margin != 0.0) set_contact(t, margin > 0.0);
  }

  /// Returns false when the run ends here.
  bool handle_roots(double t, std::vector<double>& y) {
    const auto info = integrator_->root_info();
    const int contact_root = active_ ? kRootContact : kPassiveRootContact;
    if (info[static_cast<std::size_t>(contact_root)] != 0) {
      // The contact force crossed zero: falling, the wheel lifts off; rising, it lands.
      set_contact(t, info[static_cast<std::size_t>(contact_root)] > 0);
      if (!active_) {
        restart(t, y);
        return true;
      }
    }
    if (!active_) return true;
    const ActiveState x = ActiveClosedLoop::plant_state(y.data());
    const double travel = x[kBodyPosition] - x[kWheelPosition];
    const auto& spring = setup_.active.spring;
    if (info[kRootVolume] != 0) {
      fail(RunStatus::kNonPhysicalState, t,
           fmt::format("air spring collapsed at t = {:.6f} s: travel {:.4g} m leaves {:.3g} % "
                       "of V0 = {:.4g} m3 with A = {:.4g} m2 (V = 0 at travel {:.4g} m)",
                       t, travel, 100.0 * setup_.min_volume_fraction, spring.static_volume_m3,
                       spring.effective_area_m2,
                       -spring.static_volume_m3 / spring.effective_area_m2));
      return false;
    }
    if (info[kRootPressureZero] != 0) {
      fail(RunStatus::kNonPhysicalState, t,
           fmt::format("air-spring pressure reached zero at t = {:.6f} s", t));
      return false;
    }
    if (info[kRootInversion] != 0) {
      fail(RunStatus::kActuatorLimit, t, inversion_reason(t, y));
      return false;
    }
    if (info[kRootCompressor] != 0) {
      active_->compressor_on = !active_->compressor_on;
      result_.compressor_switches.push_back(
          {t, active_->compressor_on, active_->supply_pressure(y.data())});
      restart(t, y);
    }
    if (info[kRootPressureLow] < 0) enter_low(t);
    if (info[kRootPressureLow] > 0) leave_low(t);
    if (info[kRootPressureHigh] > 0) enter_high(t);
    if (info[kRootPressureHigh] < 0) leave_high(t);
    bool restarted = info[kRootCompressor] != 0;
    if (info[kRootAdaptation] != 0) {
      if (adaptation_.on_threshold_crossed(travel, t)) {
        log_mode(t);
        restart(t, y);
        restarted = true;
      }
    }
    // A pressure that has come to rest exactly at a bound of its range (venting down to
    // Patm = 1 bar, where the flow stops) leaves its root function at exactly zero after the
    // root, which CVODE would take for a root found again at once (an error): after a restart
    // it sets such a root aside until the pressure moves off the bound.
    const bool resting_on_bound =
        (info[kRootPressureLow] != 0 && x[kPressure] == spring.min_pressure_Pa) ||
        (info[kRootPressureHigh] != 0 && x[kPressure] == spring.max_pressure_Pa);
    if ((info[kRootContact] != 0 || resting_on_bound) && !restarted) restart(t, y);
    return true;
  }

  std::string inversion_reason(double t, const std::vector<double>& y) const {
    const ActiveState x = ActiveClosedLoop::plant_state(y.data());
    const auto law = active_->law_at(y.data()).evaluate(x, y[kFilter], adaptation_.band());
    const bool charging = law.mass_flow_demand_kg_s > 0.0;
    const double p_bar = x[kPressure] / 1e5;
    const double supply_Pa = active_->has_reservoir() ? active_->supply_pressure(y.data())
                                                      : setup_.active.valve.supply_pressure_Pa;
    const double other_bar =
        charging ? supply_Pa / 1e5 : setup_.active.gas.atmospheric_pressure_Pa / 1e5;
    if (!std::isfinite(law.mass_flow_demand_kg_s)) {
      // NaN is neither charging nor venting: say what the law could not compute.
      return fmt::format(
          "valve inversion singular at t = {:.6f} s: the control law's mass-flow demand is not "
          "finite (it divides by a vanishing term) with the spring at {:.4f} bar and travel "
          "{:.4f} m",
          t, p_bar, x[kBodyPosition] - x[kWheelPosition]);
    }
    return fmt::format(
        "valve inversion singular at t = {:.6f} s: {} needs {:.4g} g/s but the spring is at "
        "{:.4f} bar against {} {:.4g} bar, so |u| reached the limit of {:.4g} V",
        t, charging ? "charging" : "venting", std::fabs(law.mass_flow_demand_kg_s) * 1e3, p_bar,
        charging ? "a supply of" : "an atmosphere of", other_bar, setup_.inversion_limit_V);
  }

  /// One ECU sample at t: measure (late and noisy as set), run the controller, hold its
  /// command. Returns false (and ends the run) when the command cannot be applied. Sets
  /// `changed` when the command that reaches the valve (saturated, dead band) is not the one
  /// held before, i.e. the right-hand side changes at t.
  bool ecu_update(double t, const std::vector<double>& y, bool& changed) {
    const ActiveState truth = ActiveClosedLoop::plant_state(y.data());
    delayed_[delay_head_] = truth;
    delay_head_ = (delay_head_ + 1) % delayed_.size();
    control::Measurement measured{t, delayed_[delay_head_]};
    // A reservoir's pressure sensor, read without delay or noise.
    measured.supply_pressure_Pa = active_->supply_pressure(y.data());
    const EcuSettings& ecu = setup_.ecu;
    const double sigma[5] = {ecu.noise_position_m, ecu.noise_velocity_m_s, ecu.noise_position_m,
                             ecu.noise_velocity_m_s, ecu.noise_pressure_Pa};
    for (std::size_t i = 0; i < 5; ++i) {
      if (sigma[i] > 0.0) measured.x[i] += sigma[i] * gaussian();
    }
    const control::ControlDecision decision = controller_->step(measured, ecu_period_s_);
    const double u = decision.command_V;
    const bool limited = setup_.valve_drive.saturate;
    if (std::isnan(u)) {
      fail(RunStatus::kActuatorLimit, t,
           fmt::format("the {} controller's command is not a number at t = {:.6f} s with P = "
                       "{:.4f} bar (its law divided by a vanishing term)",
                       controller_->name(), t, truth[kPressure] / 1e5));
      return false;
    }
    if (!limited && !(std::fabs(u) < setup_.inversion_limit_V)) {
      fail(
          RunStatus::kActuatorLimit, t,
          fmt::format("the {} controller asked for u = {:.4g} V at t = {:.6f} s with P = {:.4f} "
                      "bar, beyond the inversion limit of {:.4g} V and with no valve saturation",
                      controller_->name(), u, t, truth[kPressure] / 1e5, setup_.inversion_limit_V));
      return false;
    }
    const double held = std::isfinite(u) ? u : (u > 0 ? HUGE_VAL : -HUGE_VAL);
    const double before = physics::effective_command_V(setup_.valve_drive, active_->held_command_V);
    changed = physics::effective_command_V(setup_.valve_drive, held) != before;
    active_->held_command_V = held;
    if (decision.road_mode != last_decision_.road_mode) {
      result_.mode_switches.push_back({t, decision.road_mode});
    }
    last_decision_ = decision;
    return true;
  }

  /// A standard normal deviate, the same on every platform (Box–Muller on our own mapping
  /// of the 64-bit generator to (0, 1)).
  double gaussian() {
    auto uniform = [&] { return (static_cast<double>(noise_() >> 11) + 0.5) * 0x1.0p-53; };
    const double r = std::sqrt(-2.0 * std::log(uniform()));
    return r * std::cos(2.0 * std::numbers::pi * uniform());
  }

  std::string describe_state(const std::vector<double>& y) const {
    const double travel = y[kBodyPosition] - y[kWheelPosition];
    if (!all_finite(y.data(), static_cast<int>(y.size()))) return "with a state that is not finite";
    if (!active_) return fmt::format("with travel {:.4f} m", travel);
    const auto& spring = setup_.active.spring;
    return fmt::format("with travel {:.4f} m, P = {:.4f} bar, V = {:.3g} % of V0", travel,
                       y[kPressure] / 1e5,
                       100.0 * active_->plant().volume_m3(travel) / spring.static_volume_m3);
  }

  void enter_low(double t) {
    auto& r = result_.pressure_range;
    if (!r.first_below_s) r.first_below_s = t;
    below_since_ = t;
  }
  void leave_low(double t) {
    if (below_since_) result_.pressure_range.time_below_s += t - *below_since_;
    below_since_.reset();
  }
  void enter_high(double t) {
    auto& r = result_.pressure_range;
    if (!r.first_above_s) r.first_above_s = t;
    above_since_ = t;
  }
  void leave_high(double t) {
    if (above_since_) result_.pressure_range.time_above_s += t - *above_since_;
    above_since_.reset();
  }

  void log_mode(double t) {
    result_.mode_switches.push_back({t, static_cast<int>(adaptation_.mode())});
  }

  /// Appends the signals at (t, y). Returns false (and ends the run) when the law has no
  /// finite command there.
  bool record_sample(double t, const std::vector<double>& y) {
    const double road = setup_.road->height_m(t);
    const double force = setup_.body_force.force_N(t);
    std::array<double, 23> row{};
    row[0] = t;
    row[1] = road;
    for (int i = 0; i < 4; ++i)
      row[2 + static_cast<std::size_t>(i)] = y[static_cast<std::size_t>(i)];
    row[6] = y[kBodyPosition] - y[kWheelPosition];
    const physics::TyreLoad tyre = tyre_at(t, y);
    row[8] = tyre.dynamic_load_N;
    row[9] = tyre.contact_force_N;
    row[10] = force;
    row[11] = roll_deg(y[kBodyPosition], setup_.track_width_m);
    std::size_t width = 12;
    physics::PlantInputs inputs{road, force};
    if (active_) {
      const ActiveState x = ActiveClosedLoop::plant_state(y.data());
      inputs.supply_pressure_Pa = active_->supply_pressure(y.data());
      // The continuous law once, for the valve's command and the law's request.
      std::optional<control::BacksteppingOutput> law;
      if (!controller_) {
        law = active_->law_at(y.data()).evaluate(x, y[kFilter], adaptation_.band());
      }
      const double valve = law ? active_->law_command(*law) : active_->valve_command(y.data());
      if (!std::isfinite(valve)) {
        fail(RunStatus::kActuatorLimit, t, inversion_reason(t, y));
        return false;
      }
      // The law's request, what the valve driver passes on (saturated, dead band), and the
      // opening it reaches (the spool's position, or the driver's output without spool).
      double request = valve;
      double filter = 0.0;
      int mode = static_cast<int>(adaptation_.mode());
      double m1 = adaptation_.band().m1_m;
      double m2 = adaptation_.band().m2_m;
      if (controller_) {
        request = active_->held_command_V;
        mode = last_decision_.road_mode;
        m1 = last_decision_.comfort_band_m1_m;
        m2 = 0.0;
        if (const auto* ecu = dynamic_cast<const control::BacksteppingEcu*>(controller_.get())) {
          filter = ecu->filter_m();
          m2 = ecu->adaptation().band().m2_m;
        }
      } else {
        request = law->feasible ? law->command_V : (law->command_V > 0 ? HUGE_VAL : -HUGE_VAL);
        filter = y[kFilter];
      }
      const double driven = physics::effective_command_V(setup_.valve_drive, request);
      const double cap = setup_.inversion_limit_V;
      const ActiveState dx = active_->plant().derivatives(x, valve, inputs);
      row[7] = dx[kBodyVelocity];
      row[12] = x[kPressure];
      row[13] = std::isfinite(driven) ? driven : valve;
      row[14] = valve;
      row[15] = std::clamp(request, -cap, cap);
      row[16] = active_->plant().mass_flow_kg_s(x, valve, inputs);
      row[17] = filter;
      row[18] = static_cast<double>(mode);
      row[19] = m1;
      row[20] = m2;
      width = 21;
      if (active_->has_reservoir()) {
        row[21] = inputs.supply_pressure_Pa;
        row[22] = active_->compressor_on ? 1.0 : 0.0;
        width = 23;
      }
    } else {
      const physics::PassiveState x{y[0], y[1], y[2], y[3]};
      row[7] = passive_->plant().derivatives(x, inputs)[kBodyVelocity];
    }
    if (!all_finite(row.data(), static_cast<int>(width))) {
      fail(RunStatus::kSolverFailure, t, fmt::format("a signal is not finite at t = {:.6f} s", t));
      return false;
    }
    result_.trace.append(std::span<const double>(row.data(), width));
    return true;
  }

  /// Ends the run at t with a diagnosis.
  void fail(RunStatus status, double t, std::string reason) {
    result_.status = status;
    result_.reason = std::move(reason);
    close(t);
  }

  /// Closes the run at t and hands its result over (the trace is moved, not copied).
  RunResult finish(double t) {
    close(t);
    return std::move(result_);
  }

  void close(double t) {
    if (finished_) return;
    finished_ = true;
    leave_low(t);
    leave_high(t);
    result_.t_end_s = t;
    const auto state = integrator_->state();
    result_.final_state.assign(state.begin(), state.end());
    // A run that ends between samples closes its trace with the state where it ended.
    const auto& times = result_.trace.column(0);
    if (result_.status != RunStatus::kOk && !times.empty() && times.back() < t) {
      std::vector<double> y(state.begin(), state.end());
      const RunStatus status = result_.status;
      const std::string reason = result_.reason;
      record_sample(t, y);
      result_.status = status;
      result_.reason = reason;
    }
    result_.solver_stats = integrator_->stats();
    result_.wall_time_s = seconds_since_start();
  }

  double seconds_since_start() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  }

  const RunSetup& setup_;
  const SampleFn& on_sample_;
  control::RoadAdaptation adaptation_;
  std::chrono::steady_clock::time_point started_;
  std::unique_ptr<ActiveClosedLoop> active_;
  std::unique_ptr<PassiveLoop> passive_;
  const OdeSystem* system_ = nullptr;
  std::unique_ptr<CvodeIntegrator> integrator_;
  std::unique_ptr<control::Controller> controller_;  ///< sampled runs only
  double ecu_period_s_ = 0.0;
  std::vector<ActiveState> delayed_;  ///< ring of the last delay_samples + 1 true states
  std::size_t delay_head_ = 0;
  std::mt19937_64 noise_;
  control::ControlDecision last_decision_;
  RunResult result_;
  std::optional<double> below_since_;
  std::optional<double> above_since_;
  bool in_contact_ = true;  ///< the tyre on the road (static equilibrium at the start)
  bool finished_ = false;
};

/// A loop system with the road adaptation it refers to (detail::make_loop_system).
class ProbedLoop final : public OdeSystem {
 public:
  ProbedLoop(const RunSetup& setup, const detail::LoopConditions& conditions)
      : adaptation_(setup.adaptation) {
    if (setup.system == SuspensionSystem::kActive) {
      auto active = std::make_unique<ActiveClosedLoop>(setup, adaptation_);
      active->held_command_V = conditions.held_command_V;
      active->compressor_on = conditions.compressor_on;
      system_ = std::move(active);
    } else {
      system_ = std::make_unique<PassiveLoop>(setup);
    }
  }
  int size() const override { return system_->size(); }
  int root_count() const override { return system_->root_count(); }
  int rhs(double t, const double* y, double* ydot) const override {
    return system_->rhs(t, y, ydot);
  }
  int roots(double t, const double* y, double* g) const override { return system_->roots(t, y, g); }
  bool has_jacobian() const override { return system_->has_jacobian(); }
  int jacobian(double t, const double* y, const double* f, double* J) const override {
    return system_->jacobian(t, y, f, J);
  }

 private:
  control::RoadAdaptation adaptation_;
  std::unique_ptr<OdeSystem> system_;
};

}  // namespace

RunResult simulate(const RunSetup& setup, const SampleFn& on_sample) {
  Runner runner(setup, on_sample);
  return runner.run();
}

namespace detail {

std::unique_ptr<OdeSystem> make_loop_system(const RunSetup& setup,
                                            const LoopConditions& conditions) {
  return std::make_unique<ProbedLoop>(setup, conditions);
}

}  // namespace detail

}  // namespace airsusp::sim
