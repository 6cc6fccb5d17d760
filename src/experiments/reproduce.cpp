#include "airsusp/experiments/reproduce.hpp"

#include <fmt/format.h>

#include "airsusp/io/csv_columns.hpp"

namespace airsusp::experiments {

RunReport run_thesis_tests(const ProgressFn& progress) {
  return run_scenarios(thesis_tests(), progress);
}

RunReport reproduce(const ReproduceOptions& options, const ProgressFn& progress,
                    const io::Provenance& provenance) {
  const std::vector<io::Scenario> tests = thesis_tests();
  RunReport report = run_scenarios(tests, progress);
  OutputOptions output;
  output.out_dir = options.out_dir;
  output.figures = options.figures;
  output.extra_figures = thesis_figures(options.out_dir);
  output.title = "airsusp: the thesis' tests reproduced";
  output.provenance = provenance;
  write_outputs(report, tests, output);
  return report;
}

std::vector<io::Figure> thesis_figures(const std::filesystem::path& out_dir) {
  using sim::SuspensionSystem;
  const auto active = SuspensionSystem::kActive;
  const auto passive = SuspensionSystem::kPassive;
  auto series = [&](const std::string& test, SuspensionSystem system, const std::string& column,
                    std::string label, double scale = 1.0, bool dashed = false) {
    io::Series s;
    s.label = std::move(label);
    s.csv = out_dir / run_csv_name(test, system);
    s.x_column = 1;
    s.y_column = io::column_of(system, column);
    s.scale = scale;
    s.dashed = dashed;
    return s;
  };
  auto both = [&](const std::string& test, const std::string& column) {
    return std::vector<io::Series>{series(test, passive, column, "passive"),
                                   series(test, active, column, "active")};
  };
  const std::string t = "time [s]";
  const std::string bump10 = "test3a_bump_10cm";
  const std::string bump10_big = "test3a_bump_10cm_area_0.021";
  const std::string bump10_scaled = "test3a_bump_10cm_area_0.021_v0_scaled";
  const std::string rough = "test3b_rough_road";
  std::vector<io::Figure> figures;
  figures.push_back({"fig5_4_roll.svg", "Fig. 5.4 - roll angle in a bend (test 1)", t,
                     "roll angle [deg]", both("test1_roll", "roll_deg")});
  figures.push_back({"fig5_8_travel_5cm.svg", "Fig. 5.8 - suspension travel, 5 cm bump (test 2)", t,
                     "suspension travel [m]", both("test2_bump_5cm", "travel_m")});
  figures.push_back({"fig5_9_accel_5cm.svg", "Fig. 5.9 - body acceleration, 5 cm bump (test 2)", t,
                     "body acceleration [m/s^2]", both("test2_bump_5cm", "body_accel_m_s2")});
  figures.push_back({"fig5_10a_command_5cm.svg",
                     "Fig. 5.10a - valve command, 5 cm bump (test 2)",
                     t,
                     "command u [V]",
                     {series("test2_bump_5cm", active, "u_V", "active")}});
  figures.push_back({"fig5_10b_pressure_5cm.svg",
                     "Fig. 5.10b - air-spring pressure, 5 cm bump (test 2)",
                     t,
                     "pressure, absolute [bar]",
                     {series("test2_bump_5cm", active, "pressure_Pa_abs", "active", 1e-5)}});
  const std::vector<std::pair<std::string, std::string>> variants = {
      {bump10, "A = 0.0075 m^2"},
      {bump10_big, "A = 0.021 m^2, V0 = 0.0011 m^3"},
      {bump10_scaled, "A = 0.021 m^2, V0 scaled"}};
  auto ten_cm = [&](const std::string& column) {
    std::vector<io::Series> list = {series(bump10, passive, column, "passive")};
    for (const auto& [test, label] : variants)
      list.push_back(series(test, active, column, "active, " + label));
    return list;
  };
  figures.push_back({"fig5_12_travel_10cm.svg",
                     "Fig. 5.12 - suspension travel, 10 cm bump (test 3a)", t,
                     "suspension travel [m]", ten_cm("travel_m")});
  figures.push_back({"fig5_13_accel_10cm.svg",
                     "Fig. 5.13 - body acceleration, 10 cm bump (test 3a)", t,
                     "body acceleration [m/s^2]", ten_cm("body_accel_m_s2")});
  auto rough_travel = both(rough, "travel_m");
  rough_travel.push_back(series(rough, active, "m1_m", "m1 (road adaptation)", 1.0, true));
  rough_travel.push_back(series(rough, active, "m1_m", "-m1", -1.0, true));
  figures.push_back({"fig5_14_travel_rough.svg",
                     "Fig. 5.14 - suspension travel and m1, rough road (test 3b)", t,
                     "suspension travel, m1 [m]", rough_travel});
  figures.push_back({"fig5_15_accel_rough.svg",
                     "Fig. 5.15 - body acceleration, rough road (test 3b)", t,
                     "body acceleration [m/s^2]", both(rough, "body_accel_m_s2")});
  std::vector<io::Series> command10;
  for (const auto& [test, label] : variants)
    command10.push_back(series(test, active, "u_V", label));
  figures.push_back({"fig5_16a_command_10cm.svg",
                     "Fig. 5.16a - valve command, 10 cm bump (test 3a)", t, "command u [V]",
                     command10});
  figures.push_back({"fig5_16b_command_rough.svg",
                     "Fig. 5.16b - valve command, rough road (test 3b)",
                     t,
                     "command u [V]",
                     {series(rough, active, "u_V", "active")}});
  return figures;
}

}  // namespace airsusp::experiments
