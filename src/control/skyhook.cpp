#include "airsusp/control/skyhook.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "airsusp/control/controller_choice.hpp"
#include "airsusp/control/valve_inversion.hpp"

namespace airsusp::control {

using physics::kBodyPosition;
using physics::kBodyVelocity;
using physics::kPressure;
using physics::kWheelPosition;
using physics::kWheelVelocity;

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("SkyhookParams: " + what);
}

}  // namespace

SkyhookController::SkyhookController(const physics::ActivePlantParams& model,
                                     const SkyhookParams& params, double levelling_time_s)
    : model_(model),
      params_(params),
      plant_(model),
      static_pressure_Pa_(physics::static_pressure_Pa(model)),
      static_force_N_((static_pressure_Pa_ - model.gas.atmospheric_pressure_Pa) *
                      physics::static_area_m2(model)),
      min_reference_Pa_(std::max(model.gas.atmospheric_pressure_Pa, model.spring.min_pressure_Pa) +
                        params.pressure_margin_Pa),
      max_reference_Pa_(std::min(model.valve.supply_pressure_Pa, model.spring.max_pressure_Pa) -
                        params.pressure_margin_Pa),
      load_(levelling_gain_Pa_m_s(model, levelling_time_s)) {
  require(levelling_time_s > 0.0,
          "levelling_time_s = " + std::to_string(levelling_time_s) + " s must be > 0");
  require(std::isfinite(params.sky_damping_N_s_m) && params.sky_damping_N_s_m >= 0.0,
          "sky_damping_N_s_m = " + std::to_string(params.sky_damping_N_s_m) +
              " must be finite and >= 0 N s/m");
  require(std::isfinite(params.pressure_loop_1_s) && params.pressure_loop_1_s > 0.0,
          "pressure_loop_1_s = " + std::to_string(params.pressure_loop_1_s) +
              " must be finite and > 0 1/s");
  require(std::isfinite(params.max_command_V) && params.max_command_V > 0.0,
          "max_command_V = " + std::to_string(params.max_command_V) + " must be finite and > 0 V");
  require(std::isfinite(params.pressure_margin_Pa) && params.pressure_margin_Pa >= 0.0,
          "pressure_margin_Pa = " + std::to_string(params.pressure_margin_Pa) +
              " must be finite and >= 0 Pa");
  require(min_reference_Pa_ < static_pressure_Pa_ && static_pressure_Pa_ < max_reference_Pa_,
          "pressure_margin_Pa = " + std::to_string(params.pressure_margin_Pa) +
              " Pa leaves a reference range [" + std::to_string(min_reference_Pa_) + ", " +
              std::to_string(max_reference_Pa_) + "] Pa that does not hold the static pressure " +
              std::to_string(static_pressure_Pa_) + " Pa");
}

SkyhookOutput SkyhookController::evaluate(const physics::ActiveState& x) const noexcept {
  return evaluate(x, static_pressure_Pa_);
}

