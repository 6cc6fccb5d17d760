#include "airsusp/physics/road.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace airsusp::physics {

CosineBumpRoad::CosineBumpRoad(std::vector<CosineBump> bumps) : bumps_(std::move(bumps)) {}

double CosineBumpRoad::height_m(double t_s) const {
  double height = 0.0;
  for (const CosineBump& bump : bumps_) {
    const double end = bump.start_s + 1.0 / bump.frequency_Hz;
    if (t_s >= bump.start_s && t_s <= end) {
      height += bump.amplitude_m *
                (1.0 - std::cos(2.0 * std::numbers::pi * bump.frequency_Hz * (t_s - bump.start_s)));
    }
  }
  return height;
}

std::vector<double> CosineBumpRoad::breakpoints_s() const {
  std::vector<double> times;
  for (const CosineBump& bump : bumps_) {
    times.push_back(bump.start_s);
    times.push_back(bump.start_s + 1.0 / bump.frequency_Hz);
  }
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  return times;
}

}  // namespace airsusp::physics
