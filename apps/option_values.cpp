#include "option_values.hpp"

#include <fmt/format.h>

#include <charconv>

#include "airsusp/io/number_text.hpp"
#include "airsusp/io/scenario_file.hpp"

namespace airsusp::cli {

namespace {

std::string with_unit(const std::string& range, const std::string& unit) {
  return unit.empty() ? range : range + " " + unit;
}

}  // namespace

std::uint64_t whole_value(const std::string& option, const std::string& text, std::uint64_t lo,
                          std::uint64_t hi, const std::string& unit) {
  const std::string range = with_unit(fmt::format("[{}, {}]", lo, hi), unit);
  const bool negative = text.size() > 1 && text[0] == '-';
  const char* first = text.data() + (!text.empty() && (text[0] == '+' || negative) ? 1 : 0);
  const char* last = text.data() + text.size();
  std::uint64_t v = 0;
  const auto [end, error] = std::from_chars(first, last, v);
  const bool digits = first != last && end == last && error != std::errc::invalid_argument;
  if (!digits) {
    throw io::ScenarioError(
        fmt::format("{}: value '{}' is not a whole number in {}", option, text, range));
  }
  if (error == std::errc::result_out_of_range || (negative && v != 0) || v < lo || v > hi) {
    throw io::ScenarioError(
        fmt::format("{}: value {} is out of range; accepted {}", option, text, range));
  }
  return v;
}

double number_value(const std::string& option, const std::string& text, double lo, double hi,
                    const std::string& accepted) {
  const std::optional<double> v = io::parse_number(text, io::Infinity::kRejected);
  if (!v) {
    throw io::ScenarioError(
        fmt::format("{}: value '{}' is not a finite number; accepted {}", option, text, accepted));
  }
  if (!(*v > lo && *v <= hi)) {
    throw io::ScenarioError(
        fmt::format("{}: value {} is out of range; accepted {}", option, text, accepted));
  }
  return *v;
}

}  // namespace airsusp::cli
