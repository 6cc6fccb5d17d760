// Tests of the backstepping law (SPEC §2; thesis chapter 4): every hand-derived derivative
// against central finite differences, the closed-loop error dynamics and Lyapunov derivative
// it is designed for, the valve inversion [4.21] and the sampled filter update.

#include "airsusp/control/backstepping.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "airsusp/control/comfort_band.hpp"
#include "airsusp/experiments/thesis_tests.hpp"
#include "airsusp/physics/quarter_car.hpp"
#include "airsusp/physics/valve.hpp"
#include "airsusp/sim/simulation.hpp"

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

/// The closed-loop state: the plant's (x1, x2, x3, x4, P) and the law's filter x̄3.
struct LoopState {
  ActiveState x{};
  double filter_m = 0.0;
};

/// s + τ ṡ.
LoopState shifted(const LoopState& s, const LoopState& rate, double tau) {
  LoopState r = s;
  for (std::size_t i = 0; i < r.x.size(); ++i) r.x[i] += tau * rate.x[i];
  r.filter_m += tau * rate.filter_m;
  return r;
}

/// ṡ along the plant with valve command u, road r and no body force, and the law's filter.
LoopState loop_rate(const ActivePlant& plant, const BacksteppingController& law, const LoopState& s,
                    const ComfortBand& band, double command_V, double road_m) {
  return {plant.derivatives(s.x, command_V, PlantInputs{road_m, 0.0}),
          law.evaluate(s.x, s.filter_m, band).filter_rate_m_s};
}

/// Time derivative of a scalar function of the loop state along ṡ by central differences,
/// Richardson-extrapolated from steps h and h/2 (error O(h⁴)), with a scale for its tolerance:
/// the sum of the magnitudes of the differences along each state component alone, i.e. the
/// size of the terms that cancel in the total derivative.
struct Difference {
  double value = 0.0;
  double scale = 0.0;
};

template <typename F>
double richardson_difference(F&& f, const LoopState& s, const LoopState& rate, double h) {
  const double coarse = (f(shifted(s, rate, h)) - f(shifted(s, rate, -h))) / (2.0 * h);
  const double fine = (f(shifted(s, rate, 0.5 * h)) - f(shifted(s, rate, -0.5 * h))) / h;
  return (4.0 * fine - coarse) / 3.0;
}

template <typename F>
Difference central_difference(F&& f, const LoopState& s, const LoopState& rate, double h) {
  Difference d;
  d.value = richardson_difference(f, s, rate, h);
  for (std::size_t i = 0; i <= s.x.size(); ++i) {
    LoopState component{};
    if (i < s.x.size()) {
      component.x[i] = rate.x[i];
    } else {
      component.filter_m = rate.filter_m;
    }
    d.scale += std::fabs(richardson_difference(f, s, component, h));
  }
  return d;
}

/// Table B.1 gains in SI.
BacksteppingGains table_gains() { return BacksteppingGains{}; }

/// Gains with a strong travel nonlinearity (κ1 = 1 1/s instead of 0.0125), so that the terms
/// of φ_m, φ_m' and φ_m'' dominate α̇1 and α̇2 outside the comfort band and an error in any of
/// them shows far above the finite-difference noise.
BacksteppingGains stressed_gains() {
  BacksteppingGains g;
  g.kappa1_1_s = 1.0;
  return g;
}

/// Random loop states, fixed seed. Half of them have |ζ| beyond m1 (by 0.05 m2 up to 3 m2,
/// either sign, and |ζ| ≤ 0.12 m so that the spring volume stays positive), the others inside
/// the comfort band.
std::vector<LoopState> random_states(const ComfortBand& band, double static_pressure_Pa,
                                     int count) {
  std::mt19937 rng(20190611u);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double max_excess = std::min(3.0 * band.m2_m, 0.12 - band.m1_m);
  std::uniform_real_distribution<double> beyond(0.05 * band.m2_m, max_excess);
  std::vector<LoopState> states;
  for (int i = 0; i < count; ++i) {
    LoopState s;
    s.x[kWheelPosition] = 0.03 * unit(rng);
    double zeta = 0.0;
    if (i % 2 == 0) {
      zeta = (unit(rng) < 0.0 ? -1.0 : 1.0) * (band.m1_m + beyond(rng));
    } else {
      zeta = 0.98 * band.m1_m * unit(rng);
    }
    s.x[kBodyPosition] = s.x[kWheelPosition] + zeta;
    s.x[kBodyVelocity] = 0.8 * unit(rng);
    s.x[kWheelVelocity] = 1.5 * unit(rng);
    s.x[kPressure] = static_pressure_Pa + 2.5e5 * unit(rng);
    s.filter_m = s.x[kWheelPosition] + 0.02 * unit(rng);
    states.push_back(s);
  }
  return states;
}

