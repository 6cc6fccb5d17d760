// `airsusp check` as a user runs it: after the `ok` line, the car described at rest, its
// passive modes against the 2-DOF quarter car solved here in closed form, the heavy corner's
// warning, the linearised LQR's modes against `airsusp margins`, and the same numbers as JSON.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "../support/cli_runner.hpp"
#include "airsusp/analysis/car_description.hpp"
#include "airsusp/io/car_report.hpp"
#include "airsusp/io/scenario_file.hpp"
#include "../support/scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;

using airsusp::test::cli;
using airsusp::test::Outcome;

constexpr double kPi = std::numbers::pi;
const std::string kTest2 = std::string(AIRSUSP_SOURCE_DIR) + "/scenarios/test2_bump_5cm.yaml";

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

bool has_line(const std::string& output, const std::string& line) {
  for (const auto& l : lines_of(output)) {
    if (l == line) return true;
  }
  return false;
}

/// The lines of a mode as check prints them, from the 2-DOF quarter car solved here: the
/// undamped frequencies from Mb Mus ω⁴ − (K Mus + (K + Kt) Mb) ω² + K Kt = 0, the damped
/// ones and the damping ratios from the 4×4 state matrix's eigenvalues (Eigen).
std::vector<std::string> mode_lines(double mb, double mus, double k, double c, double kt) {
  const double b = k * mus + (k + kt) * mb;
  const double disc = std::sqrt(b * b - 4.0 * mb * mus * k * kt);
  const double undamped[2] = {std::sqrt((b - disc) / (2.0 * mb * mus)) / (2.0 * kPi),
                              std::sqrt((b + disc) / (2.0 * mb * mus)) / (2.0 * kPi)};
  Eigen::Matrix4d a;
  a << 0, 1, 0, 0, -k / mb, -c / mb, k / mb, c / mb, 0, 0, 0, 1, k / mus, c / mus, -(k + kt) / mus,
      -c / mus;
  std::vector<std::complex<double>> upper;
  // Named: a range-for over a temporary solver's eigenvalues() reads them after the solver
  // is gone (AddressSanitizer: stack-use-after-scope).
  const Eigen::EigenSolver<Eigen::Matrix4d> solver(a, false);
  for (const auto& l : solver.eigenvalues()) {
    if (l.imag() > 0.0) upper.push_back(l);
  }
  EXPECT_EQ(upper.size(), 2u);
  if (upper.size() != 2u) return {};
  if (upper[0].imag() > upper[1].imag()) std::swap(upper[0], upper[1]);
  std::vector<std::string> out;
  const char* names[2] = {"    body mode            ", "    wheel mode           "};
  for (int i = 0; i < 2; ++i) {
    out.push_back(fmt::format("{}{:#.3g} Hz undamped, {:#.3g} Hz damped, damping ratio {:.3f}",
                              names[i], undamped[i], upper[i].imag() / (2.0 * kPi),
                              -upper[i].real() / std::abs(upper[i])));
  }
  return out;
}

/// stdout of a command that must succeed (stderr goes to the output too; there is none).
std::string run_ok(const std::string& arguments) {
  const Outcome o = cli(arguments);
  EXPECT_EQ(o.status, 0) << o.output;
  return o.output;
}

TEST(CheckCli, ThesisCarPrintsStaticPressureAndPassiveModesOfTheClosedForm) {
  const std::string out = run_ok("check '" + kTest2 + "'");
  EXPECT_EQ(out.rfind(kTest2 + ": ok (test2_bump_5cm, 2 systems, 3 s)\n", 0), 0u) << out;
  EXPECT_TRUE(has_line(out,
                       "  static pressure        4.79 bar abs (3.79 bar gauge) for 290 kg "
                       "on 0.0075 m^2"))
      << out;
  // Valve closed: K = Ka + k P0 A² / V0 with P0 = Patm + Mb g / A.
  const double p0 = 1.0e5 + 290.0 * 9.81 / 0.0075;
  const double k_closed = 20000.0 + 1.4 * p0 * 0.0075 * 0.0075 / 0.0011;
  for (const auto& line : mode_lines(290.0, 59.0, k_closed, 1000.0, 190000.0)) {
    EXPECT_NE(out.find(line + "\n"), std::string::npos) << line << "\n" << out;
  }
  // The passive reference, K_pas = 16812 N/m.
  for (const auto& line : mode_lines(290.0, 59.0, 16812.0, 1000.0, 190000.0)) {
    EXPECT_NE(out.find(line + "\n"), std::string::npos) << line << "\n" << out;
  }
  // The thesis law is continuous: said, not linearised.
  EXPECT_NE(out.find("  active                 continuous thesis law: not linearised"),
            std::string::npos)
      << out;
}

