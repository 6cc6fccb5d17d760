#include "airsusp/io/csv_writer.hpp"

#include <algorithm>
#include <charconv>
#include <system_error>

#include "airsusp/io/atomic_file.hpp"

namespace airsusp::io {

namespace {

/// Appends `value` as printf's "%.10g" would print it (std::to_chars is specified so), with
/// −0 printed as 0 so that equal traces give equal files.
void append_value(std::string& out, double value) {
  char digits[32];
  const auto [end, error] = std::to_chars(
      digits, digits + sizeof digits, value == 0.0 ? 0.0 : value, std::chars_format::general, 10);
  // 10 significant digits, sign, point and a three-digit exponent fit in 32 characters.
  if (error == std::errc()) out.append(digits, end);
}

}  // namespace

std::string trace_to_csv(const sim::Trace& trace, const std::string& comment) {
  std::string out;
  const auto& names = trace.names();
  // About 12 characters per value; one allocation for the whole file in the common case.
  out.reserve(64 + comment.size() + 16 * names.size() * (trace.rows() + 1));
  for (std::size_t from = 0; from < comment.size();) {
    const std::size_t end = std::min(comment.find('\n', from), comment.size());
    out += "# ";
    out.append(comment, from, end - from);
    out += '\n';
    from = end + 1;
  }
  for (std::size_t c = 0; c < names.size(); ++c) {
    if (c != 0) out += ',';
    out += names[c];
  }
  out += '\n';
  for (std::size_t r = 0; r < trace.rows(); ++r) {
    for (std::size_t c = 0; c < names.size(); ++c) {
      if (c != 0) out += ',';
      append_value(out, trace.column(c)[r]);
    }
    out += '\n';
  }
  return out;
}

void write_trace_csv(const std::filesystem::path& path, const sim::Trace& trace,
                     const std::string& comment) {
  write_file_atomically(path, trace_to_csv(trace, comment));
}

}  // namespace airsusp::io