// ---------------------------------------------------------------------------------------------
// Travel weight φ_m [4.5]
// ---------------------------------------------------------------------------------------------

/// φ_m' and φ_m'' of `travel_weight` against central differences of φ_m and φ_m', on both
/// sides of ±m1; φ_m, φ_m', φ_m'' vanish inside the band and φ_m is even in ζ.
TEST(TravelWeightTest, DerivativesMatchFiniteDifferences) {
  for (const ComfortBand band : {ComfortBand{0.055, 0.005}, ComfortBand{0.005, 0.055}}) {
    for (double sign : {-1.0, 1.0}) {
      for (double inside : {0.0, 0.5, 0.99, 1.0}) {
        const TravelWeight w = travel_weight(band, sign * inside * band.m1_m);
        EXPECT_EQ(w.value, 0.0);
        EXPECT_EQ(w.first, 0.0);
        EXPECT_EQ(w.second, 0.0);
      }
      for (double offset_rel : {0.001, 0.02, 0.2, 1.0, 2.5}) {
        const double zeta = sign * (band.m1_m + offset_rel * band.m2_m);
        SCOPED_TRACE(testing::Message() << "m1 = " << band.m1_m << " zeta = " << zeta);
        const TravelWeight w = travel_weight(band, zeta);
        EXPECT_NEAR(w.value, std::pow(offset_rel, 4), 1e-9 * std::pow(offset_rel, 4));
        const double h = 1e-3 * offset_rel * band.m2_m;
        const TravelWeight plus = travel_weight(band, zeta + h);
        const TravelWeight minus = travel_weight(band, zeta - h);
        const double first_fd = (plus.value - minus.value) / (2.0 * h);
        const double second_fd = (plus.first - minus.first) / (2.0 * h);
        EXPECT_NEAR(w.first, first_fd, 1e-5 * std::fabs(w.first));
        EXPECT_NEAR(w.second, second_fd, 1e-5 * std::fabs(w.second));
        EXPECT_EQ(w.first > 0.0, sign > 0.0);  // odd
        EXPECT_GT(w.second, 0.0);              // even, convex
        const TravelWeight mirrored = travel_weight(band, -zeta);
        EXPECT_EQ(mirrored.value, w.value);
        EXPECT_EQ(mirrored.first, -w.first);
        EXPECT_EQ(mirrored.second, w.second);
      }
    }
  }
}

/// φ_m is C³ at |ζ| = m1: value, slope and curvature all leave zero continuously, as s⁴, s³
/// and s² of the excess s = (|ζ| − m1)/m2, so the filter rate ρ and the law are smooth there.
TEST(TravelWeightTest, SmoothAtBandEdge) {
  const ComfortBand band{0.055, 0.005};
  EXPECT_EQ(travel_weight(band, band.m1_m).value, 0.0);
  EXPECT_EQ(travel_weight(band, -band.m1_m).first, 0.0);
  for (double s : {1e-2, 1e-3, 1e-4}) {
    const TravelWeight w = travel_weight(band, band.m1_m + s * band.m2_m);
    EXPECT_NEAR(w.value, std::pow(s, 4), 1e-9 * std::pow(s, 4));
    EXPECT_NEAR(w.first, 4.0 * std::pow(s, 3) / band.m2_m, 1e-9 * std::pow(s, 3) / band.m2_m);
    EXPECT_NEAR(w.second, 12.0 * s * s / (band.m2_m * band.m2_m),
                1e-9 * s * s / (band.m2_m * band.m2_m));
  }
}

// ---------------------------------------------------------------------------------------------
// α̇1, α̇2 and h3 against finite differences
// ---------------------------------------------------------------------------------------------

struct DerivativeCase {
  const char* name;
  BacksteppingGains gains;
  ComfortBand band;
};

