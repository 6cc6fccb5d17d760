// Tests of the frequency response (include/airsusp/analysis/frequency_response.hpp and
// include/airsusp/experiments/frequency.hpp): the passive car against the 2-DOF quarter
// car's transfer functions written out here from the thesis' parameters, by the linear
// method and by stepped sines of the nonlinear model; the linearised sampled loop against
// stepped sines for two controllers of the realistic preset; the grid and the options.

#include "airsusp/analysis/frequency_response.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <string>
#include <vector>

#include "airsusp/experiments/frequency.hpp"
#include "airsusp/io/scenario_file.hpp"

namespace airsusp::experiments {
namespace {

using Complex = std::complex<double>;
constexpr double kPi = std::numbers::pi;

const std::string kTest2 = std::string(AIRSUSP_SOURCE_DIR) + "/scenarios/test2_bump_5cm.yaml";

/// The 2-DOF quarter car over road R = 1: Mb s² X1 = −k (X1 − X3),
/// Mus s² X3 = k (X1 − X3) + Kt (1 − X3), with k = K + C s. Eliminating X1 = k X3 /
/// (Mb s² + k): X3 = Kt / (Mus s² + k + Kt − k² / (Mb s² + k)).
analysis::Transmissibility closed_form(double mb, double mus, double spring, double damping,
                                       double kt, double f) {
  const Complex s(0.0, 2.0 * kPi * f);
  const Complex k = spring + damping * s;
  const Complex x3 = kt / (mus * s * s + k + kt - k * k / (mb * s * s + k));
  const Complex x1 = k * x3 / (mb * s * s + k);
  return {s * s * x1, x1 - x3, kt * (1.0 - x3)};
}

double relative(Complex a, Complex b) { return std::abs(a - b) / std::abs(b); }

TEST(FrequencyResponse, PassiveThesisCarMatchesThe2DofTransferFunctionsLinearAndSimulated) {
  const io::Scenario scenario = io::load_scenario_file(kTest2);
  // The thesis' passive car (Table A.1): 290 kg, 59 kg, 16812 N/m, 1000 N s/m, 190000 N/m.
  const auto& p = scenario.setup.passive;
  ASSERT_DOUBLE_EQ(p.car.sprung_mass_kg, 290.0);
  ASSERT_DOUBLE_EQ(p.spring_stiffness_N_m, 16812.0);
  FrequencySpec spec;
  spec.points = 12;  // 0.5 … 20 Hz, and 1, 2, 5, 10 Hz
  spec.threads = 2;
  const FrequencyStudy study = run_frequency_study("t", frequency_systems(scenario, {}), spec);
  ASSERT_EQ(study.curves.size(), 2u);
  ASSERT_EQ(study.frequency_Hz.size(), 16u);
  for (const FrequencyCurve& c : study.curves) {
    for (std::size_t i = 0; i < study.frequency_Hz.size(); ++i) {
      const double f = study.frequency_Hz[i];
      const auto expected = closed_form(290.0, 59.0, 16812.0, 1000.0, 190000.0, f);
      const auto& got = c.values[i];
      ASSERT_EQ(c.status[i], "ok") << c.method << " at " << f << " Hz";
      // Within 1 % in the complex value: gain and phase (0.01 rad) together.
      EXPECT_LT(relative(got.body_accel_m_s2_per_m, expected.body_accel_m_s2_per_m), 0.01)
          << c.method << " body acceleration at " << f << " Hz";
      EXPECT_LT(relative(got.travel_m_per_m, expected.travel_m_per_m), 0.01)
          << c.method << " travel at " << f << " Hz";
      EXPECT_LT(relative(got.tyre_load_N_per_m, expected.tyre_load_N_per_m), 0.01)
          << c.method << " tyre load at " << f << " Hz";
      if (c.method == "linear") {
        // The same linear system: to rounding.
        EXPECT_LT(relative(got.body_accel_m_s2_per_m, expected.body_accel_m_s2_per_m), 1e-9);
      }
    }
  }
}

TEST(FrequencyResponse, SampledLoopMatchesSteppedSinesForRealisticLqrAndLimitedBackstepping) {
  // preset: realistic, 1 mm road from 0.5 to 20 Hz. The loop stays linear over this whole
  // band: at 1 mm the command stays far inside the valve's ±5 V saturation (no dead band),
  // the travel (≤ 4 mm) far from the bump stops at ±0.1 m and the tabulated spring's
  // slope changes little; the design is the plant, so the valve's charging and venting
  // slopes cancel against the law's inversion on both sides and one linear loop holds. The
  // upper end stays far below the ECU's 500 Hz Nyquist frequency, where the held command's
  // images would alias into the measured bin.
  std::vector<io::Scenario> controllers;
  for (const char* c : {"lqr", "limited_backstepping"}) {
    controllers.push_back(io::load_scenario_file(
        kTest2, {{"preset", "realistic"}, {"controller.type", c}}));
  }
  std::vector<FrequencySystem> systems = frequency_systems(controllers.front(), controllers);
  systems.erase(systems.begin());  // the passive car is the test above's
  FrequencySpec spec;
  spec.points = 8;
  spec.threads = 2;
  const FrequencyStudy study = run_frequency_study("t", systems, spec);
  ASSERT_EQ(study.curves.size(), 4u) << (study.notes.empty() ? "" : study.notes.front());
  for (std::size_t s = 0; s < 2; ++s) {
    const FrequencyCurve& linear = study.curves[2 * s];
    const FrequencyCurve& simulated = study.curves[2 * s + 1];
    ASSERT_EQ(linear.method, "linear");
    ASSERT_EQ(simulated.method, "simulation");
    for (std::size_t i = 0; i < study.frequency_Hz.size(); ++i) {
      const double f = study.frequency_Hz[i];
      ASSERT_EQ(simulated.status[i], "ok") << linear.system << " at " << f << " Hz";
      EXPECT_LT(relative(simulated.values[i].body_accel_m_s2_per_m,
                         linear.values[i].body_accel_m_s2_per_m),
                0.05)
          << linear.system << " body acceleration at " << f << " Hz";
      EXPECT_LT(relative(simulated.values[i].travel_m_per_m, linear.values[i].travel_m_per_m), 0.05)
          << linear.system << " travel at " << f << " Hz";
      EXPECT_LT(
          relative(simulated.values[i].tyre_load_N_per_m, linear.values[i].tyre_load_N_per_m), 0.05)
          << linear.system << " tyre load at " << f << " Hz";
    }
  }
}

TEST(FrequencyResponse, ContinuousThesisLawGetsANoteInsteadOfALinearCurve) {
  const io::Scenario scenario = io::load_scenario_file(kTest2);
  FrequencySpec spec;
  spec.method = FrequencyMethod::kLinear;
  const FrequencyStudy study =
      run_frequency_study("t", frequency_systems(scenario, {scenario}), spec);
  ASSERT_EQ(study.curves.size(), 1u);
  EXPECT_EQ(study.curves[0].system, "passive");
  ASSERT_EQ(study.notes.size(), 1u);
  EXPECT_NE(study.notes[0].find("backstepping: no linear curve: the loop is continuous"),
            std::string::npos)
      << study.notes[0];
  EXPECT_EQ(study.runs, 0);
}

TEST(FrequencyResponse, ThreadCountDoesNotChangeTheSimulatedValues) {
  const io::Scenario scenario =
      io::load_scenario_file(kTest2, {{"preset", "realistic"}});
  FrequencySpec spec;
  spec.points = 3;
  spec.f_min_Hz = 3.0;
  spec.f_max_Hz = 12.0;
  spec.method = FrequencyMethod::kSimulation;
  const auto systems = frequency_systems(scenario, {scenario});
  spec.threads = 1;
  const FrequencyStudy one = run_frequency_study("t", systems, spec);
  spec.threads = 2;
  const FrequencyStudy two = run_frequency_study("t", systems, spec);
  ASSERT_EQ(one.curves.size(), two.curves.size());
  for (std::size_t c = 0; c < one.curves.size(); ++c) {
    for (std::size_t i = 0; i < one.frequency_Hz.size(); ++i) {
      EXPECT_EQ(one.curves[c].values[i].body_accel_m_s2_per_m,
                two.curves[c].values[i].body_accel_m_s2_per_m);
      EXPECT_EQ(one.curves[c].values[i].tyre_load_N_per_m,
                two.curves[c].values[i].tyre_load_N_per_m);
    }
  }
}

TEST(FrequencyGrid, LogSpacedWithExactEndsAndTheTableFrequenciesInside) {
  const auto f = analysis::log_spaced_frequencies(0.5, 20.0, 5);
  ASSERT_EQ(f.size(), 5u);
  EXPECT_EQ(f.front(), 0.5);
  EXPECT_EQ(f.back(), 20.0);
  for (std::size_t i = 1; i < f.size(); ++i) EXPECT_NEAR(f[i] / f[i - 1], std::pow(40.0, 0.25), 1e-12);
  FrequencySpec spec;
  spec.points = 5;
  spec.f_min_Hz = 1.5;
  const auto g = study_frequencies(spec);
  // 5 grid points and 2, 5, 10 Hz (1 Hz lies below f_min).
  ASSERT_EQ(g.size(), 8u);
  EXPECT_TRUE(std::is_sorted(g.begin(), g.end()));
  for (double hz : {2.0, 5.0, 10.0}) EXPECT_NE(std::find(g.begin(), g.end(), hz), g.end()) << hz;
  EXPECT_EQ(std::find(g.begin(), g.end(), 1.0), g.end());
}

TEST(FrequencySpecValidation, RefusesEachBadOptionNamingItsRange) {
  const auto refused = [](FrequencySpec spec, const std::string& expected) {
    try {
      validate_frequency_spec(spec);
      ADD_FAILURE() << "accepted: " << expected;
    } catch (const FrequencyError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  FrequencySpec s;
  s.f_min_Hz = 0.0;
  refused(s, "--f-min: value 0 Hz is not positive; accepted [0.01, 500) Hz");
  s = {};
  s.f_max_Hz = 0.5;
  refused(s, "--f-max: value 0.5 Hz is not above --f-min = 0.5 Hz; accepted (0.5, 500] Hz");
  s = {};
  s.points = 1;
  refused(s, "--points: value 1 is out of range; accepted [2, 2000]");
  s.points = 2001;
  refused(s, "--points: value 2001 is out of range; accepted [2, 2000]");
  s = {};
  s.amplitude_m = -1e-3;
  refused(s, "--amplitude-m: value -0.001 m is not positive; accepted (0, 0.5] m");
  EXPECT_THROW(frequency_method_from("bode"), FrequencyError);
  EXPECT_EQ(frequency_method_from("linear"), FrequencyMethod::kLinear);
}

TEST(FrequencySpecParsing, RefusesNonWholeAndNonFiniteNumbersNamingOptionAndRange) {
  const auto refused = [](FrequencySpecText text, const std::string& expected) {
    try {
      parse_frequency_spec(text);
      ADD_FAILURE() << "accepted: " << expected;
    } catch (const FrequencyError& e) {
      EXPECT_EQ(std::string(e.what()), expected);
    }
  };
  FrequencySpecText t;
  t.points = "1e9";
  refused(t, "--points: value 1e9 is not a whole number in [2, 2000]");
  t.points = "2.5";
  refused(t, "--points: value 2.5 is not a whole number in [2, 2000]");
  t.points = "";
  refused(t, "--points: value  is not a whole number in [2, 2000]");
  t = {};
  t.f_max_Hz = "inf";
  refused(t, "--f-max: value inf Hz is not a finite number; accepted (0.5, 500] Hz");
  t.f_max_Hz = "nan";
  refused(t, "--f-max: value nan Hz is not a finite number; accepted (0.5, 500] Hz");
  t = {};
  t.f_min_Hz = "-inf";
  refused(t, "--f-min: value -inf Hz is not a finite number; accepted [0.01, 500) Hz");
  t.f_min_Hz = "1Hz";
  refused(t, "--f-min: value '1Hz' is not a number; accepted [0.01, 500) Hz");
  t = {};
  t.amplitude_m = "nan";
  refused(t, "--amplitude-m: value nan m is not a finite number; accepted (0, 0.5] m");
  t = {};
  t.threads = "-2";
  refused(t, "--threads: value -2 is out of range; accepted [0, 4096], 0 = every core");
  // Good text reads exactly, the method passed through.
  t = {"0.25", "30", "+7", "2e-3", "3"};
  const FrequencySpec s = parse_frequency_spec(t, FrequencyMethod::kLinear);
  EXPECT_EQ(s.f_min_Hz, 0.25);
  EXPECT_EQ(s.f_max_Hz, 30.0);
  EXPECT_EQ(s.points, 7);
  EXPECT_EQ(s.amplitude_m, 2e-3);
  EXPECT_EQ(s.threads, 3);
  EXPECT_EQ(s.method, FrequencyMethod::kLinear);
}

TEST(FrequencyResonances, LargestValueAtTheGridsEndIsNotAResonanceFound) {
  const io::Scenario scenario = io::load_scenario_file(kTest2);
  const auto systems = frequency_systems(scenario, {});
  // The independent answer: on the same grid, the largest |X1| = |H_a|/ω² of the closed form
  // below the split, and the largest |H_F| from it on.
  const auto expected = [](const FrequencyStudy& study, bool body) {
    double best = -1.0, at = 0.0;
    for (double f : study.frequency_Hz) {
      if ((f < study.split_Hz) != body) continue;
      const auto h = closed_form(290.0, 59.0, 16812.0, 1000.0, 190000.0, f);
      const double w = 2.0 * kPi * f;
      const double v = body ? std::abs(h.body_accel_m_s2_per_m) / (w * w)
                            : std::abs(h.tyre_load_N_per_m);
      if (v > best) {
        best = v;
        at = f;
      }
    }
    return at;
  };
  FrequencySpec spec;
  spec.method = FrequencyMethod::kLinear;
  const FrequencyStudy full = run_frequency_study("t", systems, spec);
  const CurveResonances inside = resonances_of(full, full.curves.front());
  EXPECT_TRUE(inside.body.found);
  EXPECT_EQ(inside.body.edge, ResonanceEdge::kNone);
  EXPECT_DOUBLE_EQ(inside.body.largest_at_Hz, expected(full, true));
  EXPECT_GT(inside.body.largest_at_Hz, full.frequency_Hz.front());
  EXPECT_TRUE(inside.wheel_hop.found);
  EXPECT_DOUBLE_EQ(inside.wheel_hop.largest_at_Hz, expected(full, false));
  // From 1.2 Hz, past the body peak, to 6 Hz, short of the wheel hop: the largest values lie
  // at the grid's ends, and neither is a resonance found.
  spec.f_min_Hz = 1.2;
  spec.f_max_Hz = 6.0;
  const FrequencyStudy cut = run_frequency_study("t", systems, spec);
  const CurveResonances ends = resonances_of(cut, cut.curves.front());
  EXPECT_FALSE(ends.body.found);
  EXPECT_EQ(ends.body.edge, ResonanceEdge::kGridLowerEnd);
  EXPECT_DOUBLE_EQ(ends.body.largest_at_Hz, 1.2);
  EXPECT_DOUBLE_EQ(ends.body.largest_at_Hz, expected(cut, true));
  EXPECT_FALSE(ends.wheel_hop.found);
  EXPECT_EQ(ends.wheel_hop.edge, ResonanceEdge::kGridUpperEnd);
  EXPECT_DOUBLE_EQ(ends.wheel_hop.largest_at_Hz, 6.0);
  EXPECT_STREQ(to_string(ends.wheel_hop.edge), "grid_upper_end");
}

}  // namespace
}  // namespace airsusp::experiments