SkyhookOutput SkyhookController::evaluate(const physics::ActiveState& x,
                                          double static_pressure_Pa) const noexcept {
  const double patm = model_.gas.atmospheric_pressure_Pa;
  const double zeta = x[kBodyPosition] - x[kWheelPosition];
  const double zeta_rate = x[kBodyVelocity] - x[kWheelVelocity];
  const double pressure = x[kPressure];
  // The spring at this travel: area A(ζ) and its slope, volume V(ζ) and its slope dV/dζ
  // (A, 0, V0 + A ζ and A for the thesis' constant-area spring).
  const physics::TabulatedAirSpring* table = model_.spring_table.get();
  const double area = table ? table->effective_area_m2(zeta) : model_.spring.effective_area_m2;
  const double area_slope = table ? table->effective_area_slope_m2_m(zeta) : 0.0;
  const double volume = plant_.volume_m3(zeta);
  const double volume_slope = table ? table->volume_slope_m3_m(zeta) : area;

  SkyhookOutput out;
  // (1), (2): the pressure whose actuator force is the skyhook force. With a table the
  // actuator force is (P − Patm) A(ζ) − (P0 − Patm) A(0), so P_ref − Patm = n / A(ζ) with
  // n = (P0 − Patm) A(0) + F_sky; with a constant area this is P0 + F_sky / A.
  out.sky_force_N = -params_.sky_damping_N_s_m * x[kBodyVelocity];
  // The pressure force that carries the body at rest, as learned: (P0' − Patm) A(0).
  const double static_force = static_force_N_ + (static_pressure_Pa - static_pressure_Pa_) *
                                                    physics::static_area_m2(model_);
  const double wanted = patm + (static_force + out.sky_force_N) / area;
  out.reference_pressure_Pa = std::clamp(wanted, min_reference_Pa_, max_reference_Pa_);
  out.reference_limited = out.reference_pressure_Pa != wanted;

  // (3): first-order tracking, plus Ṗ_ref = Ḟ_sky / A − (P_ref − Patm) A' ζ' / A with
  // Ḟ_sky = −c_sky x2' and x2' the nominal model's body acceleration without a body force.
  double reference_rate = 0.0;
  if (params_.reference_rate_feedforward && !out.reference_limited) {
    // The design's car displaced by the learned load: its pressure shifted by P0' − P0.
    physics::ActiveState shifted = x;
    shifted[kPressure] -= static_pressure_Pa - static_pressure_Pa_;
    const double body_accel = plant_.suspension_force_N(shifted) / model_.car.sprung_mass_kg;
    reference_rate = (-params_.sky_damping_N_s_m * body_accel -
                      (out.reference_pressure_Pa - patm) * area_slope * zeta_rate) /
                     area;
  }
  out.pressure_rate_demand_Pa_s =
      -params_.pressure_loop_1_s * (pressure - out.reference_pressure_Pa) + reference_rate;

  // (4): the flow that gives that rate with the volume change fed forward.
  out.mass_flow_demand_kg_s = mass_flow_for_pressure_rate(
      model_.gas, volume_slope, volume, pressure, out.pressure_rate_demand_Pa_s, zeta_rate);

  const InvertedCommand inverted =
      invert_valve(model_.valve, model_.gas, out.mass_flow_demand_kg_s, pressure);
  out.feasible = inverted.feasible && std::isfinite(inverted.command_V);
  if (!out.feasible) {
    // No opening gives the flow; an open valve would move air the wrong way or not at all.
    out.command_V = 0.0;
    out.saturated = true;
    return out;
  }
  out.command_V = clip_command(inverted.command_V, params_.max_command_V);
  out.saturated = out.command_V != inverted.command_V;
  return out;
}

ControlDecision SkyhookController::step(const Measurement& measured, double dt_s) {
  follow_supply_pressure(model_.valve, measured);
  const SkyhookOutput out = evaluate(measured.x, load_.value(measured.x[kPressure]));
  load_.advance(measured.x[kBodyPosition] - measured.x[kWheelPosition], dt_s);
  ControlDecision decision;
  decision.command_V = out.command_V;
  decision.desired_mass_flow_kg_s = out.mass_flow_demand_kg_s;
  decision.saturated = out.saturated;
  return decision;
}

ControllerEntry skyhook_entry() {
  using P = SkyhookParams;
  ControllerEntry e;
  e.name = "skyhook";
  e.description = "force-tracking skyhook, clipped (docs/controllers.md)";
  e.defaults = P{};
  e.parameters = {
      parameter<P>("sky_damping_N_s_m", "N s/m", "c_sky of F = -c_sky x2",
                   ParameterRange::non_negative(), &P::sky_damping_N_s_m),
      parameter<P>("pressure_loop_1_s", "1/s", "bandwidth of the pressure-tracking loop",
                   ParameterRange::positive(), &P::pressure_loop_1_s),
      parameter<P>("pressure_margin_bar", "bar", "margin from both ends of the pressure range",
                   ParameterRange::non_negative(), &P::pressure_margin_Pa, 1e5),
      parameter<P>("max_command_V", "V", "the command is clipped to +-this",
                   ParameterRange::positive(), &P::max_command_V),
  };
  e.make = [](const DesignModel& design, const ControllerChoice& choice, const BacksteppingGains&,
              const RoadAdaptationParams&) -> std::unique_ptr<Controller> {
    return std::make_unique<SkyhookController>(design.plant, choice.params<P>(),
                                               choice.levelling_time_s);
  };
  return e;
}

}  // namespace airsusp::control