/// α̇1 and α̇2 are total time derivatives along the plant [4.16–4.19]: at random states
/// inside and outside the comfort band, with a road r ≠ 0, the central difference of α1 along
/// ṡ = (plant derivative with road r, filter rate) matches α̇1, and that of α2 matches
/// α̇2|_{r=0} + h3 r (and α̇2|_{r=0} alone with r = 0). The check is made with the thesis'
/// gains and with a strong travel nonlinearity, for the smooth and the rough band.
TEST(BacksteppingDerivativeTest, AlphaRatesMatchFiniteDifferences) {
  const ActivePlantParams model;
  const ActivePlant plant(model);
  const std::vector<DerivativeCase> cases = {
      {"table gains, smooth band", table_gains(), ComfortBand{0.055, 0.005}},
      {"table gains, rough band", table_gains(), ComfortBand{0.005, 0.055}},
      {"strong nonlinearity, smooth band", stressed_gains(), ComfortBand{0.055, 0.005}},
      {"strong nonlinearity, rough band", stressed_gains(), ComfortBand{0.005, 0.055}},
  };
  constexpr double kStep_s = 1e-6;
  std::mt19937 rng(7u);
  std::uniform_real_distribution<double> road(-0.06, 0.06);
  for (const DerivativeCase& c : cases) {
    SCOPED_TRACE(c.name);
    const BacksteppingController law(model, c.gains);
    const auto alpha1 = [&](const LoopState& s) {
      return law.evaluate(s.x, s.filter_m, c.band).alpha1_m_s;
    };
    const auto alpha2 = [&](const LoopState& s) {
      return law.evaluate(s.x, s.filter_m, c.band).alpha2_Pa;
    };
    int outside = 0;
    for (const LoopState& s : random_states(c.band, plant.static_pressure(), 60)) {
      const BacksteppingOutput out = law.evaluate(s.x, s.filter_m, c.band);
      if (out.rho_1_s > c.gains.epsilon0_1_s) ++outside;
      for (double r : {0.0, road(rng)}) {
        // The law is derived with the tyre on the road (the two-way tyre of [4.9]); where the
        // plant's wheel is off it, it falls freely and the law's rates no longer describe it.
        if (!plant.tyre(s.x, r).in_contact) continue;
        SCOPED_TRACE(testing::Message() << "zeta = " << s.x[0] - s.x[2] << " r = " << r);
        // The valve command moves only P, on which neither α1 nor α2 depends.
        const LoopState rate = loop_rate(plant, law, s, c.band, 0.0, r);
        const Difference d1 = central_difference(alpha1, s, rate, kStep_s);
        EXPECT_NEAR(out.alpha1_rate_m_s2, d1.value, 1e-7 * d1.scale + 1e-12);
        const Difference d2 = central_difference(alpha2, s, rate, kStep_s);
        EXPECT_NEAR(out.alpha2_rate_Pa_s + out.h3 * r, d2.value, 1e-7 * d2.scale + 1e-6);
      }
    }
    EXPECT_EQ(outside, 30);  // every other state lies beyond m1, where ρ > ε0
  }
}

/// h3 = (∂α2/∂x4) Kt / Mus: the sensitivity of α2 to the wheel velocity, through which the
/// road enters α̇2 (ẋ4 ∋ Kt r / Mus). Checked against a central difference in x4 alone.
TEST(BacksteppingDerivativeTest, RoadGainIsWheelVelocitySensitivity) {
  const ActivePlantParams model;
  const ActivePlant plant(model);
  const ComfortBand band{0.055, 0.005};
  const BacksteppingController law(model, stressed_gains());
  const double wheel_accel_per_road = model.car.tyre_stiffness_N_m / model.car.unsprung_mass_kg;
  for (const LoopState& s : random_states(band, plant.static_pressure(), 20)) {
    const BacksteppingOutput out = law.evaluate(s.x, s.filter_m, band);
    constexpr double kDelta = 1e-4;  // m/s; α2 is quadratic at most in x4
    ActiveState up = s.x;
    ActiveState down = s.x;
    up[kWheelVelocity] += kDelta;
    down[kWheelVelocity] -= kDelta;
    const double sensitivity = (law.evaluate(up, s.filter_m, band).alpha2_Pa -
                                law.evaluate(down, s.filter_m, band).alpha2_Pa) /
                               (2.0 * kDelta);
    EXPECT_NEAR(out.h3, sensitivity * wheel_accel_per_road, 1e-7 * std::fabs(out.h3));
  }
  // With Table B.1 the size SPEC §2 quotes: h3 ≈ 2.4e8 at rest.
  const BacksteppingController table(model, table_gains());
  const ActiveState rest{0.0, 0.0, 0.0, 0.0, plant.static_pressure()};
  EXPECT_NEAR(std::fabs(table.evaluate(rest, 0.0, band).h3), 2.4e8, 0.1e8);
}

