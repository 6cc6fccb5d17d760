#pragma once
/// Conversions between Python values and the data formats the engine reads and writes:
/// nested dicts to YAML text (for the scenario loader), summary JSON to Python objects.

#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "airsusp/io/scenario_file.hpp"

namespace airsusp::python {

/// YAML text (block style) of a nested structure of dicts, lists and tuples whose leaves are
/// str, bool, int, float (inf and nan too), None or os.PathLike; numpy scalars count as their
/// Python kind. Floats are written in the shortest form that reads back to the same double.
/// Throws pybind11::type_error naming the key path of a leaf of any other type.
std::string yaml_text_from_python(pybind11::handle value);

/// Overrides from Python: a mapping {"key.path": value} (each value written as YAML, as
/// above), a sequence of "key.path=value" strings (read as on the command line's --set), or
/// None for none.
std::vector<io::Override> overrides_from_python(pybind11::handle overrides);

/// The Python value of a JSON value: dict (ordered as the JSON), list, str, int, float, bool
/// or None.
pybind11::object python_from_json(const nlohmann::ordered_json& value);

/// The registry's controller names for a docstring: "a, b, c or d" (`last` "or"), each in
/// single quotes with `quoted`; `last` empty: "a, b, c, d".
std::string controller_names_text(bool quoted, const std::string& last);

}  // namespace airsusp::python
