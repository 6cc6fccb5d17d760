#pragma once
/// Deterministic road profiles r(t) [m] for scenarios beyond the thesis' cosine bump: steps,
/// potholes, sines, chirps, measured (tabulated) profiles and sums of these.
///
/// Conventions shared by every profile here: heights in m, positive up; times in s. Where a
/// profile jumps in value (a sharp step or pothole edge, the end of a sine), it takes its right
/// limit at the jump instant, like a ForcePulse on [start, end). Every instant where the value
/// or its first or second derivative jumps is a breakpoint (the simulator restarts there).
/// Constructors validate their arguments and throw std::invalid_argument naming the argument,
/// its value, the accepted range and the unit.

#include <memory>
#include <vector>

#include "airsusp/physics/interpolation.hpp"
#include "airsusp/physics/road.hpp"

namespace airsusp::physics {

/// A step of height h [m] at t0 [s], rising as a half-cosine over T_r [s]:
///   r(t) = 0                                  for t < t0,
///   r(t) = (h/2) (1 − cos(π (t − t0)/T_r))    for t0 ≤ t < t0 + T_r,
///   r(t) = h                                  for t ≥ t0 + T_r.
/// C¹ for T_r > 0 (the slope is 0 at both corners; the curvature jumps there). T_r = 0 is a
/// sharp step: r = h from t0 on. Breakpoints: t0 and t0 + T_r.
class StepRoad final : public Road {
 public:
  /// start_s: t0 [s], finite; height_m: h [m], finite, either sign; rise_time_s: T_r ≥ 0 [s].
  StepRoad(double start_s, double height_m, double rise_time_s);
  double height_m(double t_s) const override;
  std::vector<double> breakpoints_s() const override;

 private:
  double start_s_;
  double height_m_;
  double rise_time_s_;
  double end_s_;  ///< t0 + T_r, the breakpoint the comparisons use
};

/// A pothole of depth d [m] (d > 0 goes down) that starts at t0 [s] and lasts D [s] in all,
/// entered and left over half-cosine edges of T_e [s] (0 ≤ T_e ≤ D/2; the flat bottom lasts
/// D − 2 T_e):
///   r(t) = −(d/2) (1 − cos(π (t − t0)/T_e))        for t0 ≤ t < t0 + T_e,
///   r(t) = −d                                       for t0 + T_e ≤ t < t0 + D − T_e,
///   r(t) = −(d/2) (1 − cos(π (t0 + D − t)/T_e))    for t0 + D − T_e ≤ t < t0 + D,
///   r(t) = 0                                        otherwise.
/// T_e = 0: sharp edges, r = −d on [t0, t0 + D). Breakpoints at the four corners.
class PotholeRoad final : public Road {
 public:
  /// start_s: t0 [s]; depth_m: d [m], finite; duration_s: D > 0 [s]; edge_s: T_e in [0, D/2].
  PotholeRoad(double start_s, double depth_m, double duration_s, double edge_s);
  double height_m(double t_s) const override;
  std::vector<double> breakpoints_s() const override;

 private:
  double start_s_;
  double depth_m_;
  double edge_s_;
  // The corners, as listed in breakpoints_s(): every comparison is against these, so a
  // profile changes piece exactly at its breakpoints (t0 + D − t0 need not equal D).
  double bottom_start_s_;  ///< t0 + T_e
  double bottom_end_s_;    ///< t0 + D − T_e
  double end_s_;           ///< t0 + D
};

/// A sine of amplitude a [m] and frequency f [Hz] between t0 and t1 [s]:
///   r(t) = a sin(2π f (t − t0)) for t0 ≤ t < t1, else 0.
/// Continuous at t0 (its slope jumps); jumps at t1 unless t1 − t0 is a multiple of 1/(2f).
/// t1 = +∞ runs for ever. Breakpoints: t0 and a finite t1.
class SineRoad final : public Road {
 public:
  /// amplitude_m: a [m], finite; frequency_Hz: f > 0; start_s: t0, finite; end_s: t1 ≥ t0
  /// (may be +∞; t1 = t0 gives a flat road).
  SineRoad(double amplitude_m, double frequency_Hz, double start_s, double end_s);
  double height_m(double t_s) const override;
  std::vector<double> breakpoints_s() const override;

