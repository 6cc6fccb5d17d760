// The rows of a sweep: one per system of a run, its cells from one table of columns, each a name
// and the cell it takes from the run (the run index, the system, the inputs, the figures of merit),
// so that the header and the cells cannot drift apart.
#include "rows.hpp"

#include <algorithm>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "airsusp/io/scenario.hpp"
#include "airsusp/metrics/run_metrics.hpp"
#include "airsusp/sim/simulation.hpp"
#include "plan.hpp"

namespace airsusp::experiments {

namespace {

using metrics::RunMetrics;

/// What one row is made of.
struct RowSource {
  std::uint64_t run = 0;
  sim::SuspensionSystem system = sim::SuspensionSystem::kPassive;
  const std::vector<SweepValue>& inputs;  ///< one per axis, then one per distribution
  const RunMetrics& metrics;
};

/// One column of the table: its name in the header and its cell of a row.
struct Column {
  std::string name;
  std::function<SweepValue(const RowSource&)> cell;
};

SweepValue optional_value(const std::optional<double>& v) {
  return v ? SweepValue(*v) : SweepValue(std::monostate{});
}

SweepValue text_or_null(const std::string& s) {
  return s.empty() ? SweepValue(std::monostate{}) : SweepValue(s);
}

Column metric(std::string name, SweepValue (*of)(const RunMetrics&)) {
  return {std::move(name), [of](const RowSource& r) { return of(r.metrics); }};
}

/// The figures of merit of metrics::RunMetrics, in the table's order, reason last.
const std::vector<Column>& metric_columns() {
  using M = RunMetrics;
  static const std::vector<Column> columns = {
      metric("status", [](const M& m) { return SweepValue(m.status); }),
      metric("t_end_s", [](const M& m) { return SweepValue(m.t_end_s); }),
      metric("max_abs_body_accel_m_s2",
             [](const M& m) { return SweepValue(m.max_abs_body_accel_m_s2); }),
      metric("rms_body_accel_m_s2", [](const M& m) { return SweepValue(m.rms_body_accel_m_s2); }),
      metric("weighted_rms_body_accel_m_s2",
             [](const M& m) { return optional_value(m.weighted_rms_body_accel_m_s2); }),
      metric("crest_factor", [](const M& m) { return optional_value(m.crest_factor); }),
      metric("vdv_m_s1_75", [](const M& m) { return optional_value(m.vdv_m_s1_75); }),
      metric("comfort_band",
             [](const M& m) {
               return m.comfort_band ? SweepValue(*m.comfort_band) : SweepValue(std::monostate{});
             }),
      metric("rms_body_accel_above_20Hz_m_s2",
             [](const M& m) { return optional_value(m.rms_body_accel_above_20Hz_m_s2); }),
      metric("final_window_rms_body_accel_m_s2",
             [](const M& m) { return SweepValue(m.final_window.rms_body_accel_m_s2); }),
      metric("final_window_max_abs_u_V",
             [](const M& m) { return optional_value(m.final_window.max_abs_u_V); }),
      metric("settled", [](const M& m) { return SweepValue(m.final_window.settled ? 1.0 : 0.0); }),
      metric("max_travel_m", [](const M& m) { return SweepValue(m.max_travel_m); }),
      metric("min_travel_m", [](const M& m) { return SweepValue(m.min_travel_m); }),
      metric("max_abs_travel_m",
             [](const M& m) { return SweepValue(std::max(m.max_travel_m, -m.min_travel_m)); }),
      metric("stroke_used_extension",
             [](const M& m) { return SweepValue(m.stroke_used_extension); }),
      metric("stroke_used_compression",
             [](const M& m) { return SweepValue(m.stroke_used_compression); }),
      metric("max_abs_roll_deg", [](const M& m) { return SweepValue(m.max_abs_roll_deg); }),
      metric("max_abs_tyre_force_N", [](const M& m) { return SweepValue(m.max_abs_tyre_force_N); }),
      metric("rms_tyre_force_N", [](const M& m) { return SweepValue(m.rms_tyre_force_N); }),
      metric("max_dynamic_load_ratio",
             [](const M& m) { return SweepValue(m.max_dynamic_load_ratio); }),
      metric("time_lost_contact_s", [](const M& m) { return SweepValue(m.time_lost_contact_s); }),
      metric("contact_losses",
             [](const M& m) { return SweepValue(static_cast<double>(m.contact_losses)); }),
      metric("first_contact_loss_s",
             [](const M& m) { return optional_value(m.first_contact_loss_s); }),
      metric("u_min_V", [](const M& m) { return optional_value(m.u_min_V); }),
      metric("u_max_V", [](const M& m) { return optional_value(m.u_max_V); }),
      metric("time_saturated_s", [](const M& m) { return optional_value(m.time_saturated_s); }),
      metric("command_reversals_per_s",
             [](const M& m) { return optional_value(m.command_reversals_per_s); }),
      metric("limit_cycle_Hz",
             [](const M& m) {
               return m.limit_cycle ? SweepValue(m.limit_cycle->frequency_Hz)
                                    : SweepValue(std::monostate{});
             }),
      metric("air_mass_used_kg", [](const M& m) { return optional_value(m.air_mass_used_kg); }),
      metric("air_mass_returned_kg",
             [](const M& m) { return optional_value(m.air_mass_returned_kg); }),
      metric("air_mass_vented_kg", [](const M& m) { return optional_value(m.air_mass_vented_kg); }),
      metric("air_mass_from_atmosphere_kg",
             [](const M& m) { return optional_value(m.air_mass_from_atmosphere_kg); }),
      metric("p_min_bar", [](const M& m) { return optional_value(m.p_min_bar); }),
      metric("p_max_bar", [](const M& m) { return optional_value(m.p_max_bar); }),
      metric("supply_min_bar", [](const M& m) { return optional_value(m.supply_min_bar); }),
      metric("compressor_on_s", [](const M& m) { return optional_value(m.compressor_on_s); }),
      metric("design_fingerprint",
             [](const M& m) {
               return m.design_fingerprint ? SweepValue(*m.design_fingerprint)
                                           : SweepValue(std::monostate{});
             }),
      metric("warnings",
             [](const M& m) {
               std::string warnings;
               for (const std::string& w : m.warnings) {
                 warnings += (warnings.empty() ? "" : "; ") + w;
               }
               return text_or_null(warnings);
             }),
      metric("reason", [](const M& m) { return text_or_null(m.reason); }),
  };
  return columns;
}

/// Every column of a plan's table: run, system, each axis key, each distribution key, then the
/// figures of merit.
std::vector<Column> columns_of(const SweepPlan& plan) {
  std::vector<Column> columns = {
      {"run", [](const RowSource& r) { return SweepValue(static_cast<double>(r.run)); }},
      {"system",
       [](const RowSource& r) { return SweepValue(std::string(sim::to_string(r.system))); }},
  };
  std::vector<std::string> inputs;
  for (const auto& a : plan.axes) inputs.push_back(a.key);
  for (const auto& d : plan.distributions) inputs.push_back(d.key);
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    columns.push_back({inputs[i], [i](const RowSource& r) { return r.inputs[i]; }});
  }
  columns.insert(columns.end(), metric_columns().begin(), metric_columns().end());
  return columns;
}

}  // namespace

