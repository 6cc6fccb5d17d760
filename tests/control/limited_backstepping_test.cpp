// Tests of the command-limited backstepping law (docs/controllers.md, "Command-limited
// backstepping"): every derivative the law computes against central finite differences along
// the closed loop, the compensated-error dynamics and the Lyapunov identity V̇ = −Σ c v² it is
// designed for (for any road, saturated or not), the decay and ISS bounds of Proposition 1 and
// 2 along continuous and sampled closed loops, the command limit, finiteness at the pressure
// extremes, no allocation in step, and two closed-loop runs of our own: test 2 (5 cm bump)
// against the passive suspension and test 3a (10 cm bump, A = 0.0075 m²).
//
// The closed loops here are integrated by a fixed-step RK4 of our own (0.1 ms), the law sampled
// at 1 kHz with a zero-order hold, independent of the simulator.

#include "airsusp/control/limited_backstepping.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstddef>
#include <cstdlib>
#include <functional>
#include <limits>
#include <new>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "airsusp/control/comfort_band.hpp"
#include "airsusp/control/controller.hpp"
#include "airsusp/metrics/iso2631.hpp"
#include "airsusp/physics/gas.hpp"
#include "airsusp/physics/quarter_car.hpp"
#include "airsusp/physics/valve.hpp"

