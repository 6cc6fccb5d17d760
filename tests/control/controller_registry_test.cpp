// The controller registry (include/airsusp/control/controller_registry.hpp): a controller is
// its own code plus one registration line, and from then on every list has it (the scenario
// schema and `airsusp defaults`, the comparison's and the robustness study's defaults,
// controller_type_names()) and a scenario that names it loads and runs.

#include "airsusp/control/controller_registry.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "airsusp/control/controller_choice.hpp"
#include "airsusp/control/lqr.hpp"
#include "airsusp/control/skyhook.hpp"
#include "airsusp/experiments/compare.hpp"
#include "airsusp/experiments/valve_sizing.hpp"
#include "airsusp/experiments/robustness.hpp"
#include "airsusp/io/scenario_file.hpp"
#include "airsusp/sim/simulation.hpp"

namespace airsusp {
namespace {

using control::ControllerEntry;
using control::ParameterRange;

// ---------------------------------------------------------------------------------------
// A controller of the test's own: its parameter struct, its law and its entry.

/// u = −k x2 clipped to ±umax: a damper on the measured body velocity.
struct ProportionalParams {
  double gain_V_s_m = 0.0;  ///< k [V s/m]; 0: the valve stays shut
  double max_command_V = 5.0;
};

class ProportionalController final : public control::Controller {
 public:
  explicit ProportionalController(const ProportionalParams& params) : params_(params) {}
  std::string name() const override { return "test_proportional"; }
  void reset() override {}
  control::ControlDecision step(const control::Measurement& measured, double) override {
    const double wanted = -params_.gain_V_s_m * measured.x[physics::kBodyVelocity];
    control::ControlDecision d;
    d.command_V = control::clip_command(wanted, params_.max_command_V);
    d.saturated = d.command_V != wanted;
    return d;
  }

