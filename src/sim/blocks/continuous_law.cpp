#include "airsusp/sim/blocks/continuous_law.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace airsusp::sim::blocks {

using physics::kPressure;

namespace {

enum LawRoot : int { kRootAdaptation = 0, kRootInversion = 1 };
enum LawSignal : int {
  kCommand = 0,  // u_V, valve_V, u_request_V
  kValve = 1,
  kRequest = 2,
  kFilter = 3,  // filter_m, road_mode, m1_m, m2_m
  kMode = 4,
  kM1 = 5,
  kM2 = 6,
};

}  // namespace

ContinuousLaw::ContinuousLaw(const physics::ActivePlantParams& design,
                             const control::BacksteppingGains& gains,
                             const control::RoadAdaptationParams& adaptation,
                             ContinuousLawSettings settings)
    : law_(design, gains), adaptation_(adaptation), settings_(std::move(settings)) {}

void ContinuousLaw::connect(const ActiveCorner& corner, const SupplySource* supply) {
  corner_ = &corner;
  supply_ = supply;
}

void ContinuousLaw::declare(StateLayout& layout) {
  if (!corner_) throw std::logic_error("a continuous law without its corner");
  const std::string& p = settings_.prefix;
  slot_ = layout.add_slots({{prefixed(p, "filter_m"), "m", settings_.filter_abs_tol_m}});
  std::vector<std::string> roots = {prefixed(p, "road_adaptation")};
  if (!settings_.drive.saturate) roots.push_back(prefixed(p, "valve_inversion"));
  root_ = layout.add_roots(std::move(roots));
  command_port_ = layout.add_port(prefixed(p, "command_V"));
  filter_rate_port_ = layout.add_port(prefixed(p, "filter_rate_m_s"));
  request_port_ = layout.add_port(prefixed(p, "request_V"));
  demand_port_ = layout.add_port(prefixed(p, "command_magnitude_V"));
  signal_ = layout.add_signals({{prefixed(p, "u_V"), "V"},
                                {prefixed(p, "valve_V"), "V"},
                                {prefixed(p, "u_request_V"), "V"},
                                {prefixed(p, "filter_m"), "m"},
                                {prefixed(p, "road_mode"), "1"},
                                {prefixed(p, "m1_m"), "m"},
                                {prefixed(p, "m2_m"), "m"}});
}

std::vector<const Block*> ContinuousLaw::reads() const {
  if (supply_) return {supply_};
  return {};
}

control::BacksteppingOutput ContinuousLaw::law_at(const double* y) const {
  const double supply = supply_ ? supply_->pressure_Pa(y) : std::numeric_limits<double>::quiet_NaN();
  return law_.evaluate(corner_->state(y), y[slot_], adaptation_.band(), supply);
}

double ContinuousLaw::driven_command(const control::BacksteppingOutput& law) const {
  const physics::SpoolParams& drive = settings_.drive;
  if (!law.feasible || !std::isfinite(law.command_V)) {
    if (!drive.saturate) return std::numeric_limits<double>::quiet_NaN();
    return physics::effective_command_V(drive, law.command_V > 0 ? HUGE_VAL : -HUGE_VAL);
  }
  return physics::effective_command_V(drive, law.command_V);
}

int ContinuousLaw::outputs(double /*t*/, const double* y, Ports& ports, bool /*gradients*/) const {
  const double supply = supply_ ? ports[supply_->pressure_port()].value
                                : std::numeric_limits<double>::quiet_NaN();
  // The law once, for its command, its filter's rate and its roots.
  const control::BacksteppingOutput law =
      law_.evaluate(corner_->state(y), y[slot_], adaptation_.band(), supply);
  ports[command_port_].set(driven_command(law));
  ports[filter_rate_port_].set(law.filter_rate_m_s);
  ports[request_port_].set(law.feasible ? law.command_V : (law.command_V > 0 ? HUGE_VAL : -HUGE_VAL));
  ports[demand_port_].set(law.feasible ? std::fabs(law.command_V) : HUGE_VAL);
  return 0;
}

int ContinuousLaw::derivatives(double, const double*, const Ports& ports, double* ydot) const {
  ydot[slot_] = ports[filter_rate_port_].value;
  return 0;
}

