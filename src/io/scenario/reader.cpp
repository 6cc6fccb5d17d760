#include "reader.hpp"

namespace airsusp::io::scenario_detail {

std::string scalar_text(const YAML::Node& node) {
  if (!node || node.IsNull()) return "nothing (an empty value)";
  return node.IsScalar() ? node.Scalar() : std::string("a ") + (node.IsMap() ? "mapping" : "list");
}

std::optional<bool> parse_bool(const std::string& s) {
  if (s == "true" || s == "True" || s == "TRUE" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "False" || s == "FALSE" || s == "no" || s == "off") return false;
  return std::nullopt;
}

void require_one_of(const Reader& reader, const std::string& path, const YAML::Node& node,
                    const std::vector<std::string>& options) {
  if (node.IsScalar() &&
      std::find(options.begin(), options.end(), node.Scalar()) != options.end()) {
    return;
  }
  const auto near = node.IsScalar() ? closest(node.Scalar(), options) : std::nullopt;
  reader.fail(path, node,
              fmt::format("value '{}' is not one of {}{}", scalar_text(node), join(options),
                          near ? fmt::format("; did you mean '{}'?", *near) : ""));
}

[[noreturn]] void unknown_key(Reader& reader, const std::string& path, const YAML::Node& key,
                              const std::vector<std::string>& known) {
  const auto near = closest(key.Scalar(), known);
  reader.fail(path, key,
              fmt::format("unknown key{}", near ? fmt::format("; did you mean '{}'?", *near)
                                                : "; known keys here: " + join(known)));
}

void reject_duplicate_keys(const Reader& reader, const YAML::Node& node, const std::string& path) {
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      reject_duplicate_keys(reader, node[i], fmt::format("{}[{}]", path, i));
    }
    return;
  }
  if (!node.IsMap()) return;
  std::map<std::string, YAML::Mark> seen;
  for (const auto& item : node) {
    if (!item.first.IsScalar()) continue;
    const std::string key = item.first.Scalar();
    const std::string child = path.empty() ? key : path + "." + key;
    const auto [it, fresh] = seen.emplace(key, item.first.Mark());
    if (!fresh) {
      reader.fail(child, item.first,
                  fmt::format("key given twice in one mapping (first at line {}); give each key "
                              "once",
                              it->second.line + 1));
    }
    reject_duplicate_keys(reader, item.second, child);
  }
}

std::filesystem::path resolve(const std::filesystem::path& base, const std::string& file) {
  const std::filesystem::path p(file);
  return p.is_absolute() ? p : base / p;
}

ProfileTable read_table(Reader& reader, const std::string& path, const std::filesystem::path& file,
                        const std::string& x, const std::string& y) {
  std::error_code ec;
  if (std::filesystem::exists(file, ec) && !std::filesystem::is_regular_file(file, ec)) {
    reader.fail_at(path, fmt::format("{} is not a regular file", file.string()));
  }
  try {
    return read_profile_csv(file, x, y);
  } catch (const std::exception& e) {
    reader.fail_at(path, e.what());
  }
}

}  // namespace airsusp::io::scenario_detail
