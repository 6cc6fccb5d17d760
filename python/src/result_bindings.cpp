// Runs from Python: simulate, run and reproduce with the GIL released, results whose signals
// are numpy arrays over the trace's own storage and whose metrics are summary.json's.

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <memory>
#include <optional>
#include <set>

#include "airsusp/experiments/reproduce.hpp"
#include "airsusp/experiments/run_scenarios.hpp"
#include "airsusp/io/summary.hpp"
#include "bindings.hpp"
#include "python_values.hpp"
#include "scenario_bindings.hpp"

namespace py = pybind11;

namespace airsusp::python {

namespace {

/// One run as Python sees it. The run's trace is shared with every array handed out, so
/// the arrays stay valid after the Result is gone.
struct Result {
  std::shared_ptr<const sim::RunResult> run;
  io::SummaryEntry summary;
  bool has_body_force = false;

  std::string key() const { return io::summary_key(summary); }
};

/// A read-only numpy view of column `index` of the run's trace: no copy, the capsule holds a
/// reference to the run.
py::array column_array(const std::shared_ptr<const sim::RunResult>& run, std::size_t index) {
  const std::vector<double>& column = run->trace.column(index);
  auto* owner = new std::shared_ptr<const sim::RunResult>(run);
  const py::capsule base(
      owner, [](void* p) { delete static_cast<std::shared_ptr<const sim::RunResult>*>(p); });
  py::array array(py::dtype::of<double>(), {static_cast<py::ssize_t>(column.size())},
                  {static_cast<py::ssize_t>(sizeof(double))}, column.data(), base);
  array.attr("setflags")(py::arg("write") = false);
  return array;
}

std::size_t column_index(const Result& r, const std::string& name) {
  const auto& names = r.run->trace.names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return i;
  }
  throw py::key_error(fmt::format("no signal '{}' in the {} run of {}; signals: {}", name,
                                  r.summary.system, r.summary.test, fmt::join(names, ", ")));
}

/// The results of a report, in its order (passive before active for each scenario).
std::vector<Result> results_of(experiments::RunReport& report,
                               const std::vector<io::Scenario>& scenarios) {
  std::vector<Result> results;
  results.reserve(report.runs.size());
  for (std::size_t i = 0; i < report.runs.size(); ++i) {
    Result r;
    r.run = std::make_shared<const sim::RunResult>(std::move(report.runs[i].result));
    r.summary = report.summary.at(i);
    for (const auto& s : scenarios) {
      if (s.name == report.runs[i].scenario) r.has_body_force = !s.setup.body_force.empty();
    }
    results.push_back(std::move(r));
  }
  return results;
}

/// What `run` and `reproduce` hand to the Python layer, which wraps it in airsusp.Report.
py::tuple report_tuple(experiments::RunReport& report, const std::vector<io::Scenario>& scenarios) {
  py::object summary = python_from_json(io::summary_json(report.summary));
  std::vector<Result> results = results_of(report, scenarios);
  return py::make_tuple(summary, py::cast(std::move(results)), report.summary_markdown,
                        report.all_as_expected, report.simulation_seconds);
}

std::vector<io::Scenario> scenarios_of(const std::vector<LoadedScenario>& loaded) {
  std::vector<io::Scenario> scenarios;
  std::set<std::string> names;
  for (const auto& l : loaded) {
    if (!names.insert(l.scenario.name).second) {
      throw py::value_error(
          fmt::format("{}: name: value '{}' is already the name of another scenario given; "
                      "their runs would have the same keys",
                      l.scenario.source, l.scenario.name));
    }
    scenarios.push_back(l.scenario);
  }
  return scenarios;
}

Result simulate(const LoadedScenario& loaded, const std::string& system_name) {
  const std::vector<io::Scenario> one = {only_system(loaded.scenario, system_from(system_name))};
  experiments::RunReport report;
  {
    py::gil_scoped_release release;
    report = experiments::run_scenarios(one);
  }
  return std::move(results_of(report, one).front());
}

py::tuple run(const std::vector<LoadedScenario>& loaded) {
  const std::vector<io::Scenario> scenarios = scenarios_of(loaded);
  experiments::RunReport report;
  {
    py::gil_scoped_release release;
    report = experiments::run_scenarios(scenarios);
  }
  return report_tuple(report, scenarios);
}

py::tuple reproduce(const std::optional<std::filesystem::path>& out_dir, bool figures) {
  const std::vector<io::Scenario> scenarios = experiments::thesis_tests();
  experiments::RunReport report;
  {
    py::gil_scoped_release release;
    report =
        out_dir ? experiments::reproduce({*out_dir, figures}) : experiments::run_thesis_tests();
  }
  return report_tuple(report, scenarios);
}

py::dict solver_stats(const sim::IntegratorStats& s) {
  py::dict d;
  d["steps"] = s.steps;
  d["rhs_evaluations"] = s.rhs_evaluations;
  d["jacobian_evaluations"] = s.jacobian_evaluations;
  d["jacobian_rhs_evaluations"] = s.jacobian_rhs_evaluations;
  d["linear_setups"] = s.linear_setups;
  d["analytic_jacobian"] = s.analytic_jacobian;
  d["error_test_failures"] = s.error_test_failures;
  d["nonlinear_failures"] = s.nonlinear_failures;
  d["restarts"] = s.restarts;
  d["last_step_s"] = s.last_step_s;
  return d;
}

}  // namespace

