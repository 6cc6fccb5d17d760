// airsusp margins: the stability margins of a scenario's sampled loop.

#include <fmt/format.h>

#include <cstdio>
#include <string>
#include <vector>

#include "airsusp/io/margins_report.hpp"
#include "airsusp/io/scenario_file.hpp"
#include "command.hpp"
#include "errors.hpp"
#include "scenario_inputs.hpp"

namespace airsusp::cli {
namespace {

struct MarginsOptions {
  std::string file;
  std::vector<std::string> sets;
  bool json = false;
};

class MarginsCommand final : public Command {
 public:
  CLI::App* add_to(CLI::App& app) override {
    auto* margins = app.add_subcommand(
        "margins",
        "Stability margins of a scenario's sampled loop: closed-loop poles, gain, phase, delay "
        "and disk margins at the valve command");
    margins->add_option("file", options_.file, "Scenario file (YAML)")->required();
    margins->add_option("--set", options_.sets, "Override a key: key.path=value (repeatable)");
    margins->add_flag("--json", options_.json,
                      "Print JSON (margins, poles and the linearised blocks) instead of a table");
    margins->footer(
        "The loop is linearised about the plant's static point, once with the valve's charging "
        "slope and once\nwith its venting slope; the controller is the one designed from the "
        "design model.\n\n"
        "Examples:\n"
        "  airsusp margins scenarios/test2_bump_5cm.yaml --set preset=realistic\n"
        "  airsusp margins my.yaml --set ecu.delay_samples=2 --set vehicle.sprung_mass_kg=450\n"
        "  airsusp margins my.yaml --set preset=realistic --json > margins.json");
    return margins;
  }

  int run(const io::Provenance& /*provenance*/) override {
    const MarginsOptions& o = options_;
    const auto scenario = io::load_scenario_file(o.file, parse_overrides(o.sets));
    sim::RunSetup setup = scenario.setup_for(sim::SuspensionSystem::kActive);
    analysis::MarginsReport report;
    try {
      report = analysis::margins_report(setup);
    } catch (const analysis::LinearisationError& e) {
      print_error(fmt::format("{}: {}", o.file, e.what()));
      return kExitBadInput;
    }
    if (o.json) {
      std::fputs((io::margins_json(scenario, report)
                      .dump(2, ' ', false, nlohmann::json::error_handler_t::replace) +
                  "\n")
                     .c_str(),
                 stdout);
    } else {
      std::fputs(io::margins_text(scenario, report).c_str(), stdout);
    }
    return 0;
  }

 private:
  MarginsOptions options_;
};

}  // namespace

std::unique_ptr<Command> make_margins_command() { return std::make_unique<MarginsCommand>(); }

}  // namespace airsusp::cli
