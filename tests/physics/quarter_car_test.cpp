// Physical invariants and analytic solutions of the quarter-car models (SPEC §1; STYLE §9):
// static equilibrium, the isentropic closed spring, passive energy dissipation and the linear
// passive model against its transfer function.

#include "airsusp/physics/quarter_car.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <vector>

#include "airsusp/physics/air_spring.hpp"
#include "airsusp/sim/integrator.hpp"
#include "airsusp/sim/ode_system.hpp"

namespace airsusp::physics {
namespace {

/// One classical fourth-order Runge–Kutta step of y' = f(y) with step h.
template <std::size_t N, typename F>
std::array<double, N> rk4_step(const std::array<double, N>& y, double h, F&& f) {
  auto axpy = [](const std::array<double, N>& a, double s, const std::array<double, N>& b) {
    std::array<double, N> r{};
    for (std::size_t i = 0; i < N; ++i) r[i] = a[i] + s * b[i];
    return r;
  };
  const auto k1 = f(y);
  const auto k2 = f(axpy(y, 0.5 * h, k1));
  const auto k3 = f(axpy(y, 0.5 * h, k2));
  const auto k4 = f(axpy(y, h, k3));
  std::array<double, N> next{};
  for (std::size_t i = 0; i < N; ++i) {
    next[i] = y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  }
  return next;
}

// ---------------------------------------------------------------------------------------------
// Static equilibrium
// ---------------------------------------------------------------------------------------------

/// The air spring carries the body weight: P0 = Patm + Mb g / A = 4.7932 bar (Table A.1).
TEST(QuarterCarTest, StaticPressureCarriesBodyWeight) {
  const ActivePlantParams params;
  EXPECT_NEAR(static_pressure_Pa(params), 4.7932e5, 1.0);
  EXPECT_NEAR(static_pressure_Pa(params), 1.0e5 + 290.0 * 9.81 / 0.0075, 1e-9);
  EXPECT_DOUBLE_EQ(ActivePlant(params).static_pressure(), static_pressure_Pa(params));
}

/// At static equilibrium (zero deviations, P = P0, valve closed, flat road, no force) the
/// active plant is at rest: every derivative is zero, for the thesis' and an enlarged area.
TEST(QuarterCarTest, ActiveStaticEquilibriumIsAtRest) {
  for (double area : {0.0075, 0.021}) {
    ActivePlantParams params;
    params.spring.effective_area_m2 = area;
    const ActivePlant plant(params);
    const ActiveState x{0.0, 0.0, 0.0, 0.0, plant.static_pressure()};
    const ActiveState dx = plant.derivatives(x, 0.0, PlantInputs{});
    for (std::size_t i = 0; i < dx.size(); ++i) EXPECT_EQ(dx[i], 0.0) << "state " << i;
    EXPECT_EQ(plant.suspension_force_N(x), 0.0);
  }
}

/// The passive reference is at rest at zero deviation on a flat road.
TEST(QuarterCarTest, PassiveStaticEquilibriumIsAtRest) {
  const PassivePlant plant(PassivePlantParams{});
  const PassiveState dx = plant.derivatives(PassiveState{}, PlantInputs{});
  for (std::size_t i = 0; i < dx.size(); ++i) EXPECT_EQ(dx[i], 0.0) << "state " << i;
  EXPECT_EQ(plant.energy_J(PassiveState{}, 0.0), 0.0);
}

/// Newton's law of each mass with the forces written out by hand (SPEC §1 [2.3, 2.4, 3.7]).
TEST(QuarterCarTest, ActiveDerivativesMatchEquationsOfMotion) {
  const ActivePlantParams p;
  const ActivePlant plant(p);
  const ActiveState x{0.012, -0.3, -0.004, 0.8, 5.2e5};
  const PlantInputs in{0.01, -150.0};
  const double u = 1.3;
  const ActiveState dx = plant.derivatives(x, u, in);
  const double zeta = x[0] - x[2];
  const double zeta_rate = x[1] - x[3];
  const double gauge = x[4] - static_pressure_Pa(p);
  const double suspension = -20000.0 * zeta - 1000.0 * zeta_rate + 0.0075 * gauge;
  EXPECT_DOUBLE_EQ(dx[0], x[1]);
  EXPECT_NEAR(dx[1], (suspension + in.body_force_N) / 290.0, 1e-12);
  EXPECT_DOUBLE_EQ(dx[2], x[3]);
  EXPECT_NEAR(dx[3], (-suspension - 190000.0 * (x[2] - in.road_m)) / 59.0, 1e-11);
  const double volume = 0.0011 + 0.0075 * zeta;
  const double flow = valve_mass_flow_kg_s(p.valve, p.gas, u, x[4]);
  const double expected_rate =
      (1.4 * 287.0 * 290.0 * flow - 1.4 * x[4] * 0.0075 * zeta_rate) / volume;
  EXPECT_NEAR(dx[4], expected_rate, 1e-9 * std::fabs(expected_rate));
}

// ---------------------------------------------------------------------------------------------
// Closed air spring: P V^k = const
// ---------------------------------------------------------------------------------------------

/// With the valve closed the spring is a closed polytropic volume: P V^k stays constant
/// along any motion (P' = −k P A ζ' / V and V' = A ζ'). Integrated from an initial body
/// displacement and velocity with fine fixed-step RK4, the invariant holds to 1e-9 relative
/// while the pressure itself swings by tens of percent.
TEST(QuarterCarTest, ClosedSpringIsPolytropic) {
  const ActivePlantParams params;
  const ActivePlant plant(params);
  const double k = params.gas.polytropic_exponent;
  auto invariant = [&](const ActiveState& x) {
    const double volume = air_spring_volume_m3(params.spring, x[0] - x[2]);
    return x[4] * std::pow(volume, k);
  };
  ActiveState x{0.04, 0.6, -0.01, -0.5, plant.static_pressure()};
  const double reference = invariant(x);
  auto f = [&](const ActiveState& y) { return plant.derivatives(y, 0.0, PlantInputs{}); };
  constexpr double kStep = 1.0e-5;
  constexpr int kSteps = 100000;  // 1 s
  double min_pressure = x[4];
  double max_pressure = x[4];
  double worst = 0.0;
  for (int i = 0; i < kSteps; ++i) {
    x = rk4_step(x, kStep, f);
    worst = std::max(worst, std::fabs(invariant(x) / reference - 1.0));
    min_pressure = std::min(min_pressure, x[4]);
    max_pressure = std::max(max_pressure, x[4]);
  }
  EXPECT_LT(worst, 1e-9);
  // The motion really compresses and expands the spring.
  EXPECT_LT(min_pressure, 0.85 * plant.static_pressure());
  EXPECT_GT(max_pressure, 1.15 * plant.static_pressure());
}

/// The pressure rate [3.7] splits into the flow term k R T ṁ / V and the compression term
/// −k P A ζ' / V.
TEST(QuarterCarTest, PressureRateTerms) {
  const AirSpringParams spring;
  const GasParams gas;
  const double volume = air_spring_volume_m3(spring, 0.02);
  EXPECT_DOUBLE_EQ(volume, 0.0011 + 0.0075 * 0.02);
  EXPECT_NEAR(air_spring_pressure_rate_Pa_s(spring, gas, 5e5, 0.02, 0.0, 1e-3),
              1.4 * 287.0 * 290.0 * 1e-3 / volume, 1e-6);
  EXPECT_NEAR(air_spring_pressure_rate_Pa_s(spring, gas, 5e5, 0.02, 0.4, 0.0),
              -1.4 * 5e5 * 0.0075 * 0.4 / volume, 1e-6);
}

// ---------------------------------------------------------------------------------------------
// Passive energy
// ---------------------------------------------------------------------------------------------

/// On a flat road the passive suspension only dissipates: dE/dt = −Ca ζ'². The mechanical
/// energy never grows from sample to sample, is strictly lower at the end, and its loss equals
/// the energy dissipated in the damper, ∫ Ca ζ'² dt.
TEST(QuarterCarTest, PassiveEnergyNeverGrowsOnFlatRoad) {
  const PassivePlantParams params;
  const PassivePlant plant(params);
  PassiveState x{0.05, 0.3, -0.02, 1.0};
  auto f = [&](const PassiveState& y) { return plant.derivatives(y, PlantInputs{}); };
  auto damper_power = [&](const PassiveState& y) {
    const double rate = y[1] - y[3];
    return params.car.damping_N_s_m * rate * rate;
  };
  const double initial = plant.energy_J(x, 0.0);
  ASSERT_GT(initial, 1.0);
  constexpr double kStep = 1.0e-4;
  constexpr int kSteps = 30000;  // 3 s
  double previous = initial;
  double dissipated = 0.0;
  double power_before = damper_power(x);
  for (int i = 0; i < kSteps; ++i) {
    x = rk4_step(x, kStep, f);
    const double energy = plant.energy_J(x, 0.0);
    ASSERT_LE(energy, previous * (1.0 + 1e-9)) << "step " << i;
    previous = energy;
    const double power_after = damper_power(x);
    dissipated += 0.5 * kStep * (power_before + power_after);  // trapezoid
    power_before = power_after;
  }
  EXPECT_LT(previous, 0.05 * initial);
  EXPECT_NEAR(initial - previous, dissipated, 1e-5 * initial);
}

// ---------------------------------------------------------------------------------------------
// The unilateral tyre
// ---------------------------------------------------------------------------------------------

/// The tyre pushes and never pulls: F_c = max(0, F_static + Kt (r − x3)), the static wheel
/// load (290 + 59) · 9.81 = 3423.69 N at rest, zero from the lift-off deflection
/// F_static / Kt = 18.02 mm on, continuous there; the dynamic load F_c − F_static is the
/// linear Kt (r − x3) in contact and −F_static beyond.
TEST(QuarterCarTest, TheTyrePushesAndNeverPulls) {
  const QuarterCarParams car;
  const double f_static = static_wheel_load_N(car);
  EXPECT_NEAR(f_static, 3423.69, 1e-9);
  const double lift_off = f_static / car.tyre_stiffness_N_m;
  EXPECT_NEAR(lift_off, 0.018019, 1e-6);
  const TyreLoad rest = tyre_load(car, f_static, 0.0, 0.0);
  EXPECT_EQ(rest.contact_force_N, f_static);
  EXPECT_EQ(rest.dynamic_load_N, 0.0);
  EXPECT_TRUE(rest.in_contact);
  for (double road : {-0.04, 0.0, 0.03}) {
    // Compressed by 1 cm, lightly loaded at 0.99 of the lift-off, and 1 cm in the air.
    const TyreLoad pressed = tyre_load(car, f_static, road - 0.01, road);
    EXPECT_NEAR(pressed.dynamic_load_N, 0.01 * car.tyre_stiffness_N_m, 1e-9);
    EXPECT_NEAR(pressed.contact_force_N, f_static + 1900.0, 1e-9);
    const TyreLoad light = tyre_load(car, f_static, road + 0.99 * lift_off, road);
    EXPECT_TRUE(light.in_contact);
    EXPECT_NEAR(light.contact_force_N, 0.01 * f_static, 1e-9);
    EXPECT_NEAR(light.dynamic_load_N, -0.99 * f_static, 1e-9);
    const TyreLoad flying = tyre_load(car, f_static, road + lift_off + 0.01, road);
    EXPECT_FALSE(flying.in_contact);
    EXPECT_EQ(flying.contact_force_N, 0.0);
    EXPECT_EQ(flying.dynamic_load_N, -f_static);
    EXPECT_NEAR(flying.contact_margin_N, -1900.0, 1e-9);
    // Continuous at the lift-off: both sides tend to F_c = 0.
    const TyreLoad below = tyre_load(car, f_static, road + lift_off * (1.0 - 1e-12), road);
    const TyreLoad above = tyre_load(car, f_static, road + lift_off * (1.0 + 1e-12), road);
    EXPECT_NEAR(below.contact_force_N, 0.0, 1e-8);
    EXPECT_NEAR(below.dynamic_load_N, above.dynamic_load_N, 1e-8);
  }
}

/// With the wheel off the road only gravity acts on the car from outside: the momentum of
/// body and wheel, Mb x2 + Mus x4, changes at F_d − (Mb + Mus) g in deviation coordinates
/// (the road's static load F_static is gone), whatever the suspension does; and the wheel
/// alone falls under gravity plus the suspension force, Mus x4' = −F_susp − F_static. In
/// contact the same sum is F_d + Kt (r − x3). Both plants, random states.
TEST(QuarterCarTest, AFlyingCarFallsUnderGravityAlone) {
  const ActivePlant active{ActivePlantParams{}};
  const PassivePlant passive{PassivePlantParams{}};
  const QuarterCarParams car;
  const double f_static = static_wheel_load_N(car);
  const double lift_off = f_static / car.tyre_stiffness_N_m;
  std::mt19937_64 g(7);
  auto uniform = [&](double a, double b) {
    return std::uniform_real_distribution<double>(a, b)(g);
  };
  for (int i = 0; i < 50; ++i) {
    const bool flying = i % 2 == 0;
    const double road = uniform(-0.05, 0.05);
    const double x3 = road + (flying ? lift_off + uniform(1e-4, 0.05) : uniform(-0.03, lift_off));
    const ActiveState xa{x3 + uniform(-0.05, 0.05), uniform(-1, 1), x3, uniform(-2, 2),
                         uniform(3e5, 7e5)};
    const PassiveState xp{xa[0], xa[1], xa[2], xa[3]};
    const PlantInputs in{road, uniform(-2000.0, 2000.0)};
    const double external = flying ? in.body_force_N - f_static
                                   : in.body_force_N + car.tyre_stiffness_N_m * (road - x3);
    const ActiveState da = active.derivatives(xa, uniform(-5, 5), in);
    EXPECT_NEAR(car.sprung_mass_kg * da[kBodyVelocity] + car.unsprung_mass_kg * da[kWheelVelocity],
                external, 1e-9 * f_static);
    const PassiveState dp = passive.derivatives(xp, in);
    EXPECT_NEAR(car.sprung_mass_kg * dp[kBodyVelocity] + car.unsprung_mass_kg * dp[kWheelVelocity],
                external, 1e-9 * f_static);
    if (flying) {
      EXPECT_NEAR(car.unsprung_mass_kg * da[kWheelVelocity],
                  -active.suspension_force_N(xa) - f_static, 1e-9 * f_static);
    }
  }
}

/// Dropped from 5 cm above the road at rest, the passive car flies, lands and settles:
/// its energy (with the tyre's potential continued beyond lift-off as gravity's work) never
/// grows and ends lower than it began, its loss being what the damper dissipated.
TEST(QuarterCarTest, PassiveEnergyNeverGrowsThroughFlightsAndLandings) {
  const PassivePlantParams params;
  const PassivePlant plant(params);
  PassiveState x{0.05, 0.0, 0.05, 0.0};
  auto f = [&](const PassiveState& y) { return plant.derivatives(y, PlantInputs{}); };
  auto damper_power = [&](const PassiveState& y) {
    const double rate = y[1] - y[3];
    return params.car.damping_N_s_m * rate * rate;
  };
  const double initial = plant.energy_J(x, 0.0);
  // Mb g h + Mus g h less the tyre's static deflection energy: (Mb + Mus) g (h − δ_s / 2).
  const double lift_off = static_wheel_load_N(params.car) / params.car.tyre_stiffness_N_m;
  EXPECT_NEAR(initial, static_wheel_load_N(params.car) * (0.05 - 0.5 * lift_off), 1e-9);
  constexpr double kStep = 1.0e-5;
  constexpr int kSteps = 300000;  // 3 s
  double previous = initial;
  double dissipated = 0.0;
  double power_before = damper_power(x);
  int landings = 0;
  bool in_contact = plant.tyre(x, 0.0).in_contact;
  EXPECT_FALSE(in_contact);
  for (int i = 0; i < kSteps; ++i) {
    x = rk4_step(x, kStep, f);
    const double energy = plant.energy_J(x, 0.0);
    ASSERT_LE(energy, previous + 1e-9 * initial) << "step " << i;
    previous = energy;
    const double power_after = damper_power(x);
    dissipated += 0.5 * kStep * (power_before + power_after);
    power_before = power_after;
    const bool contact = plant.tyre(x, 0.0).in_contact;
    if (contact && !in_contact) ++landings;
    in_contact = contact;
  }
  EXPECT_GE(landings, 1);
  EXPECT_TRUE(in_contact);
  EXPECT_LT(previous, 0.05 * initial);
  EXPECT_NEAR(initial - previous, dissipated, 1e-5 * initial);
}

// ---------------------------------------------------------------------------------------------
// Linear passive model against its transfer function
// ---------------------------------------------------------------------------------------------

/// Passive plant driven by r(t) = r0 sin(ω t) on a flat-force road, for CVODE.
class SineRoadPassive final : public sim::OdeSystem {
 public:
  SineRoadPassive(const PassivePlant& plant, double amplitude_m, double omega_rad_s)
      : plant_(plant), amplitude_m_(amplitude_m), omega_rad_s_(omega_rad_s) {}
  int size() const override { return 4; }
  int rhs(double t, const double* y, double* ydot) const override {
    const PassiveState x{y[0], y[1], y[2], y[3]};
    const PassiveState dx =
        plant_.derivatives(x, PlantInputs{amplitude_m_ * std::sin(omega_rad_s_ * t), 0.0});
    for (std::size_t i = 0; i < 4; ++i) ydot[i] = dx[i];
    return 0;
  }