// Counting replacements of the global allocation functions, to show that step() allocates
// nothing. Every other test is unaffected: they only count. Not inlined, so that the compiler
// does not pair the malloc of one with the free of the other across call sites
// (-Wmismatched-new-delete).
namespace {
std::atomic<long> g_allocations{0};

[[gnu::noinline]] void* counted_allocation(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void counted_release(void* p) noexcept { std::free(p); }
}  // namespace

[[gnu::noinline]] void* operator new(std::size_t size) { return counted_allocation(size); }
[[gnu::noinline]] void* operator new[](std::size_t size) { return counted_allocation(size); }
[[gnu::noinline]] void operator delete(void* p) noexcept { counted_release(p); }
[[gnu::noinline]] void operator delete[](void* p) noexcept { counted_release(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { counted_release(p); }
[[gnu::noinline]] void operator delete[](void* p, std::size_t) noexcept { counted_release(p); }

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

constexpr double kSampleRate_Hz = 1000.0;
constexpr double kSamplePeriod_s = 1.0 / kSampleRate_Hz;
constexpr int kSubsteps = 10;  // RK4 at 0.1 ms between samples

/// Road of tests 2 and 3a [5.2]: r = a (1 − cos(2π f (t − t0))) on [t0, t0 + 1/f], f = 4 Hz,
/// t0 = 0.5 s.
double bump_m(double t_s, double amplitude_m) {
  if (t_s < 0.5 || t_s > 0.75) return 0.0;
  return amplitude_m * (1.0 - std::cos(2.0 * std::numbers::pi * 4.0 * (t_s - 0.5)));
}

// ---------------------------------------------------------------------------------------------
// The continuous-time closed loop: plant (x1..x4, P) and the law's state, one ODE.

struct Loop {
  ActiveState x{};
  LimitedBacksteppingState s{};
};

constexpr std::size_t kLoopSize = 11;

/// Component i of the loop state, in the order (x1, x2, x3, x4, P, x̄3, F^c, Ḟ^c, ξ1, ξ2, ξ3).
template <typename L>
auto& component(L& y, std::size_t i) {
  if (i < 5) return y.x[i];
  switch (i) {
    case 5:
      return y.s.filter_m;
    case 6:
      return y.s.force_command_N;
    case 7:
      return y.s.force_command_rate_N_s;
    case 8:
      return y.s.xi1_m;
    case 9:
      return y.s.xi2_m_s;
    default:
      return y.s.xi3_N;
  }
}

/// y + τ ẏ.
Loop shifted(const Loop& y, const Loop& rate, double tau) {
  Loop r = y;
  for (std::size_t i = 0; i < kLoopSize; ++i) component(r, i) += tau * component(rate, i);
  return r;
}

/// ẏ with the valve command the law gives at y (no hold), road r and no body force.
Loop loop_rate(const ActivePlant& plant, const LimitedBacksteppingController& law, const Loop& y,
               const ComfortBand& band, double road_m) {
  const LimitedBacksteppingOutput out = law.evaluate(y.x, y.s, band);
  return {plant.derivatives(y.x, out.command_V, PlantInputs{road_m, 0.0}), out.state_rate};
}

/// ẏ with a given command (the plant side) and the law's state rate evaluated at y.
Loop loop_rate_with_command(const ActivePlant& plant, const LimitedBacksteppingController& law,
                            const Loop& y, const ComfortBand& band, double road_m,
                            double command_V) {
  const LimitedBacksteppingOutput out = law.evaluate(y.x, y.s, band);
  return {plant.derivatives(y.x, command_V, PlantInputs{road_m, 0.0}), out.state_rate};
}

/// One RK4 step of the continuous loop over h from time t on road amplitude a.
Loop rk4_continuous(const ActivePlant& plant, const LimitedBacksteppingController& law,
                    const Loop& y, const ComfortBand& band, double t, double h, double a) {
  const Loop k1 = loop_rate(plant, law, y, band, bump_m(t, a));
  const Loop k2 = loop_rate(plant, law, shifted(y, k1, 0.5 * h), band, bump_m(t + 0.5 * h, a));
  const Loop k3 = loop_rate(plant, law, shifted(y, k2, 0.5 * h), band, bump_m(t + 0.5 * h, a));
  const Loop k4 = loop_rate(plant, law, shifted(y, k3, h), band, bump_m(t + h, a));
  Loop next = y;
  for (std::size_t i = 0; i < kLoopSize; ++i) {
    component(next, i) +=
        h / 6.0 *
        (component(k1, i) + 2.0 * component(k2, i) + 2.0 * component(k3, i) + component(k4, i));
  }
  return next;
}

/// Time derivative of g along ẏ by central differences, Richardson-extrapolated (O(h⁴)),
/// with a scale for its tolerance: the sum of the magnitudes of the differences along each
/// component alone (the size of the terms that cancel in the total derivative).
struct Difference {
  double value = 0.0;
  double scale = 0.0;
};

template <typename G>
double richardson(G&& g, const Loop& y, const Loop& rate, double h) {
  const double coarse = (g(shifted(y, rate, h)) - g(shifted(y, rate, -h))) / (2.0 * h);
  const double fine = (g(shifted(y, rate, 0.5 * h)) - g(shifted(y, rate, -0.5 * h))) / h;
  return (4.0 * fine - coarse) / 3.0;
}

template <typename G>
Difference derivative_along(G&& g, const Loop& y, const Loop& rate, double h) {
  Difference d;
  d.value = richardson(g, y, rate, h);
  for (std::size_t i = 0; i < kLoopSize; ++i) {
    Loop only{};
    component(only, i) = component(rate, i);
    d.scale += std::fabs(richardson(g, y, only, h));
  }
  return d;
}

// ---------------------------------------------------------------------------------------------
// The sampled closed loop: the law at 1 kHz, command held, plant by RK4 at 0.1 ms.

struct SampledRun {
  std::vector<double> accel_m_s2;  // body acceleration at each sample
  double max_abs_accel_m_s2 = 0.0;
  double max_travel_m = -1.0;
  double min_travel_m = 1.0;
  double min_command_V = 0.0;
  double max_command_V = 0.0;
  double min_pressure_Pa = 1e30;
  double max_pressure_Pa = -1e30;
  double max_lyapunov_m2_s2 = 0.0;
  double max_abs_v3_N = 0.0;  // compensated force error
  double max_abs_e3_N = 0.0;  // force tracking error
  bool finite = true;
  bool left_smooth = false;
  double end_time_s = 0.0;
};

/// Runs the sampled loop; `observe(law, k)` is called after each step (sample k).
/// The law runs at its own sample rate; the plant by RK4 at 0.1 ms (or finer).
SampledRun run_sampled(
    const ActivePlantParams& model, LimitedBacksteppingController& law, double amplitude_m,
    double duration_s,
    const std::function<void(const LimitedBacksteppingController&, int)>& observe = nullptr) {
  const ActivePlant plant(model);
  ActiveState x{0.0, 0.0, 0.0, 0.0, plant.static_pressure()};
  SampledRun run;
  law.reset();
  const double rate_Hz = law.sample_rate_Hz();
  const double period = 1.0 / rate_Hz;
  const int samples = static_cast<int>(std::lround(duration_s * rate_Hz));
  const int substeps = std::max(1, static_cast<int>(std::lround(period / 1e-4)));
  const double h = period / substeps;
  for (int k = 0; k < samples; ++k) {
    const double t = k * period;
    const ControlDecision decision = law.step(Measurement{t, x}, period);
    if (observe) observe(law, k);
    const double u = decision.command_V;
    if (decision.road_mode != 1) run.left_smooth = true;
    const auto f = [&](const ActiveState& s, double tau) {
      return plant.derivatives(s, u, PlantInputs{bump_m(tau, amplitude_m), 0.0});
    };
    const ActiveState rate = f(x, t);
    const double travel = x[kBodyPosition] - x[kWheelPosition];
    run.accel_m_s2.push_back(rate[kBodyVelocity]);
    run.max_abs_accel_m_s2 = std::max(run.max_abs_accel_m_s2, std::fabs(rate[kBodyVelocity]));
    run.max_travel_m = std::max(run.max_travel_m, travel);
    run.min_travel_m = std::min(run.min_travel_m, travel);
    run.min_command_V = std::min(run.min_command_V, u);
    run.max_command_V = std::max(run.max_command_V, u);
    run.min_pressure_Pa = std::min(run.min_pressure_Pa, x[kPressure]);
    run.max_pressure_Pa = std::max(run.max_pressure_Pa, x[kPressure]);
    run.max_lyapunov_m2_s2 = std::max(run.max_lyapunov_m2_s2, law.last_output().lyapunov_m2_s2);
    run.max_abs_v3_N = std::max(run.max_abs_v3_N, std::fabs(law.last_output().v3_N));
    run.max_abs_e3_N = std::max(run.max_abs_e3_N, std::fabs(law.last_output().e3_N));
    for (int i = 0; i < substeps; ++i) {
      const double tau = t + i * h;
      const ActiveState k1 = f(x, tau);
      ActiveState y;
      for (std::size_t j = 0; j < 5; ++j) y[j] = x[j] + 0.5 * h * k1[j];
      const ActiveState k2 = f(y, tau + 0.5 * h);
      for (std::size_t j = 0; j < 5; ++j) y[j] = x[j] + 0.5 * h * k2[j];
      const ActiveState k3 = f(y, tau + 0.5 * h);
      for (std::size_t j = 0; j < 5; ++j) y[j] = x[j] + h * k3[j];
      const ActiveState k4 = f(y, tau + h);
      for (std::size_t j = 0; j < 5; ++j)
        x[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
    }
    for (double value : x) run.finite = run.finite && std::isfinite(value);
    run.end_time_s = t + period;
    if (!run.finite) break;
  }
  return run;
}

/// The passive reference [2.1, 2.2] on the same road, same integrator, sampled at 1 kHz.
SampledRun run_passive(double amplitude_m, double duration_s) {
  const physics::PassivePlant plant(physics::PassivePlantParams{});
  physics::PassiveState x{};
  SampledRun run;
  const int samples = static_cast<int>(std::lround(duration_s * kSampleRate_Hz));
  const double h = kSamplePeriod_s / kSubsteps;
  const auto f = [&](const physics::PassiveState& s, double tau) {
    return plant.derivatives(s, PlantInputs{bump_m(tau, amplitude_m), 0.0});
  };
  for (int k = 0; k < samples; ++k) {
    const double t = k * kSamplePeriod_s;
    const physics::PassiveState rate = f(x, t);
    const double travel = x[kBodyPosition] - x[kWheelPosition];
    run.accel_m_s2.push_back(rate[kBodyVelocity]);
    run.max_abs_accel_m_s2 = std::max(run.max_abs_accel_m_s2, std::fabs(rate[kBodyVelocity]));
    run.max_travel_m = std::max(run.max_travel_m, travel);
    run.min_travel_m = std::min(run.min_travel_m, travel);
    for (int i = 0; i < kSubsteps; ++i) {
      const double tau = t + i * h;
      const physics::PassiveState k1 = f(x, tau);
      physics::PassiveState y;
      for (std::size_t j = 0; j < 4; ++j) y[j] = x[j] + 0.5 * h * k1[j];
      const physics::PassiveState k2 = f(y, tau + 0.5 * h);
      for (std::size_t j = 0; j < 4; ++j) y[j] = x[j] + 0.5 * h * k2[j];
      const physics::PassiveState k3 = f(y, tau + 0.5 * h);
      for (std::size_t j = 0; j < 4; ++j) y[j] = x[j] + h * k3[j];
      const physics::PassiveState k4 = f(y, tau + h);
      for (std::size_t j = 0; j < 4; ++j)
        x[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
    }
  }
  return run;
}

bool all_finite(const LimitedBacksteppingOutput& o) {
  const double values[] = {o.command_V,
                           o.travel_m,
                           o.travel_rate_m_s,
                           o.rho_1_s,
                           o.rho_travel_1_ms,
                           o.e1_m,
                           o.e1_rate_m_s,
                           o.alpha1_m_s,
                           o.alpha1_rate_m_s2,
                           o.e2_m_s,
                           o.alpha2_N,
                           o.limited_alpha2_N,
                           o.force_N,
                           o.e3_N,
                           o.v1_m,
                           o.v2_m_s,
                           o.v3_N,
                           o.compression_force_rate_N_s,
                           o.force_rate_demand_N_s,
                           o.valve_force_rate_N_s,
                           o.mass_flow_demand_kg_s,
                           o.mass_flow_kg_s,
                           o.capacity.charging_N_s,
                           o.capacity.venting_N_s,
                           o.lyapunov_m2_s2,
                           o.lyapunov_rate_m2_s3,
                           o.state_rate.filter_m,
                           o.state_rate.force_command_N,
                           o.state_rate.force_command_rate_N_s,
                           o.state_rate.xi1_m,
                           o.state_rate.xi2_m_s,
                           o.state_rate.xi3_N};
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return !std::isnan(o.unlimited_command_V);
}

class LimitedBacksteppingTest : public ::testing::Test {
 protected:
  ActivePlantParams model_{};
  LimitedBacksteppingParams params_{};
  ActivePlant plant_{model_};
  LimitedBacksteppingController law_{model_, params_, kSampleRate_Hz};
  ComfortBand band_ = params_.road.smooth;

  /// Random loop states across the regimes: inside and outside the comfort band, charging
  /// and venting, saturated or not, pressures from 1.05 to 11 bar (above Ps = 10 bar too).
  std::vector<Loop> random_states(int count, unsigned seed) const {
    std::mt19937 gen(seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::uniform_real_distribution<double> pressure(1.05e5, 11.0e5);
    std::vector<Loop> states;
    for (int i = 0; i < count; ++i) {
      Loop y;
      y.x = {0.03 * unit(gen), 0.5 * unit(gen), 0.06 * unit(gen), 1.5 * unit(gen), pressure(gen)};
      y.s = {0.03 * unit(gen),  1500.0 * unit(gen), 3.0e4 * unit(gen),
             0.002 * unit(gen), 0.05 * unit(gen),   300.0 * unit(gen)};
      states.push_back(y);
    }
    return states;
  }
};

// ---------------------------------------------------------------------------------------------
// Construction

TEST_F(LimitedBacksteppingTest, NameAndDecayRate) {
  EXPECT_EQ(law_.name(), "limited_backstepping");
  // 2 min(c1 + ε0, c2, c3) = 2 min(4, 2.5, 12) = 5 1/s.
  EXPECT_DOUBLE_EQ(law_.lyapunov_decay_rate_1_s(), 5.0);
}

TEST_F(LimitedBacksteppingTest, RejectsInvalidParameters) {
  const auto build = [&](const LimitedBacksteppingParams& p, double rate) {
    LimitedBacksteppingController law(model_, p, rate);
  };
  LimitedBacksteppingParams p = params_;
  p.c3_1_s = 0.0;
  EXPECT_THROW(build(p, 1000.0), std::invalid_argument);
  p = params_;
  p.lambda1_1_s2 = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(build(p, 1000.0), std::invalid_argument);
  p = params_;
  p.max_desired_pressure_Pa = 12.0e5;  // above Ps
  EXPECT_THROW(build(p, 1000.0), std::invalid_argument);
  p = params_;
  p.min_desired_pressure_Pa = 0.9e5;  // below Patm
  EXPECT_THROW(build(p, 1000.0), std::invalid_argument);
  p = params_;
  p.max_command_V = -1.0;
  EXPECT_THROW(build(p, 1000.0), std::invalid_argument);
  EXPECT_THROW(build(params_, 0.0), std::invalid_argument);
  try {
    p = params_;
    p.c1_1_s = -2.0;
    build(p, 1000.0);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("c1_1_s"), std::string::npos) << e.what();
  }
}

// The force-rate capacity of the valve at rest, against the hand computation of
// docs/controllers.md: w = (k R T / V0) A · Amax P_up C0 φ, both paths choked at P0.
TEST_F(LimitedBacksteppingTest, CapacityAtRestMatchesHandComputation) {
  const double k = 1.4;
  const double c0 = std::sqrt(2.0 * k / (287.0 * 290.0 * (k - 1.0)));
  const double phi_choked =
      std::sqrt((k - 1.0) / 2.0) * std::pow(2.0 / (k + 1.0), (k + 1.0) / (2.0 * (k - 1.0)));
  const double p0 = physics::static_pressure_Pa(model_);
  const double to_force_rate = k * 287.0 * 290.0 / 0.0011 * 0.0075;
  const double charging = to_force_rate * 3.0e-5 * 10.0e5 * c0 * phi_choked;
  const double venting = to_force_rate * 3.0e-5 * p0 * c0 * phi_choked;
  const ValveForceRateCapacity cap = law_.capacity(0.0, p0);
  EXPECT_NEAR(cap.charging_N_s, charging, 1e-9 * charging);
  EXPECT_NEAR(cap.venting_N_s, venting, 1e-9 * venting);
  // The figures quoted in the docs: ≈ 56.5 kN/s (75 bar/s) charging, 27.1 kN/s (36 bar/s) venting.
  EXPECT_NEAR(cap.charging_N_s, 56.5e3, 0.5e3);
  EXPECT_NEAR(cap.venting_N_s, 27.1e3, 0.5e3);
  // No flow the wanted way at the ends of the range.
  EXPECT_EQ(law_.capacity(0.0, 10.0e5).charging_N_s, 0.0);
  EXPECT_EQ(law_.capacity(0.0, 1.0e5).venting_N_s, 0.0);
}

// ---------------------------------------------------------------------------------------------
// Derivatives against finite differences

// ρ_ζ = κ1 φ_m'(ζ) against a central difference of ρ in ζ, inside and outside the band.
TEST_F(LimitedBacksteppingTest, RhoTravelDerivativeMatchesFiniteDifference) {
  const LimitedBacksteppingState s{};
  for (double zeta : {-0.09, -0.06, -0.04, -0.036, 0.0, 0.02, 0.037, 0.05, 0.08}) {
    const auto rho = [&](double z) {
      return law_.evaluate(ActiveState{z, 0.0, 0.0, 0.0, 4.8e5}, s, band_).rho_1_s;
    };
    const double h = 1e-6;
    const double fd = (rho(zeta + h) - rho(zeta - h)) / (2.0 * h);
    const double analytic =
        law_.evaluate(ActiveState{zeta, 0.0, 0.0, 0.0, 4.8e5}, s, band_).rho_travel_1_ms;
    EXPECT_NEAR(analytic, fd, 1e-6 * (1.0 + std::fabs(fd))) << "zeta " << zeta;
  }
}

// ė1, α̇1, F' = w − w_c, v̇1, v̇2, v̇3 and V̇ against central differences along the closed
// loop, at random states in every regime and for any road: the identities hold with the
// valve saturated or not, which is the point of the compensation.
TEST_F(LimitedBacksteppingTest, DerivativesAlongTheLoopMatchFiniteDifferences) {
  const double mb = model_.car.sprung_mass_kg;
  const double c1 = params_.c1_1_s;
  const double c2 = params_.c2_1_s;
  const double c3 = params_.c3_1_s;
  int saturated = 0;
  int outside_band = 0;
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> road(-0.05, 0.05);
  for (const Loop& y : random_states(300, 11)) {
    const LimitedBacksteppingOutput out = law_.evaluate(y.x, y.s, band_);
    ASSERT_TRUE(all_finite(out));
    saturated += out.saturated ? 1 : 0;
    outside_band += out.rho_travel_1_ms != 0.0 ? 1 : 0;
    const Loop rate = loop_rate(plant_, law_, y, band_, road(gen));
    const double h = 1e-5;
    const auto eval = [&](const Loop& z) { return law_.evaluate(z.x, z.s, band_); };
    const auto check = [&](const char* what, double analytic, auto&& g) {
      const Difference d = derivative_along(g, y, rate, h);
      EXPECT_NEAR(analytic, d.value, 1e-6 * d.scale + 1e-9)
          << what << " at x = (" << y.x[0] << ", " << y.x[1] << ", " << y.x[2] << ", " << y.x[3]
          << ", " << y.x[4] << ")";
    };
    check("e1'", out.e1_rate_m_s, [&](const Loop& z) { return eval(z).e1_m; });
    check("alpha1'", out.alpha1_rate_m_s2, [&](const Loop& z) { return eval(z).alpha1_m_s; });
    check("F'", out.valve_force_rate_N_s - out.compression_force_rate_N_s,
          [&](const Loop& z) { return eval(z).force_N; });
    check("v1'", -(c1 + out.rho_1_s) * out.v1_m + out.v2_m_s,
          [&](const Loop& z) { return eval(z).v1_m; });
    check("v2'", -params_.lambda1_1_s2 * out.v1_m - c2 * out.v2_m_s + out.v3_N / mb,
          [&](const Loop& z) { return eval(z).v2_m_s; });
    check("v3'", -params_.lambda3_1_s2 * mb * out.v2_m_s - c3 * out.v3_N,
          [&](const Loop& z) { return eval(z).v3_N; });
    check("V'", out.lyapunov_rate_m2_s3, [&](const Loop& z) { return eval(z).lyapunov_m2_s2; });
  }
  // The sample covers the regimes the identities must hold in.
  EXPECT_GT(saturated, 30);
  EXPECT_GT(outside_band, 30);
}

// The identities do not depend on the command: with the valve held at any u, the law's own
// ξ3 absorbs the difference, so v̇3 = −λ3 Mb v2 − c3 v3 only with the law's command. With a
// foreign command the gap shows up, as it must (a check that the test can fail).
TEST_F(LimitedBacksteppingTest, ForeignCommandBreaksTheIdentity) {
  Loop y;
  y.x = {0.0, 0.1, 0.01, -0.3, 4.6e5};
  const LimitedBacksteppingOutput out = law_.evaluate(y.x, y.s, band_);
  ASSERT_FALSE(out.saturated);
  const Loop rate = loop_rate_with_command(plant_, law_, y, band_, 0.0, out.command_V + 1.0);
  const Difference d = derivative_along(
      [&](const Loop& z) { return law_.evaluate(z.x, z.s, band_).v3_N; }, y, rate, 1e-5);
  const double identity =
      -params_.lambda3_1_s2 * model_.car.sprung_mass_kg * out.v2_m_s - params_.c3_1_s * out.v3_N;
  EXPECT_GT(std::fabs(d.value - identity), 100.0);
}

// ---------------------------------------------------------------------------------------------
// Proposition 1 and 2 along closed loops

// From rest, v(0) = 0 and the compensated errors stay zero through test 2's bump — saturated
// for tens of ms — while the tracking errors e do not: the gap is all in ξ. From a perturbed
// start V decays at least at the proven rate γ = 2 min(c1 + ε0, c2, c3), monotonically.
TEST_F(LimitedBacksteppingTest, ContinuousLoopLyapunovDecaysAtTheProvenRate) {
  const double h = 1e-4;
  const double gamma = law_.lyapunov_decay_rate_1_s();
  // From rest.
  {
    Loop y;
    y.x = {0.0, 0.0, 0.0, 0.0, plant_.static_pressure()};
    double max_lyapunov = 0.0;
    double max_e3 = 0.0;
    int saturated_steps = 0;
    for (int i = 0; i < 15000; ++i) {
      const double t = i * h;
      const LimitedBacksteppingOutput out = law_.evaluate(y.x, y.s, band_);
      max_lyapunov = std::max(max_lyapunov, out.lyapunov_m2_s2);
      max_e3 = std::max(max_e3, std::fabs(out.e3_N));
      saturated_steps += out.saturated ? 1 : 0;
      y = rk4_continuous(plant_, law_, y, band_, t, h, 0.025);
    }
    EXPECT_GT(saturated_steps, 200);  // > 20 ms at the limit
    EXPECT_GT(max_e3, 200.0);         // the force error is not small ...
    EXPECT_LT(max_lyapunov, 1e-12);   // ... but the compensated errors stay zero
  }
  // From a perturbed start: body 2 cm below the filter, moving up, force off its command.
  {
    Loop y;
    y.x = {-0.02, 0.1, 0.0, 0.0, plant_.static_pressure() + 1.0e4};
    y.s.force_command_N = -200.0;
    const double v0 = law_.evaluate(y.x, y.s, band_).lyapunov_m2_s2;
    ASSERT_GT(v0, 1e-3);
    double previous = v0;
    for (int i = 0; i < 15000; ++i) {
      const double t = i * h;
      y = rk4_continuous(plant_, law_, y, band_, t, h, 0.025);
      const double v = law_.evaluate(y.x, y.s, band_).lyapunov_m2_s2;
      EXPECT_LE(v, previous * (1.0 + 1e-9) + 1e-15) << "t = " << t + h;
      EXPECT_LE(v, v0 * std::exp(-gamma * (t + h)) * (1.0 + 1e-6) + 1e-14) << "t = " << t + h;
      previous = v;
    }
  }
}

// Proposition 2 (ISS of the compensation) along the continuous loop through test 2 and 3a:
// with ξ(0) = 0, |ξ3| ≤ sup|Δw|/c3, |ξ2| ≤ sup(|ξ3| + |Δ3|)/(c2 Mb), |ξ1| ≤ sup|ξ2|/(c1 + ε0),
// the sups over the past; and once the valve is back inside its limits ξ decays to zero.
TEST_F(LimitedBacksteppingTest, CompensationStaysWithinItsIssBounds) {
  const double mb = model_.car.sprung_mass_kg;
  const double h = 1e-4;
  for (double amplitude : {0.025, 0.05}) {
    Loop y;
    y.x = {0.0, 0.0, 0.0, 0.0, plant_.static_pressure()};
    double sup_valve_gap = 0.0;
    double sup_xi3_plus_filter_gap = 0.0;
    double sup_xi2 = 0.0;
    double peak_xi3 = 0.0;
    for (int i = 0; i < 30000; ++i) {
      const double t = i * h;
      const LimitedBacksteppingOutput out = law_.evaluate(y.x, y.s, band_);
      sup_valve_gap =
          std::max(sup_valve_gap, std::fabs(out.valve_force_rate_N_s - out.force_rate_demand_N_s));
      sup_xi3_plus_filter_gap =
          std::max(sup_xi3_plus_filter_gap,
                   std::fabs(y.s.xi3_N) + std::fabs(y.s.force_command_N - out.alpha2_N));
      sup_xi2 = std::max(sup_xi2, std::fabs(y.s.xi2_m_s));
      peak_xi3 = std::max(peak_xi3, std::fabs(y.s.xi3_N));
      const double slack = 1.0 + 1e-6;
      ASSERT_LE(std::fabs(y.s.xi3_N), sup_valve_gap / params_.c3_1_s * slack + 1e-9) << t;
      ASSERT_LE(std::fabs(y.s.xi2_m_s),
                sup_xi3_plus_filter_gap / (params_.c2_1_s * mb) * slack + 1e-12)
          << t;
      ASSERT_LE(std::fabs(y.s.xi1_m),
                sup_xi2 / (params_.c1_1_s + params_.epsilon0_1_s) * slack + 1e-12)
          << t;
      y = rk4_continuous(plant_, law_, y, band_, t, h, amplitude);
    }
    std::printf(
        "ISS bounds, bump amplitude %.3f m: sup |dw| %.1f kN/s, sup |xi3| %.0f N (bound %.0f N), "
        "sup |xi3| + |d3| %.0f N\n",
        amplitude, sup_valve_gap / 1e3, peak_xi3, sup_valve_gap / params_.c3_1_s,
        sup_xi3_plus_filter_gap);
    EXPECT_GT(peak_xi3, 100.0) << "the valve saturated, a = " << amplitude;
    EXPECT_LT(std::fabs(y.s.xi3_N), 1e-3 * peak_xi3)
        << "ξ3 decays after the bump, a = " << amplitude;
  }
}

// The sampled loop with zero-order hold is the continuous design up to the hold. From rest the
// compensated errors are no longer exactly zero but of first order in the sample period: at
// 1 kHz |v3| stays an order of magnitude below the force tracking error |e3| (33 N against
// 764 N when written), and halving the period halves v (V ∝ dt²). The discrete compensation update
// contracts exactly: |ξ3(k+1)| ≤ max(|ξ3(k)|, |Δw(k)|/c3).
TEST_F(LimitedBacksteppingTest, SampledLoopApproachesTheDesignAtFirstOrder) {
  // The design itself, at the static pressure it assumes: without levelling (which moves the
  // force's reference outside the design's error dynamics).
  const double no_levelling = std::numeric_limits<double>::infinity();
  LimitedBacksteppingController law_fixed(model_, params_, kSampleRate_Hz, no_levelling);
  double worst_xi3_excess = 0.0;
  double previous_xi3 = 0.0;
  const SampledRun run = run_sampled(
      model_, law_fixed, 0.025, 3.0, [&](const LimitedBacksteppingController& law, int) {
        const LimitedBacksteppingOutput& out = law.last_output();
        const double bound = std::max(
            std::fabs(previous_xi3),
            std::fabs(out.valve_force_rate_N_s - out.force_rate_demand_N_s) / params_.c3_1_s);
        worst_xi3_excess = std::max(worst_xi3_excess, std::fabs(law.state().xi3_N) - bound);
        previous_xi3 = law.state().xi3_N;
      });
  EXPECT_LE(worst_xi3_excess, 1e-9);
  EXPECT_GT(run.max_abs_e3_N, 500.0);
  EXPECT_LT(run.max_abs_v3_N, 0.1 * run.max_abs_e3_N);

  LimitedBacksteppingController faster(model_, params_, 2.0 * kSampleRate_Hz, no_levelling);
  const SampledRun fine = run_sampled(model_, faster, 0.025, 3.0);
  const double ratio = run.max_lyapunov_m2_s2 / fine.max_lyapunov_m2_s2;
  std::printf("sampled at 1 kHz: max |v3| %.1f N against max |e3| %.0f N; max V %.2e m2/s2, at "
              "2 kHz %.2e (ratio %.2f)\n",
              run.max_abs_v3_N, run.max_abs_e3_N, run.max_lyapunov_m2_s2, fine.max_lyapunov_m2_s2,
              ratio);
  EXPECT_GT(ratio, 2.5);  // ≈ 4: V of second order, v of first order in dt
  EXPECT_LT(ratio, 6.0);
}

// ---------------------------------------------------------------------------------------------
// Command limit and finiteness

TEST_F(LimitedBacksteppingTest, CommandAlwaysWithinTheLimit) {
  for (const Loop& y : random_states(2000, 3)) {
    const LimitedBacksteppingOutput out = law_.evaluate(y.x, y.s, band_);
    ASSERT_LE(std::fabs(out.command_V), params_.max_command_V);
    // The flow the command gives never goes against the demand (no venting into the supply).
    ASSERT_GE(out.mass_flow_kg_s * out.mass_flow_demand_kg_s, 0.0);
  }
  LimitedBacksteppingParams tight = params_;
  tight.max_command_V = 2.0;
  LimitedBacksteppingController law(model_, tight, kSampleRate_Hz);
  const SampledRun run = run_sampled(model_, law, 0.025, 1.5);
  EXPECT_GE(run.min_command_V, -2.0);
  EXPECT_LE(run.max_command_V, 2.0);
  EXPECT_DOUBLE_EQ(run.min_command_V, -2.0);  // it does use the limit
}

TEST_F(LimitedBacksteppingTest, FiniteAtPressureAndVolumeExtremes) {
  const double patm = model_.gas.atmospheric_pressure_Pa;
  const double ps = model_.valve.supply_pressure_Pa;
  const double pressures[] = {0.0,         1.0,        0.5e5,    patm - 1e-3, patm,
                              patm + 1e-9, patm + 1.0, ps - 1.0, ps - 1e-9,   ps,
                              ps + 1e-9,   ps + 1.0,   15.0e5,   30.0e5};
  const double travels[] = {-0.2, -0.1466, -0.12, -0.05, 0.0, 0.05, 0.15};
  for (double p : pressures) {
    for (double zeta : travels) {
      for (double travel_rate : {-3.0, 0.0, 3.0}) {
        for (double force_command : {-3000.0, 0.0, 3000.0}) {
          LimitedBacksteppingState s{};
          s.force_command_N = force_command;
          const ActiveState x{zeta, 0.2, 0.0, -travel_rate + 0.2, p};
          const LimitedBacksteppingOutput out = law_.evaluate(x, s, band_);
          ASSERT_TRUE(all_finite(out)) << "P = " << p << " zeta = " << zeta;
          ASSERT_LE(std::fabs(out.command_V), params_.max_command_V);
          // Where the path the demand picks has no drop the right way, the valve holds.
          if ((out.mass_flow_demand_kg_s > 0.0 && p >= ps) ||
              (out.mass_flow_demand_kg_s < 0.0 && p <= patm)) {
            ASSERT_EQ(out.command_V, 0.0) << "P = " << p;
            ASSERT_TRUE(out.saturated);
          }
        }
      }
    }
  }
  // step() at the extremes keeps the law's state finite.
  LimitedBacksteppingController law(model_, params_, kSampleRate_Hz);
  for (double p : pressures) {
    for (int k = 0; k < 50; ++k) {
      law.step(Measurement{k * kSamplePeriod_s, ActiveState{-0.1, 1.0, 0.02, -1.0, p}},
               kSamplePeriod_s);
    }
    const LimitedBacksteppingState& s = law.state();
    for (double v :
         {s.filter_m, s.force_command_N, s.force_command_rate_N_s, s.xi1_m, s.xi2_m_s, s.xi3_N}) {
      ASSERT_TRUE(std::isfinite(v)) << "P = " << p;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The sampled implementation

// step() advances the filters exactly for inputs held over the sample: x̄3 and the
// critically damped command filter against a fine RK4 of their ODEs.
TEST_F(LimitedBacksteppingTest, StepAdvancesTheFiltersExactly) {
  const ActiveState x{0.01, 0.2, 0.04, -0.5, 4.5e5};
  LimitedBacksteppingController law(model_, params_, kSampleRate_Hz);
  law.step(Measurement{0.0, x}, kSamplePeriod_s);  // the filter state is off zero now
  const LimitedBacksteppingState before = law.state();
  law.step(Measurement{kSamplePeriod_s, x}, kSamplePeriod_s);
  const LimitedBacksteppingOutput& out = law.last_output();
  const LimitedBacksteppingState after = law.state();
  // Fine RK4 of x̄3' = −ρ (x̄3 − x3), q1' = q2, q2' = ω² (α2_lim − q1) − 2ω q2, inputs held.
  const double omega = params_.filter_natural_frequency_rad_s;
  std::array<double, 3> z{before.filter_m, before.force_command_N, before.force_command_rate_N_s};
  const auto f = [&](const std::array<double, 3>& q) {
    return std::array<double, 3>{
        -out.rho_1_s * (q[0] - x[kWheelPosition]), q[2],
        omega * omega * (out.limited_alpha2_N - q[1]) - 2.0 * omega * q[2]};
  };
  const int n = 1000;
  const double h = kSamplePeriod_s / n;
  for (int i = 0; i < n; ++i) {
    const auto k1 = f(z);
    std::array<double, 3> y;
    for (int j = 0; j < 3; ++j) y[j] = z[j] + 0.5 * h * k1[j];
    const auto k2 = f(y);
    for (int j = 0; j < 3; ++j) y[j] = z[j] + 0.5 * h * k2[j];
    const auto k3 = f(y);
    for (int j = 0; j < 3; ++j) y[j] = z[j] + h * k3[j];
    const auto k4 = f(y);
    for (int j = 0; j < 3; ++j) z[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
  }
  EXPECT_NEAR(after.filter_m, z[0], 1e-14);
  EXPECT_NEAR(after.force_command_N, z[1], 1e-9 * (1.0 + std::fabs(z[1])));
  EXPECT_NEAR(after.force_command_rate_N_s, z[2], 1e-9 * (1.0 + std::fabs(z[2])));
}

TEST_F(LimitedBacksteppingTest, StepAllocatesNothing) {
  LimitedBacksteppingController law(model_, params_, kSampleRate_Hz);
  ActiveState x{0.0, 0.1, 0.03, -0.4, 4.4e5};
  const long before = g_allocations.load();
  double sink = 0.0;
  for (int k = 0; k < 2000; ++k) {
    x[kWheelPosition] = 0.05 * std::sin(0.01 * k);
    sink += law.step(Measurement{k * kSamplePeriod_s, x}, kSamplePeriod_s).command_V;
  }
  const long after = g_allocations.load();
  EXPECT_EQ(after, before);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST_F(LimitedBacksteppingTest, ResetReturnsToRest) {
  LimitedBacksteppingParams p = params_;
  p.road.smooth_to_rough_travel_m = 0.05;  // so that the 10 cm bump switches the road
  LimitedBacksteppingController law(model_, p, kSampleRate_Hz);
  run_sampled(model_, law, 0.05, 0.7);  // mid-bump: filters off rest, road rough
  EXPECT_NE(law.state().force_command_N, 0.0);
  EXPECT_EQ(law.road_adaptation().mode(), RoadMode::kRough);
  law.reset();
  EXPECT_EQ(law.state().filter_m, 0.0);
  EXPECT_EQ(law.state().force_command_N, 0.0);
  EXPECT_EQ(law.state().xi3_N, 0.0);
  EXPECT_EQ(law.road_adaptation().mode(), RoadMode::kSmooth);
  // At rest the law asks for nothing.
  const ControlDecision d = law.step(
      Measurement{0.0, ActiveState{0.0, 0.0, 0.0, 0.0, physics::static_pressure_Pa(model_)}},
      kSamplePeriod_s);
  EXPECT_EQ(d.command_V, 0.0);
  EXPECT_FALSE(d.saturated);
  EXPECT_EQ(d.road_mode, 1);
  EXPECT_DOUBLE_EQ(d.comfort_band_m1_m, params_.road.smooth.m1_m);
}

// ---------------------------------------------------------------------------------------------
// Closed-loop runs of our own (RK4 at 0.1 ms, law at 1 kHz, command held and limited to ±5 V)

// Test 2 (5 cm bump): the goal of the design. Against the passive suspension on the same
// integrator: lower peak body acceleration and lower ISO 2631 Wk-weighted RMS, within 110 % of
// the passive stroke each way, |u| ≤ 5 V, the pressure inside 1–8 bar.
TEST_F(LimitedBacksteppingTest, Test2BeatsPassiveWithinTheCommandLimit) {
  const SampledRun passive = run_passive(0.025, 3.0);
  // Our integrator reproduces the accurate passive figures of SPEC §4.
  EXPECT_NEAR(passive.max_abs_accel_m_s2, 4.07, 0.01);
  EXPECT_NEAR(passive.max_travel_m, 0.0388, 0.0002);
  EXPECT_NEAR(passive.min_travel_m, -0.0427, 0.0002);

  const SampledRun active = run_sampled(model_, law_, 0.025, 3.0);
  ASSERT_TRUE(active.finite);
  const double passive_aw =
      metrics::comfort_figures(passive.accel_m_s2, kSampleRate_Hz).weighted_rms_m_s2;
  const double active_aw =
      metrics::comfort_figures(active.accel_m_s2, kSampleRate_Hz).weighted_rms_m_s2;
  RecordProperty("peak_accel_m_s2", std::to_string(active.max_abs_accel_m_s2));
  RecordProperty("a_w_m_s2", std::to_string(active_aw));

  EXPECT_LT(active.max_abs_accel_m_s2, passive.max_abs_accel_m_s2);
  EXPECT_LT(active.max_abs_accel_m_s2, 3.7);  // 3.632 m/s² when written (passive 4.075)
  EXPECT_LT(active_aw, passive_aw);
  EXPECT_LT(active_aw, 0.53);  // 0.510 m/s² when written (passive 0.661)
  EXPECT_LE(active.max_travel_m, 1.1 * passive.max_travel_m);
  EXPECT_GE(active.min_travel_m, 1.1 * passive.min_travel_m);
  EXPECT_GE(active.min_command_V, -5.0);
  EXPECT_LE(active.max_command_V, 5.0);
  EXPECT_GE(active.min_pressure_Pa, 1.0e5);
  EXPECT_LE(active.max_pressure_Pa, 8.0e5);
  EXPECT_FALSE(active.left_smooth);  // a 5 cm bump is a smooth road
}

// Test 3a (10 cm bump, A = 0.0075 m²), where the thesis law stops during the bump: the limited
// law runs to the end with the pressure inside the spring's 1–8 bar.
TEST_F(LimitedBacksteppingTest, Test3aRunsToTheEndInsideThePressureRange) {
  const SampledRun active = run_sampled(model_, law_, 0.05, 3.0);
  ASSERT_TRUE(active.finite);
  EXPECT_NEAR(active.end_time_s, 3.0, 1e-9);
  EXPECT_GE(active.min_pressure_Pa, 1.0e5);
  EXPECT_LE(active.max_pressure_Pa, 8.0e5);
  EXPECT_GE(active.min_command_V, -5.0);
  EXPECT_LE(active.max_command_V, 5.0);
  // A single bump is no rough road: the travel (7.7 cm) stays below t_SR = m1 + m2 = 8 cm.
  EXPECT_FALSE(active.left_smooth);
  // It settles: the last 0.5 s are quiet.
  double late = 0.0;
  for (std::size_t k = active.accel_m_s2.size() - 500; k < active.accel_m_s2.size(); ++k) {
    late = std::max(late, std::fabs(active.accel_m_s2[k]));
  }
  EXPECT_LT(late, 0.2);
}

}  // namespace
}  // namespace airsusp::control
