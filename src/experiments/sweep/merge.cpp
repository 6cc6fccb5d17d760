// Joining the shards of a sweep: from one sweep, tiling its runs once each, each row's check
// and run order checked; the result has the bytes of the whole sweep run on one machine.
#include <fmt/format.h>

#include <algorithm>
#include <fstream>

#include "airsusp/experiments/sweep_table.hpp"
#include "csv_codec.hpp"

namespace airsusp::experiments {

using namespace sweep_detail;

namespace {

/// Checks that the pieces come from one sweep and tile its runs; returns their order.
std::vector<std::size_t> check_tiling(const std::vector<CsvHead>& heads,
                                      const std::vector<std::string>& names) {
  if (heads.empty()) throw SweepError("sweep-merge: no tables given");
  for (std::size_t i = 1; i < heads.size(); ++i) {
    if (heads[i].fingerprint != heads[0].fingerprint || heads[i].run_count != heads[0].run_count) {
      throw SweepError(fmt::format(
          "{}: from another sweep (fingerprint {}, {} runs) than {} (fingerprint {}, {} runs); "
          "merge the shards of one sweep only",
          names[i], heads[i].fingerprint, heads[i].run_count, names[0], heads[0].fingerprint,
          heads[0].run_count));
    }
    if (heads[i].header != heads[0].header) {
      throw SweepError(fmt::format("{}: its columns differ from those of {}", names[i], names[0]));
    }
  }
  std::vector<std::size_t> order(heads.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return heads[a].range.begin < heads[b].range.begin ||
           (heads[a].range.begin == heads[b].range.begin &&
            heads[a].range.end < heads[b].range.end);
  });
  std::uint64_t covered = 0;
  std::size_t last = order.size();  // the piece that covered up to `covered`
  for (std::size_t i : order) {
    const RunRange r = heads[i].range;
    if (r.size() == 0) continue;
    if (r.begin > covered) {
      throw SweepError(
          fmt::format("sweep-merge: {} of the {} are missing: no table given holds "
                      "them (a shard not run, or not given?)",
                      runs_text(covered, r.begin), heads[i].run_count));
    }
    if (r.begin < covered) {
      throw SweepError(fmt::format("sweep-merge: {} and {} both hold {}; give each shard once",
                                   names[last], names[i],
                                   runs_text(r.begin, std::min(covered, r.end))));
    }
    covered = r.end;
    last = i;
  }
  if (covered < heads[0].run_count) {
    throw SweepError(
        fmt::format("sweep-merge: {} of the {} are missing: no table given holds "
                    "them (a shard not run, or not given?)",
                    runs_text(covered, heads[0].run_count), heads[0].run_count));
  }
  return order;
}

}  // namespace

SweepTable merge_sweep_tables(const std::vector<SweepTable>& shards) {
  std::vector<CsvHead> heads;
  std::vector<std::string> names;
  for (std::size_t i = 0; i < shards.size(); ++i) {
    CsvHead h;
    h.fingerprint = shards[i].fingerprint;
    h.run_count = shards[i].run_count;
    h.range = shards[i].range;
    h.columns = shards[i].columns;
    h.header = sweep_csv_header(shards[i].columns);
    heads.push_back(std::move(h));
    names.push_back(
        fmt::format("table {} ({})", i, runs_text(shards[i].range.begin, shards[i].range.end)));
  }
  const auto order = check_tiling(heads, names);
  SweepTable merged;
  merged.fingerprint = heads[0].fingerprint;
  merged.run_count = heads[0].run_count;
  merged.range = {0, merged.run_count};
  merged.columns = heads[0].columns;
  for (std::size_t i : order) {
    RunSequence sequence(names[i], shards[i].range);
    std::size_t number = 0;
    for (const SweepRow& row : shards[i].rows) {
      const auto* system =
          row.values.size() > 1 ? std::get_if<std::string>(&row.values[1]) : nullptr;
      sequence.next(row.run, system != nullptr ? *system : std::string(), ++number);
      merged.rows.push_back(row);
    }
    sequence.finish();
  }
  return merged;
}

void merge_sweep_csv(const std::vector<std::filesystem::path>& inputs,
                     const std::filesystem::path& output) {
  std::vector<CsvHead> heads;
  std::vector<std::string> names;
  for (const auto& path : inputs) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw SweepError(fmt::format("{}: cannot read the table", path.string()));
    heads.push_back(read_head(in, path.string()));
    names.push_back(path.string());
  }
  const auto order = check_tiling(heads, names);
  SweepCsvWriter out(output, heads[0].fingerprint, heads[0].run_count, {0, heads[0].run_count},
                     heads[0].columns);
  for (std::size_t i : order) {
    std::ifstream in(inputs[i], std::ios::binary);
    (void)read_head(in, names[i]);
    RunSequence sequence(names[i], heads[i].range);
    std::string line;
    for (std::size_t number = 3; std::getline(in, line); ++number) {
      const std::vector<std::string> fields =
          row_fields(line, names[i], number, heads[i].columns.size());
      sequence.next(row_run(line, names[i], number), fields[1], number);
      out.write_line(line);
    }
    sequence.finish();
  }
  out.commit();
}

}  // namespace airsusp::experiments
