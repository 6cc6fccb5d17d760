#pragma once
/// The small text pieces of a sweep's arguments and tables.

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace airsusp::experiments::sweep_detail {

/// `s` without leading and trailing blanks and tabs.
std::string trim(const std::string& s);

/// The parts of `s` between separators; a trailing separator gives an empty last part.
std::vector<std::string> split(const std::string& s, char separator);

/// A whole number of at most 18 digits, the whole text.
std::optional<std::uint64_t> parse_count(const std::string& s);

/// An axis value as the overrides and the table write it: a number shortest round-trip, a
/// text as it is.
std::string value_text(const std::variant<double, std::string>& v);

}  // namespace airsusp::experiments::sweep_detail
