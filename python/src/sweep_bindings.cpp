// Sweeps from Python: a plan from a scenario and the command line's --vary / --distribution
// syntax, a range of its runs on the engine's thread pool, and the merge of shard tables.
// airsusp.sweep (__init__.py) sends shards to any concurrent.futures.Executor; every shard
// re-plans from the same plain-data spec, so a worker process needs nothing but the module.

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <string>
#include <vector>

#include "airsusp/experiments/robustness.hpp"
#include "airsusp/experiments/sweep.hpp"
#include "bindings.hpp"
#include "scenario_bindings.hpp"

namespace py = pybind11;

namespace airsusp::python {
namespace {

using experiments::SweepTable;

/// The spec a sweep is planned from: plain strings and numbers, so it pickles as it is.
experiments::SweepSpec spec_from(const py::dict& d) {
  experiments::SweepSpec spec;
  spec.scenario_file = d["scenario_file"].cast<std::string>();
  spec.scenario_yaml = d["scenario_yaml"].cast<std::string>();
  spec.origin = d["origin"].cast<std::string>();
  spec.base_dir = d["base_dir"].cast<std::string>();
  spec.overrides = d["overrides"].cast<std::vector<std::string>>();
  spec.vary = d["vary"].cast<std::vector<std::string>>();
  spec.distributions = d["distributions"].cast<std::vector<std::string>>();
  if (d.contains("cases")) spec.cases = d["cases"].cast<std::vector<std::string>>();
  spec.samples = d["samples"].cast<std::uint64_t>();
  spec.seed = d["seed"].cast<std::uint64_t>();
  if (d.contains("max_runs")) spec.max_runs = d["max_runs"].cast<std::uint64_t>();
  return spec;
}

py::dict plan_info(const py::dict& spec) {
  const experiments::SweepPlan plan = experiments::make_sweep_plan(spec_from(spec));
  py::dict info;
  info["run_count"] = plan.run_count;
  info["grid_points"] = plan.grid_points;
  info["fingerprint"] = plan.fingerprint;
  info["columns"] = experiments::sweep_columns(plan);
  return info;
}

SweepTable run_range(const py::dict& spec, std::uint64_t begin, std::uint64_t end, int threads) {
  const experiments::SweepPlan plan = experiments::make_sweep_plan(spec_from(spec));
  if (begin > end || end > plan.run_count) {
    throw py::value_error("sweep: runs [" + std::to_string(begin) + ", " + std::to_string(end) +
                          ") are not within the sweep's " + std::to_string(plan.run_count));
  }
  experiments::SweepOptions options;
  options.threads = threads;
  py::gil_scoped_release release;
  return experiments::run_sweep_table(plan, {begin, end}, options);
}

/// Where a loaded scenario came from, as the fields of a spec.
py::dict spec_source(const LoadedScenario& s) {
  py::dict d;
  const bool file = s.origin == LoadedScenario::Origin::kFile;
  d["scenario_file"] = file ? s.file_or_text : std::string();
  d["scenario_yaml"] = file ? std::string() : s.file_or_text;
  d["origin"] = file ? s.file_or_text : s.origin_name;
  d["base_dir"] = s.base_dir.string();
  std::vector<std::string> overrides;
  for (const auto& o : s.overrides) overrides.push_back(o.path + "=" + o.value);
  d["overrides"] = overrides;
  return d;
}

}  // namespace

void bind_sweep(py::module_& m) {
  py::class_<experiments::RunRange>(m, "RunRange", "Runs [begin, end) of a sweep.")
      .def_readonly("begin", &experiments::RunRange::begin)
      .def_readonly("end", &experiments::RunRange::end);

  py::class_<SweepTable>(m, "SweepTable", R"doc(
Rows of a sweep, or of one shard of it: one per system of each run, in run order.

Pickles (shards travel back from executor workers); ``merge_sweep_tables`` joins shards into
the table of the whole sweep, which ``csv()`` writes with the bytes of ``airsusp sweep``.
)doc")
      .def_readonly("fingerprint", &SweepTable::fingerprint,
                    "16 hex digits naming the sweep (scenario, overrides, axes, samples, seed).")
      .def_readonly("run_count", &SweepTable::run_count, "Runs in the whole sweep.")
      .def_readonly("range", &SweepTable::range, "The runs this table holds.")
      .def_readonly("columns", &SweepTable::columns, "Column names, as the CSV header.")
      .def_property_readonly(
          "rows",
          [](const SweepTable& t) {
            py::list rows;
            for (const auto& r : t.rows) rows.append(py::cast(r.values));
            return rows;
          },
          "Every row as a list aligned with columns: float, str, or None for an empty cell.")
      .def("csv", &experiments::sweep_table_csv,
           "The table as CSV text, as `airsusp sweep` writes sweep.csv.")
      .def(py::pickle(
          [](const SweepTable& t) {
            py::list rows;
            for (const auto& r : t.rows) rows.append(py::make_tuple(r.run, py::cast(r.values)));
            return py::make_tuple(t.fingerprint, t.run_count, t.range.begin, t.range.end, t.columns,
                                  rows);
          },
          [](const py::tuple& s) {
            SweepTable t;
            t.fingerprint = s[0].cast<std::string>();
            t.run_count = s[1].cast<std::uint64_t>();
            t.range = {s[2].cast<std::uint64_t>(), s[3].cast<std::uint64_t>()};
            t.columns = s[4].cast<std::vector<std::string>>();
            for (const auto& item : s[5].cast<py::list>()) {
              const auto row = item.cast<py::tuple>();
              t.rows.push_back({row[0].cast<std::uint64_t>(),
                                row[1].cast<std::vector<experiments::SweepValue>>()});
            }
            return t;
          }));

  m.def("_robustness_defaults", [](const LoadedScenario& scenario) {
    return py::make_tuple(experiments::default_robustness_cases(scenario.scenario),
                          experiments::default_robustness_controllers());
  });
  m.def("shard_range", &experiments::shard_range, py::arg("run_count"), py::arg("index"),
        py::arg("count"), R"doc(
The runs of shard `index` of `count`, as `airsusp sweep --shard index/count` runs them:
contiguous, disjoint, covering every run, sizes differing by at most one.
)doc");
  m.def("_sweep_source", &spec_source, py::arg("scenario"),
        "The source fields of a sweep spec for a loaded Scenario.");
  m.def("_sweep_plan", &plan_info, py::arg("spec"), R"doc(
Checks a sweep spec as `airsusp sweep` does before anything runs; returns run_count,
grid_points, fingerprint and columns. Raises ValueError with the command line's message.
)doc");
  m.def("_sweep_range", &run_range, py::arg("spec"), py::arg("begin"), py::arg("end"),
        py::arg("threads") = 0, R"doc(
Runs [begin, end) of the sweep on `threads` threads (0: all cores), the GIL released, and
returns their SweepTable.
)doc");
  m.def(
      "merge_sweep_tables",
      [](const std::vector<SweepTable>& shards) { return experiments::merge_sweep_tables(shards); },
      py::arg("shards"), R"doc(
Joins shard tables into the table of the whole sweep, as `airsusp sweep-merge` joins CSV
files; raises ValueError for tables of different sweeps, overlapping or missing runs.
)doc");
}

}  // namespace airsusp::python
