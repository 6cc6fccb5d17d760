#include "airsusp/physics/quarter_car.hpp"

#include <cmath>

namespace airsusp::physics {

ActivePlant::ActivePlant(const ActivePlantParams& params)
    : params_(params), static_pressure_Pa_(static_pressure_Pa(params)) {}

double ActivePlant::volume_m3(double travel_m) const {
  return params_.spring_table ? params_.spring_table->volume_m3(travel_m)
                              : air_spring_volume_m3(params_.spring, travel_m);
}

double ActivePlant::suspension_force_N(const ActiveState& x) const {
  const double travel = x[kBodyPosition] - x[kWheelPosition];
  const double travel_rate = x[kBodyVelocity] - x[kWheelVelocity];
  double force = -params_.spring.stiffness_N_m * travel - params_.car.damping_N_s_m * travel_rate;
  if (params_.spring_table) {
    const double patm = params_.gas.atmospheric_pressure_Pa;
    force += (x[kPressure] - patm) * params_.spring_table->effective_area_m2(travel) -
             (static_pressure_Pa_ - patm) * params_.spring_table->effective_area_m2(0.0);
  } else {
    force += params_.spring.effective_area_m2 * (x[kPressure] - static_pressure_Pa_);
  }
  if (params_.bump_stops) force += bump_stop_force_N(*params_.bump_stops, travel, travel_rate);
  return force;
}

ActiveState ActivePlant::derivatives(const ActiveState& x, double command_V,
                                     const PlantInputs& in) const {
  const auto& car = params_.car;
  const double travel = x[kBodyPosition] - x[kWheelPosition];
  const double travel_rate = x[kBodyVelocity] - x[kWheelVelocity];
  const double suspension = suspension_force_N(x);
  const double tyre = car.tyre_stiffness_N_m * (x[kWheelPosition] - in.road_m);
  const double mass_flow = mass_flow_kg_s(x, command_V, in);
  return {
      x[kBodyVelocity],
      (suspension + in.body_force_N) / car.sprung_mass_kg,
      x[kWheelVelocity],
      (-suspension - tyre) / car.unsprung_mass_kg,
      params_.spring_table
          ? params_.spring_table->pressure_rate_Pa_s(params_.gas, x[kPressure], travel, travel_rate,
                                                     mass_flow)
          : air_spring_pressure_rate_Pa_s(params_.spring, params_.gas, x[kPressure], travel,
                                          travel_rate, mass_flow),
  };
}

double ActivePlant::mass_flow_kg_s(const ActiveState& x, double command_V,
                                   const PlantInputs& in) const {
  if (std::isnan(in.supply_pressure_Pa)) {
    return valve_mass_flow_kg_s(params_.valve, params_.gas, command_V, x[kPressure]);
  }
  ValveParams valve = params_.valve;
  valve.supply_pressure_Pa = in.supply_pressure_Pa;
  return valve_mass_flow_kg_s(valve, params_.gas, command_V, x[kPressure]);
}

PassiveState PassivePlant::derivatives(const PassiveState& x, const PlantInputs& in) const {
  const auto& car = params_.car;
  const double travel = x[kBodyPosition] - x[kWheelPosition];
  const double travel_rate = x[kBodyVelocity] - x[kWheelVelocity];
  double suspension = -params_.spring_stiffness_N_m * travel - car.damping_N_s_m * travel_rate;
  if (params_.bump_stops) suspension += bump_stop_force_N(*params_.bump_stops, travel, travel_rate);
  const double tyre = car.tyre_stiffness_N_m * (x[kWheelPosition] - in.road_m);
  return {
      x[kBodyVelocity],
      (suspension + in.body_force_N) / car.sprung_mass_kg,
      x[kWheelVelocity],
      (-suspension - tyre) / car.unsprung_mass_kg,
  };
}

double PassivePlant::energy_J(const PassiveState& x, double road_m) const {
  const auto& car = params_.car;
  const double travel = x[kBodyPosition] - x[kWheelPosition];
  const double tyre = x[kWheelPosition] - road_m;
  return 0.5 * car.sprung_mass_kg * x[kBodyVelocity] * x[kBodyVelocity] +
         0.5 * car.unsprung_mass_kg * x[kWheelVelocity] * x[kWheelVelocity] +
         0.5 * params_.spring_stiffness_N_m * travel * travel +
         0.5 * car.tyre_stiffness_N_m * tyre * tyre +
         (params_.bump_stops ? bump_stop_energy_J(*params_.bump_stops, travel) : 0.0);
}

}  // namespace airsusp::physics
