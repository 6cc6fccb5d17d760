// The sampled controllers on their own, for a user's own ECU loop: the object the
// simulator's ECU runs, built from a scenario the same way.

#include <fmt/format.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <optional>

#include "airsusp/analysis/car_description.hpp"
#include "airsusp/analysis/margins.hpp"
#include "airsusp/control/controller.hpp"
#include "airsusp/control/controller_choice.hpp"
#include "airsusp/control/controller_registry.hpp"
#include "airsusp/io/car_report.hpp"
#include "airsusp/io/margins_report.hpp"
#include "bindings.hpp"
#include "python_values.hpp"
#include "scenario_bindings.hpp"

namespace py = pybind11;

namespace airsusp::python {

namespace {

/// Whether the engine's Measurement carries a measured supply pressure (a reservoir).
template <class M>
concept HasSupplyPressure = requires(M m) {
  m.supply_pressure_Pa;
};

struct Controller {
  std::unique_ptr<control::Controller> law;
  std::string scenario;
  double sample_period_s = 1e-3;

  control::ControlDecision step(const control::Measurement& measured,
                                const std::optional<double>& dt_s) {
    const double dt = dt_s.value_or(sample_period_s);
    if (!(dt > 0.0) || !std::isfinite(dt)) {
      throw py::value_error(fmt::format("dt_s: value {} is out of range; accepted (0, inf) s", dt));
    }
    // A NaN would enter the law's filters and integrators and stay there: refused, and the
    // controller's state is left as it was.
    if (const std::string problem = control::measurement_problem(measured); !problem.empty()) {
      throw py::value_error("measured: " + problem);
    }
    return law->step(measured, dt);
  }
};

Controller make(const LoadedScenario& loaded) {
  const sim::RunSetup& s = loaded.scenario.setup;
  Controller c;
  // As the simulator's ECU builds it (sim::simulate, sampled runs).
  c.law = control::make_controller(s.controller, sim::design_model_of(s), s.gains, s.adaptation);
  c.scenario = loaded.scenario.name;
  c.sample_period_s = 1.0 / s.ecu.sample_rate_Hz;
  return c;
}

control::Measurement measurement(const physics::ActiveState& x, double t_s,
                                 const std::optional<double>& supply_pressure_Pa) {
  control::Measurement m;
  m.t_s = t_s;
  m.x = x;
  if constexpr (HasSupplyPressure<control::Measurement>) {
    if (supply_pressure_Pa) m.supply_pressure_Pa = *supply_pressure_Pa;
  } else if (supply_pressure_Pa) {
    throw py::value_error("supply_pressure_Pa: this build has no supply reservoir");
  }
  return m;
}

}  // namespace

void bind_controller(py::module_& m) {
  auto measurement_class = py::class_<control::Measurement>(m, "Measurement", R"doc(
What the ECU measures at one sample: the plant state as its sensors see it and the time.

Attributes:
    t_s: time [s].
    x: (x1, x2, x3, x4, P): body position [m], body velocity [m/s], wheel position [m],
        wheel velocity [m/s], all deviations from static equilibrium (z up), and the
        absolute air-spring pressure [Pa].
)doc");
  measurement_class
      .def(py::init([](const physics::ActiveState& x, double t_s,
                       const std::optional<double>& supply_pressure_Pa) {
             return measurement(x, t_s, supply_pressure_Pa);
           }),
           py::arg("x"), py::arg("t_s") = 0.0, py::arg("supply_pressure_Pa") = py::none())
      .def_readwrite("t_s", &control::Measurement::t_s)
      .def_readwrite("x", &control::Measurement::x)
      .def("__repr__", [](const control::Measurement& mm) {
        return py::str("Measurement(x={!r}, t_s={!r})").format(py::tuple(py::cast(mm.x)), mm.t_s);
      });
  if constexpr (HasSupplyPressure<control::Measurement>) {
    measurement_class.def_readwrite("supply_pressure_Pa", &control::Measurement::supply_pressure_Pa,
                                    "Measured supply pressure [Pa, absolute]; NaN: not measured.");
  }

  py::class_<control::ControlDecision>(m, "Decision", R"doc(
What a controller decided at one sample.

Attributes:
    command_V: valve command to hold until the next sample [V].
    desired_mass_flow_kg_s: the mass flow the law asked for, before any limit [kg/s].
    saturated: whether the command was limited.
    road_mode: road-adaptation state 1..4, where the law has one.
    comfort_band_m1_m: comfort-band half-width m1 in force, where the law has one [m].
)doc")
      .def_readonly("command_V", &control::ControlDecision::command_V)
      .def_readonly("desired_mass_flow_kg_s", &control::ControlDecision::desired_mass_flow_kg_s)
      .def_readonly("saturated", &control::ControlDecision::saturated)
      .def_readonly("road_mode", &control::ControlDecision::road_mode)
      .def_readonly("comfort_band_m1_m", &control::ControlDecision::comfort_band_m1_m)
      .def("__repr__", [](const control::ControlDecision& d) {
        return py::str(
                   "Decision(command_V={!r}, desired_mass_flow_kg_s={!r}, saturated={!r}, "
                   "road_mode={!r}, comfort_band_m1_m={!r})")
            .format(d.command_V, d.desired_mass_flow_kg_s, d.saturated, d.road_mode,
                    d.comfort_band_m1_m);
      });

  // The docstrings name the registry's controllers as it holds them when the module loads.
  static const std::string class_doc = fmt::format(R"doc(
The scenario's sampled controller on its own (``controller.type``: {},
with the scenario's parameters, designed from its
design model: the plant with its ``design:`` section over it), as
the simulator's ECU builds and runs it: call ``step`` once per sample period with the
measured state and hold the command it returns until the next call.

Example:
    >>> s = airsusp.load_scenario("scenarios/test2_bump_5cm.yaml",
    ...                           {{"preset": "realistic", "controller.type": "lqr"}})
    >>> c = airsusp.Controller(s)
    >>> c.step([0.0, 0.0, 0.0, 0.0, s.static_pressure_Pa], t_s=0.0).command_V
    0.0
)doc",
                                                   controller_names_text(false, "or"));
  static const std::string name_doc = controller_names_text(true, "or") + ".";
  m.def(
      "controller_types",
      [] {
        py::list out;
        for (const control::ControllerEntry& entry : control::controller_entries()) {
          py::dict e;
          e["name"] = entry.name;
          e["description"] = entry.description;
          e["continuous_time"] = entry.continuous_time;
          e["bounded_command"] = entry.bounded_command;
          py::list keys;
          for (const control::ControllerParameter& p : entry.parameters) {
            keys.append(fmt::format("controller.{}.{}", entry.name, p.key));
          }
          e["keys"] = keys;
          out.append(e);
        }
        return out;
      },
      R"doc(
The controllers a scenario's ``controller.type`` can name, in the engine's order: for each a
dict with ``name``, ``description`` (one line), ``continuous_time`` (runs without
``ecu.sampled``), ``bounded_command`` (keeps its command within a limit of its own; the
robustness study and the valve sizing compare these by default) and ``keys`` (the key paths
of its own parameters).
)doc");

  py::class_<Controller>(m, "Controller", class_doc.c_str())
      .def(py::init(&make), py::arg("scenario"), R"doc(
Builds the controller of ``scenario`` at its ECU rate (``ecu.sample_rate_Hz``), at rest.
)doc")
      .def_property_readonly(
          "name", [](const Controller& c) { return c.law->name(); }, name_doc.c_str())
      .def_readonly("scenario", &Controller::scenario, "Name of the scenario it was built from.")
      .def_readonly("sample_period_s", &Controller::sample_period_s,
                    "The ECU's period, 1 / ecu.sample_rate_Hz [s]: the default dt_s of step.")
      .def(
          "reset", [](Controller& c) { c.law->reset(); },
          "Back to the state at t = 0 (static equilibrium, filters at rest).")
      .def(
          "step",
          [](Controller& c, const control::Measurement& measured, const std::optional<double>& dt) {
            return c.step(measured, dt);
          },
          py::arg("measured"), py::arg("dt_s") = py::none(), R"doc(
One sample: the command to hold for the next ``dt_s`` seconds.

Args:
    measured: an airsusp.Measurement.
    dt_s: time until the next sample [s]; the ECU's period when None.
)doc")
      .def(
          "step",
          [](Controller& c, const physics::ActiveState& x, double t_s,
             const std::optional<double>& dt, const std::optional<double>& supply) {
            return c.step(measurement(x, t_s, supply), dt);
          },
          py::arg("x"), py::arg("t_s"), py::arg("dt_s") = py::none(),
          py::arg("supply_pressure_Pa") = py::none(), R"doc(
One sample from the measured state: the command to hold for the next ``dt_s`` seconds.

Args:
    x: (x1, x2, x3, x4, P): body position [m], body velocity [m/s], wheel position [m],
        wheel velocity [m/s] (deviations from static equilibrium, z up) and the absolute
        air-spring pressure [Pa], as measured.
    t_s: time of the sample [s].
    dt_s: time until the next sample [s]; the ECU's period when None.
    supply_pressure_Pa: the measured supply pressure [Pa, absolute], where there is a
        reservoir; None: the model's fixed supply.
)doc")
      .def("__repr__", [](const Controller& c) {
        return fmt::format("<airsusp.Controller {} of {} at {:g} Hz>", c.law->name(), c.scenario,
                           1.0 / c.sample_period_s);
      });

  m.def(
      "_margins",
      [](const LoadedScenario& loaded) {
        const sim::RunSetup setup = loaded.scenario.setup_for(sim::SuspensionSystem::kActive);
        analysis::MarginsReport report;
        try {
          report = analysis::margins_report(setup);
        } catch (const analysis::LinearisationError& e) {
          throw py::value_error(e.what());
        }
        return python_from_json(io::margins_json(loaded.scenario, report));
      },
      py::arg("scenario"), R"doc(
The stability margins of the scenario's sampled loop, as ``airsusp margins --json`` prints
them (airsusp.margins is the documented entry point).
)doc");

  m.def(
      "_describe",
      [](const LoadedScenario& loaded) {
        return python_from_json(io::car_json(io::describe_car(loaded.scenario)));
      },
      py::arg("scenario"), R"doc(
The scenario's car described at rest, as ``airsusp check --json`` prints it
(airsusp.describe is the documented entry point).
)doc");
}

}  // namespace airsusp::python