 private:
  ProportionalParams params_;
};

ControllerEntry proportional_entry() {
  using P = ProportionalParams;
  ControllerEntry e;
  e.name = "test_proportional";
  e.description = "u = -k x2, clipped (a test's own law)";
  e.defaults = P{};
  e.parameters = {
      control::parameter<P>("gain_V_s_m", "V s/m", "k of u = -k x2", ParameterRange::non_negative(),
                            &P::gain_V_s_m),
      control::parameter<P>("max_command_V", "V", "the command is clipped to +-this",
                            ParameterRange::positive(), &P::max_command_V),
  };
  e.make = [](const control::DesignModel&, const control::ControllerChoice& choice,
              const control::BacksteppingGains&,
              const control::RoadAdaptationParams&) -> std::unique_ptr<control::Controller> {
    return std::make_unique<ProportionalController>(choice.params<P>());
  };
  return e;
}

// The one line that adds it.
const bool kRegistered = (control::register_controller(proportional_entry()), true);

// ---------------------------------------------------------------------------------------

const char* kSampled =
    "name: own_law\nduration_s: 1.5\necu: {sampled: true}\ncontroller:\n  type: "
    "test_proportional\n";

io::Scenario load(const std::string& yaml, const std::vector<io::Override>& overrides = {}) {
  return io::load_scenario_text(yaml, "s.yaml", ".", overrides);
}

std::string error_of(const std::string& yaml, const std::vector<io::Override>& overrides = {}) {
  try {
    load(yaml, overrides);
  } catch (const io::ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

bool contains(const std::vector<std::string>& list, const std::string& item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

TEST(ControllerRegistry, AScenarioRunsARegisteredControllerWithItsOwnParameters) {
  ASSERT_TRUE(kRegistered);
  const io::Scenario shut = load(kSampled);
  EXPECT_EQ(shut.setup.controller.type, "test_proportional");
  const sim::RunResult closed = sim::simulate(shut.setup_for(sim::SuspensionSystem::kActive));
  ASSERT_EQ(closed.status, sim::RunStatus::kOk) << closed.reason;
  const std::vector<double>& shut_u = closed.trace.column("u_V");
  EXPECT_TRUE(std::all_of(shut_u.begin(), shut_u.end(), [](double u) { return u == 0.0; }));

  // Its key reaches its law: k = 20 V s/m acts on the bump, within its own limit of 2 V.
  const io::Scenario damped =
      load(std::string(kSampled) + "  test_proportional: {gain_V_s_m: 20, max_command_V: 2}\n");
  EXPECT_EQ(damped.setup.controller.params<ProportionalParams>("test_proportional").gain_V_s_m,
            20.0);
  const sim::RunResult run = sim::simulate(damped.setup_for(sim::SuspensionSystem::kActive));
  ASSERT_EQ(run.status, sim::RunStatus::kOk) << run.reason;
  const std::vector<double>& u = run.trace.column("u_V");
  const double peak = std::fabs(*std::max_element(
      u.begin(), u.end(), [](double a, double b) { return std::fabs(a) < std::fabs(b); }));
  EXPECT_GT(peak, 0.1);
  EXPECT_LE(peak, 2.0);
  // The design fingerprint covers the law's own section.
  EXPECT_NE(damped.setup.design_fingerprint, shut.setup.design_fingerprint);
  EXPECT_EQ(
      load(kSampled, {{"controller.skyhook.sky_damping_N_s_m", "1"}}).setup.design_fingerprint,
      shut.setup.design_fingerprint);
}

TEST(ControllerRegistry, ARegisteredControllersKeysAreCheckedAsEveryOther) {
  EXPECT_EQ(error_of(kSampled, {{"controller.test_proportional.gain_V_s_m", "-1"}}),
            "--set controller.test_proportional.gain_V_s_m=-1: "
            "controller.test_proportional.gain_V_s_m: value -1 is out of range; accepted "
            "[0, inf) V s/m");
  EXPECT_NE(error_of(std::string(kSampled) + "  test_proportional: {gain: 1}\n")
                .find("controller.test_proportional.gain: unknown key"),
            std::string::npos);
  // Not a law of continuous time: it needs the ECU.
  EXPECT_NE(error_of("name: t\ncontroller: {type: test_proportional}\n")
                .find("controller.type: value 'test_proportional' needs ecu.sampled: true"),
            std::string::npos);
}

TEST(ControllerRegistry, EveryControllerIsInEveryList) {
  ASSERT_TRUE(kRegistered);
  const std::vector<std::string>& names = control::controller_type_names();
  ASSERT_TRUE(contains(names, "test_proportional"));
  const std::vector<std::string> paths = io::scenario_key_paths();
  const std::string defaults = io::default_scenario_yaml();
  const std::string choices = fmt::format("one of {}", fmt::join(names, ", "));
  EXPECT_NE(defaults.find(choices + "\n"), std::string::npos) << choices;

  // The comparison's default controllers: every one, after the passive car.
  const std::vector<experiments::CompareRoad> roads =
      experiments::comparison_roads(experiments::CompareOptions{});
  const experiments::ComparePlan plan = experiments::compare_plan({roads.front()}, {});
  std::vector<std::string> expected = {"passive"};
  expected.insert(expected.end(), names.begin(), names.end());
  EXPECT_EQ(plan.controllers, expected);

  const std::vector<std::string> robustness = experiments::default_robustness_controllers();
  std::size_t i = 0;
  for (const ControllerEntry& entry : control::controller_entries()) {
    EXPECT_EQ(names.at(i++), entry.name);
    EXPECT_EQ(contains(robustness, entry.name), entry.bounded_command) << entry.name;
    EXPECT_EQ(contains(experiments::SizingOptions{}.controllers, entry.name), entry.bounded_command)
        << entry.name;
    if (entry.parameters.empty()) continue;
    EXPECT_NE(defaults.find(fmt::format("\n  {}:", entry.name)), std::string::npos) << entry.name;
    for (const control::ControllerParameter& p : entry.parameters) {
      EXPECT_TRUE(contains(paths, fmt::format("controller.{}.{}", entry.name, p.key)))
          << entry.name << "." << p.key;
    }
  }
}

TEST(ControllerRegistry, EachBuiltInControllerIsNamedAsItsEntry) {
  const io::Scenario s = load("name: t\npreset: realistic\n");
  const control::DesignModel design = sim::design_model_of(s.setup);
  for (const ControllerEntry& entry : control::controller_entries()) {
    control::ControllerChoice choice = s.setup.controller;
    choice.type = entry.name;
    EXPECT_EQ(control::make_controller(choice, design, s.setup.gains, s.setup.adaptation)->name(),
              entry.name);
  }
  EXPECT_THROW((void)control::controller_entry("nope"), std::invalid_argument);
}

TEST(ControllerRegistry, AChoiceHoldsEachControllersParametersByValue) {
  control::ControllerChoice a;
  // Unset: the struct's defaults.
  EXPECT_EQ(a.params<control::SkyhookParams>("skyhook").sky_damping_N_s_m,
            control::SkyhookParams{}.sky_damping_N_s_m);
  a.params<control::LqrParams>("lqr").max_command_V = 3.0;
  control::ControllerChoice b = a;
  b.params<control::LqrParams>("lqr").max_command_V = 4.0;
  EXPECT_EQ(a.params<control::LqrParams>("lqr").max_command_V, 3.0);
  EXPECT_EQ(b.params<control::LqrParams>("lqr").max_command_V, 4.0);
  EXPECT_THROW((void)a.params<control::LqrParams>("skyhook"), std::bad_any_cast);
  EXPECT_THROW((void)a.params_of("nope"), std::invalid_argument);
  // A key in bar holds Pa in the struct.
  const io::Scenario s =
      load("name: t\npreset: realistic\ncontroller: {skyhook: {pressure_margin_bar: 0.3}}\n");
  EXPECT_DOUBLE_EQ(s.setup.controller.params<control::SkyhookParams>("skyhook").pressure_margin_Pa,
                   0.3e5);
}

TEST(ControllerRegistry, RegistrationRefusesAnEntryItCannotList) {
  auto refused = [](ControllerEntry entry) {
    try {
      control::register_controller(std::move(entry));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(registered)");
  };
  EXPECT_NE(refused(proportional_entry()).find("'test_proportional' is registered already"),
            std::string::npos);
  ControllerEntry bad_name = proportional_entry();
  bad_name.name = "Test-Law";
  EXPECT_NE(refused(bad_name).find("not lower case letters"), std::string::npos);
  ControllerEntry no_factory = proportional_entry();
  no_factory.name = "test_no_factory";
  no_factory.make = nullptr;
  EXPECT_NE(refused(no_factory).find("has no factory"), std::string::npos);
  ControllerEntry twice = proportional_entry();
  twice.name = "test_twice";
  twice.parameters.push_back(twice.parameters.front());
  EXPECT_NE(refused(twice).find("lists parameter 'gain_V_s_m' twice"), std::string::npos);
  EXPECT_FALSE(contains(control::controller_type_names(), "test_twice"));
}

}  // namespace
}  // namespace airsusp
