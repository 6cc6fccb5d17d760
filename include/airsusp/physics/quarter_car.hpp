#pragma once
/// Quarter-car models: the active air-spring suspension and the passive reference.
///
/// States are deviations from static equilibrium in SI, z up (SPEC §1). Travel
/// ζ = x1 − x3 is positive in extension. The road height r and a vertical force F_d on the
/// body are the inputs besides the valve command.

#include <array>
#include <limits>
#include <memory>
#include <optional>

#include "airsusp/physics/air_spring.hpp"
#include "airsusp/physics/air_spring_table.hpp"
#include "airsusp/physics/bump_stop.hpp"
#include "airsusp/physics/gas.hpp"
#include "airsusp/physics/valve.hpp"

namespace airsusp::physics {

inline constexpr double kGravity_m_s2 = 9.81;

/// Masses, damper and tyre of a quarter car (Table A.1).
struct QuarterCarParams {
  double sprung_mass_kg = 290.0;         ///< Mb
  double unsprung_mass_kg = 59.0;        ///< Mus
  double damping_N_s_m = 1000.0;         ///< Ca (the table's unit "Nm" is a typo)
  double tyre_stiffness_N_m = 190000.0;  ///< Kt
  double gravity_m_s2 = kGravity_m_s2;   ///< g, sets the static pressure
};

/// Static wheel load F_static = (Mb + Mus) g [N]: what the road carries at rest.
inline double static_wheel_load_N(const QuarterCarParams& car) {
  return (car.sprung_mass_kg + car.unsprung_mass_kg) * car.gravity_m_s2;
}

/// The tyre's contact with the road, unilateral: it pushes, it never pulls. In deviation
/// coordinates the tyre's linear law gives the dynamic load Kt (r − x3) (positive when the
/// tyre is compressed beyond its static deflection), so the total contact force is
///   F_c = max(0, F_static + Kt (r − x3)),
/// and the wheel's equation carries the deviation F_c − F_static ≥ −F_static: once the
/// wheel has risen F_static / Kt above the road (its static deflection) it flies, pulled
/// down by gravity and the suspension alone.
struct TyreLoad {
  /// F_static + Kt (r − x3) [N]: the contact force a two-way tyre would carry; ≥ 0 in
  /// contact, < 0 with the wheel off the road. The root function of contact loss and regain.
  double contact_margin_N = 0.0;
  double contact_force_N = 0.0;  ///< F_c = max(0, contact_margin_N) [N], never negative
  /// F_c − F_static [N], ≥ −F_static: the tyre's force on the wheel in deviation
  /// coordinates, up; Kt (r − x3) exactly while in contact.
  double dynamic_load_N = 0.0;
  bool in_contact = true;  ///< contact_margin_N ≥ 0 (the branch the plant evaluates)
};

/// The tyre load at wheel displacement x3 [m] over road height r [m] (deviations, z up),
/// with the static wheel load F_static [N] of static_wheel_load_N.
inline TyreLoad tyre_load(const QuarterCarParams& car, double static_load_N, double wheel_m,
                          double road_m) {
  TyreLoad load;
  const double linear = car.tyre_stiffness_N_m * (road_m - wheel_m);
  load.contact_margin_N = static_load_N + linear;
  load.in_contact = load.contact_margin_N >= 0.0;
  load.contact_force_N = load.in_contact ? load.contact_margin_N : 0.0;
  load.dynamic_load_N = load.in_contact ? linear : -static_load_N;
  return load;
}

/// Everything the active plant needs.
struct ActivePlantParams {
  QuarterCarParams car;
  AirSpringParams spring;
  ValveParams valve;
  GasParams gas;
  /// A height-dependent air spring (area and volume over travel, SPEC §7); null: the
  /// thesis' constant area with V = V0 + A ζ.
  std::shared_ptr<const TabulatedAirSpring> spring_table;
  /// Bump stops at the stroke ends; none in the thesis.
  std::optional<BumpStopParams> bump_stops;
};

/// The passive reference: linear spring and damper with the same masses and tyre [2.1, 2.2].
struct PassivePlantParams {
  QuarterCarParams car;
  double spring_stiffness_N_m = 16812.0;     ///< K_pas
  std::optional<BumpStopParams> bump_stops;  ///< the same stops as the active car, if any
};

/// Named indices of the plant state vectors.
enum StateIndex : int {
  kBodyPosition = 0,   ///< x1 [m]
  kBodyVelocity = 1,   ///< x2 [m/s]
  kWheelPosition = 2,  ///< x3 [m]
  kWheelVelocity = 3,  ///< x4 [m/s]
  kPressure = 4,       ///< P, absolute air-spring pressure [Pa] (active plant only)
};

using ActiveState = std::array<double, 5>;
using PassiveState = std::array<double, 4>;

/// ∂ẋ/∂x of ActivePlant::derivatives, and its derivatives in the plant's two other
/// variables: the valve command and the supply pressure (a reservoir's, a state of its own).
struct ActivePlantJacobian {
  std::array<ActiveState, 5> d_state{};  ///< d_state[i][j] = ∂ẋ_i/∂x_j
  ActiveState d_command{};               ///< ∂ẋ/∂u [per V]
  ActiveState d_supply_pressure{};       ///< ∂ẋ/∂Ps [per Pa]
  ValveFlowDerivatives mass_flow;        ///< ∂ṁ/∂u, ∂ṁ/∂P, ∂ṁ/∂Ps
};

/// ∂ẋ/∂x of PassivePlant::derivatives: d_state[i][j] = ∂ẋ_i/∂x_j.
using PassivePlantJacobian = std::array<PassiveState, 4>;

/// Inputs from the environment at one instant.
struct PlantInputs {
  double road_m = 0.0;        ///< road height r under the tyre [m]
  double body_force_N = 0.0;  ///< external vertical force F_d on the body, positive up [N]
  /// Pressure upstream of the valve's supply port [Pa, absolute]: a finite reservoir's.
  /// NaN (the default): the valve's fixed supply pressure Ps.
  double supply_pressure_Pa = std::numeric_limits<double>::quiet_NaN();
};

/// Effective area at the static height [m²]: the table's A(0), or the constant A.
inline double static_area_m2(const ActivePlantParams& p) {
  return p.spring_table ? p.spring_table->effective_area_m2(0.0) : p.spring.effective_area_m2;
}

/// Static pressure that carries the body weight: P0 = Patm + Mb g / A(0) [Pa, absolute].
inline double static_pressure_Pa(const ActivePlantParams& p) {
  return p.gas.atmospheric_pressure_Pa +
         p.car.sprung_mass_kg * p.car.gravity_m_s2 / static_area_m2(p);
}

/// The active plant, equations [4.9] with the errata of SPEC §1 fixed.
class ActivePlant {
 public:
  explicit ActivePlant(const ActivePlantParams& params);

