#pragma once
/// The building blocks of a scenario's schema: one key bound to a place in a target object
/// (Field), the range a number is accepted in, and mappings of keys (Section). The reader,
/// the writer and the checks all walk the same fields.

#include <functional>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace airsusp::io::scenario_detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------
// Accepted ranges and the fields of the schema.

struct Range {
  double lo = -kInf;
  double hi = kInf;
  bool lo_open = false;
  bool hi_open = false;

  bool contains(double v) const {
    const bool above = lo_open ? v > lo : v >= lo;
    const bool below = hi_open ? v < hi : v <= hi;
    return above && below;
  }
};

inline Range positive() { return {0.0, kInf, true, true}; }
inline Range non_negative() { return {0.0, kInf, false, true}; }
inline Range closed(double lo, double hi) { return {lo, hi, false, false}; }
inline Range open_closed(double lo, double hi) { return {lo, hi, true, false}; }
inline Range open(double lo, double hi) { return {lo, hi, true, true}; }

/// "[lo, hi] unit", "(0, inf) unit" or "any value, unit": an accepted range in messages and
/// comments.
std::string range_text(const Range& r, const std::string& unit);

enum class Kind { kNumber, kInteger, kBool, kText, kChoice };

/// One key of the schema, bound to a place in a target object T.
template <class T>
struct Field {
  std::string key;
  Kind kind = Kind::kNumber;
  std::string unit;  ///< unit of the value in the file
  std::string doc;
  Range range;
  std::vector<std::string> choices;
  std::function<double(const T&)> get_number;
  std::function<void(T&, double)> set_number;
  std::function<std::string(const T&)> get_text;
  std::function<void(T&, const std::string&)> set_text;
};

/// A field's name, kind, description and unit; the builders below add how it is read.
template <class T>
Field<T> field_of(std::string key, Kind kind, std::string doc, std::string unit = "") {
  Field<T> f;
  f.key = std::move(key);
  f.kind = kind;
  f.unit = std::move(unit);
  f.doc = std::move(doc);
  return f;
}

/// A number in the file; `scale` converts it to SI (1e5 for bar).
template <class T, class Access>
Field<T> number(std::string key, std::string unit, std::string doc, Range range, Access access,
                double scale = 1.0) {
  Field<T> f = field_of<T>(std::move(key), Kind::kNumber, std::move(doc), std::move(unit));
  f.range = range;
  f.get_number = [access, scale](const T& t) { return access(const_cast<T&>(t)) / scale; };
  f.set_number = [access, scale](T& t, double v) { access(t) = v * scale; };
  return f;
}

template <class T, class Access>
Field<T> integer(std::string key, std::string unit, std::string doc, Range range, Access access) {
  Field<T> f = field_of<T>(std::move(key), Kind::kInteger, std::move(doc), std::move(unit));
  f.range = range;
  f.get_number = [access](const T& t) { return static_cast<double>(access(const_cast<T&>(t))); };
  f.set_number = [access](T& t, double v) {
    auto& place = access(t);
    place = static_cast<std::remove_reference_t<decltype(place)>>(v);
  };
  return f;
}

template <class T, class Access>
Field<T> flag(std::string key, std::string doc, Access access) {
  Field<T> f = field_of<T>(std::move(key), Kind::kBool, std::move(doc));
  f.get_text = [access](const T& t) {
    return std::string(access(const_cast<T&>(t)) ? "true" : "false");
  };
  f.set_text = [access](T& t, const std::string& v) { access(t) = v == "true"; };
  return f;
}

template <class T, class Access>
Field<T> text(std::string key, std::string doc, Access access) {
  Field<T> f = field_of<T>(std::move(key), Kind::kText, std::move(doc));
  f.get_text = [access](const T& t) { return std::string(access(const_cast<T&>(t))); };
  f.set_text = [access](T& t, const std::string& v) { access(t) = v; };
  return f;
}

template <class T, class Get, class Set>
Field<T> choice(std::string key, std::string doc, std::vector<std::string> choices, Get get,
                Set set) {
  Field<T> f = field_of<T>(std::move(key), Kind::kChoice, std::move(doc));
  f.choices = std::move(choices);
  f.get_text = get;
  f.set_text = set;
  return f;
}

/// A mapping of fields and nested sections.
template <class T>
struct Section {
  std::string key;  ///< empty for the root
  std::string doc;
  std::vector<Field<T>> fields;
  std::vector<Section<T>> children;
};

/// "prefix.key", or "key" at the top level.
inline std::string child_path(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

}  // namespace airsusp::io::scenario_detail
