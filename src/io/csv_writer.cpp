#include "airsusp/io/csv_writer.hpp"

#include <fmt/format.h>

#include <iterator>

#include "airsusp/io/atomic_file.hpp"

namespace airsusp::io {

std::string trace_to_csv(const sim::Trace& trace, const std::string& comment) {
  fmt::memory_buffer out;
  if (!comment.empty()) fmt::format_to(std::back_inserter(out), "# {}\n", comment);
  const auto& names = trace.names();
  for (std::size_t c = 0; c < names.size(); ++c) {
    fmt::format_to(std::back_inserter(out), "{}{}", c == 0 ? "" : ",", names[c]);
  }
  out.push_back('\n');
  for (std::size_t r = 0; r < trace.rows(); ++r) {
    for (std::size_t c = 0; c < names.size(); ++c) {
      const double value = trace.column(c)[r];
      // −0 and +0 print alike, so equal traces give equal files.
      fmt::format_to(std::back_inserter(out), "{}{:.10g}", c == 0 ? "" : ",",
                     value == 0.0 ? 0.0 : value);
    }
    out.push_back('\n');
  }
  return fmt::to_string(out);
}

void write_trace_csv(const std::filesystem::path& path, const sim::Trace& trace,
                     const std::string& comment) {
  write_file_atomically(path, trace_to_csv(trace, comment));
}

}  // namespace airsusp::io
