// Tests of the sampled LQR (include/airsusp/control/lqr.hpp): the linear model against
// finite differences of the nonlinear plant, the zero-order-hold discretisation of the model
// and of the cost against direct integration, the Riccati solution (residual, stability,
// its value as the cost of the sampled loop), the continuous-time limit against the
// Hamiltonian's stable eigenvectors, the controller's step, and the closed loop on test 2's
// 5 cm bump (SPEC §3) against the passive car with RK4 between 1 ms ECU samples.

#include "airsusp/control/lqr.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <new>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "../support/counting_allocator.hpp"
#include "airsusp/control/valve_inversion.hpp"
#include "airsusp/physics/air_spring_table.hpp"
#include "airsusp/physics/quarter_car.hpp"
#include "bump_harness.hpp"

namespace airsusp::control {
namespace {

using physics::ActivePlant;
using physics::ActivePlantParams;
using physics::ActiveState;
using physics::kBodyPosition;
using physics::kBodyVelocity;
using physics::kPressure;
using physics::kWheelPosition;
using physics::kWheelVelocity;
using physics::PlantInputs;
using Vector5 = Eigen::Matrix<double, 5, 1>;

constexpr double kSampleRate_Hz = 1000.0;
constexpr double kSamplePeriod_s = 1.0 / kSampleRate_Hz;

/// Scales of the states (1 cm, 0.1 m/s, 1 cm, 0.1 m/s, 0.1 bar) and of the flow (1 g/s) in
/// which matrices of very different units can be compared entry by entry.
const Vector5 kScale = (Vector5() << 1e-2, 1e-1, 1e-2, 1e-1, 1e4).finished();
constexpr double kFlowScale = 1e-3;

LqrStateMatrix scaled_state_matrix(const LqrStateMatrix& a) {  // S⁻¹ A S
  return kScale.cwiseInverse().asDiagonal() * a * kScale.asDiagonal();
}
LqrStateMatrix scaled_form(const LqrStateMatrix& p) {  // S P S, for quadratic forms
  return kScale.asDiagonal() * p * kScale.asDiagonal();
}
LqrGain scaled_gain(const LqrGain& k) {  // K S / s_u
  return k * kScale.asDiagonal() / kFlowScale;
}

Vector5 deviation(const ActiveState& x, double p0) {
  return (Vector5() << x[0], x[1], x[2], x[3], x[4] - p0).finished();
}

TEST(Lqr, LinearModelMatchesFiniteDifferencesOfThePlantAtEquilibrium) {
  const ActivePlantParams model;
  const ActivePlant plant(model);
  const double p0 = plant.static_pressure();
  LqrStateMatrix a_c;
  LqrInputMatrix b_c;
  Eigen::Matrix<double, 4, 5> c_y;
  linear_model(model, a_c, b_c, c_y);

  const ActiveState rest{0.0, 0.0, 0.0, 0.0, p0};
  auto rate = [&](const ActiveState& x, double u) {
    const ActiveState r = plant.derivatives(x, u, PlantInputs{});
    return (Vector5() << r[0], r[1], r[2], r[3], r[4]).finished();
  };
  // ∂f/∂z by central differences, steps 1e-6 of each state's scale.
  for (int j = 0; j < 5; ++j) {
    const double h = 1e-6 * kScale(j);
    ActiveState plus = rest, minus = rest;
    plus[j] += h;
    minus[j] -= h;
    const Vector5 column = (rate(plus, 0.0) - rate(minus, 0.0)) / (2.0 * h);
    for (int i = 0; i < 5; ++i) {
      const double tolerance = 1e-6 * (std::fabs(a_c(i, j)) + kScale(i) / kScale(j));
      EXPECT_NEAR(column(i), a_c(i, j), tolerance) << "∂f" << i << "/∂z" << j;
    }
  }
  // ∂f/∂ṁ: the plant driven by the command that the valve inversion gives for ±δ.
  const double flow = 1e-5;
  const double charge = invert_valve(model.valve, model.gas, +flow, p0).command_V;
  const double vent = invert_valve(model.valve, model.gas, -flow, p0).command_V;
  ASSERT_GT(charge, 0.0);
  ASSERT_LT(vent, 0.0);
  const Vector5 b_fd = (rate(rest, charge) - rate(rest, vent)) / (2.0 * flow);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(b_fd(i), b_c(i), 1e-9 * b_c.norm()) << i;
  // and the output: body acceleration is the model's x2' row, travel x1 − x3.
  EXPECT_TRUE(c_y.row(0).isApprox(a_c.row(kBodyVelocity)));
  const Vector5 z = (Vector5() << 0.01, 0.2, -0.005, 0.5, 2e4).finished();
  ActiveState x{z(0), z(1), z(2), z(3), p0 + z(4)};
  EXPECT_NEAR(c_y.row(1).dot(z), 0.015, 1e-15);
  EXPECT_NEAR(c_y.row(0).dot(z), rate(x, 0.0)(kBodyVelocity), 1e-12);
}

TEST(Lqr, LinearModelOfATabulatedSpringMatchesFiniteDifferences) {
  // A height-dependent spring: A(ζ) and V(ζ) from a table, the force (P − Patm) A(ζ).
  ActivePlantParams model;
  model.spring_table =
      std::make_shared<const physics::TabulatedAirSpring>(physics::default_double_convoluted_table(
          model.spring.effective_area_m2, model.spring.static_volume_m3, 0.1));
  const ActivePlant plant(model);
  const double p0 = plant.static_pressure();
  LqrStateMatrix a_c;
  LqrInputMatrix b_c;
  Eigen::Matrix<double, 4, 5> c_y;
  linear_model(model, a_c, b_c, c_y);
  const ActiveState rest{0.0, 0.0, 0.0, 0.0, p0};
  auto rate = [&](const ActiveState& x) {
    const ActiveState r = plant.derivatives(x, 0.0, PlantInputs{});
    return (Vector5() << r[0], r[1], r[2], r[3], r[4]).finished();
  };
  for (int j = 0; j < 5; ++j) {
    const double h = 1e-6 * kScale(j);
    ActiveState plus = rest, minus = rest;
    plus[j] += h;
    minus[j] -= h;
    const Vector5 column = (rate(plus) - rate(minus)) / (2.0 * h);
    for (int i = 0; i < 5; ++i) {
      const double tolerance = 1e-6 * (std::fabs(a_c(i, j)) + kScale(i) / kScale(j));
      EXPECT_NEAR(column(i), a_c(i, j), tolerance) << "∂f" << i << "/∂z" << j;
    }
  }
  // The area's slope stiffens the suspension: the body row differs from the constant spring's.
  LqrStateMatrix a_const;
  linear_model(ActivePlantParams{}, a_const, b_c, c_y);
  EXPECT_GT(std::fabs(a_c(kBodyVelocity, kBodyPosition) - a_const(kBodyVelocity, kBodyPosition)),
            1.0);
  EXPECT_NO_THROW(design_lqr(model, LqrWeights{}, kSampleRate_Hz));
}

/// Integrates the linear model z' = Ac z + Bc ṁ, ṁ held, with its running cost
/// c' = zᵀ Qc z + Rc ṁ² (Nc = 0), by RK4 with `steps` steps over `duration_s`.
struct LinearRun {
  Vector5 z;
  double cost;
};
LinearRun integrate_linear(const LqrDesign& d, Vector5 z, double flow, double duration_s,
                           int steps) {
  const double h = duration_s / steps;
  double cost = 0.0;
  auto f = [&](const Vector5& s) { return Vector5(d.a_c * s + d.b_c * flow); };
  auto g = [&](const Vector5& s) { return s.dot(d.q_c * s) + d.r_c * flow * flow; };
  for (int i = 0; i < steps; ++i) {
    const Vector5 k1 = f(z), k2 = f(z + 0.5 * h * k1), k3 = f(z + 0.5 * h * k2), k4 = f(z + h * k3);
    const double c1 = g(z), c2 = g(z + 0.5 * h * k1), c3 = g(z + 0.5 * h * k2), c4 = g(z + h * k3);
    z += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    cost += h / 6.0 * (c1 + 2.0 * c2 + 2.0 * c3 + c4);
  }
  return {z, cost};
}

TEST(Lqr, ZeroOrderHoldMatchesIntegrationOfTheModel) {
  const LqrDesign d = design_lqr(ActivePlantParams{}, LqrWeights{}, kSampleRate_Hz);
  EXPECT_DOUBLE_EQ(d.sample_period_s, kSamplePeriod_s);
  // Columns of Ad from unit initial states, Bd from a unit flow, integrated over T.
  for (int j = 0; j < 5; ++j) {
    const LinearRun run =
        integrate_linear(d, kScale(j) * Vector5::Unit(j), 0.0, kSamplePeriod_s, 400);
    for (int i = 0; i < 5; ++i) {
      EXPECT_NEAR(run.z(i) / kScale(i), d.a_d(i, j) * kScale(j) / kScale(i), 1e-11) << i << j;
    }
  }
  const LinearRun input = integrate_linear(d, Vector5::Zero(), kFlowScale, kSamplePeriod_s, 400);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(input.z(i) / kScale(i), d.b_d(i) * kFlowScale / kScale(i), 1e-11) << i;
  }
}

TEST(Lqr, SampledCostWeightsMatchTheIntegralOfTheContinuousCost) {
  // zᵀ Qd z + 2 zᵀ Nd ṁ + Rd ṁ² must equal ∫₀ᵀ (zᵀ Qc z + Rc ṁ²) dt along the model.
  const LqrDesign d = design_lqr(ActivePlantParams{}, LqrWeights{}, kSampleRate_Hz);
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 20; ++trial) {
    Vector5 z;
    for (int i = 0; i < 5; ++i) z(i) = kScale(i) * normal(rng);
    const double flow = kFlowScale * normal(rng);
    const double sampled = z.dot(d.q_d * z) + 2.0 * flow * z.dot(d.n_d) + d.r_d * flow * flow;
    const double integral = integrate_linear(d, z, flow, kSamplePeriod_s, 400).cost;
    EXPECT_NEAR(sampled, integral, 1e-10 * std::fabs(integral)) << trial;
  }
  EXPECT_GT(d.n_d.norm(), 0.0) << "holding ṁ over T couples it to the state";
  EXPECT_EQ(d.n_c.norm(), 0.0);
}

