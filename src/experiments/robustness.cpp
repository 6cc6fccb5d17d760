#include "airsusp/experiments/robustness.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <variant>

#include "airsusp/control/controller_registry.hpp"
#include "airsusp/io/atomic_file.hpp"
#include "airsusp/io/controller_list.hpp"
#include "airsusp/io/figures.hpp"
#include "airsusp/io/scenario_file.hpp"

namespace airsusp::experiments {

std::vector<std::string> default_robustness_cases(const io::Scenario& nominal) {
  // Relative to the scenario's own car: the body at 200/290 and 450/290 of its mass (200 and
  // 450 kg for the thesis' 290 kg), the valve at 0.7 and 1.5 times its area.
  const double mass = nominal.setup.active.car.sprung_mass_kg;
  const double light = mass * 200.0 / 290.0;
  const double heavy = mass * 450.0 / 290.0;
  const double area = nominal.setup.active.valve.max_area_m2;
  const std::string heavy_name = fmt::format("body_{:.0f}kg", heavy);
  return {
      "nominal:",
      "delay_1:ecu.delay_samples=1",
      "delay_2:ecu.delay_samples=2",
      "spool_45Hz:valve.spool_natural_frequency_Hz=45",
      "spool_40Hz:valve.spool_natural_frequency_Hz=40",
      "spool_damping_0.5:valve.spool_damping_ratio=0.5",
      fmt::format("body_{:.0f}kg:vehicle.sprung_mass_kg={}", light, light),
      fmt::format("{}:vehicle.sprung_mass_kg={}", heavy_name, heavy),
      fmt::format("delay_1.spool_45Hz.{}:ecu.delay_samples=1,valve.spool_natural_frequency_Hz=45,"
                  "vehicle.sprung_mass_kg={}",
                  heavy_name, heavy),
      "sensor_noise:ecu.noise_position_m=0.0005,ecu.noise_velocity_m_s=0.005,"
      "ecu.noise_pressure_bar=0.005",
      fmt::format("valve_x0.7:valve.max_area_m2={}", area * 0.7),
      fmt::format("valve_x1.5:valve.max_area_m2={}", area * 1.5),
  };
}

std::vector<std::string> default_robustness_controllers() {
  return control::bounded_controller_names();
}

namespace {

std::string join(const std::vector<std::string>& items, const std::string& sep) {
  return fmt::format("{}", fmt::join(items, sep));
}

/// A table cell by column name.
class Rows {
 public:
  explicit Rows(const std::vector<std::string>& columns) {
    for (std::size_t i = 0; i < columns.size(); ++i) index_[columns[i]] = i;
  }
  const SweepValue& cell(const SweepRow& row, const std::string& column) const {
    return row.values.at(index_.at(column));
  }
  std::optional<double> number(const SweepRow& row, const std::string& column) const {
    const SweepValue& v = cell(row, column);
    if (const double* d = std::get_if<double>(&v)) return *d;
    return std::nullopt;
  }
  std::string text(const SweepRow& row, const std::string& column) const {
    const SweepValue& v = cell(row, column);
    if (const std::string* s = std::get_if<std::string>(&v)) return *s;
    if (const double* d = std::get_if<double>(&v)) return fmt::format("{}", *d);
    return "";
  }

