#pragma once
/// The travel weight φ_m of the nonlinear filter (thesis [4.5]) and its derivatives.

namespace airsusp::control {

/// Shape of the comfort band: no weight for |ζ| ≤ m1, rising as ((|ζ| − m1)/m2)^4 outside.
struct ComfortBand {
  double m1_m = 0.055;  ///< half-width of the comfort band [m]
  double m2_m = 0.005;  ///< travel beyond m1 at which the weight reaches 1 [m]
};

/// φ_m(ζ) and its first two derivatives with respect to the travel ζ.
struct TravelWeight {
  double value = 0.0;   ///< φ_m [-]
  double first = 0.0;   ///< dφ_m/dζ [1/m]
  double second = 0.0;  ///< d²φ_m/dζ² [1/m²]
};

/// φ_m(ζ) = ((|ζ| − m1)/m2)^4 for |ζ| > m1, else 0 [4.5]; C³ at |ζ| = m1.
inline TravelWeight travel_weight(const ComfortBand& band, double travel_m) {
  const double magnitude = travel_m < 0.0 ? -travel_m : travel_m;
  if (magnitude <= band.m1_m) return {};
  const double sign = travel_m < 0.0 ? -1.0 : 1.0;
  const double s = (magnitude - band.m1_m) / band.m2_m;
  const double s2 = s * s;
  return {s2 * s2, sign * 4.0 * s2 * s / band.m2_m, 12.0 * s2 / (band.m2_m * band.m2_m)};
}

}  // namespace airsusp::control