void ContinuousLaw::roots(double, const double* y, const Ports& ports, double* g) const {
  g[root_ + kRootAdaptation] = adaptation_.threshold_function(corner_->travel_m(y));
  // Unlimited, the law's command runs away where its flow has no pressure drop.
  if (!settings_.drive.saturate) {
    g[root_ + kRootInversion] = settings_.inversion_limit_V - ports[demand_port_].value;
  }
}

void ContinuousLaw::root_directions(int* directions) const {
  directions[root_ + kRootAdaptation] = adaptation_.threshold_direction();
  if (!settings_.drive.saturate) directions[root_ + kRootInversion] = -1;
}

EventResponse ContinuousLaw::on_roots(double t, const double* y, const int* info,
                                      EventSink& events) {
  const int* mine = info + root_;
  EventResponse response;
  if (!settings_.drive.saturate && mine[kRootInversion] != 0) {
    response.end = RunEnd{RunStatus::kActuatorLimit, inversion_reason(t, y)};
    return response;
  }
  if (mine[kRootAdaptation] != 0 && adaptation_.on_threshold_crossed(corner_->travel_m(y), t)) {
    events.event({RunEvent::Kind::kModeSwitch, t, false, static_cast<int>(adaptation_.mode())});
    response.restart = true;
  }
  return response;
}

void ContinuousLaw::on_deadline(double t, const double* y, EventSink& events) {
  if (adaptation_.on_deadline(corner_->travel_m(y), t)) {
    events.event({RunEvent::Kind::kModeSwitch, t, false, static_cast<int>(adaptation_.mode())});
  }
}

std::optional<RunEnd> ContinuousLaw::signals(double t, const double* y, const Ports& ports,
                                             double* out) const {
  const double valve = ports[command_port_].value;
  if (!std::isfinite(valve)) return RunEnd{RunStatus::kActuatorLimit, inversion_reason(t, y)};
  // The law's request, what the valve driver passes on (saturated, dead band), and the
  // opening it reaches (the driver's output: no spool in continuous time).
  const double request = ports[request_port_].value;
  const double driven = physics::effective_command_V(settings_.drive, request);
  const double cap = settings_.inversion_limit_V;
  double* s = out + signal_;
  s[kCommand] = std::isfinite(driven) ? driven : valve;
  s[kValve] = valve;
  s[kRequest] = std::clamp(request, -cap, cap);
  s[kFilter] = y[slot_];
  s[kMode] = static_cast<double>(static_cast<int>(adaptation_.mode()));
  s[kM1] = adaptation_.band().m1_m;
  s[kM2] = adaptation_.band().m2_m;
  return std::nullopt;
}

std::string ContinuousLaw::inversion_reason(double t, const double* y) const {
  const physics::ActiveState x = corner_->state(y);
  const control::BacksteppingOutput law = law_at(y);
  const bool charging = law.mass_flow_demand_kg_s > 0.0;
  const double p_bar = x[kPressure] / 1e5;
  const auto& plant = corner_->plant().params();
  const double supply_Pa = supply_ ? supply_->pressure_Pa(y) : plant.valve.supply_pressure_Pa;
  const double other_bar = charging ? supply_Pa / 1e5 : plant.gas.atmospheric_pressure_Pa / 1e5;
  const double travel = corner_->travel_m(y);
  if (!std::isfinite(law.mass_flow_demand_kg_s)) {
    // NaN is neither charging nor venting: say what the law could not compute.
    return fmt::format(
        "valve inversion singular at t = {:.6f} s: the control law's mass-flow demand is not "
        "finite (it divides by a vanishing term) with the spring at {:.4f} bar and travel "
        "{:.4f} m",
        t, p_bar, travel);
  }
  return fmt::format(
      "valve inversion singular at t = {:.6f} s: {} needs {:.4g} g/s but the spring is at "
      "{:.4f} bar against {} {:.4g} bar, so |u| reached the limit of {:.4g} V",
      t, charging ? "charging" : "venting", std::fabs(law.mass_flow_demand_kg_s) * 1e3, p_bar,
      charging ? "a supply of" : "an atmosphere of", other_bar, settings_.inversion_limit_V);
}

}  // namespace airsusp::sim::blocks
