// Scenarios from Python: the command line's loader and validator behind file, YAML-text and
// dict sources; a bad scenario raises ValueError with the command line's message.

#include "scenario_bindings.hpp"

#include <fmt/format.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>

#include "airsusp/experiments/thesis_tests.hpp"
#include "airsusp/physics/quarter_car.hpp"
#include "bindings.hpp"
#include "python_values.hpp"

namespace py = pybind11;

namespace airsusp::python {

namespace {

constexpr const char* kDictOrigin = "<dict>";
constexpr const char* kTextOrigin = "<text>";

LoadedScenario reload(LoadedScenario source) {
  {
    py::gil_scoped_release release;
    source.scenario = source.origin == LoadedScenario::Origin::kFile
                          ? io::load_scenario_file(source.file_or_text, source.overrides)
                          : io::load_scenario_text(source.file_or_text, source.origin_name,
                                                   source.base_dir, source.overrides);
  }
  return source;
}

py::dict expected_statuses(const io::Scenario& s) {
  py::dict out;
  for (const auto system : s.systems) {
    out[sim::to_string(system)] = sim::to_string(s.expected_status(system));
  }
  return out;
}

std::vector<std::string> override_texts(const LoadedScenario& s) {
  std::vector<std::string> texts;
  texts.reserve(s.overrides.size());
  for (const auto& o : s.overrides) texts.push_back(o.path + "=" + o.value);
  return texts;
}

}  // namespace

LoadedScenario load_file(const std::filesystem::path& path, std::vector<io::Override> overrides) {
  LoadedScenario s;
  s.origin = LoadedScenario::Origin::kFile;
  s.file_or_text = path.string();
  s.origin_name = path.string();
  s.base_dir = path.parent_path();
  s.overrides = std::move(overrides);
  return reload(std::move(s));
}

LoadedScenario load_text(const std::string& text, const std::string& origin_name,
                         const std::filesystem::path& base_dir,
                         std::vector<io::Override> overrides) {
  LoadedScenario s;
  s.origin = LoadedScenario::Origin::kText;
  s.file_or_text = text;
  s.origin_name = origin_name;
  s.base_dir = base_dir;
  s.overrides = std::move(overrides);
  return reload(std::move(s));
}

LoadedScenario with_overrides(const LoadedScenario& loaded,
                              const std::vector<io::Override>& extra) {
  LoadedScenario s = loaded;
  s.overrides.insert(s.overrides.end(), extra.begin(), extra.end());
  return reload(std::move(s));
}

std::vector<LoadedScenario> thesis_scenarios() {
  // As experiments::thesis_tests() loads them: the built-in text, named after its file.
  std::vector<LoadedScenario> list;
  for (const auto& file : experiments::thesis_scenario_texts()) {
    list.push_back(load_text(file.text, std::string("scenarios/") + file.file_name, ".", {}));
  }
  return list;
}

io::Scenario only_system(const io::Scenario& scenario, sim::SuspensionSystem system) {
  if (!scenario.runs(system)) {
    throw py::value_error(fmt::format("scenario {} does not run the {} system (systems: {})",
                                      scenario.name, sim::to_string(system),
                                      scenario.systems.size() == 1
                                          ? sim::to_string(scenario.systems.front())
                                          : "active, passive"));
  }
  io::Scenario one = scenario;
  one.systems = {system};
  return one;
}

sim::SuspensionSystem system_from(const std::string& name) {
  if (name == "active") return sim::SuspensionSystem::kActive;
  if (name == "passive") return sim::SuspensionSystem::kPassive;
  throw py::value_error(fmt::format("system: '{}' is neither 'active' nor 'passive'", name));
}

void bind_scenario(py::module_& m) {
  static const std::string controller_doc =
      fmt::format("The sampled controller: {}.", controller_names_text(true, ""));
  py::class_<LoadedScenario>(m, "Scenario", R"doc(
A validated scenario: vehicle, air spring, valve, controller, road and solver settings, run
for the active system, the passive one or both.

Build one with ``Scenario.from_file``, ``Scenario.from_yaml`` or ``Scenario.from_dict`` (or
``airsusp.load_scenario``, which picks one of them). Every source goes through the command
line's loader: a bad key or value raises ``ValueError`` with the message ``airsusp check``
prints (without its ``airsusp: error:`` prefix). A Scenario is immutable;
``with_overrides`` returns a new one.
)doc")
      .def_static(
          "from_file",
          [](const std::filesystem::path& path, py::handle overrides) {
            return load_file(path, overrides_from_python(overrides));
          },
          py::arg("path"), py::arg("overrides") = py::none(), R"doc(
Loads a scenario file (YAML). Relative paths in it (road profiles, force tables) are
relative to the file's folder.

Args:
    path: the file.
    overrides: {"key.path": value} or ["key.path=value", ...], applied as ``--set``.

Raises:
    ValueError: the file cannot be read or is not a valid scenario (the command line's
        message: ``file:line:column: key.path: what is wrong``).
)doc")
      .def_static(
          "from_yaml",
          [](const std::string& text, const std::string& origin,
             const std::filesystem::path& base_dir, py::handle overrides) {
            return load_text(text, origin, base_dir, overrides_from_python(overrides));
          },
          py::arg("text"), py::arg("origin") = kTextOrigin, py::arg("base_dir") = ".",
          py::arg("overrides") = py::none(), R"doc(
Loads a scenario from YAML text.

Args:
    text: the YAML of a scenario file.
    origin: names the text in error messages, where a file's path would be.
    base_dir: folder that relative paths in the text start from.
    overrides: {"key.path": value} or ["key.path=value", ...], applied as ``--set``.

Raises:
    ValueError: not a valid scenario (the command line's message, with ``origin``).
)doc")
      .def_static(
          "from_dict",
          [](py::handle data, const std::filesystem::path& base_dir, py::handle overrides) {
            return load_text(yaml_text_from_python(data), kDictOrigin, base_dir,
                             overrides_from_python(overrides));
          },
          py::arg("data"), py::arg("base_dir") = ".", py::arg("overrides") = py::none(), R"doc(
Loads a scenario from a nested dict with the keys of a scenario file, e.g.
``{"preset": "realistic", "road": {"type": "step", "height_m": 0.02}}``.

The dict is written as YAML (``scenario_yaml(data)`` shows the text) and read by the same
loader as a file, whose messages then name ``<dict>`` and a line and column of that text.

Raises:
    ValueError: not a valid scenario (the command line's message).
    TypeError: a value that no YAML scalar holds.
)doc")
      .def(
          "with_overrides",
          [](const LoadedScenario& s, py::handle overrides) {
            return with_overrides(s, overrides_from_python(overrides));
          },
          py::arg("overrides"), R"doc(
The same source loaded again with more overrides after those it has.

Args:
    overrides: {"key.path": value} or ["key.path=value", ...], as ``--set key.path=value``.

Raises:
    ValueError: the result is not a valid scenario (the command line's ``--set`` message).
)doc")
      .def_property_readonly(
          "name", [](const LoadedScenario& s) { return s.scenario.name; },
          "Name of the scenario; names its outputs and the keys of its runs.")
      .def_property_readonly(
          "description", [](const LoadedScenario& s) { return s.scenario.description; },
          "One line for tables.")
      .def_property_readonly(
          "preset", [](const LoadedScenario& s) { return s.scenario.preset; },
          "'thesis' or 'realistic': the defaults the scenario starts from.")
      .def_property_readonly(
          "source", [](const LoadedScenario& s) { return s.scenario.source; },
          "The file or text name it was read from, as error messages name it.")
      .def_property_readonly("overrides", override_texts,
                             "The overrides applied after the file or text, as 'key.path=value'.")
      .def_property_readonly(
          "systems",
          [](const LoadedScenario& s) {
            std::vector<std::string> names;
            for (const auto system : s.scenario.systems) names.emplace_back(sim::to_string(system));
            return names;
          },
          "The systems it runs: 'active', 'passive'.")
      .def_property_readonly(
          "expected_status", [](const LoadedScenario& s) { return expected_statuses(s.scenario); },
          "The end each system's run is expected to reach, e.g. {'active': 'ok'}.")
      .def_property_readonly(
          "duration_s", [](const LoadedScenario& s) { return s.scenario.setup.duration_s; },
          "Simulated time of each run [s].")
      .def_property_readonly(
          "sample_rate_Hz", [](const LoadedScenario& s) { return s.scenario.setup.sample_rate_Hz; },
          "Rate of the output samples (the result's arrays) [Hz].")
      .def_property_readonly(
          "sampled", [](const LoadedScenario& s) { return s.scenario.setup.ecu.sampled; },
          "Whether the active system runs its controller in a sampled ECU (False: the thesis "
          "backstepping law in continuous time).")
      .def_property_readonly(
          "ecu_sample_rate_Hz",
          [](const LoadedScenario& s) { return s.scenario.setup.ecu.sample_rate_Hz; },
          "Rate of the ECU that runs the controller [Hz].")
      .def_property_readonly(
          "controller", [](const LoadedScenario& s) { return s.scenario.setup.controller.type; },
          controller_doc.c_str())
      .def_property_readonly(
          "has_body_force",
          [](const LoadedScenario& s) { return !s.scenario.setup.body_force.empty(); },
          "Whether a force acts on the body (then the figures include the roll angle).")
      .def_property_readonly(
          "static_pressure_Pa",
          [](const LoadedScenario& s) {
            return physics::static_pressure_Pa(s.scenario.setup.active);
          },
          "P0 = Patm + Mb g / A(0), the air-spring pressure that carries the body at rest [Pa, "
          "absolute]: the pressure of the active state at t = 0.")
      .def("__repr__",
           [](const LoadedScenario& s) {
             return fmt::format("<airsusp.Scenario {} ({}, {} s, {}) from {}>", s.scenario.name,
                                s.scenario.preset, s.scenario.setup.duration_s,
                                s.scenario.systems.size() == 1
                                    ? sim::to_string(s.scenario.systems.front())
                                    : "active and passive",
                                s.scenario.source);
           })
      .def(py::pickle(
          [](const LoadedScenario& s) {
            return py::make_tuple(s.origin == LoadedScenario::Origin::kFile, s.file_or_text,
                                  s.origin_name, s.base_dir, override_texts(s));
          },
          [](const py::tuple& state) {
            if (state.size() != 5) throw std::runtime_error("airsusp.Scenario: bad pickle");
            std::vector<io::Override> overrides;
            for (const auto& text : state[4].cast<std::vector<std::string>>()) {
              overrides.push_back(io::parse_override(text));
            }
            if (state[0].cast<bool>()) {
              return load_file(state[1].cast<std::string>(), std::move(overrides));
            }
            return load_text(state[1].cast<std::string>(), state[2].cast<std::string>(),
                             state[3].cast<std::filesystem::path>(), std::move(overrides));
          }));

  m.def("thesis_scenarios", &thesis_scenarios, R"doc(
The thesis' tests as ``airsusp reproduce`` runs them, in its order: test 1 (roll), test 2
(5 cm bump), test 3a with three air springs and test 3b (rough road), each active and
passive. They are the files of ``scenarios/``, built into the module.
)doc");
  m.def("defaults", &io::default_scenario_yaml, py::arg("preset") = "thesis", R"doc(
A complete scenario with every key, its default, unit and accepted range as comments (what
``airsusp defaults [--preset realistic]`` prints). As it stands it is test 2 of the thesis,
on the thesis' car or, with preset="realistic", on the realistic preset's.
)doc");
  m.def("key_paths", &io::scenario_key_paths, R"doc(
Every key path the loader accepts (road and force keys per type as "road.<type>.key").
)doc");
  m.def(
      "scenario_yaml", [](py::handle data) { return yaml_text_from_python(data); }, py::arg("data"),
      R"doc(
The YAML text ``Scenario.from_dict(data)`` loads: line and column numbers in its error
messages refer to this text.
)doc");
}

}  // namespace airsusp::python