/// The stated quantities are the law's definitions [4.10–4.15]: e1 = x1 − x̄3,
/// α1 = −c1 e1 − ρ ζ, e2 = x2 − α1, e3 = (P − P0) − α2, ρ = ε0 + κ1 φ_m(ζ),
/// x̄3' = −ρ (x̄3 − x3), and α2 = (Mb/A)[−c2 e2 − e1 + (Ka ζ + Ca ζ')/Mb + α̇1].
TEST(BacksteppingDerivativeTest, ErrorCoordinatesFollowDefinitions) {
  const ActivePlantParams model;
  const ActivePlant plant(model);
  const ComfortBand band{0.055, 0.005};
  const BacksteppingGains gains = table_gains();
  const BacksteppingController law(model, gains);
  for (const LoopState& s : random_states(band, plant.static_pressure(), 10)) {
    const BacksteppingOutput out = law.evaluate(s.x, s.filter_m, band);
    const double zeta = s.x[kBodyPosition] - s.x[kWheelPosition];
    const double zeta_rate = s.x[kBodyVelocity] - s.x[kWheelVelocity];
    const double excess = std::max(std::fabs(zeta) - band.m1_m, 0.0) / band.m2_m;
    const double rho = gains.epsilon0_1_s + gains.kappa1_1_s * std::pow(excess, 4);
    EXPECT_NEAR(out.rho_1_s, rho, 1e-14);
    EXPECT_NEAR(out.filter_rate_m_s, -rho * (s.filter_m - s.x[kWheelPosition]), 1e-15);
    const double e1 = s.x[kBodyPosition] - s.filter_m;
    EXPECT_NEAR(out.e1_m, e1, 1e-16);
    const double alpha1 = -gains.c1_1_s * e1 - rho * zeta;
    EXPECT_NEAR(out.alpha1_m_s, alpha1, 1e-12);
    EXPECT_NEAR(out.e2_m_s, s.x[kBodyVelocity] - alpha1, 1e-12);
    const double mb = model.car.sprung_mass_kg;
    const double alpha2 =
        mb / model.spring.effective_area_m2 *
        (-gains.c2_1_s * out.e2_m_s - e1 +
         (model.spring.stiffness_N_m * zeta + model.car.damping_N_s_m * zeta_rate) / mb +
         out.alpha1_rate_m_s2);
    EXPECT_NEAR(out.alpha2_Pa, alpha2, 1e-9 * (std::fabs(alpha2) + 1e6));
    EXPECT_NEAR(out.e3_Pa, s.x[kPressure] - plant.static_pressure() - out.alpha2_Pa,
                1e-9 * (std::fabs(out.alpha2_Pa) + 1e6));
  }
}

// ---------------------------------------------------------------------------------------------
// Closed-loop error dynamics along test 2
// ---------------------------------------------------------------------------------------------