TEST(Lqr, RiccatiResidualVanishes) {
  for (const double rate_Hz : {100.0, 1000.0, 10000.0}) {
    const LqrDesign d = design_lqr(ActivePlantParams{}, LqrWeights{}, rate_Hz);
    const LqrStateMatrix residual = dare_residual(d, d.p);
    // Relative to the solution entry by entry, |R_ij| / sqrt(P_ii P_jj): invariant under a
    // rescaling of the states, so no entry hides behind another's units.
    for (int i = 0; i < 5; ++i) {
      for (int j = 0; j < 5; ++j) {
        EXPECT_LT(std::fabs(residual(i, j)) / std::sqrt(d.p(i, i) * d.p(j, j)), 1e-9)
            << rate_Hz << " Hz, entry " << i << j;
      }
    }
    const LqrStateMatrix scaled = scaled_form(d.p);
    EXPECT_LT(scaled_form(residual).norm() / scaled.norm(), 1e-9) << rate_Hz;
    EXPECT_TRUE(scaled.isApprox(scaled.transpose(), 1e-12));
    EXPECT_EQ(Eigen::LLT<LqrStateMatrix>(scaled).info(), Eigen::Success) << "P > 0";
    EXPECT_LT(d.doubling_iterations, 40) << rate_Hz;
  }
}

