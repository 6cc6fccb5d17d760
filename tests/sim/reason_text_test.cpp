// The reason a run gives for ending early is read by engineers: its numbers are finite and
// signed as the words say ("venting needs 703.6 g/s", not "-703.6"; never "nan").

#include <gtest/gtest.h>

#include <cctype>
#include <string>
#include <vector>

#include "airsusp/io/scenario_file.hpp"
#include "airsusp/sim/simulation.hpp"

namespace airsusp {
namespace {

sim::RunResult active_run(const std::vector<io::Override>& overrides) {
  const io::Scenario s = io::load_scenario_file(
      std::string(AIRSUSP_SOURCE_DIR) + "/scenarios/test2_bump_5cm.yaml", overrides);
  return sim::simulate(s.setup_for(sim::SuspensionSystem::kActive));
}

TEST(ReasonText, AVentingDemandIsSaidAsAPositiveFlowAndNeverNaN) {
  // A 1 g body: P0 − Patm is 1.3 Pa and the thesis law asks for a flow the valve cannot
  // give at once.
  const sim::RunResult r = active_run({{"vehicle.sprung_mass_kg", "1e-3"}});
  ASSERT_EQ(r.status, sim::RunStatus::kActuatorLimit) << r.reason;
  const auto at = r.reason.find("venting needs ");
  ASSERT_NE(at, std::string::npos) << r.reason;
  EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(r.reason[at + 14]))) << r.reason;
  EXPECT_EQ(r.reason.find("nan"), std::string::npos) << r.reason;
}

TEST(ReasonText, ACollapseOfATinySpringGivesItsTravelInSignificantDigits) {
  // V0 = 1e-9 m^3 on 0.0075 m^2 empties at a compression of 0.13 µm: "-0.0000 m" said nothing.
  const sim::RunResult r = active_run({{"air_spring.static_volume_m3", "1e-9"}});
  ASSERT_EQ(r.status, sim::RunStatus::kNonPhysicalState) << r.reason;
  EXPECT_EQ(r.reason.find("-0.0000 m"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("(V = 0 at travel -1.333e-07 m)"), std::string::npos) << r.reason;
}

}  // namespace
}  // namespace airsusp
