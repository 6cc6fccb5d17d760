#include "airsusp/control/limited_backstepping.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "airsusp/control/controller_choice.hpp"
#include "airsusp/control/valve_inversion.hpp"
#include "airsusp/physics/air_spring.hpp"
#include "airsusp/physics/valve.hpp"

namespace airsusp::control {

using physics::kBodyPosition;
using physics::kBodyVelocity;
using physics::kPressure;
using physics::kWheelPosition;
using physics::kWheelVelocity;

namespace {

void require_positive(double value, const char* name, const char* unit) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw std::invalid_argument(std::string("LimitedBacksteppingParams.") + name + " = " +
                                std::to_string(value) + " " + unit + " must be finite and > 0");
  }
}

/// x(dt) of ẋ = −a x + b with a > 0 and b held: x e^{−a dt} + b (1 − e^{−a dt}) / a.
double exponential_step(double x, double a, double b, double dt) {
  const double decay = std::exp(-a * dt);
  return x * decay + b * (-std::expm1(-a * dt)) / a;
}

}  // namespace

LimitedBacksteppingController::LimitedBacksteppingController(
    const physics::ActivePlantParams& model, const LimitedBacksteppingParams& params,
    double sample_rate_Hz, double levelling_time_s)
    : model_(model),
      params_(params),
      sample_rate_Hz_(sample_rate_Hz),
      static_pressure_Pa_(physics::static_pressure_Pa(model)),
      gas_factor_(model.gas.polytropic_exponent * model.gas.gas_constant_J_kgK *
                  model.gas.temperature_K),
      load_(levelling_gain_Pa_m_s(model, levelling_time_s)),
      road_(params.road) {
  if (!(levelling_time_s > 0.0)) {
    throw std::invalid_argument("LimitedBacksteppingController: levelling_time_s = " +
                                std::to_string(levelling_time_s) + " s must be > 0");
  }
  require_positive(params.c1_1_s, "c1_1_s", "1/s");
  require_positive(params.c2_1_s, "c2_1_s", "1/s");
  require_positive(params.c3_1_s, "c3_1_s", "1/s");
  require_positive(params.lambda1_1_s2, "lambda1_1_s2", "1/s^2");
  require_positive(params.lambda3_1_s2, "lambda3_1_s2", "1/s^2");
  require_positive(params.epsilon0_1_s, "epsilon0_1_s", "1/s");
  if (!(std::isfinite(params.kappa1_1_s) && params.kappa1_1_s >= 0.0)) {
    throw std::invalid_argument("LimitedBacksteppingParams.kappa1_1_s = " +
                                std::to_string(params.kappa1_1_s) + " 1/s must be finite and >= 0");
  }
  require_positive(params.road.smooth.m1_m, "road.smooth.m1_m", "m");
  require_positive(params.road.smooth.m2_m, "road.smooth.m2_m", "m");
  require_positive(params.road.rough.m1_m, "road.rough.m1_m", "m");
  require_positive(params.road.rough.m2_m, "road.rough.m2_m", "m");
  require_positive(params.filter_natural_frequency_rad_s, "filter_natural_frequency_rad_s",
                   "rad/s");
  require_positive(params.max_command_V, "max_command_V", "V");
  require_positive(params.min_volume_fraction, "min_volume_fraction", "-");
  const double patm = model.gas.atmospheric_pressure_Pa;
  const double ps = model.valve.supply_pressure_Pa;
  if (!(params.min_desired_pressure_Pa > patm &&
        params.min_desired_pressure_Pa < static_pressure_Pa_ &&
        params.max_desired_pressure_Pa > static_pressure_Pa_ &&
        params.max_desired_pressure_Pa < ps)) {
    throw std::invalid_argument(
        "LimitedBacksteppingParams: the desired pressure band [" +
        std::to_string(params.min_desired_pressure_Pa) + ", " +
        std::to_string(params.max_desired_pressure_Pa) +
        "] Pa must satisfy Patm < min < P0 < max < Ps with Patm = " + std::to_string(patm) +
        " Pa, P0 = " + std::to_string(static_pressure_Pa_) + " Pa, Ps = " + std::to_string(ps) +
        " Pa");
  }
  if (!(std::isfinite(sample_rate_Hz) && sample_rate_Hz > 0.0)) {
    throw std::invalid_argument("LimitedBacksteppingController: sample_rate_Hz = " +
                                std::to_string(sample_rate_Hz) + " Hz must be finite and > 0");
  }
}

void LimitedBacksteppingController::reset() {
  state_ = LimitedBacksteppingState{};
  road_.reset();
  load_.reset();
  last_ = LimitedBacksteppingOutput{};
}