  const ActivePlantParams& params() const { return params_; }
  double static_pressure() const { return static_pressure_Pa_; }

  /// Time derivative of the state for valve command u [V] and the inputs:
  /// Mb x2' = −Ka ζ − Ca ζ' + A (P − P0) + F_d; Mus x4' = Ka ζ + Ca ζ' + F_tyre − A (P − P0);
  /// P' = (k R T / V) ṁ(u, P) − (k P / V) A ζ'. F_tyre = F_c − F_static is the unilateral
  /// tyre's dynamic load (tyre_load): Kt (r − x3) in contact, −F_static off the road.
  ActiveState derivatives(const ActiveState& x, double command_V, const PlantInputs& in) const;

  /// The same with the spring's geometry at x's travel given, spring_geometry(x1 − x3), for
  /// a caller that needs it too (e.g. to check the volume first).
  ActiveState derivatives(const ActiveState& x, double command_V, const PlantInputs& in,
                          const AirSpringGeometry& geometry) const;

  /// Mass flow into the air spring [kg/s] at command u and the inputs' supply pressure.
  double mass_flow_kg_s(const ActiveState& x, double command_V, const PlantInputs& in) const;

  /// The Jacobian of `derivatives` at (x, u, inputs), derived by hand. With ζ = x1 − x3,
  /// ζ' = x2 − x4, the suspension force F(ζ, ζ', P) of suspension_force_N and its partials
  ///   F_ζ = −Ka + (P − Patm) A'(ζ) + ∂F_stop/∂ζ,  F_ζ' = −Ca + ∂F_stop/∂ζ',  F_P = A(ζ)
  /// (A' = 0 for the constant area), the rows are ẋ1: (0 1 0 0 0), ẋ3: (0 0 0 1 0),
  ///   ẋ2 = (F + F_d)/Mb:            (F_ζ, F_ζ', −F_ζ, −F_ζ', F_P) / Mb,
  ///   ẋ4 = (−F + F_tyre)/Mus:       (−F_ζ, −F_ζ', F_ζ − Kt_c, F_ζ', −F_P) / Mus,
  /// with Kt_c = Kt in contact and 0 off the road (the tyre's force is then the constant
  /// −F_static),
  /// and for P' = (k R T ṁ − k P V' ζ') / V, with ṁ_P = ∂ṁ/∂P (valve_mass_flow_derivatives),
  ///   ∂P'/∂ζ = −(k P V'' ζ' + P' V') / V,  ∂P'/∂ζ' = −k P V' / V,
  ///   ∂P'/∂P = (k R T ṁ_P − k V' ζ') / V,  ∂P'/∂u = k R T ṁ_u / V,  ∂P'/∂Ps = k R T ṁ_Ps / V
  /// (V' = A, V'' = 0 for the constant area; the table's V'' is one-sided at its points).
  /// Where a function has a kink — the bump stops' contact without engagement, the flow's
  /// choked/subsonic boundary (C¹, but not C²), the tyre's lift-off at F_c = 0 (contact
  /// counts as such there) — it is the derivative of the branch the right-hand side
  /// evaluates. The body force enters additively; the road only decides the tyre's branch.
  ActivePlantJacobian jacobian(const ActiveState& x, double command_V, const PlantInputs& in) const;

