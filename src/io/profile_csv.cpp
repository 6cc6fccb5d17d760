#include "airsusp/io/profile_csv.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <charconv>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <stdexcept>
#include <string_view>
#include <system_error>

namespace airsusp::io {
namespace {

std::string_view trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t");
  return text.substr(first, last - first + 1);
}

std::vector<std::string_view> split_cells(std::string_view line) {
  std::vector<std::string_view> cells;
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = line.find(',', begin);
    cells.push_back(
        trim(line.substr(begin, comma == std::string_view::npos ? line.npos : comma - begin)));
    if (comma == std::string_view::npos) break;
    begin = comma + 1;
  }
  return cells;
}

/// A reader that knows where it is, for the messages.
class CsvReader {
 public:
  explicit CsvReader(const std::filesystem::path& path) : name_(path.string()) {}

  [[noreturn]] void fail(std::size_t line, const std::string& what) const {
    throw std::runtime_error(fmt::format("{}:{}: {}", name_, line, what));
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(fmt::format("{}: {}", name_, what));
  }

  /// The number in `cell` of column `column` at `line`.
  double number(std::string_view cell, const std::string& column, std::size_t line) const {
    if (cell.empty()) fail(line, fmt::format("column '{}': empty cell, expected a number", column));
    double value = 0.0;
    const char* end = cell.data() + cell.size();
    // from_chars rejects a leading '+', which people write; accept it.
    const char* begin = cell.front() == '+' && cell.size() > 1 ? cell.data() + 1 : cell.data();
    const auto [ptr, error] = std::from_chars(begin, end, value);
    if (error == std::errc::result_out_of_range) {
      fail(line, fmt::format("column '{}': '{}' is out of the range of a double", column, cell));
    }
    if (error != std::errc() || ptr != end) {
      fail(line, fmt::format("column '{}': '{}' is not a number", column, cell));
    }
    if (!std::isfinite(value)) {
      fail(line, fmt::format("column '{}': '{}' is not finite", column, cell));
    }
    return value;
  }

 private:
  std::string name_;
};

bool is_ignored(std::string_view line) {
  const std::string_view content = trim(line);
  return content.empty() || content.front() == '#';
}

}  // namespace

ProfileTable read_profile_csv(const std::filesystem::path& path, const std::string& x_column,
                              const std::string& y_column) {
  const CsvReader reader(path);
  std::error_code status_error;
  const auto status = std::filesystem::status(path, status_error);
  if (!std::filesystem::exists(status)) reader.fail("cannot open: no such file");
  if (!std::filesystem::is_regular_file(status)) reader.fail("cannot open: not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) reader.fail("cannot open for reading");

  std::string text;
  std::size_t line_number = 0;
  auto next_line = [&]() -> bool {
    while (std::getline(in, text)) {
      ++line_number;
      if (!text.empty() && text.back() == '\r') text.pop_back();
      if (!is_ignored(text)) return true;
    }
    if (in.bad()) reader.fail(line_number, "read error");
    return false;
  };

  if (!next_line()) reader.fail("no header line (the file is empty or holds only comments)");
  const std::size_t header_line = line_number;
  const std::vector<std::string_view> header_views = split_cells(text);
  const std::vector<std::string> header(header_views.begin(), header_views.end());
  auto find_column = [&](const std::string& name) {
    std::size_t found = header.size();
    for (std::size_t c = 0; c < header.size(); ++c) {
      if (header[c] != name) continue;
      if (found != header.size()) {
        reader.fail(header_line, fmt::format("column '{}' appears twice (columns {} and {})", name,
                                             found + 1, c + 1));
      }
      found = c;
    }
    if (found == header.size()) {
      reader.fail(header_line, fmt::format("column '{}' not found; columns present: {}", name,
                                           fmt::join(header, ", ")));
    }
    return found;
  };
  const std::size_t x_index = find_column(x_column);
  const std::size_t y_index = find_column(y_column);

  ProfileTable table;
  std::size_t previous_line = 0;
  std::string previous_x_text;
  while (next_line()) {
    const std::vector<std::string_view> cells = split_cells(text);
    if (cells.size() != header.size()) {
      reader.fail(line_number, fmt::format("{} cells, but the header (line {}) names {} columns",
                                           cells.size(), header_line, header.size()));
    }
    const double x = reader.number(cells[x_index], x_column, line_number);
    const double y = reader.number(cells[y_index], y_column, line_number);
    if (!table.x.empty() && !(x > table.x.back())) {
      reader.fail(
          line_number,
          fmt::format("{0} {1} at line {2} is not after {3} at line {4} (column '{0}' "
                      "must be strictly increasing)",
                      x_column, cells[x_index], line_number, previous_x_text, previous_line));
    }
    table.x.push_back(x);
    table.y.push_back(y);
    previous_line = line_number;
    previous_x_text = std::string(cells[x_index]);
  }
  if (table.x.size() < 2) {
    reader.fail(line_number, fmt::format("{} data row(s) of '{}' and '{}'; at least 2 are needed",
                                         table.x.size(), x_column, y_column));
  }
  return table;
}

}  // namespace airsusp::io
