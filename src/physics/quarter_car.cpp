#include "airsusp/physics/quarter_car.hpp"

#include <cmath>

namespace airsusp::physics {

namespace {

/// The valve with the inputs' supply pressure, where they give one.
ValveParams valve_at_supply(const ValveParams& valve, const PlantInputs& in) {
  ValveParams v = valve;
  v.supply_pressure_Pa = in.supply_pressure_Pa;
  return v;
}

}  // namespace

ActivePlant::ActivePlant(const ActivePlantParams& params)
    : params_(params),
      static_pressure_Pa_(static_pressure_Pa(params)),
      static_wheel_load_N_(static_wheel_load_N(params.car)) {
  if (params_.spring_table) {
    static_table_force_N_ = (static_pressure_Pa_ - params_.gas.atmospheric_pressure_Pa) *
                            params_.spring_table->effective_area_m2(0.0);
  }
}

double ActivePlant::volume_m3(double travel_m) const {
  return params_.spring_table ? params_.spring_table->volume_m3(travel_m)
                              : air_spring_volume_m3(params_.spring, travel_m);
}

AirSpringGeometry ActivePlant::spring_geometry(double travel_m) const {
  return params_.spring_table ? params_.spring_table->geometry(travel_m)
                              : air_spring_geometry(params_.spring, travel_m);
}

double ActivePlant::suspension_force_N(const ActiveState& x) const {
  const double travel = x[kBodyPosition] - x[kWheelPosition];
  return suspension_force_N(x, spring_geometry(travel));
}

double ActivePlant::suspension_force_N(const ActiveState& x, const AirSpringGeometry& g) const {
  const double travel = x[kBodyPosition] - x[kWheelPosition];
  const double travel_rate = x[kBodyVelocity] - x[kWheelVelocity];
  double force = -params_.spring.stiffness_N_m * travel - params_.car.damping_N_s_m * travel_rate;
  if (params_.spring_table) {
    const double patm = params_.gas.atmospheric_pressure_Pa;
    force += (x[kPressure] - patm) * g.area_m2 - static_table_force_N_;
  } else {
    force += params_.spring.effective_area_m2 * (x[kPressure] - static_pressure_Pa_);
  }
  if (params_.bump_stops) force += bump_stop_force_N(*params_.bump_stops, travel, travel_rate);
  return force;
}

ActiveState ActivePlant::derivatives(const ActiveState& x, double command_V,
                                     const PlantInputs& in) const {
  return derivatives(x, command_V, in, spring_geometry(x[kBodyPosition] - x[kWheelPosition]));
}

ActiveState ActivePlant::derivatives(const ActiveState& x, double command_V, const PlantInputs& in,
                                     const AirSpringGeometry& g) const {
  const auto& car = params_.car;
  const auto& gas = params_.gas;
  const double travel_rate = x[kBodyVelocity] - x[kWheelVelocity];
  const double suspension = suspension_force_N(x, g);
  const double tyre = this->tyre(x, in.road_m).dynamic_load_N;
  const double mass_flow = mass_flow_kg_s(x, command_V, in);
  // [3.7] with V' = dV/dζ (A for the constant area): P' = (k R T ṁ − k P V' ζ') / V.
  const double k = gas.polytropic_exponent;
  const double pressure_rate = (k * gas.gas_constant_J_kgK * gas.temperature_K * mass_flow -
                                k * x[kPressure] * g.volume_slope_m3_m * travel_rate) /
                               g.volume_m3;
  return {
      x[kBodyVelocity],  (suspension + in.body_force_N) / car.sprung_mass_kg,
      x[kWheelVelocity], (-suspension + tyre) / car.unsprung_mass_kg,
      pressure_rate,
  };
}

double ActivePlant::mass_flow_kg_s(const ActiveState& x, double command_V,
                                   const PlantInputs& in) const {
  if (std::isnan(in.supply_pressure_Pa)) {
    return valve_mass_flow_kg_s(params_.valve, params_.gas, command_V, x[kPressure]);
  }
  return valve_mass_flow_kg_s(valve_at_supply(params_.valve, in), params_.gas, command_V,
                              x[kPressure]);
}

ValveFlowDerivatives ActivePlant::mass_flow_derivatives(const ActiveState& x, double command_V,
                                                        const PlantInputs& in) const {
  if (std::isnan(in.supply_pressure_Pa)) {
    return valve_mass_flow_derivatives(params_.valve, params_.gas, command_V, x[kPressure]);
  }
  return valve_mass_flow_derivatives(valve_at_supply(params_.valve, in), params_.gas, command_V,
                                     x[kPressure]);
}

ActivePlantJacobian ActivePlant::jacobian(const ActiveState& x, double command_V,
                                          const PlantInputs& in) const {
  const auto& car = params_.car;
  const auto& gas = params_.gas;
  const double travel = x[kBodyPosition] - x[kWheelPosition];
  const double travel_rate = x[kBodyVelocity] - x[kWheelVelocity];
  const double pressure = x[kPressure];
  const AirSpringGeometry g = spring_geometry(travel);

  // Partials of the suspension force F(ζ, ζ', P).
  double force_travel = -params_.spring.stiffness_N_m;
  double force_rate = -car.damping_N_s_m;
  double force_pressure = params_.spring.effective_area_m2;
  if (params_.spring_table) {
    force_travel += (pressure - gas.atmospheric_pressure_Pa) * g.area_slope_m2_m;
    force_pressure = g.area_m2;
  }
  if (params_.bump_stops) {
    const BumpStopForceDerivatives stop =
        bump_stop_force_derivatives(*params_.bump_stops, travel, travel_rate);
    force_travel += stop.d_travel_N_m;
    force_rate += stop.d_travel_rate_N_s_m;
  }

  ActivePlantJacobian j;
  j.d_state[kBodyPosition][kBodyVelocity] = 1.0;
  j.d_state[kWheelPosition][kWheelVelocity] = 1.0;
  const double mb = car.sprung_mass_kg;
  const double mus = car.unsprung_mass_kg;
  j.d_state[kBodyVelocity] = {force_travel / mb, force_rate / mb, -force_travel / mb,
                              -force_rate / mb, force_pressure / mb};
  // Off the road the tyre's force is the constant −F_static: no stiffness.
  const double tyre_stiffness = tyre(x, in.road_m).in_contact ? car.tyre_stiffness_N_m : 0.0;
  j.d_state[kWheelVelocity] = {-force_travel / mus, -force_rate / mus,
                               (force_travel - tyre_stiffness) / mus, force_rate / mus,
                               -force_pressure / mus};

  // P' = (k R T ṁ − k P V' ζ') / V.
  const double k = gas.polytropic_exponent;
  const double krt = k * gas.gas_constant_J_kgK * gas.temperature_K;
  const double mass_flow = mass_flow_kg_s(x, command_V, in);
  j.mass_flow = mass_flow_derivatives(x, command_V, in);
  const double volume = g.volume_m3;
  const double pressure_rate =
      (krt * mass_flow - k * pressure * g.volume_slope_m3_m * travel_rate) / volume;
  const double rate_travel = -(k * pressure * g.volume_curvature_m3_m2 * travel_rate +
                               pressure_rate * g.volume_slope_m3_m) /
                             volume;
  const double rate_travel_rate = -k * pressure * g.volume_slope_m3_m / volume;
  j.d_state[kPressure] = {
      rate_travel,
      rate_travel_rate,
      -rate_travel,
      -rate_travel_rate,
      (krt * j.mass_flow.d_spring_pressure_kg_sPa - k * g.volume_slope_m3_m * travel_rate) / volume,
  };
  j.d_command[kPressure] = krt * j.mass_flow.d_command_kg_sV / volume;
  j.d_supply_pressure[kPressure] = krt * j.mass_flow.d_supply_pressure_kg_sPa / volume;
  return j;
}

PassiveState PassivePlant::derivatives(const PassiveState& x, const PlantInputs& in) const {
  const auto& car = params_.car;
  const double travel = x[kBodyPosition] - x[kWheelPosition];
  const double travel_rate = x[kBodyVelocity] - x[kWheelVelocity];
  double suspension = -params_.spring_stiffness_N_m * travel - car.damping_N_s_m * travel_rate;
  if (params_.bump_stops) suspension += bump_stop_force_N(*params_.bump_stops, travel, travel_rate);
  const double tyre = this->tyre(x, in.road_m).dynamic_load_N;
  return {
      x[kBodyVelocity],
      (suspension + in.body_force_N) / car.sprung_mass_kg,
      x[kWheelVelocity],
      (-suspension + tyre) / car.unsprung_mass_kg,
  };
}

PassivePlantJacobian PassivePlant::jacobian(const PassiveState& x, const PlantInputs& in) const {
  const auto& car = params_.car;
  double force_travel = -params_.spring_stiffness_N_m;
  double force_rate = -car.damping_N_s_m;
  if (params_.bump_stops) {
    const double travel = x[kBodyPosition] - x[kWheelPosition];
    const double travel_rate = x[kBodyVelocity] - x[kWheelVelocity];
    const BumpStopForceDerivatives stop =
        bump_stop_force_derivatives(*params_.bump_stops, travel, travel_rate);
    force_travel += stop.d_travel_N_m;
    force_rate += stop.d_travel_rate_N_s_m;
  }
  const double mb = car.sprung_mass_kg;
  const double mus = car.unsprung_mass_kg;
  PassivePlantJacobian j{};
  j[kBodyPosition][kBodyVelocity] = 1.0;
  j[kBodyVelocity] = {force_travel / mb, force_rate / mb, -force_travel / mb, -force_rate / mb};
  j[kWheelPosition][kWheelVelocity] = 1.0;
  const double tyre_stiffness = tyre(x, in.road_m).in_contact ? car.tyre_stiffness_N_m : 0.0;
  j[kWheelVelocity] = {-force_travel / mus, -force_rate / mus,
                       (force_travel - tyre_stiffness) / mus, force_rate / mus};
  return j;
}

double PassivePlant::energy_J(const PassiveState& x, double road_m) const {
  const auto& car = params_.car;
  const double travel = x[kBodyPosition] - x[kWheelPosition];
  const double deflection = x[kWheelPosition] - road_m;  // δ, > 0 with the wheel risen
  const double lift_off = static_wheel_load_N_ / car.tyre_stiffness_N_m;  // δ_s
  const double tyre =
      deflection <= lift_off
          ? 0.5 * car.tyre_stiffness_N_m * deflection * deflection
          : 0.5 * static_wheel_load_N_ * lift_off + static_wheel_load_N_ * (deflection - lift_off);
  return 0.5 * car.sprung_mass_kg * x[kBodyVelocity] * x[kBodyVelocity] +
         0.5 * car.unsprung_mass_kg * x[kWheelVelocity] * x[kWheelVelocity] +
         0.5 * params_.spring_stiffness_N_m * travel * travel + tyre +
         (params_.bump_stops ? bump_stop_energy_J(*params_.bump_stops, travel) : 0.0);
}

}  // namespace airsusp::physics
