#pragma once
/// `airsusp compare`: controllers against the passive car over a set of roads — the
/// built-in ones (the thesis' tests 2 and 3a and ISO 8608 classes B–D, under a preset) or the
/// user's own scenario files, each designed from that scenario's design model — in one table
/// with each figure's improvement over the road's passive run, the traces of every run of a
/// road overlaid, and comfort against travel with every point named by its road.

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "airsusp/control/controller_registry.hpp"
#include "airsusp/experiments/run_scenarios.hpp"
#include "airsusp/io/provenance.hpp"
#include "airsusp/io/report_html.hpp"
#include "airsusp/io/scenario_file.hpp"

namespace airsusp::experiments {

struct CompareOptions {
  std::filesystem::path out_dir = "compare";
  /// The user's scenario files, each a road of the comparison named by its scenario name;
  /// empty: the built-in roads (builtin_roads).
  std::vector<std::filesystem::path> files;
  /// Controller types run on every road beside the passive car, which runs once per road;
  /// empty: every type of control::controller_type_names(). "passive" may be listed too.
  std::vector<std::string> controllers;
  std::string preset = "realistic";  ///< of the built-in roads (files carry their own)
  double iso_duration_s = 5.0;       ///< length of each built-in ISO 8608 run [s]
  bool figures = true;
  /// `--set` overrides applied to every run (e.g. valve.max_area_m2=6e-5).
  std::vector<std::string> overrides;
  io::Provenance provenance;  ///< the version and the command, in every file written
};

/// A road's scenario loaded again with `extra` overrides after its own (a cell's system and
/// controller); throws io::ScenarioError with the loader's message.
using RoadLoader = std::function<io::Scenario(const std::vector<io::Override>& extra)>;

/// One road of the comparison.
struct CompareRoad {
  std::string name;    ///< the scenario's name: names the rows, figures and files
  std::string source;  ///< what messages call it: the file, or "compare:<name>"
  RoadLoader load;
};

/// The built-in roads: the thesis' test 2 and test 3a (10 cm, A = 0.0075 m²), and ISO 8608
/// classes B, C and D at 50 and 90 km/h (seed 1) for `iso_duration_s`, under `preset`.
std::vector<CompareRoad> builtin_roads(const std::string& preset, double iso_duration_s,
                                       const std::vector<io::Override>& overrides);

/// A user's scenario file as a road, loaded once (and validated) for its name.
CompareRoad file_road(const std::filesystem::path& file,
                      const std::vector<io::Override>& overrides);

/// The roads of `options`: its files, or the built-in roads when it has none.
std::vector<CompareRoad> comparison_roads(const CompareOptions& options);

/// One run of the comparison.
struct CompareCell {
  std::string road;
  std::string controller;  ///< "passive" or a controller type
  io::Scenario scenario;   ///< named "<road>__<controller>", running that one system
};

struct ComparePlan {
  std::vector<std::string> roads;        ///< in the order given
  std::vector<std::string> controllers;  ///< "passive" first, then the registry's order
  std::vector<CompareCell> cells;        ///< road by road, in the order of `controllers`
  bool builtin = false;                  ///< the built-in roads (their car is one car)
  std::string title;
};

/// Checks the controllers (known, each once) and the roads (names distinct) and loads every
/// cell's scenario, so that nothing runs or is written unless all are valid. Throws
/// io::ScenarioError naming the option or file, the value and what is accepted.
ComparePlan compare_plan(const std::vector<CompareRoad>& roads,
                         const std::vector<std::string>& controllers, bool builtin = false);

/// One row of the table: a road and a controller (or the passive car).
struct CompareRow {
  std::string road;
  std::string controller;
  std::string status;  ///< how the run ended: "ok" or the limit or failure reached
  std::string reason;  ///< why it ended early; empty when ok
  double t_end_s = 0.0;
  double duration_s = 0.0;
  /// Ended "ok" at its duration. A run that did not has no figures below (nullopt): a
  /// partial run's peaks and RMS values would compare unlike with like.
  bool complete = false;
  std::optional<double> max_abs_body_accel_m_s2;
  std::optional<double> rms_body_accel_m_s2;
  std::optional<double> weighted_rms_body_accel_m_s2;  ///< a_w, ISO 2631-1 (Wk)
  std::optional<double> max_travel_m;                  ///< extension peak (largest ζ)
  std::optional<double> min_travel_m;                  ///< compression peak (smallest ζ)
  std::optional<double> rms_tyre_force_N;              ///< dynamic tyre load
  /// Improvements over the road's passive run, 100 (passive − this) / passive [%], positive
  /// = better; travel of max |ζ|. None for the passive run itself and where either run
  /// did not complete.
  std::optional<double> max_abs_body_accel_improvement_pct;
  std::optional<double> rms_body_accel_improvement_pct;
  std::optional<double> weighted_rms_body_accel_improvement_pct;
  std::optional<double> max_abs_travel_improvement_pct;
  std::optional<double> rms_tyre_force_improvement_pct;
  std::vector<std::string> warnings;
  metrics::RunMetrics metrics;  ///< the run's summary.json figures, whatever its end
};

/// A cell of compare.csv and of the rows Python gets: empty, a flag, a number or a text.
using CompareValue = std::variant<std::monostate, bool, double, std::string>;

/// The columns of compare.csv, in order (each row's values follow compare_row_values).
const std::vector<std::string>& compare_columns();
/// The values of `row` in the order of compare_columns().
std::vector<CompareValue> compare_row_values(const CompareRow& row);

struct CompareReport {
  RunReport runs;
  std::vector<CompareRow> rows;  ///< in the order of the plan's cells
  /// Every table of the comparison (the table, what a_w does not show, the margins), as
  /// compare.md and index.html show them.
  std::vector<io::ReportTable> tables;
  std::string table_markdown;  ///< compare.md
  std::string csv;             ///< compare.csv
  std::string margins_csv;     ///< compare_margins.csv
  /// One line per run that did not end ok at its duration: "<road>/<controller> ended
  /// <status> at <t> s of <duration> s: <reason>".
  std::vector<std::string> ended_early;
};

/// Runs every cell of the plan and builds the tables. Writes nothing.
CompareReport run_compare(const ComparePlan& plan, const ProgressFn& progress = {});

/// Writes into `out_dir`: every run's CSV, summary.json, summary.md, compare.md,
/// compare.csv, compare_margins.csv, the scatter's data, with `figures` figures/*.svg (per
/// road the overlaid traces, and comfort_vs_travel.svg), and index.html leading with the
/// comparison, each with the provenance, and the folder's manifest (what an earlier command
/// wrote there and this one does not is removed). Throws std::runtime_error when a file
/// cannot be written.
void write_compare(CompareReport& report, const ComparePlan& plan,
                   const std::filesystem::path& out_dir, bool figures,
                   const io::Provenance& provenance = {},
                   const std::vector<std::string>& overrides = {});

/// comparison_roads, compare_plan, run_compare and write_compare.
CompareReport compare(const CompareOptions& options, const ProgressFn& progress = {});

}  // namespace airsusp::experiments
