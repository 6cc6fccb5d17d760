#pragma once
/// The car of a scenario described at rest, without simulating it (`airsusp check`): the
/// static pressure and its distance to the air spring's working range and to the supply, the
/// natural frequencies and damping ratios of the passive car and of the linearised active
/// loop, the stroke left at rest against the road, and warnings where a value is near a limit.
///
/// Passive modes. The 2-DOF quarter car linearised at the static point, states
/// (x1, x2, x3, x4) as in SPEC §1:
///   Mb x1'' = −K ζ − C ζ',   Mus x3'' = K ζ + C ζ' − Kt x3,   ζ = x1 − x3,
/// with, for the air-spring car with its valve closed, K = Ka + K_air + K_stop,
///   K_air = k P0 A(0) V'(0) / V(0) − (P0 − Patm) A'(0)   [3.9, generalised],
/// (k P0 A² / V0 for the thesis' constant area), K_stop and C_stop the bump stops' slopes at
/// ζ = 0 (zero unless a clearance is zero), C = Ca + C_stop; for the passive reference,
/// K = K_pas + K_stop. The undamped natural frequencies are the roots of
///   det(K_m − ω² M) = Mb Mus ω⁴ − (K Mus + (K + Kt) Mb) ω² + K Kt = 0,
/// the damped ones and the damping ratios come from the eigenvalues λ of the 4×4 state
/// matrix: damped frequency Im λ / 2π, natural frequency |λ| / 2π, damping ratio −Re λ / |λ|.
/// The body mode is the one whose eigenvector moves the body more than the wheel.
///
/// Active modes. The poles of the sampled closed loop F + g h of linearise_loop (the ones
/// `airsusp margins` lists, s = ln z / T), on the less stable side of the valve (the charging
/// side when both are alike; the venting side alone when the supply is at or below the static
/// pressure, since the charging side cannot fill the spring there). Of the oscillating and real poles (z ≠ 0), those whose
/// eigenvector moves the body at least as much as the wheel are body-like, the others
/// wheel-like (|x1| against |x3|, both in metres); of each kind the one nearest in
/// frequency (ratio) to the passive car's body or wheel mode is reported. The continuous
/// thesis law is not linearised (ecu.sampled: false): `active.linearised` is false and
/// `active.reason` says so.

#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "airsusp/analysis/linear_loop.hpp"
#include "airsusp/sim/simulation.hpp"