TEST(Lqr, GainIsTheMinimiserOfTheRiccatiEquation) {
  const LqrDesign d = design_lqr(ActivePlantParams{}, LqrWeights{}, kSampleRate_Hz);
  const LqrGain k =
      (d.b_d.transpose() * d.p * d.a_d + d.n_d.transpose()) / (d.r_d + d.b_d.dot(d.p * d.b_d));
  EXPECT_TRUE(scaled_gain(k).isApprox(scaled_gain(d.k), 1e-12));
  LqrController law(ActivePlantParams{}, LqrWeights{}, kSampleRate_Hz);
  EXPECT_TRUE(scaled_gain(law.gain()).isApprox(scaled_gain(d.k), 1e-15));
}

TEST(Lqr, ClosedLoopIsStable) {
  for (const double rate_Hz : {100.0, 1000.0, 10000.0}) {
    const LqrDesign d = design_lqr(ActivePlantParams{}, LqrWeights{}, rate_Hz);
    const LqrStateMatrix closed = d.a_d - d.b_d * d.k;
    const auto eig = closed.eigenvalues();
    for (int i = 0; i < 5; ++i) {
      EXPECT_LT(std::abs(eig(i)), 1.0) << rate_Hz << " Hz";
      EXPECT_LT(std::abs(d.closed_loop_eigenvalues(i)), 1.0) << rate_Hz << " Hz";
    }
    // The reported eigenvalues are those of Ad − Bd K (compare the characteristic sums).
    EXPECT_NEAR(d.closed_loop_eigenvalues.sum().real(), closed.trace(), 1e-9);
    EXPECT_NEAR(std::abs(d.closed_loop_eigenvalues.prod()), std::fabs(closed.determinant()), 1e-9);
  }
}

