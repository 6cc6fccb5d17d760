// Tests of the loop linearisation and its margins (include/airsusp/analysis): the margins of
// a loop whose answers are known in closed form; the linearised blocks against the plant's
// Jacobian and the LQR's own gain; and the margins against the nonlinear simulator — a loop
// gain just inside the gain margin settles, just beyond it oscillates, and so does a
// measurement delay either side of the delay margin.

#include "airsusp/analysis/margins.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "airsusp/control/lqr.hpp"
#include "airsusp/io/scenario_file.hpp"
#include "airsusp/sim/simulation.hpp"

namespace airsusp::analysis {
namespace {

constexpr double kPi = std::numbers::pi;

/// L(z) = a / (z − 1): a discrete integrator under unit negative feedback, as an open loop
/// z_{k+1} = z_k + v_k, u_c = −a z_k.
LinearLoop integrator_loop(double a, double period_s) {
  LinearLoop loop;
  loop.sample_period_s = period_s;
  loop.open_a = Eigen::MatrixXd::Constant(1, 1, 1.0);
  loop.open_b = Eigen::VectorXd::Constant(1, 1.0);
  loop.open_c = Eigen::RowVectorXd::Constant(1, -a);
  loop.closed_a = loop.open_a + loop.open_b * loop.open_c;
  return loop;
}

TEST(Margins, OfADiscreteIntegratorMatchTheClosedForm) {
  // With z = e^{jθ}: |L| = a / (2 sin(θ/2)), ∠L = −(θ/2 + π/2). The gain crossover is at
  // sin(θc/2) = a/2 with PM = π/2 − θc/2; the phase reaches −π at θ = π (Nyquist), where
  // L = −a/2: GM = 2/a. The balanced disk: |(1 − L)/(1 + L)| peaks at θ = π at (2+a)/(2−a).
  const double a = 0.5;
  const double T = 1e-3;
  const LoopMargins m = loop_margins(integrator_loop(a, T));
  EXPECT_TRUE(m.stable);
  EXPECT_NEAR(m.spectral_radius, 1.0 - a, 1e-12);
  ASSERT_TRUE(m.gain_margin_up_dB);
  EXPECT_NEAR(*m.gain_margin_up_dB, 20.0 * std::log10(2.0 / a), 1e-9);
  EXPECT_NEAR(*m.gain_margin_up_Hz, 0.5 / T, 1e-6);
  EXPECT_FALSE(m.gain_margin_down_dB) << "an integrator loop is stable down to zero gain";
  const double theta_c = 2.0 * std::asin(a / 2.0);
  ASSERT_TRUE(m.phase_margin_deg);
  EXPECT_NEAR(*m.phase_margin_deg, (kPi / 2.0 - theta_c / 2.0) * 180.0 / kPi, 1e-7);
  EXPECT_NEAR(*m.phase_margin_Hz, theta_c / (2.0 * kPi * T), 1e-6);
  ASSERT_TRUE(m.delay_margin_s);
  EXPECT_NEAR(*m.delay_margin_s, (kPi / 2.0 - theta_c / 2.0) / (theta_c / T), 1e-12);
  const double peak = (2.0 + a) / (2.0 - a);
  EXPECT_NEAR(m.disk_margin, 2.0 / peak, 1e-9);
  ASSERT_TRUE(m.disk_gain_margin_dB);
  // For this loop the disk's gain margin is the classical one (both at θ = π).
  EXPECT_NEAR(*m.disk_gain_margin_dB, 20.0 * std::log10(2.0 / a), 1e-6);
  EXPECT_NEAR(m.disk_phase_margin_deg, 2.0 * std::atan(1.0 / peak) * 180.0 / kPi, 1e-7);
  // Closed: z = 1 − a, s = ln(1 − a)/T.
  ASSERT_EQ(m.poles.size(), 1u);
  EXPECT_NEAR(m.poles[0].s.real(), std::log(1.0 - a) / T, 1e-9);
  EXPECT_NEAR(m.poles[0].damping, 1.0, 1e-12);
}

TEST(Margins, AnUnstableLoopIsReportedUnstableWithNoMargin) {
  // a = 2.5: the closed loop z = −1.5 is outside the circle (the loop is stable only for
  // gains below 0.8, the phase crossover at θ = π). A margin is a stable loop's distance from
  // instability: none is given, only the poles and the crossovers.
  const LoopMargins m = loop_margins(integrator_loop(2.5, 1e-3));
  EXPECT_FALSE(m.stable);
  EXPECT_NEAR(m.spectral_radius, 1.5, 1e-12);
  EXPECT_FALSE(m.gain_margin_up_dB);
  EXPECT_FALSE(m.gain_margin_down_dB);
  EXPECT_FALSE(m.phase_margin_deg);
  EXPECT_FALSE(m.delay_margin_s);
  EXPECT_EQ(m.disk_margin, 0.0) << "an unstable loop tolerates no disk of perturbations";
  ASSERT_EQ(m.phase_crossovers_Hz.size(), 1u);
  EXPECT_NEAR(m.phase_crossovers_Hz[0], 500.0, 1e-6);
}

io::Scenario realistic(const std::vector<io::Override>& extra = {}) {
  std::vector<io::Override> sets = {{"preset", "realistic"}, {"systems", "active"}};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return io::load_scenario_file(std::string(AIRSUSP_SOURCE_DIR) + "/scenarios/test2_bump_5cm.yaml",
                                sets);
}

TEST(LinearLoop, PlantBlocksAreThePlantsJacobianAndTheSpool) {
  const io::Scenario s = realistic();
  const sim::RunSetup setup = s.setup_for(sim::SuspensionSystem::kActive);
  for (const ValveSide side : {ValveSide::kCharging, ValveSide::kVenting}) {
    const LinearLoop loop = linearise_loop(setup, side);
    const physics::ActivePlant plant(setup.active);
    const physics::ActiveState rest{0, 0, 0, 0, plant.static_pressure()};
    const double sign = side == ValveSide::kCharging ? 1.0 : -1.0;
    const physics::ActivePlantJacobian j = plant.jacobian(rest, sign * 1e-12, {});
    ASSERT_EQ(loop.plant_a.rows(), 7);  // x1..x4, P, s, s'
    for (int r = 0; r < 5; ++r) {
      for (int c = 0; c < 5; ++c) {
        EXPECT_EQ(loop.plant_a(r, c), j.d_state[r][c]) << r << c;
      }
      EXPECT_EQ(loop.plant_a(r, 5), j.d_command[r]);
    }
    const double wn = 2.0 * kPi * 60.0;
    EXPECT_NEAR(loop.plant_a(6, 5), -wn * wn, 1e-9);
    EXPECT_NEAR(loop.plant_a(6, 6), -2.0 * 0.7 * wn, 1e-9);
    EXPECT_NEAR(loop.plant_b(6), wn * wn, 1e-9);
    // Charging from 10 bar is choked at P0 = 4.79 bar, venting to 1 bar too: the gains are
    // Amax Pup C0 φ* / umax, a factor Ps / P0 apart.
    const double c0 = std::sqrt(2.0 * 1.4 / (287.0 * 290.0 * 0.4));
    const double phi = std::sqrt(0.2) * std::pow(2.0 / 2.4, 2.4 / 0.8);
    const double upstream = side == ValveSide::kCharging ? 10e5 : plant.static_pressure();
    EXPECT_NEAR(loop.plant_flow_gain_kg_sV, 3e-5 * upstream * c0 * phi / 5.0,
                1e-9 * loop.plant_flow_gain_kg_sV);
    // The law inverts the same valve: its volts per kg/s are the plant's reciprocal.
    EXPECT_NEAR(loop.controller_inversion_V_kg_s * loop.plant_flow_gain_kg_sV, 1.0, 1e-6);
  }
}

TEST(LinearLoop, TheLqrLinearisesToItsOwnGain) {
  // An LQR designed without spool or delay: ṁ = −K (x1, x2, x3, x4, P − P̂0), with the
  // levelling P̂0 ← P̂0 − g T ζ its one state.
  const io::Scenario s =
      realistic({{"valve.spool_dynamics", "false"}, {"design.valve.spool_dynamics", "false"}});
  const sim::RunSetup setup = s.setup_for(sim::SuspensionSystem::kActive);
  const LinearLoop loop = linearise_loop(setup, ValveSide::kCharging);
  const control::LqrParams& params = setup.controller.params<control::LqrParams>("lqr");
  const control::LqrController lqr(sim::design_model_of(setup), params.weights,
                                   params.max_command_V, setup.controller.levelling_time_s);
  const control::LqrGain k = lqr.gain();
  ASSERT_EQ(loop.controller_states, 1);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(loop.controller_d(i), -k(i), 1e-6 * std::fabs(k(i))) << i;
  }
  EXPECT_NEAR(loop.controller_c(0), k(4), 1e-6 * k(4));
  const double g = control::levelling_gain_Pa_m_s(setup.active, setup.controller.levelling_time_s);
  const double T = 1.0 / setup.ecu.sample_rate_Hz;
  EXPECT_NEAR(loop.controller_a(0, 0), 1.0, 1e-9);
  EXPECT_NEAR(loop.controller_b(0, 0), -g * T, 1e-6 * g * T);
  EXPECT_NEAR(loop.controller_b(0, 2), g * T, 1e-6 * g * T);
  EXPECT_NEAR(loop.controller_b(0, 4), 0.0, 1e-9);
}

TEST(LinearLoop, ADelayIsTheFactorZToTheMinusDAndItsChainInTheClosedLoop) {
  const io::Scenario nominal = realistic();
  const io::Scenario late = realistic({{"ecu.delay_samples", "3"}});
  const LinearLoop l0 =
      linearise_loop(nominal.setup_for(sim::SuspensionSystem::kActive), ValveSide::kCharging);
  const LinearLoop l3 =
      linearise_loop(late.setup_for(sim::SuspensionSystem::kActive), ValveSide::kCharging);
  const int size = 7 + l0.controller_states;
  EXPECT_EQ(l3.open_a.rows(), size) << "the open loop is the undelayed one";
  EXPECT_EQ(l3.closed_a.rows(), size + 3);
  for (double hz : {0.1, 1.5, 9.0, 28.0, 85.0, 400.0}) {
    const std::complex<double> expected =
        loop_response(l0, hz) * std::polar(1.0, -2.0 * kPi * hz * 3e-3);
    EXPECT_LT(std::abs(loop_response(l3, hz) - expected), 1e-12 * std::abs(expected)) << hz;
  }
  // The closed loop's poles are those of three delays on each of the five measurements
  // (the realisation the simulator's ECU has), but for poles at z = 0.
  const int n = 7;
  const int m = l0.controller_states;
  const int big = n + 15 + m;
  Eigen::MatrixXd f = Eigen::MatrixXd::Zero(big, big);
  f.topLeftCorner(n, n) = l0.plant_ad;
  f.block(n, 0, 5, 5) = Eigen::MatrixXd::Identity(5, 5);
  f.block(n + 5, n, 10, 10) = Eigen::MatrixXd::Identity(10, 10);
  Eigen::MatrixXd seen = Eigen::MatrixXd::Zero(5, big);
  seen.block(0, n + 10, 5, 5) = Eigen::MatrixXd::Identity(5, 5);
  f.block(n + 15, 0, m, big) += l0.controller_b * seen;
  f.block(n + 15, n + 15, m, m) += l0.controller_a;
  Eigen::RowVectorXd h = l0.controller_inversion_V_kg_s * (l0.controller_d * seen);
  h.segment(n + 15, m) += l0.controller_inversion_V_kg_s * l0.controller_c;
  Eigen::VectorXd g = Eigen::VectorXd::Zero(big);
  g.head(n) = l0.plant_bd;
  LinearLoop measured = l3;
  measured.closed_a = f + g * h;
  // Poles at z = 0 (defective chains) scatter by rounding into rings of radius up to
  // eps^(1/chain length): those within 1e-3 are compared by count.
  auto resolved = [](const LoopMargins& lm) {
    std::vector<std::complex<double>> out;
    int near_origin = 0;
    for (const auto& p : lm.poles) {
      if (std::abs(p.z) > 1e-3) {
        out.push_back(p.z);
      } else {
        near_origin += p.z.imag() > 0.0 ? 2 : 1;
      }
    }
    return std::pair{out, near_origin + lm.poles_at_origin};
  };
  const auto [a, a_origin] = resolved(loop_margins(l3));
  const auto [b, b_origin] = resolved(loop_margins(measured));
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_LT(std::abs(a[i] - b[i]), 1e-9) << i;
  EXPECT_EQ(b_origin - a_origin, 15 - 3);
  // A long delay stays a small problem: the frequency response is the undelayed loop's.
  const io::Scenario very_late = realistic({{"ecu.delay_samples", "300"}});
  const MarginsReport r = margins_report(very_late.setup_for(sim::SuspensionSystem::kActive));
  EXPECT_FALSE(r.worst.stable);
}

TEST(LinearLoop, AContinuousLoopIsRefusedSayingWhy) {
  const io::Scenario thesis = io::load_scenario_file(
      std::string(AIRSUSP_SOURCE_DIR) + "/scenarios/test2_bump_5cm.yaml", {});
  try {
    linearise_loop(thesis.setup_for(sim::SuspensionSystem::kActive), ValveSide::kCharging);
    FAIL() << "no error";
  } catch (const LinearisationError& e) {
    EXPECT_NE(std::string(e.what()).find("ecu.sampled"), std::string::npos) << e.what();
  }
}

// ---- The margins against the nonlinear simulator ----------------------------------------

/// The RMS of the command over the last second of test 2 run for 4 s.
double tail_command_rms(const std::vector<io::Override>& sets) {
  std::vector<io::Override> all = {{"duration_s", "4"}};
  all.insert(all.end(), sets.begin(), sets.end());
  const sim::RunResult r = sim::simulate(realistic(all).setup_for(sim::SuspensionSystem::kActive));
  EXPECT_EQ(r.status, sim::RunStatus::kOk) << r.reason;
  const auto& t = r.trace.column("t_s");
  const auto& u = r.trace.column("u_V");
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < 3.0) continue;
    sum += u[i] * u[i];
    ++n;
  }
  return std::sqrt(sum / n);
}

