#include "airsusp/physics/body_force.hpp"

#include <algorithm>

namespace airsusp::physics {

double BodyForce::force_N(double t_s) const {
  double force = 0.0;
  for (const ForcePulse& pulse : pulses_) {
    if (t_s >= pulse.start_s && t_s < pulse.end_s) force += pulse.force_N;
  }
  return force;
}

std::vector<double> BodyForce::breakpoints_s() const {
  std::vector<double> times;
  for (const ForcePulse& pulse : pulses_) {
    times.push_back(pulse.start_s);
    times.push_back(pulse.end_s);
  }
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  return times;
}

}  // namespace airsusp::physics
