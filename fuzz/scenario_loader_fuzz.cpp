// libFuzzer target of the scenario loader: any input either loads or is refused with a
// ScenarioError; anything else (another exception, a crash, a sanitizer report) is a bug.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "airsusp/io/scenario_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    // Paths in the input resolve against a folder that does not exist.
    const auto scenario =
        airsusp::io::load_scenario_text(text, "fuzz.yaml", "/nonexistent-airsusp");
    if (scenario.name.empty()) std::abort();
  } catch (const airsusp::io::ScenarioError&) {
    // Refused with a message: fine.
  }
  return 0;
}
