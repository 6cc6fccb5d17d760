// The analytic Jacobians CVODE gets: each loop system's `jacobian` against central
// differences of its `rhs` at many random states (sampled active loop with and without the
// spool, reservoir, orifice and ISO 6358 valves, bump stops; the passive car), and end to
// end: test 2 of the realistic preset integrated with the analytic and with the
// difference-quotient Jacobian gives the same figures for fewer right-hand sides.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "airsusp/experiments/thesis_tests.hpp"
#include "airsusp/io/scenario_file.hpp"
#include "airsusp/metrics/run_metrics.hpp"
#include "airsusp/physics/gas.hpp"
#include "airsusp/sim/integrator.hpp"
#include "airsusp/sim/detail/loop_system.hpp"
#include "airsusp/sim/simulation.hpp"

namespace airsusp {
namespace {

using sim::SuspensionSystem;

constexpr double kTolerance = 1e-6;  // relative, in each row's scaled max norm

std::mt19937_64& generator() {
  static std::mt19937_64 g(7041);
  return g;
}

double uniform(double low, double high) {
  return std::uniform_real_distribution<double>(low, high)(generator());
}

double either_sign(double low, double high) {
  return (uniform(0.0, 1.0) < 0.5 ? -1.0 : 1.0) * uniform(low, high);
}

sim::RunSetup setup_with(const std::vector<io::Override>& overrides, SuspensionSystem system) {
  return io::load_scenario_text("name: jacobian\n", "<test>", ".", overrides).setup_for(system);
}

/// Scales of the states of a loop system, in its slots: x1..x4, P, then the spool's s [V]
/// and s' [V/s], then a reservoir's P_r.
std::vector<double> state_scales(const sim::RunSetup& setup, int n) {
  std::vector<double> s{0.01, 0.1, 0.01, 0.1};
  if (setup.system == SuspensionSystem::kActive) s.push_back(1e5);
  if (setup.system == SuspensionSystem::kActive && setup.spool_dynamics) {
    s.push_back(1.0);
    s.push_back(100.0);
  }
  while (static_cast<int>(s.size()) < n) s.push_back(1e5);
  return s;
}

/// Checks the system's Jacobian against central differences (one Richardson step) of its
/// right-hand side, row by row: max_j |ΔJ_ij| s_j ≤ tol · max_j |J_ij| s_j.
void expect_jacobian_matches(const sim::OdeSystem& system, const std::vector<double>& y,
                             const std::vector<double>& scales, const std::string& what) {
  const int n = system.size();
  const auto nn = static_cast<std::size_t>(n);
  std::vector<double> f(nn);
  ASSERT_EQ(system.rhs(0.1, y.data(), f.data()), 0) << what;
  std::vector<double> jacobian(nn * nn, -99.0);  // every entry must be written
  ASSERT_EQ(system.jacobian(0.1, y.data(), f.data(), jacobian.data()), 0) << what;
  std::vector<double> numeric(nn * nn);
  std::vector<double> plus(nn), minus(nn);
  for (std::size_t j = 0; j < nn; ++j) {
    const auto difference = [&](double h) {
      std::vector<double> yp = y, ym = y;
      yp[j] += h;
      ym[j] -= h;
      EXPECT_EQ(system.rhs(0.1, yp.data(), plus.data()), 0);
      EXPECT_EQ(system.rhs(0.1, ym.data(), minus.data()), 0);
      std::vector<double> d(nn);
      for (std::size_t i = 0; i < nn; ++i) d[i] = (plus[i] - minus[i]) / (2.0 * h);
      return d;
    };
    const double h = 1e-5 * scales[j];
    const std::vector<double> coarse = difference(h);
    const std::vector<double> fine = difference(0.5 * h);
    for (std::size_t i = 0; i < nn; ++i) numeric[i + j * nn] = (4.0 * fine[i] - coarse[i]) / 3.0;
  }
  for (std::size_t i = 0; i < nn; ++i) {
    double size = 0.0;
    double error = 0.0;
    for (std::size_t j = 0; j < nn; ++j) {
      size = std::max(size, std::fabs(jacobian[i + j * nn]) * scales[j]);
      error = std::max(error, std::fabs(jacobian[i + j * nn] - numeric[i + j * nn]) * scales[j]);
    }
    EXPECT_LE(error, kTolerance * size) << what << ": row " << i;
  }
}

/// A travel away from the table's knots (every 0.02 m) and the stops' kinks: free, in the
/// extension or compression stop's engagement (2 mm), or past it.
double random_travel(int region) {
  for (;;) {
    double travel = 0.0;
    switch (region % 5) {
      case 0:
        travel = uniform(-0.095, 0.095);
        break;
      case 1:
        travel = uniform(0.1002, 0.1018);
        break;
      case 2:
        travel = uniform(0.1025, 0.115);
        break;
      case 3:
        travel = -uniform(0.1002, 0.1018);
        break;
      default:
        travel = -uniform(0.1025, 0.115);
        break;
    }
    if (std::fabs(std::remainder(travel, 0.02)) > 1e-4) return travel;
  }
}

/// A spring pressure in one flow regime of the path to `other` [Pa]: air in or out, choked
/// or subsonic (pressure ratio σ ≤ 0.9 from the critical ratio b, clear of it by 0.02), or
/// in the ISO 6358 laminar region (σ within 1e-3 of 1, clear of both its ends).
double random_pressure(int regime, double other_Pa, double b, bool laminar) {
  const double choked = uniform(0.18, b - 0.02);
  const double subsonic = uniform(b + 0.02, 0.9);
  switch (regime % 5) {
    case 0:
      return choked * other_Pa;  // in, choked
    case 1:
      return subsonic * other_Pa;  // in, subsonic
    case 2:
      return other_Pa / std::max(choked, 0.25);  // out, choked
    case 3:
      return other_Pa / subsonic;  // out, subsonic
    default:
      return laminar ? other_Pa * (1.0 - uniform(2e-4, 8e-4)) : subsonic * other_Pa;
  }
}

struct LoopCase {
  std::string name;
  std::vector<io::Override> overrides;
};

std::vector<LoopCase> sampled_cases() {
  const io::Override realistic{"preset", "realistic"};
  const io::Override iso{"valve.flow_model", "iso6358"};
  const io::Override reservoir{"supply.reservoir", "true"};
  const io::Override no_spool{"valve.spool_dynamics", "false"};
  return {
      {"realistic (spool, table, stops, orifice)", {realistic}},
      {"realistic, ISO 6358", {realistic, iso}},
      {"realistic, reservoir", {realistic, reservoir}},
      {"realistic, ISO 6358, reservoir", {realistic, iso, reservoir}},
      {"realistic, no spool, dead band", {realistic, no_spool, {"valve.dead_band_V", "0.3"}}},
      {"realistic, no spool, reservoir, ISO 6358", {realistic, no_spool, reservoir, iso}},
      {"thesis plant, sampled", {{"ecu.sampled", "true"}}},
  };
}

TEST(LoopJacobian, SampledActiveLoopMatchesCentralDifferencesAtRandomStates) {
  const physics::GasParams gas;
  for (const LoopCase& c : sampled_cases()) {
    const sim::RunSetup setup = setup_with(c.overrides, SuspensionSystem::kActive);
    const bool iso = setup.active.valve.iso6358;
    const double b = iso ? setup.active.valve.iso.critical_ratio
                         : physics::critical_pressure_ratio(gas.polytropic_exponent);
    for (int k = 0; k < 120; ++k) {
      // The held command: anywhere, in the dead band or beyond the saturation included.
      const double held = either_sign(0.0, setup.valve_drive.saturate ? 7.0 : 20.0);
      const bool compressor = k % 2 == 0;
      const auto system = sim::detail::make_loop_system(
          setup, {.held_command_V = held, .compressor_on = compressor});
      ASSERT_TRUE(system->has_jacobian()) << c.name;
      const int n = system->size();
      std::vector<double> y(static_cast<std::size_t>(n), 0.0);
      const double x3 = uniform(-0.03, 0.03);
      y[0] = x3 + random_travel(k / 5);
      y[1] = uniform(-1.0, 1.0);
      y[2] = x3;
      y[3] = uniform(-2.0, 2.0);
      // The command's sign picks the path; with the spool it is the spool's position,
      // inside ±umax or at the clip beyond it.
      double command = held;
      if (setup.spool_dynamics) {
        command = k % 3 == 0 ? either_sign(5.2, 7.0) : either_sign(0.2, 4.8);
        y[5] = command;
        y[6] = uniform(-300.0, 300.0);
      } else {
        command = physics::effective_command_V(setup.valve_drive, held);
      }
      const double supply =
          setup.reservoir ? uniform(5e5, 11e5) : setup.active.valve.supply_pressure_Pa;
      if (setup.reservoir) y.back() = supply;
      const double other = command >= 0.0 ? supply : gas.atmospheric_pressure_Pa;
      y[4] = random_pressure(k, other, b, iso);
      expect_jacobian_matches(
          *system, y, state_scales(setup, n),
          c.name + ", sample " + std::to_string(k) + ", u = " + std::to_string(command) +
              ", P = " + std::to_string(y[4]) + ", travel = " + std::to_string(y[0] - y[2]));
    }
  }
}

TEST(LoopJacobian, TheSpoolAtItsClipNoLongerMovesTheFlow) {
  const sim::RunSetup setup = setup_with({{"preset", "realistic"}}, SuspensionSystem::kActive);
  const auto system = sim::detail::make_loop_system(setup, {.held_command_V = 5.0});
  const int n = system->size();
  ASSERT_EQ(n, 7);
  std::vector<double> y{0.0, 0.0, 0.0, 0.0, 3e5, 6.0, 0.0};
  std::vector<double> f(7), j(49);
  ASSERT_EQ(system->rhs(0.0, y.data(), f.data()), 0);
  ASSERT_EQ(system->jacobian(0.0, y.data(), f.data(), j.data()), 0);
  EXPECT_EQ(j[4 + 5 * n], 0.0);  // ∂P'/∂s beyond the clip
  y[5] = 4.0;
  ASSERT_EQ(system->jacobian(0.0, y.data(), f.data(), j.data()), 0);
  EXPECT_GT(j[4 + 5 * n], 0.0);  // inside: more opening, more air in
}

TEST(LoopJacobian, PassiveCarMatchesCentralDifferencesWithAndWithoutBumpStops) {
  for (const std::vector<io::Override>& overrides :
       {std::vector<io::Override>{}, std::vector<io::Override>{{"preset", "realistic"}}}) {
    const sim::RunSetup setup = setup_with(overrides, SuspensionSystem::kPassive);
    const auto system = sim::detail::make_loop_system(setup);
    ASSERT_TRUE(system->has_jacobian());
    ASSERT_EQ(system->size(), 4);
    for (int k = 0; k < 100; ++k) {
      const double x3 = uniform(-0.03, 0.03);
      const std::vector<double> y{x3 + random_travel(k), uniform(-1.0, 1.0), x3,
                                  uniform(-2.0, 2.0)};
      expect_jacobian_matches(*system, y, state_scales(setup, 4),
                              "passive, sample " + std::to_string(k));
    }
  }
}

TEST(LoopJacobian, TheContinuousThesisLoopKeepsDifferenceQuotients) {
  const sim::RunSetup setup = setup_with({}, SuspensionSystem::kActive);
  const auto system = sim::detail::make_loop_system(setup);
  EXPECT_EQ(system->size(), 6);
  EXPECT_FALSE(system->has_jacobian());
}

// ---- The integrator uses it ------------------------------------------------------------

/// y' = −λ (y − cos t) − sin t (solution cos t), with its Jacobian −λ, counting the calls.
class StiffCosine final : public sim::OdeSystem {
 public:
  explicit StiffCosine(double lambda) : lambda_(lambda) {}
  int size() const override { return 1; }
  int rhs(double t, const double* y, double* ydot) const override {
    ydot[0] = -lambda_ * (y[0] - std::cos(t)) - std::sin(t);
    return 0;
  }
  bool has_jacobian() const override { return true; }
  int jacobian(double, const double*, const double*, double* j) const override {
    ++calls;
    j[0] = -lambda_;
    return 0;
  }
  mutable long calls = 0;

