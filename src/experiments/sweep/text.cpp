#include "text.hpp"

#include <sstream>

#include "airsusp/io/number_text.hpp"

namespace airsusp::experiments::sweep_detail {

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

std::vector<std::string> split(const std::string& s, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::stringstream stream(s);
  while (std::getline(stream, part, separator)) parts.push_back(part);
  if (!s.empty() && s.back() == separator) parts.emplace_back();
  return parts;
}

std::optional<std::uint64_t> parse_count(const std::string& s) {
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 18) {
    return std::nullopt;
  }
  return std::stoull(s);
}

std::string value_text(const std::variant<double, std::string>& v) {
  return std::holds_alternative<double>(v) ? io::number_text(std::get<double>(v))
                                           : std::get<std::string>(v);
}

}  // namespace airsusp::experiments::sweep_detail
