#include "airsusp/sim/blocks/ecu.hpp"

#include <fmt/format.h>

#include <numbers>

namespace airsusp::sim::blocks {

using physics::kPressure;

EcuBlock::EcuBlock(std::unique_ptr<control::Controller> controller, EcuBlockSettings settings)
    : controller_(std::move(controller)),
      settings_(std::move(settings)),
      period_s_(1.0 / settings_.sample_rate_Hz),
      delayed_(static_cast<std::size_t>(settings_.delay_samples) + 1, physics::ActiveState{}) {
  noise_.seed(settings_.noise_seed);
}

void EcuBlock::connect(const ActiveCorner& corner, HeldCommand& command,
                       const SupplySource* supply) {
  corner_ = &corner;
  command_ = &command;
  supply_ = supply;
}

void EcuBlock::declare(StateLayout& layout) {
  if (!corner_ || !command_) throw std::logic_error("an ECU without its corner and valve");
  const std::string& p = settings_.prefix;
  signal_ = layout.add_signals({{prefixed(p, "filter_m"), "m"},
                                {prefixed(p, "road_mode"), "1"},
                                {prefixed(p, "m1_m"), "m"},
                                {prefixed(p, "m2_m"), "m"}});
}

void EcuBlock::on_start(double, const double* y, EventSink&) {
  std::fill(delayed_.begin(), delayed_.end(), corner_->state(y));
}

double EcuBlock::gaussian() {
  // Box–Muller on our own mapping of the 64-bit generator to (0, 1).
  auto uniform = [&] { return (static_cast<double>(noise_() >> 11) + 0.5) * 0x1.0p-53; };
  const double r = std::sqrt(-2.0 * std::log(uniform()));
  return r * std::cos(2.0 * std::numbers::pi * uniform());
}

/// One sample at t: measure, run the controller, hold its command. Ends the run when the
/// command cannot be applied; asks for a restart when what reaches the valve changes.
EventResponse EcuBlock::on_sample_time(double t, const double* y, EventSink& events) {
  const physics::ActiveState truth = corner_->state(y);
  delayed_[delay_head_] = truth;
  delay_head_ = (delay_head_ + 1) % delayed_.size();
  control::Measurement measured{t, delayed_[delay_head_]};
  // A reservoir's pressure sensor, read without delay or noise.
  measured.supply_pressure_Pa =
      supply_ ? supply_->pressure_Pa(y) : std::numeric_limits<double>::quiet_NaN();
  const double sigma[5] = {settings_.noise_position_m, settings_.noise_velocity_m_s,
                           settings_.noise_position_m, settings_.noise_velocity_m_s,
                           settings_.noise_pressure_Pa};
  for (std::size_t i = 0; i < 5; ++i) {
    if (sigma[i] > 0.0) measured.x[i] += sigma[i] * gaussian();
  }
  const control::ControlDecision decision = controller_->step(measured, period_s_);
  const double u = decision.command_V;
  EventResponse response;
  if (std::isnan(u)) {
    response.end = RunEnd{
        RunStatus::kActuatorLimit,
        fmt::format("the {} controller's command is not a number at t = {:.6f} s with P = "
                    "{:.4f} bar (its law divided by a vanishing term)",
                    controller_->name(), t, truth[kPressure] / 1e5)};
    return response;
  }
  if (!command_->drive().saturate && !(std::fabs(u) < settings_.inversion_limit_V)) {
    response.end = RunEnd{
        RunStatus::kActuatorLimit,
        fmt::format("the {} controller asked for u = {:.4g} V at t = {:.6f} s with P = {:.4f} "
                    "bar, beyond the inversion limit of {:.4g} V and with no valve saturation",
                    controller_->name(), u, t, truth[kPressure] / 1e5,
                    settings_.inversion_limit_V)};
    return response;
  }
  response.restart = command_->hold(std::isfinite(u) ? u : (u > 0 ? HUGE_VAL : -HUGE_VAL));
  if (decision.road_mode != last_decision_.road_mode) {
    events.event({RunEvent::Kind::kModeSwitch, t, false, decision.road_mode});
  }
  last_decision_ = decision;
  return response;
}

std::optional<RunEnd> EcuBlock::signals(double, const double*, const Ports&, double* out) const {
  double* s = out + signal_;
  s[0] = last_decision_.filter_m;
  s[1] = static_cast<double>(last_decision_.road_mode);
  s[2] = last_decision_.comfort_band_m1_m;
  s[3] = last_decision_.comfort_band_m2_m;
  return std::nullopt;
}

}  // namespace airsusp::sim::blocks
