// A driver for a fuzz target without libFuzzer (any compiler): runs every file given (or
// every file of a folder given) and a fixed number of deterministic mutations of each (byte
// flips, truncations, insertions, splices), so the suite exercises the target on malformed
// input on every build. AIRSUSP_FUZZ_TARGET names the target in the last line.
// Usage: airsusp_fuzz_<target>_replay [-mutations=N] FILE|FOLDER...

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

void run(const std::string& input) {
  LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(input.data()), input.size());
}

}  // namespace

int main(int argc, char** argv) {
  long mutations = 500;
  std::vector<std::string> inputs;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "-mutations=", 11) == 0) {
      mutations = std::strtol(argv[i] + 11, nullptr, 10);
      continue;
    }
    std::vector<std::filesystem::path> files;
    if (std::filesystem::is_directory(argv[i])) {
      for (const auto& entry : std::filesystem::directory_iterator(argv[i])) {
        if (entry.is_regular_file()) files.push_back(entry.path());
      }
      std::sort(files.begin(), files.end());  // the same mutations on every machine
    } else {
      files.emplace_back(argv[i]);
    }
    for (const auto& file : files) {
      std::ifstream in(file, std::ios::binary);
      if (!in) {
        std::fprintf(stderr, "cannot read %s\n", file.c_str());
        return 2;
      }
      std::stringstream s;
      s << in.rdbuf();
      inputs.push_back(s.str());
    }
  }
  if (inputs.empty()) {
    std::fprintf(stderr, "no inputs given\n");
    return 2;
  }
  const std::string alphabet =
      "{}[]:,-#'\"\n\r \t0123456789.eE+-=abcdefghijklmnopqrstuvwxyz_&*!|>%@";
  std::mt19937_64 random(20261214);
  long runs = 0;
  for (const std::string& original : inputs) {
    run(original);
    ++runs;
    for (long m = 0; m < mutations; ++m) {
      std::string input = original;
      const int edits = 1 + static_cast<int>(random() % 4);
      for (int e = 0; e < edits && !input.empty(); ++e) {
        const std::size_t at = random() % input.size();
        switch (random() % 4) {
          case 0:
            input[at] = alphabet[random() % alphabet.size()];
            break;
          case 1:
            input.resize(at);
            break;
          case 2:
            input.insert(at, 1, alphabet[random() % alphabet.size()]);
            break;
          default: {
            const std::string& other = inputs[random() % inputs.size()];
            if (!other.empty()) input.insert(at, other.substr(random() % other.size(), 40));
          }
        }
      }
      run(input);
      ++runs;
    }
  }
  std::printf("%ld inputs run through the %s fuzz target, no failure\n", runs,
              AIRSUSP_FUZZ_TARGET);
  return 0;
}
