// Tests of the car described at rest (include/airsusp/analysis/car_description.hpp): the
// static pressure against P0 = Patm + Mb g / A; the passive modes against the 2-DOF quarter
// car solved here its own way (the undamped frequencies from the generalised eigenproblem
// K v = ω² M v, the damped ones from the first-order form [0 I; −M⁻¹K −M⁻¹C]); the closed
// spring's stiffness against the slope of its force by finite differences; the active modes
// against the poles `airsusp margins` lists; and the warnings' sentences with their numbers.

#include "airsusp/analysis/car_description.hpp"
#include "airsusp/io/car_report.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "airsusp/analysis/margins.hpp"
#include "airsusp/io/scenario_file.hpp"
#include "airsusp/physics/quarter_car.hpp"

namespace airsusp::analysis {
namespace {

constexpr double kPi = std::numbers::pi;
const std::string kScenarios = std::string(AIRSUSP_SOURCE_DIR) + "/scenarios/";

io::Scenario thesis_car(const std::vector<io::Override>& overrides = {}) {
  return io::load_scenario_file(kScenarios + "test2_bump_5cm.yaml", overrides);
}

bool has_warning(const CarDescription& d, const std::string& text) {
  return std::find(d.warnings.begin(), d.warnings.end(), text) != d.warnings.end();
}

/// The 2-DOF quarter car solved independently: ω² of K v = ω² M v, and the eigenvalues of
/// the first-order form, sorted by |Im| (body first: the body mode is the slower one).
struct Reference {
  double body_undamped_Hz, wheel_undamped_Hz;
  std::complex<double> body, wheel;
};

Reference reference_modes(double mb, double mus, double k, double c, double kt) {
  Eigen::Matrix2d m = Eigen::Vector2d(mb, mus).asDiagonal();
  Eigen::Matrix2d stiffness;
  stiffness << k, -k, -k, k + kt;
  Eigen::Matrix2d damping;
  damping << c, -c, -c, c;
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> undamped(stiffness, m);
  Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
  a.topRightCorner<2, 2>() = Eigen::Matrix2d::Identity();
  a.bottomLeftCorner<2, 2>() = -m.inverse() * stiffness;
  a.bottomRightCorner<2, 2>() = -m.inverse() * damping;
  const Eigen::EigenSolver<Eigen::Matrix4d> solver(a, false);
  std::vector<std::complex<double>> upper;
  for (int i = 0; i < 4; ++i) {
    if (solver.eigenvalues()(i).imag() > 0.0) upper.push_back(solver.eigenvalues()(i));
  }
  EXPECT_EQ(upper.size(), 2u) << "both modes underdamped";
  std::sort(upper.begin(), upper.end(),
            [](const auto& x, const auto& y) { return x.imag() < y.imag(); });
  return {std::sqrt(undamped.eigenvalues()(0)) / (2.0 * kPi),
          std::sqrt(undamped.eigenvalues()(1)) / (2.0 * kPi), upper[0], upper[1]};
}

void expect_mode(const VibrationMode& mode, double undamped_Hz, std::complex<double> lambda) {
  EXPECT_NEAR(mode.undamped_frequency_Hz, undamped_Hz, 1e-9 * undamped_Hz);
  EXPECT_NEAR(mode.damped_frequency_Hz, lambda.imag() / (2.0 * kPi), 1e-9 * undamped_Hz);
  EXPECT_NEAR(mode.natural_frequency_Hz, std::abs(lambda) / (2.0 * kPi), 1e-9 * undamped_Hz);
  EXPECT_NEAR(mode.damping_ratio, -lambda.real() / std::abs(lambda), 1e-9);
}

TEST(CarDescription, ThesisStaticPressureIsPatmPlusBodyWeightOverArea) {
  const CarDescription d = describe_car(thesis_car());
  // SPEC §1: P0 = 1 bar + 290 kg · 9.81 m/s² / 0.0075 m² = 4.7932 bar.
  EXPECT_NEAR(d.static_point.pressure_Pa, 1.0e5 + 290.0 * 9.81 / 0.0075, 1e-6);
  EXPECT_NEAR(d.static_point.pressure_Pa / 1e5, 4.79, 0.005);
  EXPECT_DOUBLE_EQ(d.static_point.supply_pressure_Pa, 10.0e5);
  EXPECT_DOUBLE_EQ(d.static_point.max_pressure_Pa, 8.0e5);
  // V0 + A ζ = 0 at ζ = −V0 / A.
  ASSERT_TRUE(d.static_point.zero_volume_travel_m.has_value());
  EXPECT_DOUBLE_EQ(*d.static_point.zero_volume_travel_m, -0.0011 / 0.0075);
}

TEST(CarDescription, ThesisPassiveModesMatchTheTwoDofQuarterCar) {
  const CarDescription d = describe_car(thesis_car());
  // Valve closed: K = Ka + k P0 A² / V0 [3.9].
  const double p0 = 1.0e5 + 290.0 * 9.81 / 0.0075;
  const double k_air = 1.4 * p0 * 0.0075 * 0.0075 / 0.0011;
  EXPECT_NEAR(d.closed_valve.air_stiffness_N_m, k_air, 1e-8 * k_air);
  EXPECT_NEAR(d.closed_valve.stiffness_N_m, 20000.0 + k_air, 1e-8 * k_air);
  const Reference closed = reference_modes(290.0, 59.0, 20000.0 + k_air, 1000.0, 190000.0);
  expect_mode(d.closed_valve.modes.body, closed.body_undamped_Hz, closed.body);
  expect_mode(d.closed_valve.modes.wheel, closed.wheel_undamped_Hz, closed.wheel);
  // The passive reference: K_pas = 16812 N/m.
  ASSERT_TRUE(d.passive_reference.has_value());
  const Reference passive = reference_modes(290.0, 59.0, 16812.0, 1000.0, 190000.0);
  expect_mode(d.passive_reference->modes.body, passive.body_undamped_Hz, passive.body);
  expect_mode(d.passive_reference->modes.wheel, passive.wheel_undamped_Hz, passive.wheel);
  // The figures the docs quote.
  EXPECT_NEAR(d.closed_valve.modes.body.undamped_frequency_Hz, 1.91, 0.005);
  EXPECT_NEAR(d.closed_valve.modes.wheel.undamped_frequency_Hz, 10.3, 0.05);
  EXPECT_NEAR(d.passive_reference->modes.body.undamped_frequency_Hz, 1.16, 0.005);
}

TEST(CarDescription, OverdampedModeIsTheProductOfItsTwoRealEigenvalues) {
  // A damper far beyond critical: the body's mode splits into two real eigenvalues λa λb
  // with λa λb = ω² and λa + λb = −2 ζ ω.
  const QuarterCarModes modes = quarter_car_modes(290.0, 59.0, 20000.0, 60000.0, 190000.0);
  EXPECT_EQ(modes.body.damped_frequency_Hz, 0.0);
  EXPECT_GT(modes.body.damping_ratio, 1.0);
  EXPECT_GT(modes.body.body_share, modes.wheel.body_share);
  Eigen::Matrix4d a;
  a << 0, 1, 0, 0, -20000.0 / 290, -60000.0 / 290, 20000.0 / 290, 60000.0 / 290, 0, 0, 0, 1,
      20000.0 / 59, 60000.0 / 59, -210000.0 / 59, -60000.0 / 59;
  // The product of all four eigenvalues is det A = K Kt / (Mb Mus) = ω_body² ω_wheel².
  const double omega_body = 2.0 * kPi * modes.body.natural_frequency_Hz;
  const double omega_wheel = 2.0 * kPi * modes.wheel.natural_frequency_Hz;
  EXPECT_NEAR(omega_body * omega_body * omega_wheel * omega_wheel, a.determinant(),
              1e-8 * a.determinant());
}

TEST(CarDescription, ClosedSpringStiffnessIsTheSlopeOfItsForce) {
  // The closed spring's force F(ζ) = −Ka ζ + (P(ζ) − Patm) A(ζ) − (P0 − Patm) A(0) with
  // P(ζ) = P0 (V(0)/V(ζ))^k (isentropic, ṁ = 0): K = −dF/dζ at 0 by central differences,
  // for the thesis' constant area and for the realistic preset's tabulated bellows.
  for (const char* preset : {"thesis", "realistic"}) {
    const io::Scenario s = thesis_car({{"preset", preset}});
    const CarDescription d = describe_car(s);
    const physics::ActivePlant plant(s.setup.active);
    const double p0 = plant.static_pressure();
    const double patm = s.setup.active.gas.atmospheric_pressure_Pa;
    const auto force = [&](double zeta) {
      const auto g = plant.spring_geometry(zeta);
      const double p = p0 * std::pow(plant.spring_geometry(0.0).volume_m3 / g.volume_m3, 1.4);
      return -s.setup.active.spring.stiffness_N_m * zeta + (p - patm) * g.area_m2;
    };
    const double h = 1e-5;
    const double slope = -(force(h) - force(-h)) / (2.0 * h);
    EXPECT_NEAR(d.closed_valve.stiffness_N_m, slope, 1e-5 * slope) << preset;
  }
}

TEST(CarDescription, HeavyCornerWarnsNearTheSpringsUpperLimit) {
  // 450 kg: P0 = 1 + 450 · 9.81 / 0.0075 / 1e5 = 6.886 bar, 86 % of 8 bar (warned from 85 %).
  for (const char* preset : {"thesis", "realistic"}) {
    const CarDescription d =
        describe_car(thesis_car({{"preset", preset}, {"vehicle.sprung_mass_kg", "450"}}));
    EXPECT_NEAR(d.static_point.pressure_Pa, 1.0e5 + 450.0 * 9.81 / 0.0075, 1e-6);
    EXPECT_TRUE(has_warning(d,
                            "The static pressure 6.89 bar abs is within 15 % of the air "
                            "spring's upper limit of 8.00 bar (1.11 bar below it, 86 % of it): "
                            "a compression soon leaves the working range."))
        << preset;
  }
  // The nominal corner (4.79 bar, 60 %) is not warned.
  for (const auto& w : describe_car(thesis_car()).warnings) {
    EXPECT_EQ(w.find("upper limit"), std::string::npos) << w;
  }
}

TEST(CarDescription, RealisticLqrActiveModesAreMarginsPoles) {
  const io::Scenario s = thesis_car({{"preset", "realistic"}});
  const CarDescription d = describe_car(s);
  ASSERT_TRUE(d.active.has_value());
  ASSERT_TRUE(d.active->linearised) << d.active->reason;
  ASSERT_TRUE(d.active->body.has_value());
  ASSERT_TRUE(d.active->wheel.has_value());
  const MarginsReport report = margins_report(s.setup_for(sim::SuspensionSystem::kActive));
  const auto listed = [&](const VibrationMode& mode) {
    for (const ClosedLoopPole& p : report.worst.poles) {
      if (std::abs(p.s - mode.eigenvalue_1_s) < 1e-9 * std::abs(p.s)) {
        EXPECT_NEAR(mode.natural_frequency_Hz, p.frequency_Hz, 1e-9 * p.frequency_Hz);
        EXPECT_NEAR(mode.damping_ratio, p.damping, 1e-9);
        return true;
      }
    }
    return false;
  };
  EXPECT_TRUE(listed(*d.active->body));
  EXPECT_TRUE(listed(*d.active->wheel));
  // The body-like pole moves the body more than the wheel, the wheel-like one the wheel.
  EXPECT_GE(d.active->body->body_share, 0.5);
  EXPECT_LT(d.active->wheel->body_share, 0.5);
  // Near the passive car's modes (1.92 Hz, 10.3 Hz), as margins prints them: 1.565 Hz,
  // damping 0.652; 9.081 Hz, damping 0.083, which the low-damping warning names.
  EXPECT_NEAR(d.active->body->natural_frequency_Hz, 1.565, 0.001);
  EXPECT_NEAR(d.active->wheel->natural_frequency_Hz, 9.081, 0.001);
  EXPECT_TRUE(has_warning(d,
                          "The wheel-like mode of the linearised lqr loop at 9.08 Hz has a "
                          "damping ratio of 0.083, below 0.1: it rings."));
}

TEST(CarDescription, ContinuousThesisLawIsNotLinearised) {
  const CarDescription d = describe_car(thesis_car());
  ASSERT_TRUE(d.active.has_value());
  EXPECT_FALSE(d.active->linearised);
  EXPECT_EQ(d.active->reason.rfind("continuous thesis law: not linearised", 0), 0u);
  // A passive-only scenario has no active loop to describe.
  EXPECT_FALSE(describe_car(thesis_car({{"systems", "passive"}})).active.has_value());
}

TEST(CarDescription, StrokeAndRoadAtRest) {
  // The 5 cm bump rises 2a = 0.05 m, inside the 0.1 m stroke: no road warning.
  const CarDescription bump = describe_car(thesis_car());
  EXPECT_NEAR(bump.travel.road_max_height_m, 0.05, 1e-12);
  EXPECT_DOUBLE_EQ(bump.travel.compression_m, 0.1);
  EXPECT_FALSE(bump.travel.to_bump_stops);
  EXPECT_FALSE(bump.travel.road_speed_m_s.has_value());
  // The rough road's 8 cm bumps against 0.1 m of stroke: 80 %, above 2/3.
  const CarDescription rough =
      describe_car(io::load_scenario_file(kScenarios + "test3b_rough_road.yaml"));
  EXPECT_TRUE(has_warning(rough,
                          "The road rises 0.080 m, 80 % of the 0.100 m of compression stroke at "
                          "rest (warned above 67 %)."));
  // Realistic: to the bump stops at ±0.1 m.
  const CarDescription stops = describe_car(thesis_car({{"preset", "realistic"}}));
  EXPECT_TRUE(stops.travel.to_bump_stops);
  EXPECT_DOUBLE_EQ(stops.travel.extension_m, 0.1);
}

TEST(CarDescription, EnlargedAreaCollapsesInsideTheStroke) {
  // Erratum 4: A = 0.021 m² with V0 = 0.0011 m³ empties the spring at ζ = −0.0524 m.
  const CarDescription d =
      describe_car(io::load_scenario_file(kScenarios + "test3a_bump_10cm_area_0.021.yaml"));
  ASSERT_TRUE(d.static_point.zero_volume_travel_m.has_value());
  EXPECT_NEAR(*d.static_point.zero_volume_travel_m, -0.0011 / 0.021, 1e-15);
  EXPECT_TRUE(has_warning(d,
                          "The air spring's volume V0 + A zeta = 0.0011 m^3 + 0.021 m^2 zeta "
                          "reaches zero at zeta = -0.0524 m, inside the 0.100 m of compression "
                          "stroke: the spring collapses before the stroke ends."));
  // V0 scaled with the area keeps the volume positive over the stroke: no such warning.
  const CarDescription scaled = describe_car(
      io::load_scenario_file(kScenarios + "test3a_bump_10cm_area_0.021_v0_scaled.yaml"));
  for (const auto& w : scaled.warnings) EXPECT_EQ(w.find("collapses"), std::string::npos) << w;
}

TEST(CarDescription, SupplyNearTheStaticPressureIsWarned) {
  // A 7.2 bar reservoir under a 450 kg corner (6.886 bar): 96 %, above 90 %; its compressor
  // starts at 6.8 bar, below the static pressure.
  const CarDescription d = describe_car(thesis_car({{"vehicle.sprung_mass_kg", "450"},
                                                    {"supply.reservoir", "true"},
                                                    {"supply.initial_pressure_bar", "7.2"},
                                                    {"supply.cut_in_bar", "6.8"},
                                                    {"supply.cut_out_bar", "7.5"}}));
  EXPECT_TRUE(d.static_point.reservoir);
  EXPECT_DOUBLE_EQ(d.static_point.supply_pressure_Pa, 7.2e5);
  EXPECT_TRUE(has_warning(d,
                          "The static pressure 6.89 bar abs is 96 % of the reservoir's initial "
                          "pressure of 7.20 bar (warned above 90 %): the valve can raise it by "
                          "only 0.31 bar, and fills slowly."));
  EXPECT_TRUE(has_warning(d,
                          "The reservoir's compressor starts only at 6.80 bar, 0.09 bar below "
                          "the static pressure 6.89 bar abs: drawn down that far, the reservoir "
                          "cannot fill the spring."));
}

TEST(CarDescription, IsoRoadHasItsSpeed) {
  const io::Scenario s = io::load_scenario_text(
      "name: iso\nroad:\n  type: iso8608\n  road_class: B\n  speed_m_s: 25\n", "<text>");
  const CarDescription d = describe_car(s);
  ASSERT_TRUE(d.travel.road_speed_m_s.has_value());
  EXPECT_DOUBLE_EQ(*d.travel.road_speed_m_s, 25.0);
  EXPECT_GT(d.travel.road_max_height_m, 0.0);
  EXPECT_LT(d.travel.road_min_height_m, 0.0);
}

}  // namespace
}  // namespace airsusp::analysis

