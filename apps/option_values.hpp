#pragma once
// Number options read from their text as typed, so that a bad one is refused naming the
// option, the value as given, the accepted range and the unit (CLI11 would wrap -1 into
// 18446744073709551615 for an unsigned option, read "" as 0 and "1e400" as inf, and say only
// "Could not convert").

#include <cstdint>
#include <string>

namespace airsusp::cli {

/// The whole number `text` is (digits with an optional '+'), in [lo, hi]; throws
/// io::ScenarioError "--seed: value -1 is out of range; accepted [0, 18446744073709551615]"
/// or "--points: value 1.5 is not a whole number in [2, 200] valve sizes".
std::uint64_t whole_value(const std::string& option, const std::string& text, std::uint64_t lo,
                          std::uint64_t hi, const std::string& unit = "");

/// The finite number `text` is (io::parse_number), in (lo, hi]; throws io::ScenarioError
/// naming the option, the text and `accepted` ("(0, 1e6] s").
double number_value(const std::string& option, const std::string& text, double lo, double hi,
                    const std::string& accepted);

}  // namespace airsusp::cli