/// Checks the closed-loop error dynamics of SPEC §2 at one loop state s with road r:
/// with the valve inversion exact (P' = P'_des), the errors obey pointwise
///   ė1 = −(c1+ρ) e1 + e2,  ė2 = −e1 − c2 e2 + (A/Mb) e3,
///   ė3 = −(A/Mb) e2 − (c3 + b3 h3²) e3 − h3 r,
/// and V = ½(e1² + e2² + e3²) changes as V̇ = −(c1+ρ)e1² − c2e2² − (c3+b3h3²)e3² − h3 r e3.
/// The left sides are central differences of the law's errors at s ± h ṡ, ṡ the plant's
/// derivative with the law's command and the road r, and the filter rate.
void expect_error_dynamics(const ActivePlantParams& model, const BacksteppingGains& gains,
                           const LoopState& s, const ComfortBand& band, double r, double h_s) {
  const ActivePlant plant(model);
  const BacksteppingController law(model, gains);
  const double c1 = gains.c1_1_s;
  const double c2 = gains.c2_1_s;
  const double c3 = gains.c3_1_s;
  const double b3 = gains.b3;
  const double a_mb = model.spring.effective_area_m2 / model.car.sprung_mass_kg;
  const BacksteppingOutput out = law.evaluate(s.x, s.filter_m, band);
  ASSERT_TRUE(out.feasible);
  const LoopState rate = loop_rate(plant, law, s, band, out.command_V, r);
  // The inversion makes the plant's pressure rate the demanded one.
  EXPECT_NEAR(rate.x[kPressure], out.pressure_rate_demand_Pa_s,
              1e-9 * std::fabs(out.pressure_rate_demand_Pa_s) + 1e-3);

  const auto e = [&](const LoopState& q) { return law.evaluate(q.x, q.filter_m, band); };
  const Difference d1 =
      central_difference([&](const LoopState& q) { return e(q).e1_m; }, s, rate, h_s);
  const Difference d2 =
      central_difference([&](const LoopState& q) { return e(q).e2_m_s; }, s, rate, h_s);
  const Difference d3 =
      central_difference([&](const LoopState& q) { return e(q).e3_Pa; }, s, rate, h_s);
  const double e1 = out.e1_m;
  const double e2 = out.e2_m_s;
  const double e3 = out.e3_Pa;
  const double rho = out.rho_1_s;
  const double h3 = out.h3;
  const double e1_rate = -(c1 + rho) * e1 + e2;
  const double e2_rate = -e1 - c2 * e2 + a_mb * e3;
  const double e3_rate = -a_mb * e2 - (c3 + b3 * h3 * h3) * e3 - h3 * r;
  EXPECT_NEAR(d1.value, e1_rate, 1e-7 * d1.scale + 1e-13);
  EXPECT_NEAR(d2.value, e2_rate, 1e-7 * d2.scale + 1e-11);
  EXPECT_NEAR(d3.value, e3_rate, 1e-7 * d3.scale + 1e-4);

  const auto lyapunov = [&](const LoopState& q) {
    const BacksteppingOutput o = e(q);
    return 0.5 * (o.e1_m * o.e1_m + o.e2_m_s * o.e2_m_s + o.e3_Pa * o.e3_Pa);
  };
  const Difference dv = central_difference(lyapunov, s, rate, h_s);
  const double v_rate =
      -(c1 + rho) * e1 * e1 - c2 * e2 * e2 - (c3 + b3 * h3 * h3) * e3 * e3 - h3 * r * e3;
  EXPECT_NEAR(dv.value, v_rate, 1e-7 * dv.scale + 1e-4 * std::fabs(e3));
}

/// A model of order-one numbers (masses, area, stiffnesses and gains all near 1): in SI with
/// Table A.1 the coupling terms ±(A/Mb) e_i are some 1e-15 of α̇2 and no difference could see
/// them; here every term of the error dynamics is of comparable size, so the algebra of the
/// law is checked term by term.
ActivePlantParams unit_scale_model() {
  ActivePlantParams m;
  m.car.sprung_mass_kg = 2.0;
  m.car.unsprung_mass_kg = 0.5;
  m.car.damping_N_s_m = 1.5;
  m.car.tyre_stiffness_N_m = 8.0;
  m.spring.effective_area_m2 = 0.4;
  m.spring.static_volume_m3 = 1.0;
  m.spring.stiffness_N_m = 3.0;
  // g only sets the static pressure, P0 − Patm = Mb g / A = 2.5 bar: both valve paths open.
  m.car.gravity_m_s2 = 5.0e4;
  return m;
}

BacksteppingGains unit_scale_gains() {
  BacksteppingGains g;
  g.c1_1_s = 2.0;
  g.c2_1_s = 3.0;
  g.c3_1_s = 4.0;
  g.b3 = 0.05;
  g.epsilon0_1_s = 0.5;
  g.kappa1_1_s = 0.3;
  return g;
}