 private:
  double amplitude_m_;
  double angular_frequency_rad_s_;
  double start_s_;
  double end_s_;
};

/// A swept sine (chirp) of amplitude a [m] from f0 to f1 [Hz] over T [s] starting at t0 [s]:
///   r(t) = a sin φ(τ), τ = t − t0, for 0 ≤ τ < T, else 0, with φ(τ) = 2π ∫_0^τ f(s) ds:
///   linear:      f(τ) = f0 + (f1 − f0) τ/T,   φ(τ) = 2π (f0 τ + (f1 − f0) τ²/(2T));
///   logarithmic: f(τ) = f0 k^(τ/T), k = f1/f0, φ(τ) = 2π f0 T (k^(τ/T) − 1)/ln k
///                (the linear formula when f1 = f0).
/// Continuous at t0 (φ(0) = 0); jumps at t0 + T unless φ(T) is a multiple of π.
/// Breakpoints: t0 and t0 + T.
class SweptSineRoad final : public Road {
 public:
  /// amplitude_m: a [m]; f_start_Hz, f_end_Hz: f0, f1 > 0 [Hz]; start_s: t0 [s];
  /// duration_s: T > 0 [s]; logarithmic: exponential rather than linear frequency sweep.
  SweptSineRoad(double amplitude_m, double f_start_Hz, double f_end_Hz, double start_s,
                double duration_s, bool logarithmic);
  double height_m(double t_s) const override;
  std::vector<double> breakpoints_s() const override;
  /// Instantaneous frequency f(τ) [Hz] at time t [s] inside the sweep (dφ/dt / 2π).
  double frequency_Hz(double t_s) const;

 private:
  double amplitude_m_;
  double f_start_Hz_;
  double f_end_Hz_;
  double start_s_;
  double duration_s_;
  double end_s_;  ///< t0 + T
  bool logarithmic_;
  double log_ratio_;  ///< ln(f1/f0), 0 for a linear sweep or f1 = f0
};

/// A measured profile r(t) [m] through samples (t_k, r_k), interpolated by the monotone C¹
/// piecewise cubic of MonotoneCubic (PCHIP): it passes through every sample, has no kinks at
/// the samples and never overshoots them. r = r_0 before t_0 and r = r_{n−1} after t_{n−1}.
/// Breakpoints: t_0 and t_{n−1} only (the slope may jump there; inside, the curvature jumps
/// at every sample, which the integrator's error control handles).
class TabulatedRoad final : public Road {
 public:
  /// t_s strictly increasing [s], height_m [m], same size ≥ 2, all finite; otherwise throws
  /// std::invalid_argument naming the index and the values.
  TabulatedRoad(std::vector<double> t_s, std::vector<double> height_m);
  double height_m(double t_s) const override { return curve_.value(t_s); }
  std::vector<double> breakpoints_s() const override { return {curve_.x_front(), curve_.x_back()}; }
  const MonotoneCubic& curve() const { return curve_; }

 private:
  MonotoneCubic curve_;
};

/// The sum of several roads: r(t) = Σ r_i(t); breakpoints are the union of theirs.
class SumRoad final : public Road {
 public:
  /// Throws std::invalid_argument if a part is null.
  explicit SumRoad(std::vector<std::shared_ptr<const Road>> parts);
  double height_m(double t_s) const override;
  std::vector<double> breakpoints_s() const override;
  const std::vector<std::shared_ptr<const Road>>& parts() const { return parts_; }

 private:
  std::vector<std::shared_ptr<const Road>> parts_;
};

/// `count` cosine bumps [5.2] of amplitude a [m] (height 2a) and frequency f [Hz], the k-th
/// starting at start_s + k · spacing_s (k = 0 … count − 1), as a CosineBumpRoad. Bumps closer
/// than 1/f overlap and add. count = 0 gives a flat road. Throws std::invalid_argument for
/// count < 0, f ≤ 0, spacing_s < 0 or non-finite values.
std::shared_ptr<const Road> make_bump_train(double start_s, double amplitude_m, double frequency_Hz,
                                            int count, double spacing_s);

}  // namespace airsusp::physics
