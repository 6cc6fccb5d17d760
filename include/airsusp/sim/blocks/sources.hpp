#pragma once
/// The two kinds of block a corner reads: what commands its valve, and what feeds it air.

#include "airsusp/sim/block.hpp"

namespace airsusp::sim::blocks {

/// A block whose port is the command that reaches a valve's orifice [V] (after saturation
/// and dead band, or the spool's position): a continuous law, or a held ECU command.
class CommandSource : public Block {
 public:
  int command_port() const { return command_port_; }

 protected:
  int command_port_ = -1;
};

/// A block whose port is the pressure at the valves' supply ports [Pa, absolute]: a finite
/// reservoir. Without one the valves see their own fixed supply pressure.
class SupplySource : public Block {
 public:
  int pressure_port() const { return pressure_port_; }
  /// The supply pressure at state y [Pa, absolute] (the port's value, outside an evaluation).
  virtual double pressure_Pa(const double* y) const = 0;
  /// Connects a corner's valve: its port `drawn_port` is the mass flow it draws [kg/s].
  void connect_draw(int drawn_port) { drawn_ports_.push_back(drawn_port); }

 protected:
  int pressure_port_ = -1;
  std::vector<int> drawn_ports_;
};

}  // namespace airsusp::sim::blocks