 private:
  std::map<std::string, std::size_t> index_;
};

std::string fixed(const std::optional<double>& v, int digits) {
  return v ? fmt::format("{:.{}f}", *v, digits) : std::string("–");
}

/// The name of a run's case and grid point: the case, then each --vary axis's value.
std::string case_label(const SweepPlan& plan, const Rows& rows, const SweepRow& row) {
  std::vector<std::string> parts;
  for (const auto& axis : plan.axes) {
    if (axis.key == "controller.type") continue;
    const std::string v = rows.text(row, axis.key);
    parts.push_back(axis.key == "case" ? v : axis.key + "=" + v);
  }
  return parts.empty() ? std::string("nominal") : join(parts, ", ");
}

}  // namespace

SweepPlan robustness_plan(const RobustnessOptions& options) {
  SweepSpec spec;
  spec.scenario_file = options.scenario_file;
  spec.overrides = options.overrides;
  spec.overrides.push_back("systems=active");
  const std::vector<std::string> controllers =
      options.controllers.empty() ? default_robustness_controllers() : options.controllers;
  try {
    io::checked_controllers(controllers, io::PassiveInList::kRefused);
  } catch (const std::invalid_argument& e) {
    throw SweepError(e.what());
  }
  spec.cases = options.cases;
  if (spec.cases.empty() && options.vary.empty()) {
    // The defaults follow the scenario's own car (as every run loads it).
    std::vector<io::Override> sets;
    for (const auto& o : spec.overrides) sets.push_back(io::parse_override(o));
    spec.cases = default_robustness_cases(io::load_scenario_file(options.scenario_file, sets));
  }
  // A case perturbs the plant: the design is the scenario's (--set design.* for every run).
  // The sweep's own parser reads the cases (and says what is wrong with a malformed one).
  if (!spec.cases.empty()) {
    const SweepAxis cases = parse_cases(spec.cases);
    for (std::size_t i = 0; i < cases.cases.size(); ++i) {
      for (const io::Override& o : cases.cases[i]) {
        if (o.path.rfind("design.", 0) != 0) continue;
        throw SweepError(fmt::format(
            "--case {}: {} is a key of the design model; a robustness study runs each "
            "controller designed once on perturbed plants: set the design for every run with "
            "--set {}={}",
            cases.case_arguments[i], o.path, o.path, o.value));
      }
    }
  }
  spec.vary.push_back("controller.type=" + join(controllers, ","));
  spec.vary.insert(spec.vary.end(), options.vary.begin(), options.vary.end());
  try {
    SweepPlan plan = make_sweep_plan(spec);
    validate_sweep_runs(plan, {0, plan.run_count}, options.threads);
    return plan;
  } catch (const io::ScenarioError& e) {
    // The controllers' axis is the --controllers the user gave, not a --vary of theirs.
    std::string message = e.what();
    const std::string axis = "--vary controller.type=" + join(controllers, ",");
    for (auto at = message.find(axis); at != std::string::npos; at = message.find(axis)) {
      message.replace(at, axis.size(), "--controllers " + join(controllers, ","));
    }
    throw SweepError(message);
  }
}

RobustnessReport run_robustness(const RobustnessOptions& options, const SweepProgressFn& progress) {
  const SweepPlan plan = robustness_plan(options);
  std::filesystem::create_directories(options.out_dir);
  RobustnessReport report;
  SweepTable table;
  table.columns = sweep_columns(plan);
  {
    SweepCsvWriter csv(options.out_dir / "robustness.csv", plan.fingerprint, plan.run_count,
                       {0, plan.run_count}, table.columns);
    SweepOptions sweep_options;
    sweep_options.threads = options.threads;
    report.stats = run_sweep(
        plan, {0, plan.run_count}, sweep_options,
        [&](const SweepRow& row) {
          csv.write(row);
          table.rows.push_back(row);
        },
        progress);
    csv.commit();
  }
  const Rows rows(table.columns);

  // The controllers in the order given, and the case labels in run order.
  std::vector<std::string> controllers;
  std::vector<std::string> labels;
  for (const SweepRow& row : table.rows) {
    const std::string c = rows.text(row, "controller.type");
    if (std::find(controllers.begin(), controllers.end(), c) == controllers.end()) {
      controllers.push_back(c);
    }
    const std::string label = case_label(plan, rows, row);
    if (std::find(labels.begin(), labels.end(), label) == labels.end()) labels.push_back(label);
  }

  // robustness.md
  std::string md;
  md += fmt::format("# Robustness: {}\n\n", options.scenario_file.string());
  md += fmt::format(
      "Each controller is designed once, from the scenario's design model, and run on every "
      "plant below ({} runs, sweep fingerprint {}). A run **settles** when over its last "
      "1.5 s the RMS body acceleration is below 0.02 m/s² and no sample of the command is "
      "within 2 % of the valve's limit.\n\n",
      plan.run_count, plan.fingerprint);
  if (!plan.axes.empty() && plan.axes.front().key == "case") {
    md += "| case | the plant's keys it sets |\n|---|---|\n";
    const SweepAxis& cases = plan.axes.front();
    for (std::size_t i = 0; i < cases.values.size(); ++i) {
      std::vector<std::string> sets;
      for (const auto& o : cases.cases[i]) sets.push_back(o.path + " = " + o.value);
      md += fmt::format("| {} | {} |\n", std::get<std::string>(cases.values[i]),
                        sets.empty() ? std::string("(none: the nominal plant)") : join(sets, ", "));
    }
    md += "\n";
  }
  for (const std::string& c : controllers) {
    RobustnessSummary s;
    s.controller = c;
    std::string body;
    for (const SweepRow& row : table.rows) {
      if (rows.text(row, "controller.type") != c) continue;
      ++s.runs;
      const bool settled = rows.number(row, "settled").value_or(0.0) == 1.0;
      const std::string status = rows.text(row, "status");
      if (settled) ++s.settled;
      if (status == "ok") ++s.ok;
      const std::string fp = rows.text(row, "design_fingerprint");
      if (std::find(s.fingerprints.begin(), s.fingerprints.end(), fp) == s.fingerprints.end()) {
        s.fingerprints.push_back(fp);
      }
      const std::string warnings = rows.text(row, "warnings");
      body += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
                          case_label(plan, rows, row), status, settled ? "yes" : "**no**",
                          fixed(rows.number(row, "final_window_rms_body_accel_m_s2"), 4),
                          fixed(rows.number(row, "final_window_max_abs_u_V"), 2),
                          fixed(rows.number(row, "max_abs_body_accel_m_s2"), 3),
                          fixed(rows.number(row, "weighted_rms_body_accel_m_s2"), 3),
                          fixed(rows.number(row, "max_abs_travel_m"), 4),
                          fixed(rows.number(row, "max_abs_tyre_force_N"), 0),
                          warnings.empty() ? "–" : warnings);
    }
    md += fmt::format("## {}\n\n", c);
    md += fmt::format(
        "Settled in {} of {} runs ({} ended ok); designed once: {} ({}).\n\n", s.settled, s.runs,
        s.ok,
        s.fingerprints.size() == 1 ? "one design fingerprint in every row" : "SEVERAL designs",
        join(s.fingerprints, ", "));
    md +=
        "| case | end | settled | final RMS accel [m/s²] | final max \\|u\\| [V] | peak accel "
        "[m/s²] | a_w [m/s²] | max \\|travel\\| [m] | peak tyre load [N] | warnings |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n";
    md += body + "\n";
    report.summary.push_back(std::move(s));
  }
  report.markdown = md;
  io::write_file_atomically(options.out_dir / "robustness.md", md);

