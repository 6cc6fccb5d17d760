// A sweep's table as CSV: the comment line, the header with the row check column last, each
// row's cells and check, read back and written atomically.
#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>

#include "airsusp/io/atomic_file.hpp"
#include "airsusp/io/fingerprint.hpp"
#include "airsusp/io/number_text.hpp"
#include "csv_codec.hpp"
#include "text.hpp"

namespace airsusp::experiments::sweep_detail {

namespace {

std::string quoted_if_needed(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  if (s.find_first_of(",\"") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    out += c;
    if (c == '"') out += '"';
  }
  return out + "\"";
}

std::string cell_text(const SweepValue& v) {
  if (std::holds_alternative<double>(v)) return io::number_text(std::get<double>(v));
  if (std::holds_alternative<std::string>(v)) return quoted_if_needed(std::get<std::string>(v));
  return "";
}

SweepValue parse_cell(const std::string& text) {
  if (text.empty()) return std::monostate{};
  if (const auto v = io::parse_number(text, io::Infinity::kRejected)) return *v;
  return text;
}

}  // namespace

std::optional<std::vector<std::string>> split_csv(const std::string& line) {
  std::vector<std::string> fields(1);
  bool in_quotes = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (in_quotes) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          fields.back() += '"';
          ++i;
        } else {
          in_quotes = false;
        }
      } else {
        fields.back() += c;
      }
    } else if (c == '"' && fields.back().empty()) {
      in_quotes = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  if (in_quotes) return std::nullopt;
  return fields;
}

CsvHead read_head(std::istream& in, const std::string& name) {
  std::string comment, header;
  if (!std::getline(in, comment) || comment.rfind(kCommentStart, 0) != 0) {
    throw SweepError(
        fmt::format("{}:1: not an airsusp sweep table: the first line is not "
                    "'{}fingerprint=... runs=... range=...'",
                    name, kCommentStart));
  }
  CsvHead head;
  std::map<std::string, std::string> fields;
  for (const std::string& item : split(comment.substr(std::strlen(kCommentStart)), ' ')) {
    const auto eq = item.find('=');
    if (eq != std::string::npos) fields[item.substr(0, eq)] = item.substr(eq + 1);
  }
  head.fingerprint = fields["fingerprint"];
  const auto runs = parse_count(fields["runs"]);
  const std::string range = fields["range"];
  const auto colon = range.find(':');
  const auto begin = parse_count(range.substr(0, colon));
  const auto end = colon == std::string::npos ? std::nullopt : parse_count(range.substr(colon + 1));
  const bool readable = head.fingerprint.size() == 16 && runs && begin && end;
  head.run_count = runs.value_or(0);
  head.range = {begin.value_or(0), end.value_or(0)};
  if (!readable || head.range.begin > head.range.end || head.range.end > head.run_count) {
    throw SweepError(
        fmt::format("{}:1: not an airsusp sweep table: cannot read fingerprint, "
                    "runs and range in '{}'",
                    name, comment));
  }
  if (!std::getline(in, header)) {
    throw SweepError(fmt::format("{}:2: the header of column names is missing", name));
  }
  head.header = header;
  head.columns = split(header, ',');
  if (head.columns.size() < 3 || head.columns[0] != "run" || head.columns[1] != "system") {
    throw SweepError(fmt::format("{}:2: the header does not start with run,system", name));
  }
  if (head.columns.back() != kCheckColumn) {
    throw SweepError(fmt::format(
        "{}:2: the header does not end with the row check column '{}' (a table of an older "
        "airsusp, or edited); run the sweep or shard again",
        name, kCheckColumn));
  }
  head.columns.pop_back();
  return head;
}

std::string_view checked_cells(const std::string& line, const std::string& name,
                               std::size_t number) {
  const std::size_t comma = line.rfind(',');
  const std::string_view cells =
      comma == std::string::npos ? std::string_view() : std::string_view(line).substr(0, comma);
  const std::string_view check = comma == std::string::npos
                                     ? std::string_view(line)
                                     : std::string_view(line).substr(comma + 1);
  if (comma == std::string::npos || check != sweep_row_check(cells)) {
    throw SweepError(fmt::format(
        "{}:{}: run {}'s row does not match its check: a value was edited or the row was "
        "damaged; run that shard again instead of editing its table",
        name, number, line.substr(0, line.find(','))));
  }
  return cells;
}

