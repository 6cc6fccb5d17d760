#pragma once
/// Height-dependent air spring: effective area and volume tabulated over the travel, and
/// the force, pressure dynamics and thermodynamic stiffness they imply (thesis §3.3 and
/// [3.9]; SPEC §7: "a height-dependent air-spring characteristic").
///
/// Travel ζ [m] is positive in extension (SPEC §1). With A(ζ) the effective area, V(ζ) the
/// volume and P the absolute pressure:
///   force on the body (positive up)   F = (P − Patm) A(ζ),
///   pressure rate [3.4, 3.7 gen.]     P' = (k R T / V) ṁ − (k P / V) (dV/dζ) ζ',
///   thermodynamic stiffness [3.9 gen.] K = −dF/dζ|_closed = k P A (dV/dζ) / V − (P − Patm) dA/dζ,
/// the last being the slope of the force of a closed spring (ṁ = 0, P V^k constant), so
/// it holds at any (ζ, P), not only at the static point as in [3.9]. With a constant area and
/// V = V0 + A ζ all three reduce to the thesis' model (air_spring.hpp), K = k P A² / V.

#include <vector>

#include "airsusp/physics/air_spring.hpp"
#include "airsusp/physics/gas.hpp"
#include "airsusp/physics/interpolation.hpp"

namespace airsusp::physics {

/// Datasheet-like points of an air spring over its travel.
struct AirSpringTable {
  std::vector<double> travel_m;           ///< ζ_i [m], strictly increasing, ≥ 2 points
  std::vector<double> effective_area_m2;  ///< A(ζ_i) > 0 [m²]
  std::vector<double> volume_m3;          ///< V(ζ_i) > 0 [m³]
};

/// Checks a table: the three columns have the same size, at least 2 points, all finite,
/// travel strictly increasing, area and volume positive. Throws std::invalid_argument whose
/// message names the column, the index and the value.
void validate_air_spring_table(const AirSpringTable& table);

/// An air spring whose area and volume are interpolated from a table by the monotone C¹
/// cubic MonotoneCubic (PCHIP): the curves pass through every point, never overshoot the
/// data, and dA/dζ, dV/dζ are continuous. Outside the table both are extrapolated linearly
/// with the end slopes, so they stay C¹ at the table ends (the caller must still keep the
/// travel where V > 0, e.g. with bump stops; far outside a table the extrapolated volume
/// can reach zero). Immutable after construction; all methods are const and pure.
class TabulatedAirSpring {
 public:
  /// Validates (validate_air_spring_table) and builds the interpolants.
  explicit TabulatedAirSpring(const AirSpringTable& table);

  /// A(ζ) [m²].
  double effective_area_m2(double travel_m) const;
  /// dA/dζ [m²/m].
  double effective_area_slope_m2_m(double travel_m) const;
  /// V(ζ) [m³].
  double volume_m3(double travel_m) const;
  /// dV/dζ [m³/m].
  double volume_slope_m3_m(double travel_m) const;

  /// d²V/dζ² [m³/m²] of the cubic of the interval ζ lies in (the interpolant is C¹, so the
  /// curvature jumps at the inner points, where this is the right-hand value); 0 outside the
  /// table (linear extrapolation) and at its two ends.
  double volume_curvature_m3_m2(double travel_m) const;

  /// A, dA/dζ, V, dV/dζ and d²V/dζ² at travel ζ with one interval search per curve: the
  /// values of the functions above.
  AirSpringGeometry geometry(double travel_m) const;

  /// Force on the body [N], positive up: F = (P − Patm) A(ζ), P absolute [Pa], Patm =
  /// gas.atmospheric_pressure_Pa.
  double force_N(const GasParams& gas, double pressure_Pa, double travel_m) const;

  /// Thermodynamic stiffness [N/m], [3.9] generalised to any (ζ, P):
  ///   K(ζ, P) = k P A (dV/dζ) / V − (P − Patm) dA/dζ = −dF/dζ of a closed spring.
  /// Positive when the spring pushes back against the travel.
  double thermodynamic_stiffness_N_m(const GasParams& gas, double pressure_Pa,
                                     double travel_m) const;

  /// Rate of the absolute pressure [Pa/s] [3.4 with 3.6 generalised]:
  ///   P' = (k R T / V) ṁ − (k P / V) (dV/dζ) ζ',
  /// ṁ [kg/s] into the spring, ζ' [m/s] the travel rate.
  double pressure_rate_Pa_s(const GasParams& gas, double pressure_Pa, double travel_m,
                            double travel_rate_m_s, double mass_flow_kg_s) const;

  /// First and last tabulated travel [m]: the range the data cover.
  double min_travel_m() const { return area_.x_front(); }
  double max_travel_m() const { return area_.x_back(); }

  const AirSpringTable& table() const { return table_; }

 private:
  AirSpringTable table_;
  MonotoneCubic area_;
  MonotoneCubic volume_;
};

/// A two-point table of constant area A over travel ±stroke with V = V0 + A ζ: exactly the
/// thesis' spring (air_spring.hpp) once extrapolated. Throws std::invalid_argument if an
/// argument is not finite and positive or V0 − A stroke ≤ 0 (the volume would vanish
/// inside the stroke, as in erratum 4 of SPEC §1).
AirSpringTable constant_area_table(double area_m2, double static_volume_m3, double stroke_m);

/// An illustrative datasheet-like table of a double-convoluted bellows — a plausible shape,
/// not a real datasheet — around an effective area A and a static volume V0 at ζ = 0,
/// 11 points evenly over [−stroke, +stroke]. With x = ζ / stroke:
///   A(ζ) = A (1 − 0.03 x − 0.01 x³)                       (−4 % at full extension,
///                                                          +4 % at full compression),
///   V(ζ) = V0 + A stroke (x − 0.015 x² − 0.0025 x⁴)       (V' = A(ζ): nearly linear),
/// i.e. the area falls slightly in extension and rises in compression, steeper towards the
/// ends as the convolutions straighten or bottom, and dV/dζ = A(ζ) exactly at the points,
/// the virtual-work relation of a membrane that stores no elastic energy. For the thesis'
/// A = 0.0075 m², V0 = 0.0011 m³ and stroke 0.1 m: A from 0.0078 to 0.0072 m², V from
/// 0.000337 to 0.00184 m³. Throws std::invalid_argument if an argument is not finite and
/// positive or the volume at −stroke would not be positive.
AirSpringTable default_double_convoluted_table(double area_m2, double static_volume_m3,
                                               double stroke_m);

}  // namespace airsusp::physics