void bind_results(py::module_& m) {
  py::class_<Result>(m, "Result", R"doc(
One simulated run of one system of a scenario.

Signals are numpy arrays on the 1 kHz (``sample_rate_Hz``) grid up to ``t_end_s``, by name:
``result["body_accel_m_s2"]``; ``columns`` lists them (the columns of the CLI's CSV). They
are read-only views of the engine's own storage (no copy); ``numpy.array(a)`` makes a
writable copy. ``metrics`` is the run's object of summary.json.
)doc")
      .def_property_readonly(
          "scenario", [](const Result& r) { return r.summary.test; }, "Name of the scenario.")
      .def_property_readonly(
          "description", [](const Result& r) { return r.summary.description; },
          "The scenario's description.")
      .def_property_readonly(
          "system", [](const Result& r) { return r.summary.system; }, "'active' or 'passive'.")
      .def_property_readonly("key", &Result::key,
                             "Key of the run in summary.json: '<scenario>/<system>'.")
      .def_property_readonly(
          "status", [](const Result& r) { return std::string(sim::to_string(r.run->status)); },
          "How the run ended: 'ok', 'actuator_limit', 'non_physical_state' or "
          "'solver_failure'.")
      .def_property_readonly(
          "expected_status", [](const Result& r) { return r.summary.expected_status; },
          "The end the scenario expected.")
      .def_property_readonly(
          "as_expected",
          [](const Result& r) {
            return r.summary.expected_status == sim::to_string(r.run->status);
          },
          "Whether the run ended as expected (a diagnosed limit can be expected).")
      .def_property_readonly(
          "reason", [](const Result& r) { return r.run->reason; },
          "Why the run ended early; '' when ok.")
      .def_property_readonly(
          "t_end_s", [](const Result& r) { return r.run->t_end_s; }, "Time reached [s].")
      .def_property_readonly(
          "has_body_force", [](const Result& r) { return r.has_body_force; },
          "Whether a force acted on the body (the figures then include the roll angle).")
      .def_property_readonly(
          "columns", [](const Result& r) { return r.run->trace.names(); },
          "Names of the signals, with units, in the order of the CLI's CSV.")
      .def_property_readonly(
          "rows", [](const Result& r) { return r.run->trace.rows(); },
          "Number of samples of every signal.")
      .def(
          "__getitem__",
          [](const Result& r, const std::string& name) {
            return column_array(r.run, column_index(r, name));
          },
          py::arg("name"), "The signal `name` as a read-only float64 array (no copy).")
      .def(
          "__contains__",
          [](const Result& r, const std::string& name) { return r.run->trace.has(name); },
          py::arg("name"))
      .def_property_readonly(
          "signals",
          [](const Result& r) {
            py::dict signals;
            const auto& names = r.run->trace.names();
            for (std::size_t i = 0; i < names.size(); ++i) {
              signals[py::str(names[i])] = column_array(r.run, i);
            }
            return signals;
          },
          "Every signal by name, as read-only float64 arrays (no copy).")
      .def_property_readonly(
          "metrics",
          [](const Result& r) { return python_from_json(io::summary_json({r.summary})[r.key()]); },
          "The run's figures, as its object in summary.json: status, t_end_s, "
          "max_abs_body_accel_m_s2, weighted_rms_body_accel_m_s2, max_travel_m, ... "
          "(None where a figure does not apply).")
      .def_property_readonly(
          "final_state",
          [](const Result& r) {
            return py::array_t<double>(static_cast<py::ssize_t>(r.run->final_state.size()),
                                       r.run->final_state.data());
          },
          "The integrator's state at t_end: x1, x2, x3, x4 [, P, ...] (SI, P absolute).")
      .def_property_readonly(
          "mode_switches",
          [](const Result& r) {
            py::list list;
            for (const auto& s : r.run->mode_switches) {
              py::dict d;
              d["t_s"] = s.t_s;
              d["mode"] = s.mode;
              list.append(d);
            }
            return list;
          },
          "Road-adaptation switches of the active system: [{'t_s': ..., 'mode': 1..4}].")
      .def_property_readonly(
          "compressor_switches",
          [](const Result& r) {
            py::list list;
            for (const auto& s : r.run->compressor_switches) {
              py::dict d;
              d["t_s"] = s.t_s;
              d["on"] = s.on;
              d["supply_pressure_Pa"] = s.supply_pressure_Pa;
              list.append(d);
            }
            return list;
          },
          "The supply reservoir's compressor switching on and off (a scenario with a "
          "reservoir only): [{'t_s': ..., 'on': bool, 'supply_pressure_Pa': ...}].")
      .def_property_readonly(
          "solver_stats", [](const Result& r) { return solver_stats(r.run->solver_stats); },
          "CVODE's counters over the run: steps, rhs_evaluations, restarts, ...")
      .def_property_readonly(
          "wall_time_s", [](const Result& r) { return r.run->wall_time_s; },
          "Wall time the simulation took [s].")
      .def("__repr__", [](const Result& r) {
        return fmt::format("<airsusp.Result {}: {} at t = {:.4f} s, {} samples>", r.key(),
                           sim::to_string(r.run->status), r.run->t_end_s, r.run->trace.rows());
      });

  m.def("simulate", &simulate, py::arg("scenario"), py::arg("system") = "active", R"doc(
Simulates one system of a scenario, as ``airsusp run`` does (the same engine, the same
metrics). The GIL is released while the engine runs, so simulations in threads run in
parallel.

Args:
    scenario: an airsusp.Scenario.
    system: 'active' or 'passive'; the scenario must run it.

Returns:
    Result: never raises for a run that reaches a physical limit or fails numerically; its
    status, reason and t_end_s say what happened.
)doc");
  m.def("_run", &run, py::arg("scenarios"),
        "Runs every system of every scenario (airsusp.run wraps the result in a Report).");
  m.def("_reproduce", &reproduce, py::arg("out_dir") = py::none(), py::arg("figures") = true,
        "Runs the thesis' tests, writing the CLI's files when out_dir is given (airsusp.reproduce "
        "wraps the result in a Report).");
}

}  // namespace airsusp::python
