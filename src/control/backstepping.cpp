#include "airsusp/control/backstepping.hpp"

#include <cmath>

#include "airsusp/control/valve_inversion.hpp"
#include "airsusp/physics/air_spring.hpp"

namespace airsusp::control {

using physics::kBodyPosition;
using physics::kBodyVelocity;
using physics::kPressure;
using physics::kWheelPosition;
using physics::kWheelVelocity;

BacksteppingController::BacksteppingController(const physics::ActivePlantParams& model,
                                               const BacksteppingGains& gains)
    : model_(model), gains_(gains), static_pressure_Pa_(physics::static_pressure_Pa(model)) {}

BacksteppingOutput BacksteppingController::evaluate(const physics::ActiveState& x, double filter_m,
                                                    const ComfortBand& band) const noexcept {
  return evaluate_with(model_.valve, x, filter_m, band);
}

BacksteppingOutput BacksteppingController::evaluate(const physics::ActiveState& x, double filter_m,
                                                    const ComfortBand& band,
                                                    double supply_pressure_Pa) const noexcept {
  if (std::isnan(supply_pressure_Pa)) return evaluate_with(model_.valve, x, filter_m, band);
  physics::ValveParams valve = model_.valve;
  valve.supply_pressure_Pa = supply_pressure_Pa;
  return evaluate_with(valve, x, filter_m, band);
}

BacksteppingOutput BacksteppingController::evaluate_with(const physics::ValveParams& valve,
                                                         const physics::ActiveState& x,
                                                         double filter_m,
                                                         const ComfortBand& band) const noexcept {
  const double mb = model_.car.sprung_mass_kg;
  const double mus = model_.car.unsprung_mass_kg;
  const double ka = model_.spring.stiffness_N_m;
  const double ca = model_.car.damping_N_s_m;
  const double kt = model_.car.tyre_stiffness_N_m;
  const double area = model_.spring.effective_area_m2;
  const double c1 = gains_.c1_1_s;
  const double c2 = gains_.c2_1_s;
  const double c3 = gains_.c3_1_s;

  // Coordinates of the law: travel ζ, its rate v, e1 and the body velocity x2.
  const double zeta = x[kBodyPosition] - x[kWheelPosition];
  const double v = x[kBodyVelocity] - x[kWheelVelocity];
  const double x2 = x[kBodyVelocity];
  const double gauge = x[kPressure] - static_pressure_Pa_;

  // ρ(ζ) = ε0 + κ1 φ_m(ζ) and its derivatives in ζ [4.4, 4.5].
  const TravelWeight w = travel_weight(band, zeta);
  const double rho = gains_.epsilon0_1_s + gains_.kappa1_1_s * w.value;
  const double rho1 = gains_.kappa1_1_s * w.first;
  const double rho2 = gains_.kappa1_1_s * w.second;

  BacksteppingOutput out;
  out.rho_1_s = rho;
  out.filter_rate_m_s = -rho * (filter_m - x[kWheelPosition]);

  // Step 1 [4.10–4.13].
  const double e1 = x[kBodyPosition] - filter_m;
  const double e1_rate = x2 + rho * (zeta - e1);
  const double alpha1 = -c1 * e1 - rho * zeta;
  const double e2 = x2 - alpha1;
  // α̇1 = −c1 ė1 − (ρ' ζ + ρ) ζ', a function of the state alone.
  const double alpha1_rate = -c1 * e1_rate - (rho1 * zeta + rho) * v;

  // Step 2 [4.14, 4.15]: α2 in gauge pressure.
  const double k_area = mb / area;
  const double alpha2 = k_area * (-c2 * e2 - e1 + (ka * zeta + ca * v) / mb + alpha1_rate);
  const double e3 = gauge - alpha2;

  // ∂α̇1 in the coordinates (ζ, e1, x2, v).
  const double g_zeta = -c1 * (rho1 * (zeta - e1) + rho) - (rho2 * zeta + 2.0 * rho1) * v;
  const double g_e1 = c1 * rho;
  const double g_x2 = -c1;
  const double g_v = -(rho1 * zeta + rho);
  // ∂α2 in the same coordinates; ∂e2/∂ζ = ρ'ζ + ρ, ∂e2/∂e1 = c1, ∂e2/∂x2 = 1.
  const double a_zeta = k_area * (-c2 * (rho1 * zeta + rho) + ka / mb + g_zeta);
  const double a_e1 = k_area * (-c2 * c1 - 1.0 + g_e1);
  const double a_x2 = k_area * (-c2 + g_x2);
  const double a_v = k_area * (ca / mb + g_v);

  // Accelerations the model predicts with r = 0 and no body force.
  const double suspension = -ka * zeta - ca * v + area * gauge;
  const double body_accel = suspension / mb;
  const double wheel_accel_no_road = (-suspension - kt * x[kWheelPosition]) / mus;

  // α̇2 = ∂α2/∂ζ ζ' + ∂α2/∂e1 ė1 + ∂α2/∂x2 ẋ2 + ∂α2/∂v v'; v' = ẋ2 − ẋ4 and ẋ4 holds + Kt r / Mus.
  const double alpha2_rate =
      a_zeta * v + a_e1 * e1_rate + a_x2 * body_accel + a_v * (body_accel - wheel_accel_no_road);
  const double h3 = -a_v * kt / mus;

  // Step 3 [4.20]: the pressure rate that makes V̇ = −(c1+ρ)e1² − c2 e2² − (c3 + b3 h3²) e3² − h3 r
  // e3.
  const double pressure_rate = -c3 * e3 - (area / mb) * e2 - gains_.b3 * h3 * h3 * e3 + alpha2_rate;

  // Valve inversion [4.21]: the mass flow that gives that rate, then the command.
  const double volume = physics::air_spring_volume_m3(model_.spring, zeta);
  const double mass_flow =
      mass_flow_for_pressure_rate(model_.gas, area, volume, x[kPressure], pressure_rate, v);

  out.e1_m = e1;
  out.e2_m_s = e2;
  out.e3_Pa = e3;
  out.alpha1_m_s = alpha1;
  out.alpha1_rate_m_s2 = alpha1_rate;
  out.alpha2_Pa = alpha2;
  out.alpha2_rate_Pa_s = alpha2_rate;
  out.h3 = h3;
  out.pressure_rate_demand_Pa_s = pressure_rate;
  out.mass_flow_demand_kg_s = mass_flow;

  const InvertedCommand command = invert_valve(valve, model_.gas, mass_flow, x[kPressure]);
  out.command_V = command.command_V;
  out.feasible = command.feasible;
  return out;
}

BacksteppingOutput BacksteppingController::step(const physics::ActiveState& x, double dt_s,
                                                const ComfortBand& band) noexcept {
  const BacksteppingOutput out = evaluate(x, filter_m_, band);
  // x̄3' = −ρ (x̄3 − x3) with ρ and x3 held over the sample: exact exponential decay.
  filter_m_ = x[kWheelPosition] + (filter_m_ - x[kWheelPosition]) * std::exp(-out.rho_1_s * dt_s);
  return out;
}

}  // namespace airsusp::control