/// The error dynamics and the Lyapunov derivative hold at any feasible state, for any
/// parameters: random states (inside and beyond the band, road r ≠ 0) of the order-one model,
/// with the pressure set so that e3 is of order one, like e1 and e2.
TEST(BacksteppingErrorDynamicsTest, HoldAtRandomStatesOfUnitScaleModel) {
  const ActivePlantParams model = unit_scale_model();
  const BacksteppingGains gains = unit_scale_gains();
  const BacksteppingController law(model, gains);
  std::mt19937 rng(99u);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (const ComfortBand band : {ComfortBand{0.055, 0.005}, ComfortBand{0.005, 0.055}}) {
    for (LoopState s : random_states(band, physics::static_pressure_Pa(model), 40)) {
      // e3 of order one: P = P0 + α2 + O(1).
      s.x[kPressure] = physics::static_pressure_Pa(model) +
                       law.evaluate(s.x, s.filter_m, band).alpha2_Pa + unit(rng);
      const double r = 0.05 * unit(rng);
      SCOPED_TRACE(testing::Message() << "zeta = " << s.x[0] - s.x[2] << " r = " << r);
      expect_error_dynamics(model, gains, s, band, r, 1e-6);
    }
  }
}

/// The closed loop of test 2 (5 cm bump), simulated once for the tests that sample it.
class ClosedLoopTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    for (const auto& test : experiments::thesis_tests()) {
      if (test.name == "test2_bump_5cm") {
        setup_ = new sim::RunSetup(experiments::setup_for(test, sim::SuspensionSystem::kActive));
      }
    }
    ASSERT_NE(setup_, nullptr);
    setup_->duration_s = 1.5;  // bump from 0.5 s to 0.75 s, then the recovery
    result_ = new sim::RunResult(sim::simulate(*setup_));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete setup_;
    result_ = nullptr;
    setup_ = nullptr;
  }

  static LoopState state_at(std::size_t i) {
    const sim::Trace& trace = result_->trace;
    return {{trace.column("body_m")[i], trace.column("body_vel_m_s")[i], trace.column("wheel_m")[i],
             trace.column("wheel_vel_m_s")[i], trace.column("pressure_Pa_abs")[i]},
            trace.column("filter_m")[i]};
  }
  static ComfortBand band_at(std::size_t i) {
    return {result_->trace.column("m1_m")[i], result_->trace.column("m2_m")[i]};
  }

  static sim::RunSetup* setup_;
  static sim::RunResult* result_;
};

sim::RunSetup* ClosedLoopTest::setup_ = nullptr;
sim::RunResult* ClosedLoopTest::result_ = nullptr;

/// The error dynamics of SPEC §2 hold at instants of the simulated test 2 with the thesis'
/// model and gains, before, on and after the bump, with the known road r(t).
TEST_F(ClosedLoopTest, ErrorDynamicsMatchDesign) {
  ASSERT_NE(result_, nullptr);
  ASSERT_EQ(result_->status, sim::RunStatus::kOk) << result_->reason;
  const auto& t = result_->trace.column("t_s");
  int checked = 0;
  int on_bump = 0;
  for (std::size_t i = 5; i < t.size(); i += 10) {
    SCOPED_TRACE(testing::Message() << "t = " << t[i]);
    const double r = setup_->road->height_m(t[i]);
    expect_error_dynamics(setup_->active, setup_->gains, state_at(i), band_at(i), r, 1e-6);
    if (r != 0.0) ++on_bump;
    ++checked;
  }
  EXPECT_GE(checked, 140);
  EXPECT_GE(on_bump, 20);
}