  /// ∂ṁ of mass_flow_kg_s in u, P and the inputs' supply pressure (valve_mass_flow_derivatives).
  ValveFlowDerivatives mass_flow_derivatives(const ActiveState& x, double command_V,
                                             const PlantInputs& in) const;

  /// The air spring's area, volume and their slopes at travel ζ [m]: the table's, or the
  /// constant area's (air_spring_geometry).
  AirSpringGeometry spring_geometry(double travel_m) const;

  /// The unilateral tyre's load at state x over road height r [m] (tyre_load).
  TyreLoad tyre(const ActiveState& x, double road_m) const {
    return tyre_load(params_.car, static_wheel_load_N_, x[kWheelPosition], road_m);
  }

  /// Suspension force on the body [N] (spring, damper, pressure and bump stops, without F_d):
  /// −Ka ζ − Ca ζ' + (P − Patm) A(ζ) − (P0 − Patm) A(0) + F_stop; with a constant area the
  /// pressure term is A (P − P0).
  double suspension_force_N(const ActiveState& x) const;

  /// Air-spring volume at travel ζ [m³]: V0 + A ζ, or the table's V(ζ).
  double volume_m3(double travel_m) const;

 private:
  /// suspension_force_N with the spring's geometry at the state's travel given.
  double suspension_force_N(const ActiveState& x, const AirSpringGeometry& geometry) const;

  ActivePlantParams params_;
  double static_pressure_Pa_;
  double static_wheel_load_N_;  ///< F_static = (Mb + Mus) g
  /// (P0 − Patm) A(0) [N]: the table's pressure force at rest, which gravity cancels.
  double static_table_force_N_ = 0.0;
};

/// The passive reference plant [2.1, 2.2], with the unilateral tyre of tyre_load.
class PassivePlant {
 public:
  explicit PassivePlant(const PassivePlantParams& params)
      : params_(params), static_wheel_load_N_(static_wheel_load_N(params.car)) {}
  const PassivePlantParams& params() const { return params_; }

  /// Mb x2' = −K_pas ζ − Ca ζ' + F_stop + F_d; Mus x4' = K_pas ζ + Ca ζ' − F_stop + F_tyre,
  /// with F_tyre = F_c − F_static of tyre_load (Kt (r − x3) in contact).
  PassiveState derivatives(const PassiveState& x, const PlantInputs& in) const;

  /// The Jacobian of `derivatives` at x over the inputs' road (the body force enters
  /// additively). With the suspension force F = −K_pas ζ − Ca ζ' + F_stop(ζ, ζ'),
  /// F_ζ = −K_pas + ∂F_stop/∂ζ and F_ζ' = −Ca + ∂F_stop/∂ζ' (bump_stop_force_derivatives),
  /// the rows are (0 1 0 0), (F_ζ, F_ζ', −F_ζ, −F_ζ') / Mb, (0 0 0 1),
  /// (−F_ζ, −F_ζ', F_ζ − Kt_c, F_ζ') / Mus with Kt_c = Kt in contact and 0 off the road (at
  /// F_c = 0 the contact branch, which the right-hand side evaluates): constant (the model
  /// is linear) unless a bump stop is touched or the wheel is off the road.
  PassivePlantJacobian jacobian(const PassiveState& x, const PlantInputs& in = {}) const;

  /// The unilateral tyre's load at state x over road height r [m] (tyre_load).
  TyreLoad tyre(const PassiveState& x, double road_m) const {
    return tyre_load(params_.car, static_wheel_load_N_, x[kWheelPosition], road_m);
  }

  /// Mechanical energy of the deviation from equilibrium [J]: kinetic plus spring, stops and
  /// tyre. The tyre's potential, of its force −F_tyre on the wheel over δ = x3 − r, is
  /// ½ Kt δ² up to the lift-off deflection δ_s = F_static / Kt and
  /// ½ Kt δ_s² + F_static (δ − δ_s) beyond it (gravity's work on the flying car).
  double energy_J(const PassiveState& x, double road_m) const;

 private:
  PassivePlantParams params_;
  double static_wheel_load_N_;  ///< F_static = (Mb + Mus) g
};

}  // namespace airsusp::physics
