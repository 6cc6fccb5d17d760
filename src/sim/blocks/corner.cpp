#include "airsusp/sim/blocks/corner.hpp"

#include <fmt/format.h>

#include <numbers>

namespace airsusp::sim::blocks {

using physics::ActiveState;
using physics::kBodyPosition;
using physics::kBodyVelocity;
using physics::kPressure;
using physics::kWheelPosition;

namespace {

// The corner's roots, after its first.
enum ActiveRoot : int {
  kRootPressureLow = 0,
  kRootPressureHigh = 1,
  kRootVolume = 2,
  kRootPressureZero = 3,
  kRootContact = 4,
  kActiveRootCount = 5,
};

// The corner's signals, after its first (corner_signals gives their names).
enum CornerSignal : int {
  kRoad = 0,
  kBody = 1,   // .. kBody + 3: x1, x2, x3, x4
  kTravel = 5,
  kBodyAccel = 6,
  kTyreForce = 7,
  kContactForce = 8,
  kBodyForce = 9,
  kRoll = 10,
  kPressureSignal = 11,
  kMassFlow = 12,
};

std::vector<StateSlot> corner_slots(const CornerSettings& s, bool active) {
  const CornerTolerances& tol = s.tolerances;
  std::vector<StateSlot> slots = {
      {prefixed(s.prefix, "body_m"), "m", tol.position_m},
      {prefixed(s.prefix, "body_vel_m_s"), "m/s", tol.velocity_m_s},
      {prefixed(s.prefix, "wheel_m"), "m", tol.position_m},
      {prefixed(s.prefix, "wheel_vel_m_s"), "m/s", tol.velocity_m_s},
  };
  if (active) slots.push_back({prefixed(s.prefix, "pressure_Pa_abs"), "Pa", tol.pressure_Pa});
  return slots;
}

void input_breakpoints(const SegmentInputs& inputs, std::vector<double>& times) {
  for (double t : inputs.road->breakpoints_s()) times.push_back(t);
  for (double t : inputs.force.breakpoints_s()) times.push_back(t);
}

/// The signals both corners give, road to roll (all but the acceleration and the air), from
/// x1..x4 at t over the road and force at t.
void wheel_signals(double* s, const double* x, double road_m, double force_N,
                   const physics::TyreLoad& tyre, double track_width_m) {
  s[kRoad] = road_m;
  for (int i = 0; i < 4; ++i) s[kBody + i] = x[i];
  s[kTravel] = x[kBodyPosition] - x[kWheelPosition];
  s[kTyreForce] = tyre.dynamic_load_N;
  s[kContactForce] = tyre.contact_force_N;
  s[kBodyForce] = force_N;
  s[kRoll] = roll_deg(x[kBodyPosition], track_width_m);
}

}  // namespace

void TyreContact::set(double t, bool in_contact, EventSink& events) {
  if (in_contact == in_contact_) return;
  in_contact_ = in_contact;
  events.event({RunEvent::Kind::kContactChange, t, in_contact});
}

physics::PlantInputs SegmentInputs::at(double t) const {
  return {road_at(t), force.force_in_segment_N(t, segment_start_s)};
}

double SegmentInputs::road_at(double t) const {
  const double t_road = t < segment_end_s ? t : std::nextafter(segment_end_s, -HUGE_VAL);
  return road->height_m(t_road);
}

double roll_deg(double body_m, double track_m) {
  return std::atan(2.0 * body_m / track_m) * 180.0 / std::numbers::pi;
}

std::vector<SignalInfo> corner_signals(const std::string& prefix, bool active) {
  std::vector<SignalInfo> signals = {
      {prefixed(prefix, "road_m"), "m"},
      {prefixed(prefix, "body_m"), "m"},
      {prefixed(prefix, "body_vel_m_s"), "m/s"},
      {prefixed(prefix, "wheel_m"), "m"},
      {prefixed(prefix, "wheel_vel_m_s"), "m/s"},
      {prefixed(prefix, "travel_m"), "m"},
      {prefixed(prefix, "body_accel_m_s2"), "m/s^2"},
      {prefixed(prefix, "tyre_force_N"), "N"},
      {prefixed(prefix, "tyre_contact_force_N"), "N"},
      {prefixed(prefix, "body_force_N"), "N"},
      {prefixed(prefix, "roll_deg"), "deg"},
  };
  if (active) {
    signals.push_back({prefixed(prefix, "pressure_Pa_abs"), "Pa"});
    signals.push_back({prefixed(prefix, "mass_flow_kg_s"), "kg/s"});
  }
  return signals;
}

// --- ActiveCorner --------------------------------------------------------------------------

ActiveCorner::ActiveCorner(const physics::ActivePlantParams& plant, SegmentInputs inputs,
                           CornerSettings settings)
    : plant_(plant),
      inputs_(std::move(inputs)),
      settings_(std::move(settings)),
      min_volume_m3_(settings_.min_volume_fraction * plant.spring.static_volume_m3) {}

void ActiveCorner::connect(const CommandSource& command, SupplySource* supply) {
  command_ = &command;
  supply_ = supply;
}

double ActiveCorner::supply_pressure_Pa(const double* y) const {
  return supply_ ? supply_->pressure_Pa(y) : std::numeric_limits<double>::quiet_NaN();
}

void ActiveCorner::declare(StateLayout& layout) {
  if (!command_) throw std::logic_error("an active corner without a valve command");
  slot_ = layout.add_slots(corner_slots(settings_, true));
  root_ = layout.add_roots({prefixed(settings_.prefix, "pressure_low"),
                            prefixed(settings_.prefix, "pressure_high"),
                            prefixed(settings_.prefix, "spring_volume"),
                            prefixed(settings_.prefix, "pressure_zero"),
                            prefixed(settings_.prefix, "tyre_contact")});
  signal_ = layout.add_signals(corner_signals(settings_.prefix, true));
  if (supply_) {
    drawn_port_ = layout.add_port(prefixed(settings_.prefix, "drawn_kg_s"));
    supply_->connect_draw(drawn_port_);
  }
}

std::vector<const Block*> ActiveCorner::reads() const {
  std::vector<const Block*> blocks = {command_};
  if (supply_) blocks.push_back(supply_);
  return blocks;
}

void ActiveCorner::initial_state(double* y) const { y[slot_ + kPressure] = plant_.static_pressure(); }

void ActiveCorner::on_start(double t, const double* y, EventSink& events) {
  const double p = y[slot_ + kPressure];
  const auto& spring = plant_.params().spring;
  if (p < spring.min_pressure_Pa) events.event({RunEvent::Kind::kPressureBelow, t, true});
  if (p > spring.max_pressure_Pa) events.event({RunEvent::Kind::kPressureAbove, t, true});
}

physics::PlantInputs ActiveCorner::inputs_at(double t, const Ports& ports) const {
  physics::PlantInputs in = inputs_.at(t);
  in.supply_pressure_Pa = supply_ ? ports[supply_->pressure_port()].value
                                  : std::numeric_limits<double>::quiet_NaN();
  return in;
}

/// With a reservoir: the flow the valve draws from it, ṁ > 0 only while u > 0 connects the
/// spring with the supply (u < 0 vents to the atmosphere); negative where air flows back.
int ActiveCorner::outputs(double t, const double* y, Ports& ports, bool gradients) const {
  if (drawn_port_ < 0) return 0;
  Port& drawn = ports[drawn_port_];
  const Port& command = ports[command_->command_port()];
  const double u = command.value;
  if (!(u > 0.0)) {
    drawn.set(0.0);
    return 0;
  }
  const ActiveState x = state(y);
  const physics::PlantInputs in = inputs_at(t, ports);
  drawn.set(plant_.mass_flow_kg_s(x, u, in));
  if (gradients) {
    const physics::ValveFlowDerivatives d = plant_.mass_flow_derivatives(x, u, in);
    drawn.add_term(slot_ + kPressure, d.d_spring_pressure_kg_sPa);
    const Port& supply = ports[supply_->pressure_port()];
    for (int k = 0; k < supply.terms; ++k) {
      drawn.add_term(supply.slot[static_cast<std::size_t>(k)],
                     d.d_supply_pressure_kg_sPa * supply.d[static_cast<std::size_t>(k)]);
    }
    for (int k = 0; k < command.terms; ++k) {
      drawn.add_term(command.slot[static_cast<std::size_t>(k)],
                     d.d_command_kg_sV * command.d[static_cast<std::size_t>(k)]);
    }
  }
  return 0;
}

int ActiveCorner::derivatives(double t, const double* y, const Ports& ports, double* ydot) const {
  const ActiveState x = state(y);
  if (!(x[kPressure] > 0.0)) return 1;
  const physics::AirSpringGeometry geometry =
      plant_.spring_geometry(x[kBodyPosition] - x[kWheelPosition]);
  if (!(geometry.volume_m3 > 0.0)) return 1;
  const double command = ports[command_->command_port()].value;
  if (!std::isfinite(command)) return 1;
  const ActiveState dx = plant_.derivatives(x, command, inputs_at(t, ports), geometry);
  for (int i = 0; i < 5; ++i) ydot[slot_ + i] = dx[static_cast<std::size_t>(i)];
  return 0;
}

/// ActivePlant::jacobian in x1..x4, P, with the command's and the supply pressure's columns
/// through their ports (the spool's clipped position, the reservoir's pressure).
int ActiveCorner::jacobian(double t, const double* y, const Ports& ports, JacobianView J) const {
  const ActiveState x = state(y);
  if (!(x[kPressure] > 0.0)) return 1;
  if (!(plant_.spring_geometry(x[kBodyPosition] - x[kWheelPosition]).volume_m3 > 0.0)) return 1;
  const Port& command = ports[command_->command_port()];
  const physics::ActivePlantJacobian plant = plant_.jacobian(x, command.value, inputs_at(t, ports));
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) {
      J(slot_ + i, slot_ + j) = plant.d_state[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
    }
  }
  for (int i = 0; i < 5; ++i) {
    J.add_through(slot_ + i, plant.d_command[static_cast<std::size_t>(i)], command);
    if (supply_) {
      J.add_through(slot_ + i, plant.d_supply_pressure[static_cast<std::size_t>(i)],
                    ports[supply_->pressure_port()]);
    }
  }
  return 0;
}