std::vector<std::string> row_fields(const std::string& line, const std::string& name,
                                    std::size_t number, std::size_t columns) {
  const auto fields = split_csv(std::string(checked_cells(line, name, number)));
  if (!fields || fields->size() != columns) {
    throw SweepError(fmt::format("{}:{}: the row does not have the {} columns of the header", name,
                                 number, columns + 1));
  }
  return *fields;
}

std::string runs_text(std::uint64_t begin, std::uint64_t end) {
  return end - begin == 1 ? fmt::format("run {}", begin)
                          : fmt::format("runs {} to {}", begin, end - 1);
}

std::uint64_t row_run(const std::string& line, const std::string& name, std::size_t number) {
  const auto run = parse_count(line.substr(0, line.find(',')));
  if (!run) {
    throw SweepError(fmt::format("{}:{}: the row does not start with a run index", name, number));
  }
  return *run;
}

}  // namespace airsusp::experiments::sweep_detail

namespace airsusp::experiments {

using namespace sweep_detail;

std::string sweep_csv_comment(const std::string& fingerprint, std::uint64_t run_count,
                              RunRange range) {
  return fmt::format("{}fingerprint={} runs={} range={}:{}", kCommentStart, fingerprint, run_count,
                     range.begin, range.end);
}

std::string sweep_csv_header(const std::vector<std::string>& columns) {
  std::string out;
  for (const auto& c : columns) out += (out.empty() ? "" : ",") + c;
  return out + "," + kCheckColumn;
}

std::string sweep_row_check(std::string_view cells) {
  io::Fnv1a h;
  h.field("airsusp sweep row v1");
  h.add(cells);
  return fmt::format("{:016x}", h.value());
}

std::string sweep_csv_line(const SweepRow& row) {
  std::string out = std::to_string(row.run);
  for (std::size_t i = 1; i < row.values.size(); ++i) {
    out += ',';
    out += cell_text(row.values[i]);
  }
  return out;
}

std::string sweep_table_csv(const SweepTable& table) {
  std::string out = sweep_csv_comment(table.fingerprint, table.run_count, table.range) + "\n" +
                    sweep_csv_header(table.columns) + "\n";
  for (const auto& row : table.rows) {
    const std::string cells = sweep_csv_line(row);
    out += cells + "," + sweep_row_check(cells) + "\n";
  }
  return out;
}

SweepTable read_sweep_csv(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SweepError(fmt::format("{}: cannot read the table", path.string()));
  const CsvHead head = read_head(in, path.string());
  SweepTable table;
  table.fingerprint = head.fingerprint;
  table.run_count = head.run_count;
  table.range = head.range;
  table.columns = head.columns;
  RunSequence sequence(path.string(), head.range);
  std::string line;
  for (std::size_t number = 3; std::getline(in, line); ++number) {
    const std::vector<std::string> fields =
        row_fields(line, path.string(), number, table.columns.size());
    SweepRow row;
    row.run = row_run(line, path.string(), number);
    sequence.next(row.run, fields[1], number);
    for (const auto& f : fields) row.values.push_back(parse_cell(f));
    table.rows.push_back(std::move(row));
  }
  sequence.finish();
  return table;
}

struct SweepCsvWriter::File {
  File(const std::filesystem::path& path, std::string fp)
      : file(path), fingerprint(std::move(fp)) {}
  io::TemporaryFile file;
  std::string fingerprint;
  bool committed = false;
  void line(const std::string& text) {
    file.write(text);
    file.write("\n");
  }
};

SweepCsvWriter::SweepCsvWriter(const std::filesystem::path& path, const std::string& fingerprint,
                               std::uint64_t run_count, RunRange range,
                               const std::vector<std::string>& columns)
    : file_(std::make_unique<File>(path, fingerprint)) {
  file_->line(sweep_csv_comment(fingerprint, run_count, range));
  file_->line(sweep_csv_header(columns));
}

// The temporary is removed by io::TemporaryFile when the table was not committed.
SweepCsvWriter::~SweepCsvWriter() = default;

void SweepCsvWriter::write(const SweepRow& row) {
  const std::string cells = sweep_csv_line(row);
  write_line(cells + "," + sweep_row_check(cells));
}

void SweepCsvWriter::write_line(const std::string& csv_line) {
  if (file_->committed) throw std::logic_error("SweepCsvWriter: written after commit");
  file_->line(csv_line);
}

void SweepCsvWriter::commit() {
  if (file_->committed) throw std::logic_error("SweepCsvWriter: committed twice");
  file_->committed = true;
  file_->file.commit();
}

}  // namespace airsusp::experiments