 private:
  double lambda_;
};

TEST(CvodeIntegratorJacobian, TheAnalyticJacobianReplacesTheDifferenceQuotients) {
  for (bool analytic : {true, false}) {
    const StiffCosine system(1e5);
    sim::IntegratorOptions options;
    options.abs_tol = {1e-10};
    options.analytic_jacobian = analytic;
    const auto integrator_owner = sim::make_integrator(system, options);
  sim::Integrator& integrator = *integrator_owner;
    const double y0 = 1.0;
    integrator.start(0.0, {&y0, 1}, {});
    ASSERT_EQ(integrator.advance(2.0, 2.0).outcome, sim::AdvanceOutcome::kReached);
    EXPECT_NEAR(integrator.state()[0], std::cos(2.0), 1e-6);
    const sim::IntegratorStats s = integrator.stats();
    EXPECT_EQ(s.analytic_jacobian, analytic);
    EXPECT_GT(s.jacobian_evaluations, 0);
    if (analytic) {
      EXPECT_EQ(system.calls, s.jacobian_evaluations);
      EXPECT_EQ(s.jacobian_rhs_evaluations, 0);
    } else {
      EXPECT_EQ(system.calls, 0);
      EXPECT_EQ(s.jacobian_rhs_evaluations, s.jacobian_evaluations);  // n = 1
    }
  }
}

// ---- End to end: test 2 ----------------------------------------------------------------

std::string test2_text() {
  for (const auto& t : experiments::thesis_scenario_texts()) {
    if (std::string(t.file_name) == "test2_bump_5cm.yaml") return t.text;
  }
  return "";
}

sim::RunResult run_test2(std::vector<io::Override> overrides, SuspensionSystem system,
                         bool analytic) {
  overrides.push_back({"solver.analytic_jacobian", analytic ? "true" : "false"});
  const io::Scenario s = io::load_scenario_text(test2_text(), "test2", ".", overrides);
  EXPECT_EQ(s.setup.solver.analytic_jacobian, analytic);
  return sim::simulate(s.setup_for(system));
}

void expect_same_figures(const sim::RunResult& a, const sim::RunResult& b,
                         const std::string& what) {
  ASSERT_EQ(a.status, sim::RunStatus::kOk) << what << ": " << a.reason;
  ASSERT_EQ(b.status, sim::RunStatus::kOk) << what << ": " << b.reason;
  const metrics::RunMetrics ma = metrics::compute_metrics(a);
  const metrics::RunMetrics mb = metrics::compute_metrics(b);
  const auto near = [&](double x, double y, const char* name) {
    EXPECT_LE(std::fabs(x - y), 1e-6 * std::max(std::fabs(x), std::fabs(y)))
        << what << ": " << name;
  };
  near(ma.max_abs_body_accel_m_s2, mb.max_abs_body_accel_m_s2, "max |body accel|");
  near(ma.rms_body_accel_m_s2, mb.rms_body_accel_m_s2, "rms body accel");
  near(*ma.weighted_rms_body_accel_m_s2, *mb.weighted_rms_body_accel_m_s2, "a_w");
  near(ma.max_travel_m, mb.max_travel_m, "max travel");
  near(ma.min_travel_m, mb.min_travel_m, "min travel");
  near(ma.max_abs_tyre_force_N, mb.max_abs_tyre_force_N, "max tyre force");
  if (ma.p_min_bar) {
    near(*ma.p_min_bar, *mb.p_min_bar, "p_min");
    near(*ma.p_max_bar, *mb.p_max_bar, "p_max");
    near(*ma.air_mass_used_kg, *mb.air_mass_used_kg, "air used");
  }
}

TEST(LoopJacobianEndToEnd, RealisticTest2GivesTheSameFiguresForFewerRightHandSides) {
  struct Case {
    std::string name;
    std::vector<io::Override> overrides;
    SuspensionSystem system;
    double rhs_ratio;  ///< at most this share of the difference-quotient run's right-hand sides
  };
  // The sampled loop restarts at every ECU sample (1 kHz), and each restart needs a new
  // Jacobian: 7 right-hand sides each by difference quotients, against ~18 for the steps.
  // The passive car needs a Jacobian every ~50 steps only. The sampled loop with CVODE's BDF
  // (its default, ARKODE's explicit method, needs no Jacobian).
  for (const Case& c :
       {Case{"realistic, active",
             {{"preset", "realistic"}, {"solver.method", "cvode_bdf"}},
             SuspensionSystem::kActive,
             0.8},
        Case{"realistic, active, ISO 6358 and reservoir",
             {{"preset", "realistic"},
              {"solver.method", "cvode_bdf"},
              {"valve.flow_model", "iso6358"},
              {"supply.reservoir", "true"}},
             SuspensionSystem::kActive,
             0.8},
        Case{"realistic, passive", {{"preset", "realistic"}}, SuspensionSystem::kPassive, 1.0}}) {
    const sim::RunResult analytic = run_test2(c.overrides, c.system, true);
    const sim::RunResult quotients = run_test2(c.overrides, c.system, false);
    expect_same_figures(analytic, quotients, c.name);
    const sim::IntegratorStats& a = analytic.solver_stats;
    const sim::IntegratorStats& q = quotients.solver_stats;
    EXPECT_TRUE(a.analytic_jacobian) << c.name;
    EXPECT_FALSE(q.analytic_jacobian) << c.name;
    // The analytic run spends no right-hand side on its Jacobians; the other n per Jacobian.
    const auto n = static_cast<long>(analytic.final_state.size());
    EXPECT_EQ(a.jacobian_rhs_evaluations, 0) << c.name;
    EXPECT_EQ(q.jacobian_rhs_evaluations, n * q.jacobian_evaluations) << c.name;
    EXPECT_GT(a.jacobian_evaluations, 0) << c.name;
    // A wrong Jacobian would cost Newton iterations and steps: the analytic one costs none.
    EXPECT_LE(a.steps, q.steps + q.steps / 50) << c.name;
    EXPECT_LT(a.rhs_evaluations + a.jacobian_rhs_evaluations,
              c.rhs_ratio * static_cast<double>(q.rhs_evaluations + q.jacobian_rhs_evaluations))
        << c.name;
  }
}

TEST(LoopJacobianEndToEnd, TheThesisContinuousLoopUsesDifferenceQuotientsEitherWay) {
  const sim::RunResult r = run_test2({}, SuspensionSystem::kActive, true);
  ASSERT_EQ(r.status, sim::RunStatus::kOk);
  EXPECT_FALSE(r.solver_stats.analytic_jacobian);
  EXPECT_EQ(r.solver_stats.jacobian_rhs_evaluations, 6 * r.solver_stats.jacobian_evaluations);
}

TEST(LoopJacobianEndToEnd, TheScenarioKeyDefaultsToTheAnalyticJacobian) {
  EXPECT_TRUE(io::load_scenario_text("name: a\n", "<test>").setup.solver.analytic_jacobian);
  EXPECT_FALSE(io::load_scenario_text("name: a\nsolver: {analytic_jacobian: false}\n", "<test>")
                   .setup.solver.analytic_jacobian);
  EXPECT_NE(io::default_scenario_yaml().find("analytic_jacobian: true"), std::string::npos);
}

}  // namespace
}  // namespace airsusp