/// Along the simulated trajectory the plant receives exactly the flow the law demands
/// (the recorded mass flow is ṁ_des), and where the road is flat again after the bump the
/// Lyapunov function V = ½(e1² + e2² + e3²) of the actual trajectory never grows: the
/// closed loop is stable, not only the formula.
TEST_F(ClosedLoopTest, TrajectoryFollowsDemandedFlowAndLyapunovDecays) {
  ASSERT_NE(result_, nullptr);
  ASSERT_EQ(result_->status, sim::RunStatus::kOk) << result_->reason;
  const BacksteppingController law(setup_->active, setup_->gains);
  const sim::Trace& trace = result_->trace;
  const auto& t = trace.column("t_s");
  double previous_v = -1.0;
  double peak_v = 0.0;
  int decaying = 0;
  for (std::size_t i = 0; i < trace.rows(); ++i) {
    SCOPED_TRACE(testing::Message() << "t = " << t[i]);
    const LoopState s = state_at(i);
    const ComfortBand band = band_at(i);
    const BacksteppingOutput out = law.evaluate(s.x, s.filter_m, band);
    const double flow = trace.column("mass_flow_kg_s")[i];
    EXPECT_NEAR(flow, out.mass_flow_demand_kg_s, 1e-10 * std::fabs(flow) + 1e-15);
    const double v = 0.5 * (out.e1_m * out.e1_m + out.e2_m_s * out.e2_m_s + out.e3_Pa * out.e3_Pa);
    peak_v = std::max(peak_v, v);
    const bool flat =
        setup_->road->height_m(t[i]) == 0.0 && (i == 0 || setup_->road->height_m(t[i - 1]) == 0.0);
    const bool same_band =
        i > 0 && band.m1_m == band_at(i - 1).m1_m && band.m2_m == band_at(i - 1).m2_m;
    if (flat && same_band && previous_v >= 0.0) {
      EXPECT_LE(v, previous_v + 1e-9 * peak_v);
      ++decaying;
    }
    previous_v = v;
  }
  EXPECT_GT(peak_v, 1.0);  // the bump excites the errors
  EXPECT_GT(decaying, 1000);
}

// ---------------------------------------------------------------------------------------------
// Valve inversion [4.21]
// ---------------------------------------------------------------------------------------------

/// Where the valve can deliver it (P strictly between Patm and Ps), the command inverts the
/// valve: the plant's mass flow with that command is ṁ_des, the plant's P' is P'_des, and the
/// command's sign picks the path (u > 0 charging, u < 0 venting).
TEST(BacksteppingInversionTest, CommandDeliversDemandedFlow) {
  const ActivePlantParams model;
  const ActivePlant plant(model);
  const ComfortBand band{0.055, 0.005};
  const BacksteppingController law(model, table_gains());
  std::mt19937 rng(42u);
  std::uniform_real_distribution<double> pressure(1.05e5, 9.9e5);
  int charging = 0;
  int venting = 0;
  for (LoopState s : random_states(band, plant.static_pressure(), 200)) {
    s.x[kPressure] = pressure(rng);
    const BacksteppingOutput out = law.evaluate(s.x, s.filter_m, band);
    SCOPED_TRACE(testing::Message() << "P = " << s.x[kPressure]);
    ASSERT_TRUE(out.feasible);
    ASSERT_TRUE(std::isfinite(out.command_V));
    const double flow =
        physics::valve_mass_flow_kg_s(model.valve, model.gas, out.command_V, s.x[kPressure]);
    EXPECT_NEAR(flow, out.mass_flow_demand_kg_s, 1e-12 * std::fabs(out.mass_flow_demand_kg_s));
    EXPECT_EQ(out.command_V > 0.0, out.mass_flow_demand_kg_s > 0.0);
    const ActiveState dx = plant.derivatives(s.x, out.command_V, PlantInputs{0.02, 0.0});
    // P' = (k R T ṁ − k P A ζ') / V: cancellation between the two terms sets the scale.
    const double compression = 1.4 * s.x[kPressure] * model.spring.effective_area_m2 *
                               std::fabs(s.x[kBodyVelocity] - s.x[kWheelVelocity]) /
                               physics::air_spring_volume_m3(model.spring, s.x[0] - s.x[2]);
    EXPECT_NEAR(dx[kPressure], out.pressure_rate_demand_Pa_s,
                1e-12 * (std::fabs(out.pressure_rate_demand_Pa_s) + compression));
    (out.command_V > 0.0 ? charging : venting)++;
  }
  EXPECT_GT(charging, 20);
  EXPECT_GT(venting, 20);
}

