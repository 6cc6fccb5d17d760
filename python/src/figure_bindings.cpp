// The figures the command line draws, as data for airsusp.plot: which signal of which run
// goes into which figure, with titles, labels and scales (io::scenario_figures and the
// thesis' figures of experiments::thesis_figures).

#include <fmt/format.h>
#include <pybind11/stl.h>

#include <map>
#include <utility>

#include "airsusp/experiments/reproduce.hpp"
#include "airsusp/io/run_figures.hpp"
#include "bindings.hpp"
#include "scenario_bindings.hpp"

namespace py = pybind11;

namespace airsusp::python {

namespace {

/// The run a CSV file name stands for: its summary key and system.
using RunOfCsv = std::map<std::string, std::pair<std::string, sim::SuspensionSystem>>;

void add_run(RunOfCsv& runs, const std::string& scenario, sim::SuspensionSystem system) {
  runs[experiments::run_csv_name(scenario, system)] = {scenario + "/" + sim::to_string(system),
                                                       system};
}

std::string column_name(sim::SuspensionSystem system, int one_based) {
  const auto names = sim::trace_columns(system);
  if (one_based < 1 || static_cast<std::size_t>(one_based) > names.size()) {
    throw std::logic_error(fmt::format("figure column {} of no signal", one_based));
  }
  return names[static_cast<std::size_t>(one_based - 1)];
}

py::list figures_data(const std::vector<io::Figure>& figures, const RunOfCsv& runs) {
  py::list list;
  for (const auto& f : figures) {
    py::list series;
    for (const auto& s : f.series) {
      const auto it = runs.find(s.csv.filename().string());
      if (it == runs.end()) throw std::logic_error("figure series of no run: " + s.csv.string());
      const auto& [key, system] = it->second;
      py::dict d;
      d["label"] = s.label;
      d["run"] = key;
      d["x"] = column_name(system, s.x_column);
      d["y"] = column_name(system, s.y_column);
      d["scale"] = s.scale;
      d["dashed"] = s.dashed;
      d["points"] = s.points;
      series.append(d);
    }
    py::dict d;
    const std::string& file = f.file_name;
    d["name"] = file.size() > 4 && file.ends_with(".svg") ? file.substr(0, file.size() - 4) : file;
    d["file_name"] = file;
    d["title"] = f.title;
    d["x_label"] = f.x_label;
    d["y_label"] = f.y_label;
    d["log_x"] = f.log_x;
    d["series"] = series;
    list.append(d);
  }
  return list;
}

}  // namespace

void bind_figures(py::module_& m) {
  m.def(
      "_scenario_figures",
      [](const std::string& scenario, const std::vector<std::string>& systems,
         bool has_body_force) {
        RunOfCsv runs;
        std::vector<io::RunCsv> csvs;
        for (const auto& name : systems) {
          const sim::SuspensionSystem system = system_from(name);
          add_run(runs, scenario, system);
          csvs.push_back({name, system, experiments::run_csv_name(scenario, system)});
        }
        return figures_data(io::scenario_figures(scenario, csvs, has_body_force), runs);
      },
      py::arg("scenario"), py::arg("systems"), py::arg("has_body_force"),
      "The figures `airsusp run` draws for a scenario whose runs are `systems` in that order.");
  m.def(
      "_thesis_figures",
      [] {
        RunOfCsv runs;
        for (const auto& s : experiments::thesis_tests()) {
          for (const auto system : s.systems) add_run(runs, s.name, system);
        }
        return figures_data(experiments::thesis_figures(""), runs);
      },
      "The thesis' figures `airsusp reproduce` draws (5.4, 5.8-5.10, 5.12-5.16).");
}

}  // namespace airsusp::python
