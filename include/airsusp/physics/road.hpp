#pragma once
/// Road profiles as seen by the tyre, as functions of time.

#include <memory>
#include <vector>

namespace airsusp::physics {

/// A road height under the tyre r(t) [m], positive up, with the instants where it or one of
/// its derivatives jumps (the integrator restarts there: SPEC §5).
class Road {
 public:
  virtual ~Road() = default;
  /// Road height at time t [s], in m.
  virtual double height_m(double t_s) const = 0;
  /// Instants [s] at which the profile is not smooth, ascending.
  virtual std::vector<double> breakpoints_s() const = 0;
};

/// A flat road: r = 0.
class FlatRoad final : public Road {
 public:
  double height_m(double) const override { return 0.0; }
  std::vector<double> breakpoints_s() const override { return {}; }
};

/// One cosine bump [5.2]: r = a (1 − cos(2π f (t − t0))) for t0 ≤ t ≤ t0 + 1/f, else 0.
/// Its height is 2a; it lasts 1/f.
struct CosineBump {
  double start_s = 0.5;        ///< t0 [s]
  double amplitude_m = 0.025;  ///< a, half the bump height [m]
  double frequency_Hz = 4.0;   ///< f [Hz]
};

/// A sequence of cosine bumps; overlapping bumps add.
class CosineBumpRoad final : public Road {
 public:
  explicit CosineBumpRoad(std::vector<CosineBump> bumps);
  double height_m(double t_s) const override;
  std::vector<double> breakpoints_s() const override;
  const std::vector<CosineBump>& bumps() const { return bumps_; }

 private:
  std::vector<CosineBump> bumps_;
};

}  // namespace airsusp::physics