namespace airsusp::analysis {
namespace {

/// The poles s = ln z / T of one side's linearised loop, z the eigenvalues of its closed-loop
/// matrix (Eigen, unbalanced: its z agree with the balanced ones to about 1e-6, which
/// s = ln z / T magnifies by 1/T, so poles are matched to 1e-3 of |s|).
std::vector<std::complex<double>> side_poles(const io::Scenario& s, ValveSide side) {
  const LinearLoop loop = linearise_loop(s.setup_for(sim::SuspensionSystem::kActive), side);
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(loop.closed_a, false);
  std::vector<std::complex<double>> out;
  for (Eigen::Index i = 0; i < solver.eigenvalues().size(); ++i) {
    const std::complex<double> z = solver.eigenvalues()(i);
    if (std::abs(z) > 1e-6) out.push_back(std::log(z) / loop.sample_period_s);
  }
  return out;
}

bool among(const std::vector<std::complex<double>>& poles, std::complex<double> s) {
  double nearest = std::numeric_limits<double>::infinity();
  for (std::complex<double> p : poles) nearest = std::min(nearest, std::abs(p - s));
  EXPECT_LT(nearest, 1e-3 * std::abs(s)) << "nearest pole to " << s;
  return nearest < 1e-3 * std::abs(s);
}

TEST(CarDescription, UndampedRealisticLqrLoopIsUnstableNotRinging) {
  // Without its damper the realistic LQR's wheel-like pole lies in the right half-plane:
  // |z| > 1, it grows by e^(Re s · t) and doubles in ln 2 / Re s.
  const io::Scenario s = thesis_car({{"preset", "realistic"}, {"vehicle.damping_N_s_m", "0"}});
  const CarDescription d = describe_car(s);
  ASSERT_TRUE(d.active && d.active->linearised) << (d.active ? d.active->reason : "");
  ASSERT_TRUE(d.active->wheel.has_value());
  const VibrationMode& wheel = *d.active->wheel;
  const std::complex<double> p = wheel.eigenvalue_1_s;
  EXPECT_TRUE(among(side_poles(s, ValveSide::kCharging), p));
  ASSERT_GT(p.real(), 0.0);
  EXPECT_TRUE(grows(wheel));
  EXPECT_FALSE(grows(*d.active->body));
  EXPECT_DOUBLE_EQ(doubling_time_s(wheel), std::log(2.0) / p.real());
  EXPECT_EQ(doubling_time_s(*d.active->body), 0.0);
  EXPECT_EQ(d.active->growing_pole_count, 1);
  const std::string warning = fmt::format(
      "The linearised active loop (lqr, charging side) is unstable: a wheel-like pole at {:.3g} "
      "Hz grows (s = {:+.3g} ± {:.3g}i 1/s, doubling in {:.2g} s).",
      std::abs(p) / (2.0 * kPi), p.real(), p.imag(), std::log(2.0) / p.real());
  EXPECT_EQ(warning,
            "The linearised active loop (lqr, charging side) is unstable: a wheel-like pole at "
            "9.36 Hz grows (s = +3.73 ± 58.7i 1/s, doubling in 0.19 s).");
  EXPECT_TRUE(has_warning(d, warning));
  for (const std::string& w : d.warnings) {
    EXPECT_FALSE(w.find("wheel-like") != std::string::npos && w.find("rings") != std::string::npos)
        << w;
    EXPECT_EQ(w.find("-0.000"), std::string::npos) << w;
  }
  // The undamped passive car's modes are marginal (Re λ ≈ ±1e-17), neither growing nor −0.
  EXPECT_FALSE(grows(d.closed_valve.modes.body));
  EXPECT_TRUE(has_warning(d,
                          "The body mode of the passive car (valve closed) at 1.92 Hz has a "
                          "damping ratio of 0.000, below 0.1: it rings."));
}

TEST(CarDescription, SupplyBelowStaticPressureDescribesTheVentingSide) {
  // A 4 bar supply under the realistic car's 4.79 bar abs: the valve can only vent, so the
  // modes are the venting side's poles.
  // (The loader refuses such a scenario; a program that builds one gets it described.)
  io::Scenario s = thesis_car({{"preset", "realistic"}});
  s.setup.active.valve.supply_pressure_Pa = 4e5;
  const CarDescription d = describe_car(s);
  ASSERT_TRUE(d.active && d.active->linearised) << (d.active ? d.active->reason : "");
  EXPECT_EQ(d.active->side, ValveSide::kVenting);
  EXPECT_EQ(d.active->side_note,
            "the charging side cannot fill the spring: the supply 4.00 bar abs is at or below "
            "the static pressure 4.79 bar abs");
  const auto venting = side_poles(s, ValveSide::kVenting);
  ASSERT_TRUE(d.active->body && d.active->wheel);
  EXPECT_TRUE(among(venting, d.active->body->eigenvalue_1_s));
  EXPECT_TRUE(among(venting, d.active->wheel->eigenvalue_1_s));
  // With a supply above the static pressure the side is chosen by stability, with no note.
  const CarDescription normal = describe_car(thesis_car({{"preset", "realistic"}}));
  EXPECT_TRUE(normal.active->side_note.empty());
}

}  // namespace
}  // namespace airsusp::analysis
