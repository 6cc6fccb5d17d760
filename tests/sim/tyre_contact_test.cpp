// The unilateral tyre in a run: a wheel dropped off a step flies under gravity and the
// suspension force alone, lands where its contact force returns to zero (a located root),
// and the contact force in the trace is never negative.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "airsusp/physics/road_profiles.hpp"
#include "airsusp/sim/simulation.hpp"

namespace airsusp::sim {
namespace {

constexpr double kStepTime_s = 0.5;
constexpr double kStepHeight_m = -0.05;  // down: the road falls away under the wheel

/// The car at rest on a road that steps down 5 cm at 0.5 s: the wheel, 18 mm deflected at
/// rest, is left 3.2 cm in the air.
RunSetup step_down(SuspensionSystem system, double duration_s = 1.5) {
  RunSetup s;
  s.name = "step_down";
  s.system = system;
  s.road = std::make_shared<physics::StepRoad>(kStepTime_s, kStepHeight_m, 0.0);
  s.duration_s = duration_s;
  return s;
}

const physics::QuarterCarParams& car_of(const RunSetup& s) {
  return s.system == SuspensionSystem::kActive ? s.active.car : s.passive.car;
}

/// The first flight: lift-off at the step (a jump of the road, found at the restart there)
/// and touch-down at a root of the contact force. While the wheel flies, nothing outside the
/// car but gravity acts on it: its momentum Mb x2 + Mus x4 falls at (Mb + Mus) g and, from
/// rest at the step, its centre of mass falls by ½ g τ² (deviations from static equilibrium,
/// in which the road's static load F_static = (Mb + Mus) g is gone). The trace's dynamic tyre
/// load is −F_static and its contact force 0 there.
void expect_free_fall_off_the_step(SuspensionSystem system) {
  const RunSetup setup = step_down(system);
  const RunResult r = simulate(setup);
  ASSERT_EQ(r.status, RunStatus::kOk) << r.reason;
  ASSERT_GE(r.contact_changes.size(), 2u);
  EXPECT_EQ(r.contact_changes[0].t_s, kStepTime_s);
  EXPECT_FALSE(r.contact_changes[0].in_contact);
  EXPECT_TRUE(r.contact_changes[1].in_contact);
  for (std::size_t i = 1; i < r.contact_changes.size(); ++i) {
    EXPECT_NE(r.contact_changes[i].in_contact, r.contact_changes[i - 1].in_contact);
    EXPECT_GT(r.contact_changes[i].t_s, r.contact_changes[i - 1].t_s);
  }
  const double landing = r.contact_changes[1].t_s;
  // Falling 32 mm takes about √(2 · 0.032 / g) = 81 ms; the suspension's pull shortens it.
  EXPECT_GT(landing - kStepTime_s, 0.02);
  EXPECT_LT(landing - kStepTime_s, 0.09);

  const auto& car = car_of(setup);
  const double mb = car.sprung_mass_kg;
  const double mus = car.unsprung_mass_kg;
  const double g = car.gravity_m_s2;
  const double f_static = physics::static_wheel_load_N(car);
  const double lift_off = f_static / car.tyre_stiffness_N_m;
  const Trace& tr = r.trace;
  const auto& t = tr.column("t_s");
  const auto& x1 = tr.column("body_m");
  const auto& x2 = tr.column("body_vel_m_s");
  const auto& x3 = tr.column("wheel_m");
  const auto& x4 = tr.column("wheel_vel_m_s");
  const auto& dynamic = tr.column("tyre_force_N");
  const auto& contact = tr.column("tyre_contact_force_N");
  int in_flight = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_GE(contact[i], 0.0) << "t = " << t[i];
    EXPECT_GE(dynamic[i], -f_static) << "t = " << t[i];
    EXPECT_NEAR(contact[i] - f_static, dynamic[i], 1e-9 * f_static) << "t = " << t[i];
    if (!(t[i] > kStepTime_s && t[i] < landing)) continue;
    ++in_flight;
    const double tau = t[i] - kStepTime_s;
    EXPECT_NEAR(mb * x2[i] + mus * x4[i], -f_static * tau, 1e-6 * f_static * tau) << t[i];
    EXPECT_NEAR((mb * x1[i] + mus * x3[i]) / (mb + mus), -0.5 * g * tau * tau,
                1e-6 * 0.5 * g * tau * tau)
        << t[i];
    EXPECT_EQ(contact[i], 0.0);
    EXPECT_EQ(dynamic[i], -f_static);
    EXPECT_GT(x3[i], kStepHeight_m + lift_off);  // above the lift-off deflection
  }
  EXPECT_GT(in_flight, 20);
  // The touch-down lies between the samples around it: the wheel comes down through its
  // lift-off deflection over the new road level there.
  const auto after =
      static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), landing) - t.begin());
  ASSERT_GT(after, 0u);
  ASSERT_LT(after, t.size());
  EXPECT_GT(x3[after - 1], kStepHeight_m + lift_off);
  EXPECT_LT(x3[after], kStepHeight_m + lift_off);
  EXPECT_GT(contact[after], 0.0);
}

TEST(TyreContact, PassiveWheelDroppedOffAStepFliesAndLandsAtARoot) {
  expect_free_fall_off_the_step(SuspensionSystem::kPassive);
}

TEST(TyreContact, ActiveWheelDroppedOffAStepFliesAndLandsAtARoot) {
  expect_free_fall_off_the_step(SuspensionSystem::kActive);
}

/// The touch-down is a root located to the solver's precision, not a trace sample: with
/// the tolerances 1000 times tighter it moves by less than a microsecond. Each contact change
/// restarts the integrator (the right-hand side's derivative jumps there).
TEST(TyreContact, TouchDownTimesConvergeAndEachChangeRestarts) {
  RunSetup loose = step_down(SuspensionSystem::kPassive);
  RunSetup tight = loose;
  tight.solver.rel_tol = 1e-11;
  tight.solver.abs_tol_position_m = 1e-13;
  tight.solver.abs_tol_velocity_m_s = 1e-12;
  const RunResult a = simulate(loose);
  const RunResult b = simulate(tight);
  ASSERT_EQ(a.contact_changes.size(), b.contact_changes.size());
  for (std::size_t i = 0; i < a.contact_changes.size(); ++i) {
    EXPECT_NEAR(a.contact_changes[i].t_s, b.contact_changes[i].t_s, 1e-6) << i;
  }
  // One restart at the step (the road's breakpoint), one at each later contact change.
  EXPECT_GE(a.solver_stats.restarts, static_cast<long>(a.contact_changes.size()));
}

/// A road the wheel never leaves: no contact change, and the trace's contact force is the
/// static load plus the dynamic load throughout.
TEST(TyreContact, AGentleStepLeavesTheTyreOnTheRoad) {
  RunSetup s = step_down(SuspensionSystem::kPassive);
  s.road = std::make_shared<physics::StepRoad>(kStepTime_s, -0.005, 0.05);
  const RunResult r = simulate(s);
  ASSERT_EQ(r.status, RunStatus::kOk);
  EXPECT_TRUE(r.contact_changes.empty());
  const double f_static = physics::static_wheel_load_N(s.passive.car);
  const auto& contact = r.trace.column("tyre_contact_force_N");
  EXPECT_GT(*std::min_element(contact.begin(), contact.end()), 0.5 * f_static);
}

}  // namespace
}  // namespace airsusp::sim