TEST(Lqr, RiccatiValueIsTheCostOfTheSampledLoop) {
  // From z0, the loop ṁ_k = −K z_k held over each period costs J = z0ᵀ P z0 in the continuous
  // cost ∫ (yᵀ W y + w_flow ṁ²) dt; integrate it directly.
  const LqrDesign d = design_lqr(ActivePlantParams{}, LqrWeights{}, kSampleRate_Hz);
  const Vector5 z0 = (Vector5() << 0.01, -0.05, 0.002, 0.1, -3e3).finished();
  Vector5 z = z0;
  double cost = 0.0;
  for (int k = 0; k < 20000; ++k) {  // 20 s; the slowest mode decays well before
    const double flow = -d.k.dot(z);
    const LinearRun run = integrate_linear(d, z, flow, kSamplePeriod_s, 8);
    z = run.z;
    cost += run.cost;
  }
  EXPECT_LT(scaled_form(LqrStateMatrix(z * z.transpose())).norm(), 1e-20);
  EXPECT_NEAR(cost, z0.dot(d.p * z0), 1e-7 * cost);
}

/// The continuous LQR gain for (Ac, Bc, Qc, Rc) (Nc = 0) from the stable invariant subspace
/// of the Hamiltonian [A −B R⁻¹ Bᵀ; −Q −Aᵀ], in the scaled coordinates.
LqrGain continuous_gain(const LqrDesign& d) {
  const LqrStateMatrix a = scaled_state_matrix(d.a_c);
  const LqrInputMatrix b = kScale.cwiseInverse().asDiagonal() * d.b_c * kFlowScale;
  const LqrStateMatrix q = scaled_form(d.q_c);
  const double r = d.r_c * kFlowScale * kFlowScale;
  Eigen::Matrix<double, 10, 10> hamiltonian;
  hamiltonian << a, -b * b.transpose() / r, -q, -a.transpose();
  const Eigen::EigenSolver<Eigen::Matrix<double, 10, 10>> solver(hamiltonian);
  Eigen::Matrix<std::complex<double>, 10, 5> stable;
  int count = 0;
  for (int i = 0; i < 10; ++i) {
    if (solver.eigenvalues()(i).real() < 0.0) {
      EXPECT_LT(count, 5);
      if (count < 5) stable.col(count) = solver.eigenvectors().col(i);
      ++count;
    }
  }
  EXPECT_EQ(count, 5);
  const Eigen::Matrix<std::complex<double>, 5, 5> x1 = stable.topRows<5>();
  const Eigen::Matrix<std::complex<double>, 5, 5> x2 = stable.bottomRows<5>();
  const Eigen::Matrix<std::complex<double>, 5, 5> p = x2 * x1.inverse();
  EXPECT_LT(p.imag().norm(), 1e-8 * p.real().norm());
  const LqrStateMatrix p_real = p.real();
  const LqrGain k_scaled = b.transpose() * p_real / r;  // K̃ = R̃⁻¹ B̃ᵀ P̃
  return k_scaled * kFlowScale * kScale.cwiseInverse().asDiagonal();
}

