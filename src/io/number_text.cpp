#include "airsusp/io/number_text.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <limits>

namespace airsusp::io {

std::optional<double> parse_number(const std::string& text, Infinity infinity) {
  if (infinity == Infinity::kAccepted &&
      (text == "inf" || text == ".inf" || text == "+inf" || text == "+.inf")) {
    return std::numeric_limits<double>::infinity();
  }
  // strtod takes hexadecimal and "nan"/"infinity" forms; a number here is a plain decimal.
  if (text.empty() || text.find_first_of("xXnNiI") != std::string::npos) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::string number_text(double value) { return fmt::format("{}", value); }

}  // namespace airsusp::io