TEST(CheckCli, HeavyCornerShowsItsHigherPressureAndAWarning) {
  const std::string warning =
      "  warning                The static pressure 6.89 bar abs is within 15 % of the air "
      "spring's upper limit of 8.00 bar (1.11 bar below it, 86 % of it): a compression soon "
      "leaves the working range.";
  for (const char* preset : {"thesis", "realistic"}) {
    const std::string out = run_ok(
        fmt::format("check '{}' --set vehicle.sprung_mass_kg=450 --set preset={}", kTest2, preset));
    // P0 = 1 bar + 450 kg · 9.81 m/s² / 0.0075 m² = 6.886 bar.
    EXPECT_TRUE(has_line(out,
                         "  static pressure        6.89 bar abs (5.89 bar gauge) for 450 "
                         "kg on 0.0075 m^2"))
        << out;
    EXPECT_TRUE(has_line(out, warning)) << preset << "\n" << out;
  }
  EXPECT_EQ(run_ok("check '" + kTest2 + "'").find("upper limit of"), std::string::npos);
}

TEST(CheckCli, RealisticLqrModesAgreeWithMarginsPoles) {
  const auto car =
      nlohmann::json::parse(run_ok("check '" + kTest2 + "' --set preset=realistic --json"));
  const auto margins =
      nlohmann::json::parse(run_ok("margins '" + kTest2 + "' --set preset=realistic --json"));
  const auto& active = car.at("active");
  ASSERT_TRUE(active.at("linearised").get<bool>()) << active.dump();
  EXPECT_EQ(active.at("controller"), "lqr");
  for (const char* mode : {"body", "wheel"}) {
    const auto& m = active.at(mode);
    const double re = m.at("eigenvalue_real_1_s").get<double>();
    const double im = m.at("eigenvalue_imag_rad_s").get<double>();
    bool found = false;
    for (const auto& p : margins.at("worst").at("poles")) {
      const double pre = p.at("s_real_1_s").get<double>();
      const double pim = p.at("s_imag_rad_s").get<double>();
      if (std::hypot(re - pre, im - pim) > 1e-9 * std::hypot(pre, pim)) continue;
      found = true;
      EXPECT_NEAR(m.at("natural_frequency_Hz").get<double>(), p.at("frequency_Hz").get<double>(),
                  1e-9 * p.at("frequency_Hz").get<double>());
      EXPECT_NEAR(m.at("damping_ratio").get<double>(), p.at("damping").get<double>(), 1e-9);
    }
    EXPECT_TRUE(found) << mode << ": " << m.dump();
  }
  // As text, with the numbers margins prints (1.565 Hz 0.652; 9.081 Hz 0.083).
  const std::string text = run_ok("check '" + kTest2 + "' --set preset=realistic");
  EXPECT_NE(text.find("    body-like mode       1.56 Hz, damping ratio 0.652"), std::string::npos)
      << text;
  EXPECT_NE(text.find("    wheel-like mode      9.08 Hz, damping ratio 0.083"), std::string::npos)
      << text;
}

TEST(CheckCli, JsonHoldsTheSameNumbersAsTheLibraryAndTheText) {
  const std::string out = run_ok("check '" + kTest2 + "' --json");
  ASSERT_EQ(lines_of(out).size(), 1u) << out;
  const auto j = nlohmann::json::parse(out);
  // The same object the library builds for the same file.
  const auto scenario = airsusp::io::load_scenario_file(kTest2);
  EXPECT_EQ(out, airsusp::io::car_json(airsusp::io::describe_car(scenario)).dump() + "\n");
  EXPECT_NEAR(j.at("static").at("pressure_bar_abs").get<double>(), 1.0 + 290.0 * 9.81 / 750.0,
              1e-12);
  EXPECT_NEAR(j.at("static").at("pressure_bar_gauge").get<double>(), 290.0 * 9.81 / 750.0, 1e-12);
  // The text's rounded figures are the JSON's.
  const std::string text = run_ok("check '" + kTest2 + "'");
  const auto& body = j.at("passive_closed_valve").at("body");
  EXPECT_NE(text.find(fmt::format("    body mode            {:#.3g} Hz undamped, {:#.3g} Hz "
                                  "damped, damping ratio {:.3f}",
                                  body.at("undamped_frequency_Hz").get<double>(),
                                  body.at("damped_frequency_Hz").get<double>(),
                                  body.at("damping_ratio").get<double>())),
            std::string::npos)
      << text;
  EXPECT_EQ(j.at("active").at("linearised"), false);
  EXPECT_TRUE(j.at("travel").at("road_speed_m_s").is_null());
  // Same input, same bytes; one object a file.
  EXPECT_EQ(run_ok("check '" + kTest2 + "' --json"), out);
  EXPECT_EQ(lines_of(run_ok("check '" + kTest2 + "' '" + kTest2 + "' --json")).size(), 2u);
}