TEST(Lqr, FastSamplingApproachesTheContinuousGain) {
  const ActivePlantParams model;
  const LqrDesign d10k = design_lqr(model, LqrWeights{}, 10000.0);
  const LqrDesign d20k = design_lqr(model, LqrWeights{}, 20000.0);
  const LqrGain k_c = scaled_gain(continuous_gain(d10k));
  const double error10k = (scaled_gain(d10k.k) - k_c).norm() / k_c.norm();
  const double error20k = (scaled_gain(d20k.k) - k_c).norm() / k_c.norm();
  std::printf("LQR gain: |K(10 kHz) − Kc| / |Kc| = %.2e, at 20 kHz %.2e\n", error10k, error20k);
  EXPECT_LT(error10k, 0.03);
  // The sampled design is first order in T: halving T halves the gap, and the Richardson
  // extrapolation 2 K(T/2) − K(T) removes it.
  EXPECT_NEAR(error10k / error20k, 2.0, 0.1);
  const LqrGain extrapolated = 2.0 * scaled_gain(d20k.k) - scaled_gain(d10k.k);
  EXPECT_LT((extrapolated - k_c).norm() / k_c.norm(), 1e-3);
  // At 1 kHz the gain still has the continuous one's signs.
  const LqrGain k1k = scaled_gain(design_lqr(model, LqrWeights{}, 1000.0).k);
  for (int i = 0; i < 5; ++i) {
    if (std::fabs(k_c(i)) > 0.05 * k_c.norm()) {
      EXPECT_GT(k1k(i) * k_c(i), 0.0) << i;
    }
  }
}

TEST(Lqr, WeightsThatLeaveTheRideHeightModeUnseenAreRejected) {
  // With no travel weight, the level mode (more air, body higher, at rest; eigenvalue 0)
  // is unobservable in the cost: no stabilising Riccati solution exists.
  LqrWeights w;
  w.travel = 0.0;
  EXPECT_THROW(design_lqr(ActivePlantParams{}, w, kSampleRate_Hz), std::runtime_error);
  w = LqrWeights{};
  w.body_accel = -1.0;
  EXPECT_THROW(design_lqr(ActivePlantParams{}, w, kSampleRate_Hz), std::invalid_argument);
  w = LqrWeights{};
  w.mass_flow = 0.0;
  EXPECT_THROW(design_lqr(ActivePlantParams{}, w, kSampleRate_Hz), std::invalid_argument);
  EXPECT_THROW(design_lqr(ActivePlantParams{}, LqrWeights{}, 0.0), std::invalid_argument);
  EXPECT_THROW(LqrController(ActivePlantParams{}, LqrWeights{}, kSampleRate_Hz, 0.0),
               std::invalid_argument);
}

