#include "airsusp/physics/quarter_car.hpp"

namespace airsusp::physics {

ActivePlant::ActivePlant(const ActivePlantParams& params)
    : params_(params), static_pressure_Pa_(static_pressure_Pa(params)) {}

double ActivePlant::suspension_force_N(const ActiveState& x) const {
  const double travel = x[kBodyPosition] - x[kWheelPosition];
  const double travel_rate = x[kBodyVelocity] - x[kWheelVelocity];
  return -params_.spring.stiffness_N_m * travel - params_.car.damping_N_s_m * travel_rate +
         params_.spring.effective_area_m2 * (x[kPressure] - static_pressure_Pa_);
}

ActiveState ActivePlant::derivatives(const ActiveState& x, double command_V,
                                     const PlantInputs& in) const {
  const auto& car = params_.car;
  const double travel = x[kBodyPosition] - x[kWheelPosition];
  const double travel_rate = x[kBodyVelocity] - x[kWheelVelocity];
  const double suspension = suspension_force_N(x);
  const double tyre = car.tyre_stiffness_N_m * (x[kWheelPosition] - in.road_m);
  const double mass_flow = valve_mass_flow_kg_s(params_.valve, params_.gas, command_V, x[kPressure]);
  return {
      x[kBodyVelocity],
      (suspension + in.body_force_N) / car.sprung_mass_kg,
      x[kWheelVelocity],
      (-suspension - tyre) / car.unsprung_mass_kg,
      air_spring_pressure_rate_Pa_s(params_.spring, params_.gas, x[kPressure], travel, travel_rate,
                                    mass_flow),
  };
}

PassiveState PassivePlant::derivatives(const PassiveState& x, const PlantInputs& in) const {
  const auto& car = params_.car;
  const double travel = x[kBodyPosition] - x[kWheelPosition];
  const double travel_rate = x[kBodyVelocity] - x[kWheelVelocity];
  const double suspension = -params_.spring_stiffness_N_m * travel - car.damping_N_s_m * travel_rate;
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
         0.5 * car.tyre_stiffness_N_m * tyre * tyre;
}

}  // namespace airsusp::physics
