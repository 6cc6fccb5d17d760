// airsusp check: scenario files validated, not run, and each car described at rest.

#include <fmt/format.h>

#include <cstdio>
#include <string>
#include <vector>

#include "airsusp/io/car_report.hpp"
#include "airsusp/io/scenario_file.hpp"
#include "command.hpp"
#include "errors.hpp"
#include "scenario_inputs.hpp"

namespace airsusp::cli {
namespace {

struct CheckOptions {
  std::vector<std::string> files;
  std::vector<std::string> sets;
  bool json = false;
};

class CheckCommand final : public Command {
 public:
  CLI::App* add_to(CLI::App& app) override {
    auto* check = app.add_subcommand(
        "check",
        "Validate scenario files without running them and describe each car at rest: static "
        "pressure and its margins, passive and linearised active modes, stroke, warnings");
    check->add_option("files", options_.files, "Scenario files (YAML)")->required();
    check->add_option("--set", options_.sets, "Override a key: key.path=value (repeatable)");
    check->add_flag("--json", options_.json,
                    "Print one JSON object a file (one line each) instead of the text");
    check->footer(
        "Examples:\n"
        "  airsusp check my.yaml --set solver.rel_tol=1e-6\n"
        "  airsusp check scenarios/test2_bump_5cm.yaml --set vehicle.sprung_mass_kg=450\n"
        "  airsusp check scenarios/test2_bump_5cm.yaml --set preset=realistic --json");
    return check;
  }

  /// Every file is checked; the status is 2 when any is bad.
  int run(const io::Provenance& /*provenance*/) override {
    const CheckOptions& o = options_;
    int status = 0;
    const auto overrides = parse_overrides(o.sets);
    for (const auto& file : o.files) {
      try {
        const auto s = io::load_scenario_file(file, overrides);
        const auto car = io::describe_car(s);
        if (o.json) {
          std::fputs(
              (io::car_json(car).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) +
               "\n")
                  .c_str(),
              stdout);
          continue;
        }
        fmt::print("{}: ok ({}, {} system{}, {} s)\n", file, s.name, s.systems.size(),
                   s.systems.size() == 1 ? "" : "s", s.setup.duration_s);
        std::fputs(io::car_text(car).c_str(), stdout);
      } catch (const io::ScenarioError& e) {
        print_error(e.what());
        status = kExitBadInput;
      }
    }
    return status;
  }

 private:
  CheckOptions options_;
};

}  // namespace

std::unique_ptr<Command> make_check_command() { return std::make_unique<CheckCommand>(); }

}  // namespace airsusp::cli