void ActiveCorner::roots(double t, const double* y, const Ports& /*ports*/, double* g) const {
  const ActiveState x = state(y);
  const double travel = x[kBodyPosition] - x[kWheelPosition];
  const auto& spring = plant_.params().spring;
  g[root_ + kRootPressureLow] = x[kPressure] - spring.min_pressure_Pa;
  g[root_ + kRootPressureHigh] = x[kPressure] - spring.max_pressure_Pa;
  g[root_ + kRootVolume] = plant_.volume_m3(travel) - min_volume_m3_;
  g[root_ + kRootPressureZero] = x[kPressure];
  // Lift-off and touch-down: the right-hand side's derivative jumps there (restart).
  g[root_ + kRootContact] = plant_.tyre(x, inputs_.road_at(t)).contact_margin_N;
}

void ActiveCorner::root_directions(int* directions) const {
  directions[root_ + kRootVolume] = -1;
  directions[root_ + kRootPressureZero] = -1;
}

EventResponse ActiveCorner::on_roots(double t, const double* y, const int* info,
                                     EventSink& events) {
  const int* mine = info + root_;
  EventResponse response;
  if (mine[kRootContact] != 0) {
    // The contact force crossed zero: falling, the wheel lifts off; rising, it lands.
    contact_.set(t, mine[kRootContact] > 0, events);
    response.restart = true;
  }
  const ActiveState x = state(y);
  const double travel = x[kBodyPosition] - x[kWheelPosition];
  const auto& spring = plant_.params().spring;
  if (mine[kRootVolume] != 0) {
    response.end = RunEnd{
        RunStatus::kNonPhysicalState,
        fmt::format("air spring collapsed at t = {:.6f} s: travel {:.4g} m leaves {:.3g} % "
                    "of V0 = {:.4g} m3 with A = {:.4g} m2 (V = 0 at travel {:.4g} m)",
                    t, travel, 100.0 * settings_.min_volume_fraction, spring.static_volume_m3,
                    spring.effective_area_m2, -spring.static_volume_m3 / spring.effective_area_m2)};
    return response;
  }
  if (mine[kRootPressureZero] != 0) {
    response.end = RunEnd{RunStatus::kNonPhysicalState,
                          fmt::format("air-spring pressure reached zero at t = {:.6f} s", t)};
    return response;
  }
  const int low = mine[kRootPressureLow];
  const int high = mine[kRootPressureHigh];
  if (low != 0) events.event({RunEvent::Kind::kPressureBelow, t, low < 0});
  if (high != 0) events.event({RunEvent::Kind::kPressureAbove, t, high > 0});
  // A pressure that has come to rest exactly at a bound of its range (venting down to
  // Patm = 1 bar, where the flow stops) leaves its root function at exactly zero after the
  // root, which CVODE would take for a root found again at once (an error): after a restart
  // it sets such a root aside until the pressure moves off the bound.
  if ((low != 0 && x[kPressure] == spring.min_pressure_Pa) ||
      (high != 0 && x[kPressure] == spring.max_pressure_Pa)) {
    response.restart = true;
  }
  return response;
}