void LimitedBacksteppingController::get_state(double* out) const {
  out[0] = state_.filter_m;
  out[1] = state_.force_command_N;
  out[2] = state_.force_command_rate_N_s;
  out[3] = state_.xi1_m;
  out[4] = state_.xi2_m_s;
  out[5] = state_.xi3_N;
  out[6] = load_.estimate_Pa();
}

void LimitedBacksteppingController::set_state(const double* in) {
  state_.filter_m = in[0];
  state_.force_command_N = in[1];
  state_.force_command_rate_N_s = in[2];
  state_.xi1_m = in[3];
  state_.xi2_m_s = in[4];
  state_.xi3_N = in[5];
  load_.set_estimate_Pa(in[6]);
}

void LimitedBacksteppingController::state_scales(double* out) const {
  const double scales[7] = {1e-2, 1e2, 1e3, 1e-2, 1e-1, 1e2, 1e4};
  for (int i = 0; i < 7; ++i) out[i] = scales[i];
}

double LimitedBacksteppingController::lyapunov_decay_rate_1_s() const noexcept {
  return 2.0 * std::min({params_.c1_1_s + params_.epsilon0_1_s, params_.c2_1_s, params_.c3_1_s});
}

ValveForceRateCapacity LimitedBacksteppingController::capacity(double travel_m,
                                                               double pressure_Pa) const noexcept {
  const double area = model_.spring.effective_area_m2;
  const double volume = std::max(physics::air_spring_volume_m3(model_.spring, travel_m),
                                 params_.min_volume_fraction * model_.spring.static_volume_m3);
  const double to_force_rate = gas_factor_ * area / volume;
  const double limit = params_.max_command_V;
  ValveForceRateCapacity out;
  out.charging_N_s = std::max(
      0.0,
      to_force_rate * physics::valve_mass_flow_kg_s(model_.valve, model_.gas, limit, pressure_Pa));
  out.venting_N_s =
      std::max(0.0, -to_force_rate * physics::valve_mass_flow_kg_s(model_.valve, model_.gas, -limit,
                                                                   pressure_Pa));
  return out;
}

LimitedBacksteppingOutput LimitedBacksteppingController::evaluate(
    const physics::ActiveState& x, const LimitedBacksteppingState& s,
    const ComfortBand& band) const noexcept {
  return evaluate(x, s, band, static_pressure_Pa_);
}