std::size_t sweep_detail::status_column(const SweepPlan& plan) {
  const std::vector<std::string> names = sweep_columns(plan);
  return static_cast<std::size_t>(std::find(names.begin(), names.end(), "status") - names.begin());
}

std::vector<std::string> sweep_columns(const SweepPlan& plan) {
  std::vector<std::string> names;
  for (const Column& c : columns_of(plan)) names.push_back(c.name);
  return names;
}

std::vector<SweepRow> run_rows(const SweepPlan& plan, std::uint64_t run) {
  const io::Scenario scenario = run_scenario(plan, run);
  const auto idx = sweep_detail::grid_indices(plan, run);
  std::vector<SweepValue> inputs;
  for (std::size_t i = 0; i < plan.axes.size(); ++i) {
    std::visit([&](const auto& v) { inputs.emplace_back(v); }, plan.axes[i].values[idx[i]]);
  }
  for (const auto& d : plan.distributions) {
    inputs.emplace_back(sample_value(d, plan.seed, run % plan.samples));
  }
  const std::vector<Column> columns = columns_of(plan);
  std::vector<SweepRow> rows;
  // Passive first, as the tables show them.
  for (const auto system : {sim::SuspensionSystem::kPassive, sim::SuspensionSystem::kActive}) {
    if (!scenario.runs(system)) continue;
    const sim::RunResult result = sim::simulate(scenario.setup_for(system));
    const RunMetrics m = metrics::compute_metrics(result, io::metrics_context(scenario, system));
    const RowSource source{run, system, inputs, m};
    SweepRow row;
    row.run = run;
    row.values.reserve(columns.size());
    for (const Column& c : columns) row.values.push_back(c.cell(source));
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace airsusp::experiments
