#include "airsusp/sim/blocks/held_command.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace airsusp::sim::blocks {

bool HeldCommand::hold(double command_V) {
  const double before = physics::effective_command_V(settings_.drive, held_V_);
  const bool changed = physics::effective_command_V(settings_.drive, command_V) != before;
  held_V_ = command_V;
  return changed;
}

void HeldCommand::declare(StateLayout& layout) {
  const std::string& p = settings_.prefix;
  if (settings_.spool) {
    slot_ = layout.add_slots({{prefixed(p, "spool_V"), "V", settings_.spool_abs_tol_V},
                              {prefixed(p, "spool_rate_V_s"), "V/s", settings_.spool_rate_abs_tol_V_s}});
  }
  command_port_ = layout.add_port(prefixed(p, "command_V"));
  signal_ = layout.add_signals(
      {{prefixed(p, "u_V"), "V"}, {prefixed(p, "valve_V"), "V"}, {prefixed(p, "u_request_V"), "V"}});
}

int HeldCommand::outputs(double, const double* y, Ports& ports, bool gradients) const {
  Port& command = ports[command_port_];
  if (!settings_.spool) {
    command.set(physics::effective_command_V(settings_.drive, held_V_));
    return 0;
  }
  command.set(physics::clip_opening_V(settings_.drive, y[slot_]));
  if (gradients) command.add_term(slot_, physics::clip_opening_slope(settings_.drive, y[slot_]));
  return 0;
}

int HeldCommand::derivatives(double, const double* y, const Ports&, double* ydot) const {
  if (!settings_.spool) return 0;
  const auto ds = physics::spool_derivatives(settings_.drive, y[slot_], y[slot_ + 1], held_V_);
  ydot[slot_] = ds[0];
  ydot[slot_ + 1] = ds[1];
  return 0;
}

int HeldCommand::jacobian(double, const double*, const Ports&, JacobianView J) const {
  if (!settings_.spool) return 0;
  const auto ds = physics::spool_jacobian(settings_.drive);
  J(slot_, slot_) = ds[0][0];
  J(slot_, slot_ + 1) = ds[0][1];
  J(slot_ + 1, slot_) = ds[1][0];
  J(slot_ + 1, slot_ + 1) = ds[1][1];
  return 0;
}

std::optional<RunEnd> HeldCommand::signals(double t, const double*, const Ports& ports,
                                           double* out) const {
  const double valve = ports[command_port_].value;
  if (!std::isfinite(valve)) {
    return RunEnd{RunStatus::kActuatorLimit,
                  fmt::format("the valve's command is not finite at t = {:.6f} s", t)};
  }
  // The ECU's request, what the valve driver passes on (saturated, dead band), and the
  // opening it reaches (the spool's position, or the driver's output without spool).
  const double driven = physics::effective_command_V(settings_.drive, held_V_);
  const double cap = settings_.inversion_limit_V;
  double* s = out + signal_;
  s[0] = std::isfinite(driven) ? driven : valve;
  s[1] = valve;
  s[2] = std::clamp(held_V_, -cap, cap);
  return std::nullopt;
}

}  // namespace airsusp::sim::blocks