/// Records a change of the tyre's contact that a jump of the road at a restart brings about
/// (a step down the wheel cannot follow). At a contact force of exactly zero the contact
/// stays as it was.
void ActiveCorner::on_restart(double t, const double* y, EventSink& events) {
  inputs_.segment_start_s = t;
  contact_.follow(t, plant_.tyre(state(y), inputs_.road->height_m(t)).contact_margin_N, events);
}

void ActiveCorner::breakpoints(std::vector<double>& times) const { input_breakpoints(inputs_, times); }

std::optional<RunEnd> ActiveCorner::signals(double t, const double* y, const Ports& ports,
                                            double* out) const {
  const double road = inputs_.road->height_m(t);
  const double force = inputs_.force.force_N(t);
  const ActiveState x = state(y);
  double* s = out + signal_;
  wheel_signals(s, x.data(), road, force, plant_.tyre(x, road), settings_.track_width_m);
  physics::PlantInputs in{road, force};
  in.supply_pressure_Pa = supply_pressure_Pa(y);
  const double valve = ports[command_->command_port()].value;
  s[kBodyAccel] = plant_.derivatives(x, valve, in)[kBodyVelocity];
  s[kPressureSignal] = x[kPressure];
  s[kMassFlow] = plant_.mass_flow_kg_s(x, valve, in);
  return std::nullopt;
}

