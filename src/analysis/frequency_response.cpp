#include "airsusp/analysis/frequency_response.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

#include "airsusp/analysis/balance.hpp"

namespace airsusp::analysis {

using Complex = std::complex<double>;

Transmissibility transmissibility_of_state(const Eigen::VectorXcd& state, double frequency_Hz,
                                           double tyre_stiffness_N_m) {
  const Complex s(0.0, 2.0 * std::numbers::pi * frequency_Hz);
  Transmissibility t;
  t.body_accel_m_s2_per_m = s * state(physics::kBodyVelocity);
  t.travel_m_per_m = state(physics::kBodyPosition) - state(physics::kWheelPosition);
  t.tyre_load_N_per_m = tyre_stiffness_N_m * (1.0 - state(physics::kWheelPosition));
  return t;
}

Transmissibility passive_transmissibility(const physics::PassivePlantParams& params,
                                          double frequency_Hz) {
  const physics::PassivePlant plant(params);
  const physics::PassivePlantJacobian j = plant.jacobian(physics::PassiveState{});
  Eigen::Matrix4cd shifted;
  const Complex s(0.0, 2.0 * std::numbers::pi * frequency_Hz);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      shifted(r, c) = (r == c ? s : Complex(0.0)) -
                      j[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
    }
  }
  Eigen::Vector4cd road = Eigen::Vector4cd::Zero();
  road(physics::kWheelVelocity) = params.car.tyre_stiffness_N_m / params.car.unsprung_mass_kg;
  const Eigen::VectorXcd state = shifted.partialPivLu().solve(road);
  return transmissibility_of_state(state, frequency_Hz, params.car.tyre_stiffness_N_m);
}

Transmissibility loop_transmissibility(const LinearLoop& loop,
                                       const physics::QuarterCarParams& car, double frequency_Hz) {
  const LoopRoadResponse r = road_response(loop, frequency_Hz);
  return transmissibility_of_state(r.plant_state, frequency_Hz, car.tyre_stiffness_N_m);
}

double closed_loop_spectral_radius(const LinearLoop& loop) {
  if (loop.closed_a.rows() == 0) return 0.0;
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(balance(loop.closed_a).matrix, false);
  double radius = 0.0;
  for (const Complex& z : solver.eigenvalues()) radius = std::max(radius, std::abs(z));
  return radius;
}

std::vector<double> log_spaced_frequencies(double f_min_Hz, double f_max_Hz, int points) {
  std::vector<double> f(static_cast<std::size_t>(std::max(points, 2)));
  const double ratio = std::log(f_max_Hz / f_min_Hz);
  for (std::size_t i = 0; i < f.size(); ++i) {
    f[i] = f_min_Hz * std::exp(ratio * static_cast<double>(i) / static_cast<double>(f.size() - 1));
  }
  f.front() = f_min_Hz;
  f.back() = f_max_Hz;
  return f;
}

}  // namespace airsusp::analysis