LimitedBacksteppingOutput LimitedBacksteppingController::evaluate(
    const physics::ActiveState& x, const LimitedBacksteppingState& s, const ComfortBand& band,
    double static_pressure_Pa) const noexcept {
  const double mb = model_.car.sprung_mass_kg;
  const double ka = model_.spring.stiffness_N_m;
  const double ca = model_.car.damping_N_s_m;
  const double area = model_.spring.effective_area_m2;
  const double c1 = params_.c1_1_s;
  const double c2 = params_.c2_1_s;
  const double c3 = params_.c3_1_s;
  const double lambda1 = params_.lambda1_1_s2;
  const double lambda3 = params_.lambda3_1_s2;
  const double pressure = x[kPressure];

  LimitedBacksteppingOutput out;
  const double zeta = x[kBodyPosition] - x[kWheelPosition];
  const double zeta_rate = x[kBodyVelocity] - x[kWheelVelocity];
  const double x2 = x[kBodyVelocity];
  out.travel_m = zeta;
  out.travel_rate_m_s = zeta_rate;

  // ρ(ζ) = ε0 + κ1 φ_m(ζ) and ρ_ζ = κ1 φ_m'(ζ) [4.4, 4.5].
  const TravelWeight weight = travel_weight(band, zeta);
  const double rho = params_.epsilon0_1_s + params_.kappa1_1_s * weight.value;
  const double rho_zeta = params_.kappa1_1_s * weight.first;
  out.rho_1_s = rho;
  out.rho_travel_1_ms = rho_zeta;

  // Step 1: the body against the filtered wheel.
  const double e1 = x[kBodyPosition] - s.filter_m;
  const double e1_rate = x2 + rho * (zeta - e1);
  const double alpha1 = -c1 * e1 - rho * zeta;
  const double alpha1_rate = -c1 * e1_rate - (rho_zeta * zeta + rho) * zeta_rate;
  const double e2 = x2 - alpha1;
  const double v1 = e1 - s.xi1_m;
  const double v2 = e2 - s.xi2_m_s;

  // Step 2: the desired force, limited to the pressure band; the command filter takes it.
  const double alpha2 = ka * zeta + ca * zeta_rate + mb * (alpha1_rate - c2 * e2 - lambda1 * v1);
  const double min_force =
      std::min(area * (params_.min_desired_pressure_Pa - static_pressure_Pa), 0.0);
  const double max_force =
      std::max(area * (params_.max_desired_pressure_Pa - static_pressure_Pa), 0.0);
  const double limited_alpha2 = std::clamp(alpha2, min_force, max_force);
  const double force = area * (pressure - static_pressure_Pa);
  const double e3 = force - s.force_command_N;
  const double v3 = e3 - s.xi3_N;

  // Step 3: the force rate to plan, F' = w − w_c with w the valve's share.
  const double volume = std::max(physics::air_spring_volume_m3(model_.spring, zeta),
                                 params_.min_volume_fraction * model_.spring.static_volume_m3);
  const double to_force_rate = gas_factor_ * area / volume;  // w = to_force_rate · ṁ
  const double compression =
      model_.gas.polytropic_exponent * pressure * area * area * zeta_rate / volume;
  const double demand = compression + s.force_command_rate_N_s - c3 * e3 - lambda3 * mb * v2;
  const double mass_flow_demand = demand / to_force_rate;

  // The command: the inversion [4.21], limited to ±umax. Where the path the demand's sign
  // picks carries air the wrong way (charging with P > Ps, venting with P < Patm), hold.
  double command = 0.0;
  double unlimited = 0.0;
  bool saturated = false;
  if (mass_flow_demand != 0.0) {
    const InvertedCommand inverted =
        invert_valve(model_.valve, model_.gas, mass_flow_demand, pressure);
    unlimited = inverted.command_V;
    const double sign = mass_flow_demand > 0.0 ? 1.0 : -1.0;
    if (inverted.feasible) {
      command = clip_command(unlimited, params_.max_command_V);
      saturated = std::fabs(unlimited) > params_.max_command_V;
    } else {
      saturated = true;
      const physics::ValvePath path = physics::valve_path(model_.valve, model_.gas, sign, pressure);
      command = path.direction == sign ? sign * params_.max_command_V : 0.0;
    }
  }
  const double mass_flow =
      physics::valve_mass_flow_kg_s(model_.valve, model_.gas, command, pressure);
  const double valve_rate = to_force_rate * mass_flow;

  // Rates of the law's state.
  const double omega = params_.filter_natural_frequency_rad_s;
  const double filter_gap = s.force_command_N - alpha2;  // Δ3 = F^c − α2
  const double valve_gap = valve_rate - demand;          // Δw = w − w_des
  LimitedBacksteppingState& rate = out.state_rate;
  rate.filter_m = -rho * (s.filter_m - x[kWheelPosition]);
  rate.force_command_N = s.force_command_rate_N_s;
  rate.force_command_rate_N_s =
      omega * omega * (limited_alpha2 - s.force_command_N) - 2.0 * omega * s.force_command_rate_N_s;
  rate.xi1_m = -(c1 + rho) * s.xi1_m + s.xi2_m_s;
  rate.xi2_m_s = -c2 * s.xi2_m_s + (s.xi3_N + filter_gap) / mb;
  rate.xi3_N = -c3 * s.xi3_N + valve_gap;

  out.command_V = command;
  out.unlimited_command_V = unlimited;
  out.saturated = saturated;
  out.e1_m = e1;
  out.e1_rate_m_s = e1_rate;
  out.alpha1_m_s = alpha1;
  out.alpha1_rate_m_s2 = alpha1_rate;
  out.e2_m_s = e2;
  out.alpha2_N = alpha2;
  out.limited_alpha2_N = limited_alpha2;
  out.force_N = force;
  out.e3_N = e3;
  out.v1_m = v1;
  out.v2_m_s = v2;
  out.v3_N = v3;
  out.compression_force_rate_N_s = compression;
  out.force_rate_demand_N_s = demand;
  out.valve_force_rate_N_s = valve_rate;
  out.mass_flow_demand_kg_s = mass_flow_demand;
  out.mass_flow_kg_s = mass_flow;
  out.capacity = capacity(zeta, pressure);
  const double force_weight = 1.0 / (lambda3 * mb * mb);
  out.lyapunov_m2_s2 = 0.5 * (lambda1 * v1 * v1 + v2 * v2 + force_weight * v3 * v3);
  out.lyapunov_rate_m2_s3 =
      -lambda1 * (c1 + rho) * v1 * v1 - c2 * v2 * v2 - c3 * force_weight * v3 * v3;
  return out;
}

