#pragma once
/// Time series as CSV: comment lines, a header of column names with units, one row a sample.

#include <filesystem>
#include <string>

#include "airsusp/sim/trace.hpp"

namespace airsusp::io {

/// The CSV text of a trace. Numbers use up to 10 significant digits, so the same trace
/// always gives the same bytes. Each line of `comment` ('\n' between lines) becomes a line
/// at the top, prefixed with "# ".
std::string trace_to_csv(const sim::Trace& trace, const std::string& comment);

/// Writes the CSV atomically (see atomic_file.hpp).
void write_trace_csv(const std::filesystem::path& path, const sim::Trace& trace,
                     const std::string& comment);

}  // namespace airsusp::io