  // The figures of an earlier study in this folder go: what is there is this study's.
  {
    std::error_code ec;
    const std::filesystem::path folder = options.out_dir / "figures";
    if (std::filesystem::is_directory(folder, ec)) {
      for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
        const std::string name = entry.path().filename().string();
        if (name.rfind("robustness_", 0) == 0 &&
            (entry.path().extension() == ".svg" || entry.path().extension() == ".csv")) {
          std::filesystem::remove(entry.path(), ec);
        }
      }
    }
  }
  if (options.figures && !labels.empty()) {
    // One data file per controller: case index, then the four figures.
    const std::filesystem::path folder = options.out_dir / "figures";
    std::filesystem::create_directories(folder);
    struct Quantity {
      const char* column;
      const char* file;
      const char* title;
      const char* label;
    };
    const Quantity quantities[] = {
        {"max_abs_body_accel_m_s2", "robustness_peak_accel.svg", "peak body acceleration",
         "max |body acceleration| [m/s²]"},
        {"weighted_rms_body_accel_m_s2", "robustness_a_w.svg", "ISO 2631-1 weighted RMS a_w",
         "a_w [m/s²]"},
        {"max_abs_travel_m", "robustness_travel.svg", "largest travel", "max |travel| [m]"},
        {"max_abs_tyre_force_N", "robustness_tyre_load.svg", "peak dynamic tyre load",
         "max |dynamic tyre load| [N]"},
    };
    std::vector<io::Figure> figures;
    for (const Quantity& q : quantities) {
      io::Figure f;
      f.file_name = q.file;
      f.title = std::string(q.title) + " over the perturbed plants (controllers designed once)";
      f.x_label = "plant";
      f.y_label = q.label;
      f.x_tick_labels = labels;
      figures.push_back(f);
    }
    for (std::size_t ci = 0; ci < controllers.size(); ++ci) {
      const std::string data_name = "robustness_" + controllers[ci] + ".csv";
      std::string data = "case_index";
      for (const Quantity& q : quantities) data += std::string(",") + q.column;
      data += "\n";
      for (const SweepRow& row : table.rows) {
        if (rows.text(row, "controller.type") != controllers[ci]) continue;
        const std::string label = case_label(plan, rows, row);
        const auto at = std::find(labels.begin(), labels.end(), label) - labels.begin() + 1;
        data += fmt::format("{}", at);
        for (const Quantity& q : quantities) {
          const auto v = rows.number(row, q.column);
          data += v ? fmt::format(",{}", *v) : std::string(",NaN");
        }
        data += "\n";
      }
      io::write_file_atomically(folder / data_name, data);
      for (std::size_t qi = 0; qi < std::size(quantities); ++qi) {
        io::Series series;
        series.label = controllers[ci];
        series.csv = folder / data_name;
        series.x_column = 1;
        series.y_column = static_cast<int>(qi) + 2;
        series.points = true;
        figures[qi].series.push_back(series);
      }
    }
    io::render_figures(figures, folder);
    for (const auto& f : figures) report.figure_files.push_back("figures/" + f.file_name);
  }
  return report;
}

}  // namespace airsusp::experiments