std::string ActiveCorner::describe_state(const double* y) const {
  const double travel = travel_m(y);
  return fmt::format("with travel {:.4f} m, P = {:.4f} bar, V = {:.3g} % of V0", travel,
                     y[slot_ + kPressure] / 1e5,
                     100.0 * plant_.volume_m3(travel) / plant_.params().spring.static_volume_m3);
}

// --- PassiveCorner -------------------------------------------------------------------------

PassiveCorner::PassiveCorner(const physics::PassivePlantParams& plant, SegmentInputs inputs,
                             CornerSettings settings)
    : plant_(plant), inputs_(std::move(inputs)), settings_(std::move(settings)) {}

void PassiveCorner::declare(StateLayout& layout) {
  slot_ = layout.add_slots(corner_slots(settings_, false));
  root_ = layout.add_roots({prefixed(settings_.prefix, "tyre_contact")});
  signal_ = layout.add_signals(corner_signals(settings_.prefix, false));
}

int PassiveCorner::derivatives(double t, const double* y, const Ports&, double* ydot) const {
  const physics::PassiveState dx = plant_.derivatives(state(y), inputs_.at(t));
  for (int i = 0; i < 4; ++i) ydot[slot_ + i] = dx[static_cast<std::size_t>(i)];
  return 0;
}

/// PassivePlant::jacobian: constant, but for the bump stops' force while touched and the
/// tyre's stiffness while the wheel is off the road.
int PassiveCorner::jacobian(double t, const double* y, const Ports&, JacobianView J) const {
  const physics::PassivePlantJacobian j = plant_.jacobian(state(y), inputs_.at(t));
  for (int row = 0; row < 4; ++row) {
    for (int column = 0; column < 4; ++column) {
      J(slot_ + row, slot_ + column) =
          j[static_cast<std::size_t>(row)][static_cast<std::size_t>(column)];
    }
  }
  return 0;
}

void PassiveCorner::roots(double t, const double* y, const Ports&, double* g) const {
  g[root_] = plant_.tyre(state(y), inputs_.road_at(t)).contact_margin_N;
}

EventResponse PassiveCorner::on_roots(double t, const double*, const int* info,
                                      EventSink& events) {
  if (info[root_] == 0) return {};
  contact_.set(t, info[root_] > 0, events);
  return {.restart = true, .end = std::nullopt};
}

void PassiveCorner::on_restart(double t, const double* y, EventSink& events) {
  inputs_.segment_start_s = t;
  contact_.follow(t, plant_.tyre(state(y), inputs_.road->height_m(t)).contact_margin_N, events);
}

void PassiveCorner::breakpoints(std::vector<double>& times) const {
  input_breakpoints(inputs_, times);
}

std::optional<RunEnd> PassiveCorner::signals(double t, const double* y, const Ports&,
                                             double* out) const {
  const double road = inputs_.road->height_m(t);
  const double force = inputs_.force.force_N(t);
  const physics::PassiveState x = state(y);
  double* s = out + signal_;
  wheel_signals(s, x.data(), road, force, plant_.tyre(x, road), settings_.track_width_m);
  s[kBodyAccel] = plant_.derivatives(x, physics::PlantInputs{road, force})[kBodyVelocity];
  return std::nullopt;
}

std::string PassiveCorner::describe_state(const double* y) const {
  return fmt::format("with travel {:.4f} m", y[slot_] - y[slot_ + 2]);
}

}  // namespace airsusp::sim::blocks
