#pragma once
/// Air spring of constant effective area: volume, pressure dynamics, static pressure.

#include "airsusp/physics/gas.hpp"

namespace airsusp::physics {

/// A double-convoluted air spring with constant effective area (thesis §3.3, Table A.1).
struct AirSpringParams {
  double effective_area_m2 = 0.0075;  ///< A_eff [m²]
  double static_volume_m3 = 0.0011;   ///< V0 at the static height [m³]
  double stiffness_N_m = 20000.0;     ///< Ka, elastic stiffness kept apart from A (P − P0) [N/m]
  double min_pressure_Pa = 1.0e5;     ///< lower end of the datasheet working range, absolute [Pa]
  double max_pressure_Pa = 8.0e5;     ///< upper end of the datasheet working range, absolute [Pa]
};

/// The shape of an air spring at one travel: effective area, volume and their slopes, what
/// the plant's force, pressure rate and their derivatives need.
struct AirSpringGeometry {
  double area_m2 = 0.0;                 ///< A(ζ) [m²]
  double area_slope_m2_m = 0.0;         ///< dA/dζ [m²/m]
  double volume_m3 = 0.0;               ///< V(ζ) [m³]
  double volume_slope_m3_m = 0.0;       ///< dV/dζ [m³/m]
  double volume_curvature_m3_m2 = 0.0;  ///< d²V/dζ² [m³/m²]
};

/// The constant-area spring's geometry: A, 0, V0 + A ζ, A, 0.
inline AirSpringGeometry air_spring_geometry(const AirSpringParams& spring, double travel_m) {
  return {spring.effective_area_m2, 0.0,
          spring.static_volume_m3 + spring.effective_area_m2 * travel_m, spring.effective_area_m2,
          0.0};
}

/// Volume at suspension travel ζ [m] (positive = extension): V = V0 + A ζ [3.5], in m³.
inline double air_spring_volume_m3(const AirSpringParams& spring, double travel_m) {
  return spring.static_volume_m3 + spring.effective_area_m2 * travel_m;
}

/// Rate of the absolute pressure [Pa/s] [3.7]:
/// P' = (k R T / V) ṁ − (k P / V) A ζ', with ṁ [kg/s] into the spring, ζ' [m/s].
inline double air_spring_pressure_rate_Pa_s(const AirSpringParams& spring, const GasParams& gas,
                                            double pressure_Pa, double travel_m,
                                            double travel_rate_m_s, double mass_flow_kg_s) {
  const double volume = air_spring_volume_m3(spring, travel_m);
  const double k = gas.polytropic_exponent;
  return (k * gas.gas_constant_J_kgK * gas.temperature_K * mass_flow_kg_s -
          k * pressure_Pa * spring.effective_area_m2 * travel_rate_m_s) /
         volume;
}

/// Air mass in the spring [kg] from the ideal gas law P V = m R T [3.2].
inline double air_spring_mass_kg(const AirSpringParams& spring, const GasParams& gas,
                                 double pressure_Pa, double travel_m) {
  return pressure_Pa * air_spring_volume_m3(spring, travel_m) /
         (gas.gas_constant_J_kgK * gas.temperature_K);
}

}  // namespace airsusp::physics
