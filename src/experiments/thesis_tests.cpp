#include "airsusp/experiments/thesis_tests.hpp"

#include <memory>

namespace airsusp::experiments {

namespace {

std::shared_ptr<const physics::Road> bumps(std::vector<physics::CosineBump> list) {
  return std::make_shared<physics::CosineBumpRoad>(std::move(list));
}

ThesisTest make(std::string name, std::string description, double duration_s) {
  ThesisTest test;
  test.name = std::move(name);
  test.description = std::move(description);
  test.setup.name = test.name;
  test.setup.duration_s = duration_s;
  return test;
}

}  // namespace

std::vector<ThesisTest> thesis_tests() {
  std::vector<ThesisTest> tests;

  ThesisTest roll = make("test1_roll", "roll in a bend: -1920 N on the body from 1 s to 4 s", 6.0);
  roll.setup.body_force = physics::BodyForce({{1.0, 4.0, -1920.0}});
  tests.push_back(roll);

  ThesisTest bump5 = make("test2_bump_5cm", "single 5 cm cosine bump at 4 Hz from 0.5 s", 3.0);
  bump5.setup.road = bumps({{0.5, 0.025, 4.0}});
  tests.push_back(bump5);

  ThesisTest bump10 = make("test3a_bump_10cm", "single 10 cm bump, A = 0.0075 m2", 3.0);
  bump10.setup.road = bumps({{0.5, 0.05, 4.0}});
  bump10.expected_active = sim::RunStatus::kActuatorLimit;
  tests.push_back(bump10);

  ThesisTest big = bump10;
  big.name = big.setup.name = "test3a_bump_10cm_area_0.021";
  big.description = "single 10 cm bump, A = 0.021 m2, V0 = 0.0011 m3 as in Table 5.3";
  big.setup.active.spring.effective_area_m2 = 0.021;
  big.expected_active = sim::RunStatus::kNonPhysicalState;
  tests.push_back(big);

  ThesisTest scaled = big;
  scaled.name = scaled.setup.name = "test3a_bump_10cm_area_0.021_v0_scaled";
  scaled.description = "single 10 cm bump, A = 0.021 m2, V0 = 0.00308 m3 (static height kept)";
  scaled.setup.active.spring.static_volume_m3 = 0.0011 * 0.021 / 0.0075;
  scaled.expected_active = sim::RunStatus::kActuatorLimit;
  tests.push_back(scaled);

  ThesisTest rough = make("test3b_rough_road", "three 8 cm bumps at 4 Hz, one every 0.5 s", 5.0);
  rough.setup.road = bumps({{0.5, 0.04, 4.0}, {1.0, 0.04, 4.0}, {1.5, 0.04, 4.0}});
  rough.setup.active.spring.effective_area_m2 = 0.021;
  rough.setup.active.spring.static_volume_m3 = 0.0011 * 0.021 / 0.0075;
  tests.push_back(rough);

  return tests;
}

sim::RunSetup setup_for(const ThesisTest& test, sim::SuspensionSystem system) {
  sim::RunSetup setup = test.setup;
  setup.system = system;
  return setup;
}

}  // namespace airsusp::experiments
