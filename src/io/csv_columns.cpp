#include "airsusp/io/csv_columns.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace airsusp::io {

std::optional<int> find_column(const std::vector<std::string>& columns, const std::string& name) {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<int>(i) + 1;
  }
  return std::nullopt;
}

int column_of(const std::vector<std::string>& columns, const std::string& name,
              const std::string& table) {
  if (const auto column = find_column(columns, name)) return *column;
  throw std::out_of_range(fmt::format("no column {} in {}", name, table));
}

int column_of(sim::SuspensionSystem system, const std::string& name) {
  return column_of(sim::trace_columns(system), name,
                   fmt::format("the trace of a {} run", sim::to_string(system)));
}

}  // namespace airsusp::io
