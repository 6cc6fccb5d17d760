#include "python_values.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>

#include "airsusp/control/controller_registry.hpp"

namespace py = pybind11;

namespace airsusp::python {

namespace {

std::string child_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

/// The YAML scalar of a double that reads back to the same double.
std::string yaml_number(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  return fmt::format("{}", v);
}

/// numpy.bool_ and the numpy integer and floating types are not subclasses of Python's
/// bool and int; they are recognised by their dtype's kind.
char numpy_kind(py::handle value) {
  if (!py::hasattr(value, "dtype") || !py::hasattr(value, "item")) return '\0';
  if (py::len(value.attr("shape")) != 0) return '\0';  // arrays are not scalars
  const auto kind = value.attr("dtype").attr("kind").cast<std::string>();
  return kind.size() == 1 ? kind[0] : '\0';
}

YAML::Node node_from_python(py::handle value, const std::string& path) {
  if (value.is_none()) return YAML::Node(YAML::NodeType::Null);
  if (py::isinstance<py::bool_>(value)) {
    return YAML::Node(value.cast<bool>() ? "true" : "false");
  }
  if (py::isinstance<py::int_>(value)) return YAML::Node(py::str(value).cast<std::string>());
  if (py::isinstance<py::float_>(value)) return YAML::Node(yaml_number(value.cast<double>()));
  if (py::isinstance<py::str>(value)) return YAML::Node(value.cast<std::string>());
  if (py::isinstance<py::dict>(value) || py::hasattr(value, "keys")) {
    YAML::Node map(YAML::NodeType::Map);
    for (const auto key : value.attr("keys")()) {
      const auto name = py::str(key).cast<std::string>();
      map[name] = node_from_python(value[key], child_path(path, name));
    }
    return map;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    YAML::Node list(YAML::NodeType::Sequence);
    std::size_t index = 0;
    for (const auto item : value) {
      list.push_back(node_from_python(item, fmt::format("{}[{}]", path, index++)));
    }
    return list;
  }
  switch (numpy_kind(value)) {
    case 'b':
      return YAML::Node(value.attr("item")().cast<bool>() ? "true" : "false");
    case 'i':
    case 'u':
      return YAML::Node(py::str(value.attr("item")()).cast<std::string>());
    case 'f':
      return YAML::Node(yaml_number(value.attr("item")().cast<double>()));
    default:
      break;
  }
  if (py::hasattr(value, "tolist") && py::hasattr(value, "shape")) {
    return node_from_python(value.attr("tolist")(), path);  // a numpy array: as a list
  }
  if (py::hasattr(value, "__fspath__")) {
    return YAML::Node(py::module_::import("os").attr("fspath")(value).cast<std::string>());
  }
  throw py::type_error(
      fmt::format("{}: a scenario holds dicts, lists, str, bool, int, float and None, not {}",
                  path.empty() ? "(top level)" : path,
                  py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>()));
}

}  // namespace

std::string yaml_text_from_python(py::handle value) {
  YAML::Emitter out;
  out << node_from_python(value, "");
  if (!out.good()) throw std::runtime_error("cannot write YAML: " + out.GetLastError());
  return std::string(out.c_str()) + "\n";
}

std::vector<io::Override> overrides_from_python(py::handle overrides) {
  std::vector<io::Override> list;
  if (overrides.is_none()) return list;
  if (py::isinstance<py::str>(overrides)) {
    throw py::type_error(
        "overrides: expected a dict {'key.path': value} or a list of 'key.path=value' "
        "strings, not a str");
  }
  if (py::isinstance<py::dict>(overrides) || py::hasattr(overrides, "keys")) {
    for (const auto key : overrides.attr("keys")()) {
      const auto path = py::str(key).cast<std::string>();
      std::string value = yaml_text_from_python(overrides[key]);
      while (!value.empty() && value.back() == '\n') value.pop_back();
      list.push_back({path, value});
    }
    return list;
  }
  for (const auto item : overrides) {
    if (!py::isinstance<py::str>(item)) {
      throw py::type_error("overrides: each item of a list is a 'key.path=value' string");
    }
    list.push_back(io::parse_override(item.cast<std::string>()));
  }
  return list;
}

py::object python_from_json(const nlohmann::ordered_json& value) {
  using Type = nlohmann::ordered_json::value_t;
  switch (value.type()) {
    case Type::null:
      return py::none();
    case Type::boolean:
      return py::bool_(value.get<bool>());
    case Type::number_integer:
      return py::int_(value.get<long long>());
    case Type::number_unsigned:
      return py::int_(value.get<unsigned long long>());
    case Type::number_float:
      return py::float_(value.get<double>());
    case Type::string:
      return py::str(value.get_ref<const std::string&>());
    case Type::array: {
      py::list list;
      for (const auto& item : value) list.append(python_from_json(item));
      return list;
    }
    case Type::object: {
      py::dict dict;
      for (const auto& [key, item] : value.items()) dict[py::str(key)] = python_from_json(item);
      return dict;
    }
    default:
      break;
  }
  throw std::logic_error("python_from_json: a JSON value of no Python kind");
}

std::string controller_names_text(bool quoted, const std::string& last) {
  const std::vector<std::string>& names = control::controller_type_names();
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const bool final = i + 1 == names.size() && i > 0;
    if (i > 0) out += final && !last.empty() ? fmt::format(" {} ", last) : std::string(", ");
    out += quoted ? fmt::format("'{}'", names[i]) : names[i];
  }
  return out;
}

}  // namespace airsusp::python
