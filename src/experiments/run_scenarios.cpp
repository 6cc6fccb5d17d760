#include "airsusp/experiments/run_scenarios.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>

#include "airsusp/io/atomic_file.hpp"
#include "airsusp/io/csv_writer.hpp"
#include "airsusp/io/output_folder.hpp"
#include "airsusp/io/report_html.hpp"
#include "airsusp/io/run_figures.hpp"
#include "airsusp/io/scenario_file.hpp"
#include "airsusp/metrics/run_metrics.hpp"
#include "elapsed.hpp"

namespace airsusp::experiments {

std::string run_csv_name(const std::string& scenario, sim::SuspensionSystem system) {
  return scenario + "_" + sim::to_string(system) + ".csv";
}

std::filesystem::path default_run_folder(const std::vector<std::string>& scenario_files) {
  std::vector<std::string> stems;
  for (const std::string& file : scenario_files) {
    stems.push_back(std::filesystem::path(file).stem().string());
  }
  const std::string name = stems.empty() ? "run" : fmt::format("{}", fmt::join(stems, "+"));
  return std::filesystem::path("runs") / name;
}

std::string run_controller_name(const io::Scenario& scenario, sim::SuspensionSystem system) {
  if (system == sim::SuspensionSystem::kPassive) return "passive";
  return scenario.setup.controller.type;
}

std::vector<std::string> run_csv_comments(const ScenarioRun& run, const io::SummaryEntry& entry,
                                          const io::Provenance& provenance) {
  std::vector<std::string> lines = {fmt::format("airsusp {}", provenance.airsusp_version)};
  if (!provenance.command_line.empty()) {
    lines.push_back(fmt::format("command: {}", provenance.command_line));
  }
  const std::string overrides =
      entry.overrides.empty() ? "none" : fmt::format("{}", fmt::join(entry.overrides, " "));
  lines.push_back(fmt::format("scenario: {}; preset: {}; controller: {}; overrides: {}",
                              run.scenario, entry.preset, entry.controller, overrides));
  lines.push_back(
      fmt::format("airsusp {} run of {}: status {}, t_end {:.6f} s; SI units, pressure absolute",
                  sim::to_string(run.result.system), run.scenario,
                  sim::to_string(run.result.status), run.result.t_end_s));
  return lines;
}

RunReport run_scenarios(const std::vector<io::Scenario>& scenarios, const ProgressFn& progress) {
  RunReport report;
  const auto start = std::chrono::steady_clock::now();
  double total = 0.0;
  for (const auto& s : scenarios)
    total += s.setup.duration_s * static_cast<double>(s.systems.size());
  double done = 0.0;
  for (const io::Scenario& scenario : scenarios) {
    // Passive first, as in the thesis' tables.
    for (const auto system : {sim::SuspensionSystem::kPassive, sim::SuspensionSystem::kActive}) {
      if (!scenario.runs(system)) {
        continue;
      }
      ScenarioRun run;
      run.scenario = scenario.name;
      run.expected = scenario.expected_status(system);
      sim::SampleFn on_sample;
      if (progress) {
        on_sample = [&, done](double t) { progress(total > 0 ? (done + t) / total : 1.0); };
      }
      run.result = sim::simulate(scenario.setup_for(system), on_sample);
      done += scenario.setup.duration_s;
      if (progress) progress(total > 0 ? done / total : 1.0);
      if (run.result.status != run.expected) report.all_as_expected = false;
      io::SummaryEntry entry;
      entry.test = scenario.name;
      entry.description = scenario.description;
      entry.system = sim::to_string(system);
      entry.expected_status = sim::to_string(run.expected);
      entry.preset = scenario.preset;
      entry.controller = run_controller_name(scenario, system);
      entry.metrics = metrics::compute_metrics(run.result, io::metrics_context(scenario, system));
      report.summary.push_back(std::move(entry));
      report.runs.push_back(std::move(run));
    }
  }
  report.simulation_seconds = seconds_since(start);
  report.summary_markdown = io::summary_markdown(report.summary);
  return report;
}

void write_outputs(RunReport& report, const std::vector<io::Scenario>& scenarios,
                   const OutputOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  for (io::SummaryEntry& entry : report.summary) entry.overrides = options.overrides;
  report.summary_markdown = io::summary_markdown(report.summary);
  io::OutputFolder folder(options.out_dir);
  for (std::size_t i = 0; i < report.runs.size(); ++i) {
    const ScenarioRun& run = report.runs[i];
    const std::string comment = fmt::format(
        "{}", fmt::join(run_csv_comments(run, report.summary.at(i), options.provenance), "\n"));
    io::write_trace_csv(folder.file(run_csv_name(run.scenario, run.result.system)),
                        run.result.trace, comment);
  }
  io::write_file_atomically(folder.file("summary.json"),
                            io::summary_document(report.summary, options.provenance)
                                    .dump(2, ' ', false, nlohmann::json::error_handler_t::replace) +
                                "\n");
  io::write_file_atomically(folder.file("summary.md"),
                            io::summary_markdown(report.summary, &options.provenance));
  // Every scenario as it ran, every key: scenario.resolved.yaml, or one per scenario.
  for (const io::Scenario& scenario : scenarios) {
    const std::string name =
        scenarios.size() == 1 ? "scenario.resolved.yaml" : scenario.name + ".resolved.yaml";
    io::write_resolved_scenario(folder.file(name), scenario,
                                io::resolved_header(options.provenance));
  }

  std::vector<io::Figure> figures;
  if (options.figures) {
    figures = options.extra_figures;
    for (const io::Scenario& scenario : scenarios) {
      if (!scenario.figures) continue;
      std::vector<io::RunCsv> csvs;
      for (const ScenarioRun& run : report.runs) {
        if (run.scenario != scenario.name) continue;
        // A run that ended at its first sample has no curve to draw (its CSV and reason
        // say why it ended).
        if (run.result.trace.rows() < 2) continue;
        csvs.push_back({sim::to_string(run.result.system), run.result.system,
                        options.out_dir / run_csv_name(run.scenario, run.result.system),
                        sim::to_string(run.result.status), run.result.t_end_s});
      }
      if (csvs.empty()) continue;
      const auto list =
          io::scenario_figures(scenario.name, csvs, !scenario.setup.body_force.empty());
      figures.insert(figures.end(), list.begin(), list.end());
    }
  }
  std::vector<std::string> figure_files;
  if (!figures.empty()) {
    io::render_figures(figures, options.out_dir / "figures");
    for (const auto& f : figures) {
      figure_files.push_back("figures/" + f.file_name);
      folder.file(figure_files.back());
      // The data a figure drew that it wrote itself (the PSDs' CSV files) is the command's
      // output too.
      for (const auto& series : f.series) {
        const auto relative = series.csv.lexically_relative(options.out_dir);
        if (!relative.empty() && *relative.begin() != "..") folder.file(relative.string());
      }
    }
  }
  io::ReportOptions page;
  page.provenance = options.provenance;
  io::write_index_html(options.out_dir, options.title, report.summary, figure_files, page);
  folder.file("index.html");
  if (options.more_outputs) options.more_outputs(folder);
  folder.commit();
  report.output_seconds = seconds_since(start);
}

}  // namespace airsusp::experiments
