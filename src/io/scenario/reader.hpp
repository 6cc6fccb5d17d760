#pragma once
/// Reading a scenario's YAML tree into targets through the schema's fields: each key checked
/// (number, range, whole number, true/false, one of a list) with a message that names where
/// it came from (file:line:column or the --set that gave it), the key path, the value and
/// what is accepted.

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "airsusp/io/number_text.hpp"
#include "airsusp/io/profile_csv.hpp"
#include "airsusp/io/scenario_file.hpp"
#include "field.hpp"
#include "suggestions.hpp"

namespace airsusp::io::scenario_detail {

/// Reads one YAML document into targets, remembering where each key came from.
class Reader {
 public:
  /// `prefix` goes before every key path in messages ("design." for the design model).
  Reader(std::string origin, std::map<std::string, std::string> overridden, std::string prefix = "")
      : origin_(std::move(origin)),
        overridden_(std::move(overridden)),
        prefix_(std::move(prefix)) {}

  std::string location(const std::string& path, const YAML::Node& node) const {
    for (std::string p = path;; p = p.substr(0, p.rfind('.'))) {
      const auto it = overridden_.find(p);
      if (it != overridden_.end()) return "--set " + it->second;
      if (p.find('.') == std::string::npos) break;
    }
    // A section that an override made (--set foo.bar=1 makes foo): that override.
    const auto below = overridden_.lower_bound(path + ".");
    if (below != overridden_.end() && below->first.rfind(path + ".", 0) == 0 &&
        node.Mark().line < 0) {
      return "--set " + below->second;
    }
    const YAML::Mark mark = node.Mark();
    if (mark.line < 0) return origin_;
    return fmt::format("{}:{}:{}", origin_, mark.line + 1, mark.column + 1);
  }

  [[noreturn]] void fail(const std::string& path, const YAML::Node& node,
                         const std::string& what) const {
    throw ScenarioError(fmt::format("{}: {}{}: {}", location(path, node), prefix_, path, what));
  }

  /// Remembers where a key was read, for checks that involve several keys.
  void seen(const std::string& path, const YAML::Node& node) { seen_[path] = location(path, node); }
  std::string where(const std::string& path) const {
    const auto it = seen_.find(path);
    return it == seen_.end() ? origin_ : it->second;
  }
  [[noreturn]] void fail_at(const std::string& path, const std::string& what) const {
    throw ScenarioError(fmt::format("{}: {}{}: {}", where(path), prefix_, path, what));
  }
  bool was_set(const std::string& path) const { return seen_.count(path) != 0; }
  const std::string& prefix() const { return prefix_; }

 private:
  std::string origin_;
  std::map<std::string, std::string> overridden_;
  std::string prefix_;
  std::map<std::string, std::string> seen_;
};

/// The value of a node as a message quotes it: its text, "a mapping", "a list" or
/// "nothing (an empty value)".
std::string scalar_text(const YAML::Node& node);

/// true / false in YAML's spellings (True, TRUE, yes, on; False, FALSE, no, off).
std::optional<bool> parse_bool(const std::string& s);

/// Refuses `node` at `path` unless it is one of `options`: "value 'V' is not one of a, b, c",
/// with the closest option when one is ("; did you mean 'b'?").
void require_one_of(const Reader& reader, const std::string& path, const YAML::Node& node,
                    const std::vector<std::string>& options);

/// Refuses an unknown key, suggesting the closest known one or listing them.
[[noreturn]] void unknown_key(Reader& reader, const std::string& path, const YAML::Node& key,
                              const std::vector<std::string>& known);

/// Refuses a key given twice in one mapping, anywhere in the tree: YAML leaves which copy
/// counts to the reader, and the plant and the design model would each read one.
void reject_duplicate_keys(const Reader& reader, const YAML::Node& node, const std::string& path);

/// `file` relative to `base` (the scenario's folder), unless it is absolute.
std::filesystem::path resolve(const std::filesystem::path& base, const std::string& file);

/// Columns `x` and `y` of the CSV `file` (profile_csv.hpp); its errors are refused at `path`.
ProfileTable read_table(Reader& reader, const std::string& path, const std::filesystem::path& file,
                        const std::string& x, const std::string& y);

/// Reads one key's value into `target`, refusing what the field does not accept.
template <class T>
void read_field(Reader& reader, const Field<T>& field, const YAML::Node& node,
                const std::string& path, T& target) {
  reader.seen(path, node);
  if (!node.IsScalar()) {
    reader.fail(path, node, fmt::format("expects a single value, not {}", scalar_text(node)));
  }
  const std::string value = node.Scalar();
  switch (field.kind) {
    case Kind::kNumber:
    case Kind::kInteger: {
      const std::string accepted = range_text(field.range, field.unit);
      const auto v = parse_number(value, Infinity::kAccepted);
      if (!v) {
        reader.fail(path, node,
                    fmt::format("value '{}' is not a number; accepted {}", value, accepted));
      }
      if (field.kind == Kind::kInteger && (std::isinf(*v) || std::floor(*v) != *v)) {
        reader.fail(path, node,
                    fmt::format("value {} is not a whole number; accepted {}", value, accepted));
      }
      if (!field.range.contains(*v)) {
        reader.fail(path, node,
                    fmt::format("value {} is out of range; accepted {}", value, accepted));
      }
      field.set_number(target, *v);
      break;
    }
    case Kind::kBool: {
      const auto v = parse_bool(value);
      if (!v) reader.fail(path, node, fmt::format("value '{}' is not true or false", value));
      field.set_text(target, *v ? "true" : "false");
      break;
    }
    case Kind::kChoice: {
      require_one_of(reader, path, node, field.choices);
      field.set_text(target, value);
      break;
    }
    case Kind::kText:
      field.set_text(target, value);
      break;
  }
}

/// Reads a mapping into fields of T; `extra` handles keys outside the schema (returns
/// false when it does not know the key either).
template <class T>
void read_section(Reader& reader, const Section<T>& section, const YAML::Node& node,
                  const std::string& prefix, T& target,
                  const std::function<bool(const std::string&, const YAML::Node&)>& extra = {},
                  const std::vector<std::string>& extra_keys = {}) {
  if (!node.IsMap()) {
    reader.fail(prefix.empty() ? "(top level)" : prefix, node,
                fmt::format("expects a mapping of keys, not {}",
                            node.IsScalar() ? "'" + node.Scalar() + "'" : scalar_text(node)));
  }
  std::vector<std::string> known;
  for (const auto& f : section.fields) known.push_back(f.key);
  for (const auto& c : section.children) known.push_back(c.key);
  known.insert(known.end(), extra_keys.begin(), extra_keys.end());
  for (const auto& item : node) {
    if (!item.first.IsScalar()) reader.fail(prefix, item.first, "a key must be a plain name");
    const std::string key = item.first.Scalar();
    const std::string path = child_path(prefix, key);
    const auto field = std::find_if(section.fields.begin(), section.fields.end(),
                                    [&](const Field<T>& f) { return f.key == key; });
    if (field != section.fields.end()) {
      read_field(reader, *field, item.second, path, target);
      continue;
    }
    const auto child = std::find_if(section.children.begin(), section.children.end(),
                                    [&](const Section<T>& c) { return c.key == key; });
    if (child != section.children.end()) {
      read_section(reader, *child, item.second, path, target);
      continue;
    }
    if (extra && extra(key, item.second)) continue;
    unknown_key(reader, path, item.first, known);
  }
}

}  // namespace airsusp::io::scenario_detail
