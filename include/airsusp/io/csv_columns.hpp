#pragma once
/// Columns of the CSV tables by name, numbered from 1 as gnuplot counts them: where a
/// figure's series finds its data.

#include <optional>
#include <string>
#include <vector>

#include "airsusp/sim/simulation.hpp"

namespace airsusp::io {

/// The column of `name` among `columns` (1 for the first), or nothing when it is not there.
std::optional<int> find_column(const std::vector<std::string>& columns, const std::string& name);

/// The column of `name` among `columns` (1 for the first). Throws std::out_of_range naming
/// the column and `table` (what the columns are of) when it is not there.
int column_of(const std::vector<std::string>& columns, const std::string& name,
              const std::string& table);

/// The column of `name` in the trace CSV of a run of `system` (sim::trace_columns).
/// Throws std::out_of_range naming the column and the system when it is not there.
int column_of(sim::SuspensionSystem system, const std::string& name);

}  // namespace airsusp::io
