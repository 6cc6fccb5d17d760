#pragma once
/// Random roads of the ISO 8608 classes A–H as seeded sums of sinusoids (SPEC §6).

#include <cstdint>
#include <vector>

#include "airsusp/physics/road.hpp"

namespace airsusp::physics {

/// Spatial frequency of reference of ISO 8608, n0 [cycles/m].
inline constexpr double kIso8608ReferenceWavenumber_cycles_m = 0.1;

/// Class mean of the displacement PSD at n0, Gd(n0) [m³] (ISO 8608 Table; SPEC §6):
/// A 16e-6, B 64e-6, C 256e-6, D 1024e-6, E 4096e-6, F 16384e-6, G 65536e-6, H 262144e-6
/// (a factor 4 a class; the class limits are half and double the mean).
/// Throws std::invalid_argument for a class outside 'A'–'H'.
double iso8608_gd_n0_m3(char road_class);

/// Displacement PSD of a class, Gd(n) = Gd(n0) (n/n0)^−2 [m³ = m²/(cycles/m)], for a spatial
/// frequency n > 0 [cycles/m] (throws std::invalid_argument otherwise).
double iso8608_psd_m3(char road_class, double n_cycles_m);

/// RMS height [m] of a class between n_min and n_max [cycles/m], 0 < n_min < n_max:
///   σ = sqrt(∫ Gd dn) = sqrt(Gd(n0) n0² (1/n_min − 1/n_max)).
double iso8608_rms_m(char road_class, double n_min_cycles_m, double n_max_cycles_m);

/// What an ISO 8608 road is built from. Validated by Iso8608Road's constructor.
struct Iso8608Params {
  char road_class = 'C';         ///< 'A' … 'H'
  double speed_m_s = 20;         ///< v > 0 [m/s]: the road seen in time, f = n v
  std::uint64_t seed = 1;        ///< seed of std::mt19937_64 for the phases
  double n_min_cycles_m = 0.01;  ///< lowest spatial frequency [cycles/m], > 0
  double n_max_cycles_m = 10;    ///< highest spatial frequency [cycles/m], > n_min
  int wave_count = 200;          ///< N ≥ 1 sinusoids
  double start_s = 0;            ///< t_s [s]: r = 0 before, x = v (t − t_s) after
  double fade_in_s = 0.5;        ///< T_f ≥ 0 [s]: half-cosine fade-in (0: a jump at start)
};

/// One sinusoid of the sum.
struct Iso8608Wave {
  double n_cycles_m;   ///< centre spatial frequency n_i [cycles/m]
  double dn_cycles_m;  ///< width Δn_i of its band [cycles/m]
  double amplitude_m;  ///< A_i = sqrt(2 Gd(n_i) Δn_i) [m]
  double phase_rad;    ///< θ_i in [0, 2π)
};

/// A random road of an ISO 8608 class (SPEC §6) as a sum of N sinusoids in space,
///   z(x) = Σ_i A_i cos(2π n_i x + θ_i),   A_i = sqrt(2 Gd(n_i) Δn_i),
/// seen at constant speed v from t_s on, with a fade-in w(t) over T_f:
///   r(t) = 0 for t < t_s,   r(t) = w(t) z(v (t − t_s)) for t ≥ t_s,
///   w = (1 − cos(π (t − t_s)/T_f))/2 on [t_s, t_s + T_f), 1 after.
/// r and dr/dt are continuous at t_s (w = w' = 0 there); the curvature jumps at t_s and
/// t_s + T_f, the two breakpoints.
///
/// Spacing (our choice): logarithmic. [n_min, n_max] is cut into N bands of equal ratio,
/// edges e_k = n_min (n_max/n_min)^(k/N), k = 0 … N; wave i sits at the geometric centre
/// n_i = sqrt(e_i e_{i+1}) with Δn_i = e_{i+1} − e_i. Every octave then holds the same number
/// of waves (a linear grid with N = 200 over 0.01–10 cycles/m would put one wave below
/// 0.05 cycles/m, where most of the variance is), and for Gd ∝ n^−2 the geometric centre makes
/// Gd(n_i) Δn_i equal the band's exact integral Gd(n0) n0² (1/e_i − 1/e_{i+1}), so the
/// variance Σ A_i²/2 equals iso8608_rms_m(class, n_min, n_max)² to rounding, for any N.
///
/// Phases: θ_i = 2π u_i, u_i = (g_i >> 11) · 2^−53 in [0, 1), g_i the i-th output of
/// std::mt19937_64(seed) (i = 0 … N−1 from the lowest n up). The engine is fully specified
/// by the standard and the mapping is ours (not std::uniform_real_distribution, whose output
/// differs between standard libraries), so a seed gives the same road everywhere, up to
/// rounding (the cosine is our own polynomial, not the platform's libm; see iso8608.cpp).
class Iso8608Road final : public Road {
 public:
  /// Throws std::invalid_argument for a class outside A–H, v ≤ 0, n_min ≤ 0, n_max ≤ n_min,
  /// N < 1, T_f < 0 or a non-finite value, naming the field, its value, range and unit.
  explicit Iso8608Road(const Iso8608Params& params);
  double height_m(double t_s) const override;
  /// {t_s, t_s + T_f} (only t_s when T_f = 0).
  std::vector<double> breakpoints_s() const override;

  const Iso8608Params& params() const { return params_; }
  std::vector<Iso8608Wave> waves() const;
  /// RMS of z over infinite time, sqrt(Σ A_i²/2) [m].
  double rms_m() const;

 private:
  /// z at τ = t − t_s [s]: Σ A_i cos(2π (f_i τ + θ_i/2π)), f_i = n_i v.
  double unfaded_height_m(double tau_s) const;

  Iso8608Params params_;
  double fade_end_s_ = 0.0;  ///< t_s + T_f, the second breakpoint
  // Structure of arrays for the inner loop of height_m.
  std::vector<double> amplitude_m_;
  std::vector<double> frequency_Hz_;  ///< f_i = n_i v
  std::vector<double> phase_cycles_;  ///< θ_i / 2π = u_i in [0, 1)
  std::vector<double> n_cycles_m_;
  std::vector<double> dn_cycles_m_;
};

}  // namespace airsusp::physics