TEST(Lqr, StepIsMinusKzThroughTheValveInversionClipped) {
  const ActivePlantParams model;
  // Without levelling: the static pressure stays the one learned at rest.
  LqrController law(model, LqrWeights{}, kSampleRate_Hz, 5.0,
                    std::numeric_limits<double>::infinity());
  const double p0 = law.static_pressure_Pa();
  EXPECT_EQ(law.name(), "lqr");
  const ControlDecision rest =
      law.step(Measurement{0.0, {0.0, 0.0, 0.0, 0.0, p0}}, kSamplePeriod_s);
  EXPECT_EQ(rest.command_V, 0.0);
  EXPECT_FALSE(rest.saturated);

  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int clipped = 0, free = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    const ActiveState x{0.05 * unit(rng), 0.5 * unit(rng), 0.02 * unit(rng), 1.0 * unit(rng),
                        p0 + 2e5 * unit(rng)};
    const ControlDecision d = law.step(Measurement{0.0, x}, kSamplePeriod_s);
    const double flow = -law.gain().dot(deviation(x, p0));
    ASSERT_NEAR(d.desired_mass_flow_kg_s, flow, 1e-12 * std::fabs(flow) + 1e-18);
    const InvertedCommand raw = invert_valve(model.valve, model.gas, flow, x[kPressure]);
    ASSERT_TRUE(raw.feasible);
    ASSERT_LE(std::fabs(d.command_V), 5.0);
    ASSERT_EQ(d.saturated, std::fabs(raw.command_V) > 5.0);
    if (!d.saturated) {
      ASSERT_NEAR(d.command_V, raw.command_V, 1e-12 * std::fabs(raw.command_V));
      ++free;
    } else {
      ASSERT_EQ(d.command_V, raw.command_V > 0.0 ? 5.0 : -5.0);
      ++clipped;
    }
  }
  EXPECT_GT(clipped, 100);
  EXPECT_GT(free, 100);

  // No pressure drop the right way: venting demanded at atmospheric pressure gives 0 V.
  const double vent_state_x1 = 1.0;  // body far too high: the law vents
  const ActiveState flat{vent_state_x1, 0.0, 0.0, 0.0, model.gas.atmospheric_pressure_Pa};
  const ControlDecision none = law.step(Measurement{0.0, flat}, kSamplePeriod_s);
  ASSERT_LT(none.desired_mass_flow_kg_s, 0.0);
  EXPECT_EQ(none.command_V, 0.0);
  EXPECT_TRUE(none.saturated);
}

TEST(Lqr, StepDoesNotAllocate) {
  const ActivePlantParams model;
  LqrController law(model, LqrWeights{}, kSampleRate_Hz);
  ActiveState x{0.01, 0.1, 0.0, -0.2, law.static_pressure_Pa() + 1e4};
  const long before = g_allocations.load();
  double sum = 0.0;
  for (int i = 0; i < 1000; ++i) {
    x[kWheelVelocity] = 0.001 * i;
    sum += law.step(Measurement{0.0, x}, kSamplePeriod_s).command_V;
  }
  EXPECT_EQ(g_allocations.load(), before);
  EXPECT_TRUE(std::isfinite(sum));
}

// ---- Closed loop on test 2 (tests/control/bump_harness.hpp) --------------------------

using bump_harness::BumpFigures;
using bump_harness::run_bump;
using bump_harness::run_passive_bump;

TEST(Lqr, BeatsThePassiveCarOnTheFiveCentimetreBumpWithinFiveVolts) {
  const BumpFigures passive = run_passive_bump();
  EXPECT_NEAR(passive.peak_accel_m_s2, 4.07, 0.01);
  EXPECT_NEAR(passive.peak_extension_m, 0.0388, 0.0002);
  EXPECT_NEAR(passive.peak_compression_m, -0.0427, 0.0002);

  const ActivePlantParams model;
  LqrController law(model, LqrWeights{}, kSampleRate_Hz);
  const BumpFigures active = run_bump(model, law);
  const LqrGain& k = law.gain();
  std::printf(
      "LQR, test 2 at 1 kHz: K = [%.4g %.4g %.4g %.4g %.4g]; peak |a| %.3f m/s² (passive "
      "%.3f), travel +%.4f/%.4f m (passive +%.4f/%.4f), tyre %.4f m (passive %.4f), command "
      "%.2f…%.2f V, pressure %.3f…%.3f bar, %d saturated samples, travel at 3 s %.2e m\n",
      k(0), k(1), k(2), k(3), k(4), active.peak_accel_m_s2, passive.peak_accel_m_s2,
      active.peak_extension_m, active.peak_compression_m, passive.peak_extension_m,
      passive.peak_compression_m, active.peak_tyre_deflection_m, passive.peak_tyre_deflection_m,
      active.min_command_V, active.max_command_V, active.min_pressure_Pa / 1e5,
      active.max_pressure_Pa / 1e5, active.saturated_samples, active.final_travel_m);
  EXPECT_GE(active.min_command_V, -5.0);
  EXPECT_LE(active.max_command_V, 5.0);
  EXPECT_LT(active.peak_accel_m_s2, 0.87 * passive.peak_accel_m_s2);
  EXPECT_LT(active.peak_extension_m, passive.peak_extension_m);
  EXPECT_GT(active.peak_compression_m, 1.11 * passive.peak_compression_m);
  EXPECT_GT(active.min_pressure_Pa, model.spring.min_pressure_Pa);
  EXPECT_LT(active.max_pressure_Pa, model.spring.max_pressure_Pa);
  EXPECT_LT(std::fabs(active.final_travel_m), 1e-3) << "the travel weight levels the car";
  EXPECT_LT(active.peak_tyre_deflection_m, passive.peak_tyre_deflection_m);
}

}  // namespace
}  // namespace airsusp::control

