// Fuzz target of sweep tables, the input of `sweep-merge`: the input is one to four shard
// tables separated by lines "--8<--". Each is read by experiments::read_sweep_csv, the
// tables read are joined by merge_sweep_tables (the Python module's merge), the files by
// merge_sweep_csv (the command line's), and a merged table is read back by
// write_sweep_report as `sweep-merge` does. Any input either merges or is refused with a
// SweepError; anything else (another exception, a crash, a sanitizer report, a hang) is a
// bug.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "airsusp/experiments/sweep.hpp"
#include "fuzz_scratch.hpp"

namespace {

constexpr std::size_t kMaxShards = 4;

std::vector<std::string> shards_of(const std::string& text) {
  std::vector<std::string> shards(1);
  std::size_t begin = 0;
  while (begin <= text.size()) {
    auto end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(begin, end - begin);
    if (line == "--8<--" && shards.size() < kMaxShards) {
      shards.emplace_back();
    } else {
      shards.back() += line;
      if (end < text.size()) shards.back() += '\n';
    }
    begin = end + 1;
  }
  return shards;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace ex = airsusp::experiments;
  const auto shards = shards_of(airsusp::fuzz::as_text(data, size));
  std::vector<std::filesystem::path> files;
  std::vector<ex::SweepTable> tables;
  for (std::size_t i = 0; i < shards.size(); ++i) {
    files.push_back(
        airsusp::fuzz::write_scratch("shard" + std::to_string(i) + ".csv", shards[i]));
    try {
      tables.push_back(ex::read_sweep_csv(files.back()));
    } catch (const ex::SweepError&) {
      // Refused with a message: fine.
    }
  }
  if (tables.size() == files.size()) {
    try {
      const ex::SweepTable merged = ex::merge_sweep_tables(tables);
      (void)ex::sweep_table_csv(merged);
    } catch (const ex::SweepError&) {
    }
  }
  const std::filesystem::path out = airsusp::fuzz::scratch_folder() / "merged";
  std::error_code ec;
  std::filesystem::remove_all(out, ec);
  std::filesystem::create_directories(out);
  try {
    ex::merge_sweep_csv(files, out / "sweep.csv");
    (void)ex::write_sweep_report(out, false);
  } catch (const ex::SweepError&) {
  }
  return 0;
}