ControlDecision LimitedBacksteppingController::step(const Measurement& measured, double dt_s) {
  const physics::ActiveState& x = measured.x;
  follow_supply_pressure(model_.valve, measured);
  const double zeta = x[kBodyPosition] - x[kWheelPosition];
  road_.update(zeta, measured.t_s);
  const ComfortBand& band = road_.band();
  last_ = evaluate(x, state_, band, load_.value(x[kPressure]));
  const LimitedBacksteppingOutput& out = last_;

  // Advance the law's state over dt with x, u and the filter input held.
  LimitedBacksteppingState next = state_;
  const double dt = dt_s > 0.0 ? dt_s : 0.0;
  // x̄3' = −ρ (x̄3 − x3): exact decay.
  next.filter_m =
      x[kWheelPosition] + (state_.filter_m - x[kWheelPosition]) * std::exp(-out.rho_1_s * dt);
  // Critically damped filter q̈ + 2ω q̇ + ω² q = ω² α2_lim, exact for α2_lim held:
  // δ = q − α2_lim, δ(t) = e^{−ωt} (δ0 + (q̇0 + ω δ0) t), q̇(t) = e^{−ωt} (q̇0 − ω (q̇0 + ω δ0) t).
  const double omega = params_.filter_natural_frequency_rad_s;
  const double delta0 = state_.force_command_N - out.limited_alpha2_N;
  const double q_rate0 = state_.force_command_rate_N_s;
  const double decay = std::exp(-omega * dt);
  const double growth = (q_rate0 + omega * delta0) * dt;
  next.force_command_N = out.limited_alpha2_N + decay * (delta0 + growth);
  next.force_command_rate_N_s = decay * (q_rate0 - omega * growth);
  // Compensation, the cascade ξ3 → ξ2 → ξ1 with each input averaged over the sample.
  const double mb = model_.car.sprung_mass_kg;
  next.xi3_N = exponential_step(state_.xi3_N, params_.c3_1_s,
                                out.valve_force_rate_N_s - out.force_rate_demand_N_s, dt);
  const double filter_gap = 0.5 * (state_.force_command_N + next.force_command_N) - out.alpha2_N;
  next.xi2_m_s = exponential_step(state_.xi2_m_s, params_.c2_1_s,
                                  (0.5 * (state_.xi3_N + next.xi3_N) + filter_gap) / mb, dt);
  next.xi1_m = exponential_step(state_.xi1_m, params_.c1_1_s + out.rho_1_s,
                                0.5 * (state_.xi2_m_s + next.xi2_m_s), dt);
  state_ = next;
  load_.advance(zeta, dt);

  ControlDecision decision;
  decision.command_V = out.command_V;
  decision.desired_mass_flow_kg_s = out.mass_flow_demand_kg_s;
  decision.saturated = out.saturated;
  decision.road_mode = static_cast<int>(road_.mode());
  decision.comfort_band_m1_m = band.m1_m;
  return decision;
}

ControllerEntry limited_backstepping_entry() {
  using P = LimitedBacksteppingParams;
  const ParameterRange positive = ParameterRange::positive();
  ControllerEntry e;
  e.name = "limited_backstepping";
  e.description = "command-limited backstepping (docs/controllers.md)";
  e.defaults = P{};
  e.parameters = {
      parameter<P>("c1_1_s", "1/s", "rate of the body-position error", positive, &P::c1_1_s),
      parameter<P>("c2_1_s", "1/s", "rate of the body-velocity error", positive, &P::c2_1_s),
      parameter<P>("c3_1_s", "1/s", "rate of the force error", positive, &P::c3_1_s),
      parameter<P>("lambda1_1_s2", "1/s^2", "weight of the position error", positive,
                   &P::lambda1_1_s2),
      parameter<P>("lambda3_1_s2", "1/s^2", "weight of the force error", positive,
                   &P::lambda3_1_s2),
      parameter<P>("kappa1_1_s", "1/s", "gain of phi_m on the filter rate",
                   ParameterRange::non_negative(), &P::kappa1_1_s),
      parameter<P>("filter_natural_frequency_rad_s", "rad/s",
                   "command filter of the virtual control", positive,
                   &P::filter_natural_frequency_rad_s),
      parameter<P>("min_desired_pressure_bar", "bar", "lowest pressure the law plans for", positive,
                   &P::min_desired_pressure_Pa, 1e5),
      parameter<P>("max_desired_pressure_bar", "bar", "highest pressure the law plans for",
                   positive, &P::max_desired_pressure_Pa, 1e5),
      parameter<P>("max_command_V", "V", "the law keeps |u| within this", positive,
                   &P::max_command_V),
  };
  e.make = [](const DesignModel& design, const ControllerChoice& choice, const BacksteppingGains&,
              const RoadAdaptationParams&) -> std::unique_ptr<Controller> {
    return std::make_unique<LimitedBacksteppingController>(
        design.plant, choice.params<P>(), design.sample_rate_Hz, choice.levelling_time_s);
  };
  return e;
}

}  // namespace airsusp::control