// ---- The actuator in the design: spool, delay, levelling --------------------------------

namespace airsusp::control {
namespace {

DesignModel with_spool_and_delay(int delay_samples) {
  DesignModel d;
  d.sample_rate_Hz = kSampleRate_Hz;
  physics::SpoolParams spool;
  spool.natural_frequency_Hz = 60.0;
  spool.damping_ratio = 0.7;
  d.spool = spool;
  d.delay_samples = delay_samples;
  return d;
}

TEST(LqrWithActuator, TheSpoolIsTwoStatesBetweenTheCommandedFlowAndThePressure) {
  const LqrDesign d = design_lqr(with_spool_and_delay(0), LqrWeights{});
  ASSERT_EQ(d.a_c.rows(), 7);
  const double wn = 2.0 * std::numbers::pi * 60.0;
  // q̈ = ωn² (ṁ_c − q) − 2 ζ ωn q̇; p' takes (k R T / V0) q, not the input.
  EXPECT_NEAR(d.a_c(6, 5), -wn * wn, 1e-9);
  EXPECT_NEAR(d.a_c(6, 6), -2.0 * 0.7 * wn, 1e-9);
  EXPECT_NEAR(d.b_c(6), wn * wn, 1e-9);
  EXPECT_EQ(d.b_c(kPressure), 0.0);
  LqrStateMatrix a5;
  LqrInputMatrix b5;
  Eigen::Matrix<double, 4, 5> c5;
  linear_model(ActivePlantParams{}, a5, b5, c5);
  EXPECT_EQ(d.a_c(kPressure, 5), b5(kPressure));
  // The Riccati solution, its residual relative to the solution's own scale, stability.
  const Eigen::MatrixXd r = dare_residual(d, d.p);
  for (int i = 0; i < 7; ++i) {
    for (int j = 0; j < 7; ++j) {
      EXPECT_LT(std::fabs(r(i, j)) / std::sqrt(d.p(i, i) * d.p(j, j)), 1e-9) << i << j;
    }
  }
  for (int i = 0; i < d.closed_loop_eigenvalues.size(); ++i) {
    EXPECT_LT(std::abs(d.closed_loop_eigenvalues(i)), 1.0);
  }
}

TEST(LqrWithActuator, ThePredictorRemovesAKnownDelayExactly) {
  // On the design's own linear model, the law fed the state D samples late (and knowing the
  // flows it commanded since) commands −K x_k of the present state x_k, exactly, from the
  // moment its memory holds the true past (k ≥ D).
  const int delay = 3;
  const DesignModel design = with_spool_and_delay(delay);
  const double no_levelling = std::numeric_limits<double>::infinity();
  LqrController law(design, LqrWeights{}, 1e9, no_levelling);  // no clipping: the linear law
  const LqrDesign& d = law.design();
  const double p0 = law.static_pressure_Pa();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(7);
  // The pressure at its static value at first, so that the law learns P̂0 = P0; the spool at
  // rest, as the law's model starts.
  x << 0.004, -0.02, 0.001, 0.05, 0.0, 0.0, 0.0;
  std::vector<Eigen::VectorXd> history(delay + 1, x);  // x_{k−D} … x_k
  double worst = 0.0;
  double largest = 0.0;
  for (int k = 0; k < 200; ++k) {
    const Eigen::VectorXd& late = history.front();
    const ControlDecision dec = law.step(
        Measurement{kSamplePeriod_s * k, {late(0), late(1), late(2), late(3), p0 + late(4)}},
        kSamplePeriod_s);
    ASSERT_EQ(law.static_pressure_estimate().estimate_Pa(), p0);
    const double ideal = -d.k.dot(x);
    if (k >= delay) {
      worst = std::max(worst, std::fabs(dec.desired_mass_flow_kg_s - ideal));
      largest = std::max(largest, std::fabs(ideal));
    }
    x = d.a_d * x + d.b_d * dec.desired_mass_flow_kg_s;
    history.erase(history.begin());
    history.push_back(x);
  }
  EXPECT_GT(largest, 1e-3);
  EXPECT_LT(worst, 1e-12 * largest);
}

TEST(LqrWithActuator, StateRoundTripsThroughGetAndSet) {
  LqrController a(with_spool_and_delay(2), LqrWeights{});
  const double p0 = a.static_pressure_Pa();
  a.step(Measurement{0.0, {0.01, 0.1, 0.0, -0.3, p0 + 1e4}}, kSamplePeriod_s);
  a.step(Measurement{0.001, {0.011, 0.09, 0.001, -0.2, p0 + 2e4}}, kSamplePeriod_s);
  ASSERT_EQ(a.state_size(), 1 + 2 + 2);
  std::vector<double> s(a.state_size());
  a.get_state(s.data());
  LqrController b(with_spool_and_delay(2), LqrWeights{});
  b.set_state(s.data());
  const Measurement next{0.002, {0.012, 0.08, 0.0015, -0.1, p0 + 1.5e4}};
  EXPECT_EQ(a.step(next, kSamplePeriod_s).desired_mass_flow_kg_s,
            b.step(next, kSamplePeriod_s).desired_mass_flow_kg_s);
}

TEST(LqrWithActuator, LevellingLearnsTheLoadFromTheTravel) {
  // The static pressure starts at the first measured pressure and integrates the travel:
  // P̂0_{k+1} = P̂0_k − g T ζ_k with g = K / (A(0) τ).
  const ActivePlantParams model;
  const double tau = 10.0;
  LqrController law(model, LqrWeights{}, kSampleRate_Hz, 5.0, tau);
  const double g = levelling_gain_Pa_m_s(model, tau);
  const double k_closed = model.spring.stiffness_N_m +
                          1.4 * physics::static_pressure_Pa(model) * 0.0075 * 0.0075 / 0.0011;
  EXPECT_NEAR(g, k_closed / (0.0075 * tau), 1e-9 * g);
  const double loaded = 6.5e5;  // a heavier car than designed, at its ride height
  law.step(Measurement{0.0, {0, 0, 0, 0, loaded}}, kSamplePeriod_s);
  EXPECT_EQ(law.static_pressure_estimate().estimate_Pa(), loaded);
  const ControlDecision at_rest =
      law.step(Measurement{0.001, {0, 0, 0, 0, loaded}}, kSamplePeriod_s);
  EXPECT_EQ(at_rest.desired_mass_flow_kg_s, 0.0) << "the loaded car at rest is a rest";
  for (int k = 0; k < 100; ++k) {
    law.step(Measurement{0.002 + 0.001 * k, {-0.01, 0, 0, 0, loaded}}, kSamplePeriod_s);
  }
  EXPECT_NEAR(law.static_pressure_estimate().estimate_Pa(),
              loaded + 100 * g * kSamplePeriod_s * 0.01, 1e-6);
}

}  // namespace
}  // namespace airsusp::control
