#include "airsusp/sim/blocks/reservoir.hpp"

#include <fmt/format.h>

namespace airsusp::sim::blocks {

ReservoirBlock::ReservoirBlock(const physics::ReservoirParams& params,
                               const physics::GasParams& gas, ReservoirSettings settings)
    : params_(params), gas_(gas), settings_(std::move(settings)) {}

void ReservoirBlock::declare(StateLayout& layout) {
  const std::string& p = settings_.prefix;
  slot_ = layout.add_slots({{prefixed(p, "supply_Pa_abs"), "Pa", settings_.abs_tol_Pa}});
  root_ = layout.add_roots({prefixed(p, "compressor_switch")});
  pressure_port_ = layout.add_port(prefixed(p, "supply_Pa"));
  signal_ = layout.add_signals({{prefixed(p, "supply_Pa_abs"), "Pa"}, {prefixed(p, "compressor_on"), "1"}});
}

void ReservoirBlock::initial_state(double* y) const { y[slot_] = params_.initial_pressure_Pa; }

void ReservoirBlock::on_start(double t, const double* y, EventSink& events) {
  compressor_on_ = physics::compressor_state(params_, y[slot_], false);
  if (compressor_on_) {
    events.event({RunEvent::Kind::kCompressorSwitch, t, true, 0, y[slot_]});
  }
}

int ReservoirBlock::outputs(double, const double* y, Ports& ports, bool gradients) const {
  Port& pressure = ports[pressure_port_];
  pressure.set(y[slot_]);
  if (gradients) pressure.add_term(slot_, 1.0);
  return 0;
}

/// P_r' from the compressor's flow in and the valves' flows out [SPEC §7].
int ReservoirBlock::derivatives(double, const double* y, const Ports& ports, double* ydot) const {
  double drawn = 0.0;
  for (int port : drawn_ports_) drawn += ports[port].value;
  ydot[slot_] =
      physics::reservoir_pressure_rate_Pa_s(params_, gas_, y[slot_], drawn, compressor_on_);
  return 0;
}

/// Its row −(k R T / V_r) ∂ṁ through each valve's flow.
int ReservoirBlock::jacobian(double, const double*, const Ports& ports, JacobianView J) const {
  const double per_flow = physics::reservoir_rate_per_flow_Pa_kg(params_, gas_);
  for (int port : drawn_ports_) J.add_through(slot_, per_flow, ports[port]);
  return 0;
}

void ReservoirBlock::roots(double, const double* y, const Ports&, double* g) const {
  // Off: it starts when P_r falls to cut-in; on: it stops when P_r reaches cut-out.
  const double threshold = compressor_on_ ? params_.cut_out_Pa : params_.cut_in_Pa;
  g[root_] = y[slot_] - threshold;
}

EventResponse ReservoirBlock::on_roots(double t, const double* y, const int* info,
                                       EventSink& events) {
  if (info[root_] == 0) return {};
  compressor_on_ = !compressor_on_;
  events.event({RunEvent::Kind::kCompressorSwitch, t, compressor_on_, 0, y[slot_]});
  return {.restart = true, .end = std::nullopt};
}

std::optional<RunEnd> ReservoirBlock::signals(double, const double* y, const Ports&,
                                              double* out) const {
  out[signal_] = y[slot_];
  out[signal_ + 1] = compressor_on_ ? 1.0 : 0.0;
  return std::nullopt;
}

}  // namespace airsusp::sim::blocks