namespace airsusp::analysis {

/// One mode of vibration of a linear system.
struct VibrationMode {
  double undamped_frequency_Hz = 0.0;  ///< ω/2π of det(K − ω² M) = 0 (passive); |s|/2π (active)
  double natural_frequency_Hz = 0.0;    ///< |λ| / 2π of the state matrix's eigenvalue
  double damped_frequency_Hz = 0.0;     ///< Im λ / 2π; 0 for an overdamped (real) mode
  double damping_ratio = 0.0;           ///< −Re λ / |λ|; ≥ 1 for an overdamped mode
  std::complex<double> eigenvalue_1_s;  ///< λ with Im λ ≥ 0 [1/s]
  double body_share = 0.0;              ///< |v_x1| / (|v_x1| + |v_x3|) of its eigenvector
};

/// Below this damping ratio a mode grows (its pole has a positive real part): the numerical
/// noise of a marginal pole (an undamped car's ±1e-17) is not counted.
inline constexpr double kGrowingDampingRatio = -1e-9;

/// True when the mode's pole lies in the right half-plane (|z| > 1 for a sampled loop).
inline bool grows(const VibrationMode& m) { return m.damping_ratio < kGrowingDampingRatio; }

/// The time a growing mode takes to double, ln 2 / Re λ [s]; 0 when it does not grow.
double doubling_time_s(const VibrationMode& m);

/// Body and wheel modes of the 2-DOF quarter car.
struct QuarterCarModes {
  VibrationMode body, wheel;
};

/// The modes of the linear 2-DOF quarter car: masses Mb, Mus [kg], suspension stiffness K
/// [N/m] and damping C [N·s/m], tyre stiffness Kt [N/m]. See the header comment.
QuarterCarModes quarter_car_modes(double sprung_mass_kg, double unsprung_mass_kg,
                                  double stiffness_N_m, double damping_N_s_m,
                                  double tyre_stiffness_N_m);

/// A linearised passive car: its parts and its modes.
struct PassiveCar {
  double elastic_stiffness_N_m = 0.0;  ///< Ka (air-spring car) or K_pas (passive reference)
  double air_stiffness_N_m = 0.0;      ///< K_air of the closed air spring; 0 for the reference
  double stop_stiffness_N_m = 0.0;     ///< K_stop at ζ = 0
  double stiffness_N_m = 0.0;          ///< K, the sum
  double damping_N_s_m = 0.0;          ///< C = Ca + C_stop
  QuarterCarModes modes;
};

/// The linearised sampled loop's body-like and wheel-like modes, or why there are none.
struct ActiveLoopModes {
  bool linearised = false;
  std::string reason;      ///< why not, when not linearised
  std::string controller;  ///< the sampled law's name
  ValveSide side = ValveSide::kCharging;
  /// Why the side was chosen when not by stability ("the charging side cannot fill ..."),
  /// else empty.
  std::string side_note;
  double sample_rate_Hz = 0.0;
  std::optional<VibrationMode> body, wheel;  ///< none: no pole of that kind
  int pole_count = 0;  ///< poles with Im s ≥ 0 and z ≠ 0 among which they were picked
  int growing_pole_count = 0;  ///< of those, the ones that grow (Re s > 0, |z| > 1)
};

/// The air spring at rest and its distance to the limits of pressure.
struct StaticPoint {
  double pressure_Pa = 0.0;              ///< P0 = Patm + Mb g / A(0), absolute
  double atmospheric_pressure_Pa = 0.0;  ///< Patm
  double min_pressure_Pa = 0.0;          ///< the spring's working range, absolute
  double max_pressure_Pa = 0.0;
  double supply_pressure_Pa = 0.0;  ///< the valve's Ps, or the reservoir's initial pressure
  bool reservoir = false;
  double reservoir_cut_in_Pa = 0.0;  ///< with a reservoir: its compressor starts here
  double effective_area_m2 = 0.0;    ///< A(0)
  double volume_m3 = 0.0;            ///< V(0)
  double air_mass_kg = 0.0;          ///< P0 V(0) / (R T)
  /// V at the compression limit of the stroke (travel.compression_m) [m³]; ≤ 0: collapsed.
  double volume_at_compression_limit_m3 = 0.0;
  /// The constant-area spring's V0 + A ζ = 0 at ζ = −V0/A [m]; none for a table.
  std::optional<double> zero_volume_travel_m;
};

/// The stroke left at rest and the road it meets.
struct TravelAtRest {
  double extension_m = 0.0;        ///< stroke in extension at rest [m]
  double compression_m = 0.0;      ///< stroke in compression at rest [m]
  bool to_bump_stops = false;      ///< true: to the bump stops' contact; false: the metrics' stroke
  double road_max_height_m = 0.0;  ///< highest road point over the run, on the output grid
  double road_min_height_m = 0.0;  ///< lowest
  std::optional<double> road_speed_m_s;  ///< where the road is given at a speed (ISO 8608)
};

/// Everything `airsusp check` says of a scenario's car.
struct CarDescription {
  std::string scenario;  ///< its name
  std::string source;    ///< the file it came from
  std::string preset;
  double sprung_mass_kg = 0.0;
  double unsprung_mass_kg = 0.0;
  double tyre_stiffness_N_m = 0.0;
  StaticPoint static_point;
  PassiveCar closed_valve;                      ///< the air-spring car, valve closed
  std::optional<PassiveCar> passive_reference;  ///< where the scenario runs the passive system
  std::optional<ActiveLoopModes> active;        ///< where the scenario runs the active system
  TravelAtRest travel;
  std::vector<std::string> warnings;  ///< one sentence each, with the numbers
};

/// Thresholds of the warnings.
inline constexpr double kUpperPressureWarningFraction = 0.85;  ///< of the spring's upper limit
inline constexpr double kSupplyWarningFraction = 0.90;         ///< of the supply pressure
inline constexpr double kLowDampingRatio = 0.1;
/// Warned when the road rises (dips) more than this share of the compression (extension)
/// stroke at rest.
inline constexpr double kRoadStrokeWarningFraction = 2.0 / 3.0;

/// Describes the car of a validated scenario. Cheap: no simulation; the active loop is
/// linearised as `airsusp margins` does. Never throws on a loop that cannot be linearised
/// (active.reason says why).
/// What a description needs besides the car: the active set-up (its passive reference
/// included) and what the scenario says of its runs and its name.
struct CarToDescribe {
  sim::RunSetup setup;
  std::string name;
  std::string source;
  std::string preset;
  double stroke_extension_m = 0.0;    ///< the metrics' stroke, without bump stops [m]
  double stroke_compression_m = 0.0;  ///< [m]
  bool runs_active = true;
  bool runs_passive = true;
};

CarDescription describe_car(const CarToDescribe& car);

}  // namespace airsusp::analysis