 private:
  const PassivePlant& plant_;
  double amplitude_m_;
  double omega_rad_s_;
};

/// Amplitude and phase of a sinusoid a sin(ωt) + b cos(ωt) + c fitted by least squares.
struct SineFit {
  double amplitude;
  double phase_rad;
};

SineFit fit_sine(const std::vector<double>& t, const std::vector<double>& y, double omega) {
  Eigen::MatrixXd basis(static_cast<Eigen::Index>(t.size()), 3);
  Eigen::VectorXd values(static_cast<Eigen::Index>(t.size()));
  for (std::size_t i = 0; i < t.size(); ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    basis(row, 0) = std::sin(omega * t[i]);
    basis(row, 1) = std::cos(omega * t[i]);
    basis(row, 2) = 1.0;
    values(row) = y[i];
  }
  const Eigen::VectorXd c = basis.colPivHouseholderQr().solve(values);
  return {std::hypot(c(0), c(1)), std::atan2(c(1), c(0))};
}

double wrap_angle(double angle) { return std::remainder(angle, 2.0 * std::numbers::pi); }

/// The passive quarter car is linear: its steady-state response to a sinusoidal road is the
/// road times the 2-DOF transfer functions, with Z(s) = K + C s,
///   D(s) = (Mb s² + Z)(Mus s² + Z + Kt) − Z²,
///   body/road = Z Kt / D,  wheel/road = (Mb s² + Z) Kt / D.
/// Simulated with CVODE at tight tolerances from rest, transients left to decay (slowest mode
/// decays as e^{−1.7 t}), the amplitude and phase fitted over the last periods agree with
/// H(jω) to 1e-6 relative and 1e-6 rad (about 1e-9 is reached), below, at and above the body
/// and wheel resonances. The road's 2 mm keep the tyre on it: at 10 Hz the dynamic deflection
/// |H_wheel − 1| r0 is 6.5 mm, below the 18 mm at which the tyre lifts off and the model stops
/// being linear (with 1 cm it did lift off).
TEST(QuarterCarTest, PassiveSteadyStateMatchesTransferFunction) {
  const PassivePlantParams params;
  const PassivePlant plant(params);
  const double mb = params.car.sprung_mass_kg;
  const double mus = params.car.unsprung_mass_kg;
  const double kt = params.car.tyre_stiffness_N_m;
  const double ks = params.spring_stiffness_N_m;
  const double cs = params.car.damping_N_s_m;
  constexpr double kRoadAmplitude = 0.002;
  constexpr double kSettle_s = 12.0;
  constexpr int kFitPeriods = 4;
  constexpr int kSamplesPerPeriod = 64;

  for (double frequency_Hz : {1.0, 1.5, 5.0, 10.0}) {
    SCOPED_TRACE(testing::Message() << "f = " << frequency_Hz << " Hz");
    const double omega = 2.0 * std::numbers::pi * frequency_Hz;
    const std::complex<double> s(0.0, omega);
    const std::complex<double> z = ks + cs * s;
    const std::complex<double> d = (mb * s * s + z) * (mus * s * s + z + kt) - z * z;
    const std::complex<double> body_gain = z * kt / d;
    const std::complex<double> wheel_gain = (mb * s * s + z) * kt / d;

    const SineRoadPassive system(plant, kRoadAmplitude, omega);
    sim::IntegratorOptions options;
    options.rel_tol = 1e-11;
    options.abs_tol = {1e-14, 1e-13, 1e-14, 1e-13};
    options.max_steps_per_advance = 200000;
    const auto integrator_owner = sim::make_integrator(system, options);
  sim::Integrator& integrator = *integrator_owner;
    const std::array<double, 4> y0{};
    integrator.start(0.0, y0, {});

    const double period = 1.0 / frequency_Hz;
    const double t_fit0 = std::ceil(kSettle_s / period) * period;
    const double t_end = t_fit0 + kFitPeriods * period;
    std::vector<double> times, body, wheel;
    for (int i = 0; i <= kFitPeriods * kSamplesPerPeriod; ++i) {
      const double t_out = t_fit0 + i * period / kSamplesPerPeriod;
      const sim::AdvanceResult r = integrator.advance(t_out, t_end);
      ASSERT_EQ(r.outcome, sim::AdvanceOutcome::kReached) << r.message;
      const auto state = integrator.state();
      times.push_back(r.t);
      body.push_back(state[kBodyPosition]);
      wheel.push_back(state[kWheelPosition]);
    }

    const SineFit body_fit = fit_sine(times, body, omega);
    const SineFit wheel_fit = fit_sine(times, wheel, omega);
    EXPECT_NEAR(body_fit.amplitude / kRoadAmplitude, std::abs(body_gain),
                1e-6 * std::abs(body_gain));
    EXPECT_NEAR(wrap_angle(body_fit.phase_rad - std::arg(body_gain)), 0.0, 1e-6);
    EXPECT_NEAR(wheel_fit.amplitude / kRoadAmplitude, std::abs(wheel_gain),
                1e-6 * std::abs(wheel_gain));
    EXPECT_NEAR(wrap_angle(wheel_fit.phase_rad - std::arg(wheel_gain)), 0.0, 1e-6);
  }
}

}  // namespace
}  // namespace airsusp::physics