TEST(MarginsAgainstTheSimulator, ALoopGainEitherSideOfTheGainMargin) {
  // The LQR designed for a valve k times smaller than the plant's commands k times the volts
  // the plant needs: the loop gain is k. Just inside the gain margin the bump's response dies
  // out; just beyond it the command grows into a limit cycle at the valve's limit.
  const io::Scenario s = realistic();
  const MarginsReport report = margins_report(s.setup_for(sim::SuspensionSystem::kActive));
  ASSERT_TRUE(report.worst.gain_margin_up_dB);
  const double k_up = std::pow(10.0, *report.worst.gain_margin_up_dB / 20.0);
  std::printf("LQR gain margin %.2f dB (x %.3f) at %.1f Hz\n", *report.worst.gain_margin_up_dB,
              k_up, *report.worst.gain_margin_up_Hz);
  auto with_gain = [](double k) {
    return std::vector<io::Override>{
        {"design.valve.max_area_m2", fmt::format("{:.17g}", 3e-5 / k)}};
  };
  const double inside = tail_command_rms(with_gain(k_up / 1.12));  // 1 dB inside
  const double beyond = tail_command_rms(with_gain(k_up * 1.12));  // 1 dB beyond
  std::printf("tail RMS command: %.3g V at 1 dB inside, %.3g V at 1 dB beyond\n", inside, beyond);
  EXPECT_LT(inside, 0.01);
  EXPECT_GT(beyond, 1.0);
}

