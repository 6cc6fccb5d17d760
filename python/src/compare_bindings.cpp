// `airsusp compare` from Python: the user's scenarios (files, texts, dicts or Scenarios) or
// the built-in roads, with the GIL released while the runs go, the table's rows as dicts.

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <optional>

#include "airsusp/experiments/compare.hpp"
#include "airsusp/io/controller_list.hpp"
#include "bindings.hpp"
#include "scenario_bindings.hpp"

namespace py = pybind11;

namespace airsusp::python {

namespace {

py::object python_value(const experiments::CompareValue& v) {
  if (const bool* b = std::get_if<bool>(&v)) return py::bool_(*b);
  if (const double* d = std::get_if<double>(&v)) return py::float_(*d);
  if (const std::string* s = std::get_if<std::string>(&v)) return py::str(*s);
  return py::none();
}

/// Runs the comparison; writes the command line's files when `out_dir` is given. Returns
/// (rows, markdown, ended_early).
py::tuple compare(const std::optional<std::vector<LoadedScenario>>& scenarios,
                  const std::vector<std::string>& controllers,
                  const std::optional<std::filesystem::path>& out_dir, bool figures) {
  std::vector<experiments::CompareRoad> roads;
  if (scenarios) {
    for (const LoadedScenario& loaded : *scenarios) {
      roads.push_back({loaded.scenario.name, loaded.scenario.source,
                       [loaded](const std::vector<io::Override>& extra) {
                         return with_overrides(loaded, extra).scenario;
                       }});
    }
  } else {
    roads = experiments::builtin_roads("realistic", 5.0, {});
  }
  const experiments::ComparePlan plan =
      experiments::compare_plan(roads, controllers, !scenarios.has_value());
  experiments::CompareReport report;
  {
    py::gil_scoped_release release;
    report = experiments::run_compare(plan);
    if (out_dir) experiments::write_compare(report, plan, *out_dir, figures);
  }
  const std::vector<std::string>& names = experiments::compare_columns();
  py::list rows;
  for (const experiments::CompareRow& row : report.rows) {
    const auto values = experiments::compare_row_values(row);
    py::dict d;
    for (std::size_t i = 0; i < names.size(); ++i) d[py::str(names[i])] = python_value(values[i]);
    rows.append(d);
  }
  return py::make_tuple(rows, report.table_markdown, report.ended_early);
}

}  // namespace

void bind_compare(py::module_& m) {
  m.def(
      "_checked_controllers",
      [](const std::vector<std::string>& names, bool refuse_passive, const std::string& option) {
        try {
          return io::checked_controllers(
              names, refuse_passive ? io::PassiveInList::kRefused : io::PassiveInList::kDropped,
              option);
        } catch (const std::invalid_argument& e) {
          throw py::value_error(e.what());
        }
      },
      py::arg("names"), py::arg("refuse_passive"), py::arg("option"),
      "The command line's check of a controller list (io::checked_controllers).");
  m.def("_compare", &compare, py::arg("scenarios"), py::arg("controllers"),
        py::arg("out_dir") = py::none(), py::arg("figures") = true,
        "Runs airsusp compare (airsusp.compare wraps the rows in a CompareTable).");
}

}  // namespace airsusp::python
