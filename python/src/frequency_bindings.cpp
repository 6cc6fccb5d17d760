// Frequency responses and power spectra from Python: `airsusp frequency`'s curves as numpy
// arrays, and the Welch PSD the figures of `airsusp run` draw.

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <complex>
#include <string>
#include <vector>

#include "airsusp/control/controller_choice.hpp"
#include "airsusp/control/controller_registry.hpp"
#include "airsusp/experiments/frequency.hpp"
#include "airsusp/io/controller_list.hpp"
#include "airsusp/metrics/spectrum.hpp"
#include "bindings.hpp"
#include "scenario_bindings.hpp"

namespace py = pybind11;

namespace airsusp::python {

namespace {

py::array_t<double> array_of(const std::vector<double>& values) {
  py::array_t<double> a(static_cast<py::ssize_t>(values.size()));
  auto view = a.mutable_unchecked<1>();
  for (std::size_t i = 0; i < values.size(); ++i) view(static_cast<py::ssize_t>(i)) = values[i];
  return a;
}

py::dict curve_dict(const experiments::FrequencyCurve& c) {
  struct Part {
    const char* name;
    std::complex<double> analysis::Transmissibility::*value;
  };
  const Part parts[] = {
      {"body_accel", &analysis::Transmissibility::body_accel_m_s2_per_m},
      {"travel", &analysis::Transmissibility::travel_m_per_m},
      {"tyre_load", &analysis::Transmissibility::tyre_load_N_per_m},
  };
  py::dict d;
  for (const Part& p : parts) {
    std::vector<double> gain, phase;
    for (const auto& v : c.values) {
      gain.push_back(std::abs(v.*p.value));
      phase.push_back(std::arg(v.*p.value) * 180.0 / 3.14159265358979323846);
    }
    d[py::str(fmt::format("{}_gain", p.name))] = array_of(gain);
    d[py::str(fmt::format("{}_phase_deg", p.name))] = array_of(phase);
  }
  d["status"] = c.status;
  return d;
}

/// A resonance: its frequency [Hz] only when found inside the grid, else None, with where the
/// band's largest value lies and, when not found, which edge it sits on.
py::dict resonance_dict(const experiments::Resonance& r) {
  py::dict d;
  d["found"] = r.found;
  d["frequency_Hz"] = r.found ? py::object(py::float_(r.largest_at_Hz)) : py::object(py::none());
  d["largest_at_Hz"] = r.any ? py::object(py::float_(r.largest_at_Hz)) : py::object(py::none());
  d["gain"] = r.any ? py::object(py::float_(r.gain)) : py::object(py::none());
  d["edge"] = r.found || !r.any ? py::object(py::none())
                                : py::object(py::str(experiments::to_string(r.edge)));
  return d;
}

}  // namespace

void bind_frequency(py::module_& m) {
  m.def(
      "_frequency",
      [](const LoadedScenario& loaded, const std::vector<std::string>& controllers, double f_min,
         double f_max, int points, const std::string& method, double amplitude_m, int threads) {
        experiments::FrequencySpec spec;
        spec.f_min_Hz = f_min;
        spec.f_max_Hz = f_max;
        spec.points = points;
        spec.amplitude_m = amplitude_m;
        spec.threads = threads;
        std::vector<io::Scenario> actives;
        // Both systems run whatever the scenario's `systems` (as experiments::frequency_plan).
        const LoadedScenario both = with_overrides(loaded, {{"systems", "both"}});
        try {
          spec.method = experiments::frequency_method_from(method);
          experiments::validate_frequency_spec(spec);
          if (controllers.empty()) actives.push_back(both.scenario);
          // The command line's checks of --controllers ("passive" is always drawn).
          for (const std::string& c :
               io::checked_controllers(controllers, io::PassiveInList::kDropped, "controllers")) {
            actives.push_back(with_overrides(both, {{"controller.type", c}}).scenario);
          }
        } catch (const experiments::FrequencyError& e) {
          throw py::value_error(e.what());
        } catch (const std::invalid_argument& e) {
          throw py::value_error(e.what());
        }
        const auto systems = experiments::frequency_systems(both.scenario, actives);
        experiments::FrequencyStudy study;
        {
          py::gil_scoped_release release;
          study = experiments::run_frequency_study(loaded.scenario.name, systems, spec);
        }
        py::dict curves;
        for (const auto& c : study.curves) {
          py::dict curve = curve_dict(c);
          const experiments::CurveResonances r = experiments::resonances_of(study, c);
          curve["body_resonance"] = resonance_dict(r.body);
          curve["wheel_hop"] = resonance_dict(r.wheel_hop);
          curves[py::str(c.system + "/" + c.method)] = curve;
        }
        py::dict out;
        out["frequency_Hz"] = array_of(study.frequency_Hz);
        out["curves"] = curves;
        out["notes"] = study.notes;
        out["split_Hz"] = study.split_Hz;
        return out;
      },
      py::arg("scenario"), py::arg("controllers"), py::arg("f_min"), py::arg("f_max"),
      py::arg("points"), py::arg("method"), py::arg("amplitude_m"), py::arg("threads"),
      R"doc(The curves of ``airsusp frequency`` (airsusp.frequency is the documented entry point).)doc");

  m.def(
      "_psd",
      [](const std::vector<double>& x, double sample_rate_Hz, std::size_t segment_samples) {
        metrics::PowerSpectrum p;
        try {
          p = metrics::welch_psd(x, sample_rate_Hz, segment_samples);
        } catch (const std::invalid_argument& e) {
          throw py::value_error(e.what());
        }
        py::dict out;
        out["frequency_Hz"] = array_of(p.frequency_Hz);
        out["density"] = array_of(p.density);
        out["segment_samples"] = p.segment_samples;
        out["segments"] = p.segments;
        return out;
      },
      py::arg("x"), py::arg("sample_rate_Hz"), py::arg("segment_samples") = 0,
      R"doc(Welch's PSD (airsusp.psd is the documented entry point).)doc");
}

}  // namespace airsusp::python