/// The inversion is impossible where the path has no pressure drop in the needed direction:
/// charging demanded with P ≥ Ps, venting demanded with P ≤ Patm. Then `feasible` is false
/// and the command is an infinite value of the demanded sign, never NaN.
TEST(BacksteppingInversionTest, InfeasibleWithoutPressureDrop) {
  const ActivePlantParams model;
  const ComfortBand band{0.055, 0.005};
  const BacksteppingController law(model, table_gains());
  const double ps = model.valve.supply_pressure_Pa;
  const double patm = model.gas.atmospheric_pressure_Pa;
  // Body 5 cm below the filter: α2 ≈ +5e8 Pa, so e3 ≪ 0 and the law demands charging.
  for (double p : {ps, 1.2 * ps, 2.0 * ps}) {
    const ActiveState x{-0.05, 0.0, 0.0, 0.0, p};
    const BacksteppingOutput out = law.evaluate(x, 0.0, band);
    SCOPED_TRACE(testing::Message() << "charging at P = " << p);
    ASSERT_GT(out.mass_flow_demand_kg_s, 0.0);
    EXPECT_FALSE(out.feasible);
    EXPECT_FALSE(std::isnan(out.command_V));
    EXPECT_GT(out.command_V, 0.0);
  }
  // Body 5 cm above the filter: the law demands venting.
  for (double p : {patm, 0.8 * patm, 0.3 * patm}) {
    const ActiveState x{0.05, 0.0, 0.0, 0.0, p};
    const BacksteppingOutput out = law.evaluate(x, 0.0, band);
    SCOPED_TRACE(testing::Message() << "venting at P = " << p);
    ASSERT_LT(out.mass_flow_demand_kg_s, 0.0);
    EXPECT_FALSE(out.feasible);
    EXPECT_FALSE(std::isnan(out.command_V));
    EXPECT_LT(out.command_V, 0.0);
  }
  // Just inside the working pressures the same demands are feasible, with a finite command
  // that grows without bound as the pressure drop vanishes (the singularity of SPEC §5).
  double previous = 0.0;
  for (double gap : {1e-1, 1e-2, 1e-3, 1e-4}) {
    const ActiveState x{-0.05, 0.0, 0.0, 0.0, ps * (1.0 - gap)};
    const BacksteppingOutput out = law.evaluate(x, 0.0, band);
    ASSERT_TRUE(out.feasible);
    ASSERT_TRUE(std::isfinite(out.command_V));
    EXPECT_GT(out.command_V, previous);
    previous = out.command_V;
  }
}

// ---------------------------------------------------------------------------------------------
// Sampled filter
// ---------------------------------------------------------------------------------------------

/// `step` evaluates the law with the filter it holds, then advances the filter exactly over
/// dt with ρ and x3 held: x̄3 ← x3 + (x̄3 − x3) e^{−ρ dt}, the solution of x̄3' = −ρ (x̄3 − x3).
TEST(BacksteppingStepTest, FilterAdvancesAsExactExponential) {
  const ActivePlantParams model;
  const ActivePlant plant(model);
  for (const ComfortBand band : {ComfortBand{0.055, 0.005}, ComfortBand{0.005, 0.055}}) {
    for (const LoopState& s : random_states(band, plant.static_pressure(), 10)) {
      BacksteppingController law(model, stressed_gains());
      law.reset(s.filter_m);
      EXPECT_EQ(law.filter_m(), s.filter_m);
      constexpr double kDt = 1e-3;
      const BacksteppingOutput expected = law.evaluate(s.x, s.filter_m, band);
      const BacksteppingOutput out = law.step(s.x, kDt, band);
      EXPECT_EQ(out.command_V, expected.command_V);
      EXPECT_EQ(out.e3_Pa, expected.e3_Pa);
      const double x3 = s.x[kWheelPosition];
      const double rho = out.rho_1_s;
      EXPECT_NEAR(law.filter_m(), x3 + (s.filter_m - x3) * std::exp(-rho * kDt), 1e-16);
      // Held input: n steps compose to the exponential over n dt.
      for (int n = 1; n < 1000; ++n) law.step(s.x, kDt, band);
      EXPECT_NEAR(law.filter_m(), x3 + (s.filter_m - x3) * std::exp(-rho * 1000 * kDt), 1e-14);
    }
  }
  // With a tiny step the update approaches the continuous filter rate.
  BacksteppingController law(model, table_gains());
  law.reset(0.01);
  const ActiveState x{0.0, 0.0, -0.02, 0.0, plant.static_pressure()};
  const ComfortBand band{0.055, 0.005};
  const double rate = law.evaluate(x, 0.01, band).filter_rate_m_s;
  law.step(x, 1e-7, band);
  EXPECT_NEAR((law.filter_m() - 0.01) / 1e-7, rate, 1e-6 * std::fabs(rate));
}

}  // namespace
}  // namespace airsusp::control