TEST(MarginsAgainstTheSimulator, AMeasurementDelayEitherSideOfTheDelayMargin) {
  const io::Scenario s = realistic();
  const MarginsReport report = margins_report(s.setup_for(sim::SuspensionSystem::kActive));
  ASSERT_TRUE(report.worst.delay_margin_s);
  const double T = 1.0 / s.setup.ecu.sample_rate_Hz;
  const int below = static_cast<int>(std::floor(*report.worst.delay_margin_s / T));
  std::printf("LQR delay margin %.3f ms: %d samples inside, %d beyond\n",
              *report.worst.delay_margin_s * 1e3, below, below + 1);
  ASSERT_GE(below, 2);
  // The linearisation with that delay agrees: stable at `below` samples, not one more.
  const auto delayed = [&](int d) {
    return realistic({{"ecu.delay_samples", std::to_string(d)}})
        .setup_for(sim::SuspensionSystem::kActive);
  };
  EXPECT_TRUE(margins_report(delayed(below)).worst.stable);
  EXPECT_FALSE(margins_report(delayed(below + 1)).worst.stable);
  EXPECT_LT(tail_command_rms({{"ecu.delay_samples", std::to_string(below)}}), 0.01);
  EXPECT_GT(tail_command_rms({{"ecu.delay_samples", std::to_string(below + 1)}}), 1.0);
}

}  // namespace
}  // namespace airsusp::analysis
