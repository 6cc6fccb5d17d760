// airsusp defaults: a complete, commented scenario on standard output.

#include <cstdio>
#include <string>

#include "airsusp/io/scenario_file.hpp"
#include "command.hpp"

namespace airsusp::cli {
namespace {

struct DefaultsOptions {
  std::string preset = "thesis";
};

class DefaultsCommand final : public Command {
 public:
  CLI::App* add_to(CLI::App& app) override {
    auto* defaults = app.add_subcommand(
        "defaults", "Print a complete, commented scenario with every key, default and unit");
    defaults
        ->add_option("--preset", options_.preset,
                     "thesis (the thesis' car and law) or realistic (a real valve, ECU, spring, "
                     "bump stops and the LQR)")
        ->capture_default_str();
    defaults->footer(
        "Examples:\n  airsusp defaults > my.yaml && airsusp run my.yaml\n"
        "  airsusp defaults --preset realistic > my.yaml   # the starting point for your own car");
    return defaults;
  }

  int run(const io::Provenance& /*provenance*/) override {
    std::fputs(io::default_scenario_yaml(options_.preset).c_str(), stdout);
    return 0;
  }

 private:
  DefaultsOptions options_;
};

}  // namespace

std::unique_ptr<Command> make_defaults_command() { return std::make_unique<DefaultsCommand>(); }

}  // namespace airsusp::cli