TEST(CheckCli, BadFileStillGivesOneErrorAndStatusTwo) {
  const fs::path dir = airsusp::test::scratch_root() / "airsusp_check_cli_bad";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "bad.yaml") << "vehicle:\n  sprung_mass_kg: -450\n";
  for (const char* flags : {"", " --json"}) {
    const Outcome o = cli(std::string("check bad.yaml") + flags, dir);
    EXPECT_EQ(o.status, 2) << o.output;
    const auto lines = lines_of(o.output);
    ASSERT_EQ(lines.size(), 1u) << o.output;
    EXPECT_EQ(
        lines[0].rfind("airsusp: error: bad.yaml:2:19: vehicle.sprung_mass_kg: value -450", 0), 0u)
        << o.output;
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
  fs::remove_all(dir);
}

TEST(CheckCli, UndampedRealisticLqrIsSaidUnstableAndZeroDampingIsNotNegative) {
  const std::string text =
      run_ok("check '" + kTest2 + "' --set preset=realistic --set vehicle.damping_N_s_m=0");
  // The passive car without a damper: its modes are marginal, damping ratio 0 (not −0).
  EXPECT_EQ(text.find("-0.000"), std::string::npos) << text;
  EXPECT_TRUE(has_line(text,
                       "    body mode            1.92 Hz undamped, 1.92 Hz damped, "
                       "damping ratio 0.000"))
      << text;
  // The loop's wheel-like pole s with Re s > 0: said unstable in its line and a warning,
  // with its doubling time ln 2 / Re s, and never "it rings".
  const auto j = nlohmann::json::parse(
      run_ok("check '" + kTest2 + "' --set preset=realistic --set vehicle.damping_N_s_m=0 --json"));
  const auto& wheel = j.at("active").at("wheel");
  const double re = wheel.at("eigenvalue_real_1_s").get<double>();
  const double im = wheel.at("eigenvalue_imag_rad_s").get<double>();
  ASSERT_GT(re, 0.0);
  EXPECT_TRUE(wheel.at("grows").get<bool>());
  EXPECT_DOUBLE_EQ(wheel.at("doubling_time_s").get<double>(), std::log(2.0) / re);
  EXPECT_EQ(j.at("active").at("stable"), false);
  EXPECT_EQ(j.at("active").at("growing_pole_count"), 1);
  EXPECT_TRUE(j.at("active").at("body").at("doubling_time_s").is_null());
  EXPECT_TRUE(
      has_line(text, fmt::format("    wheel-like mode      {:#.3g} Hz, UNSTABLE: it grows, "
                                 "doubling in {:.2g} s (damping ratio {:.3f}, s = {:+.4g} + "
                                 "{:.4g}i 1/s)",
                                 std::hypot(re, im) / (2.0 * kPi), std::log(2.0) / re,
                                 -re / std::hypot(re, im), re, im)))
      << text;
  EXPECT_TRUE(has_line(text,
                       "  warning                The linearised active loop (lqr, charging "
                       "side) is unstable: a wheel-like pole at 9.36 Hz grows (s = +3.73 ± "
                       "58.7i 1/s, doubling in 0.19 s)."))
      << text;
  EXPECT_EQ(text.find("-0.063, below 0.1: it rings"), std::string::npos) << text;
}

TEST(CheckCli, AStaticPressurePastTheSpringOrTheSupplyIsRefusedNamingTheKeys) {
  // A 0.001 m^2 spring under 290 kg: P0 = 1 + 290 · 9.81 / 0.001 / 1e5 = 29.45 bar abs, past
  // the spring's 8 bar. Refused at load (it was once described as "21.45 bar above").
  const Outcome tiny =
      cli("check '" + kTest2 + "' --set preset=realistic --set air_spring.effective_area_m2=0.001");
  EXPECT_EQ(tiny.status, 2) << tiny.output;
  EXPECT_NE(tiny.output.find("--set air_spring.effective_area_m2=0.001: "
                             "air_spring.effective_area_m2: value 0.001 m^2 with "
                             "vehicle.sprung_mass_kg = 290 kg"),
            std::string::npos)
      << tiny.output;
  EXPECT_NE(tiny.output.find("= 29.45 bar, above the spring's working range [1, 8] bar"),
            std::string::npos)
      << tiny.output;
  // A 4 bar supply under the realistic car's 1 + 290 · 9.81 / 0.0075 / 1e5 = 4.79 bar abs.
  const Outcome low =
      cli("check '" + kTest2 + "' --set preset=realistic --set valve.supply_pressure_bar=4");
  EXPECT_EQ(low.status, 2) << low.output;
  EXPECT_NE(low.output.find("accepted valve.supply_pressure_bar > 4.793 bar"), std::string::npos)
      << low.output;
}

}  // namespace
