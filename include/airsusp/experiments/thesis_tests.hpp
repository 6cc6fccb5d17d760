#pragma once
/// The tests of the thesis' chapter 5 (SPEC §3), each run active and passive.

#include <string>
#include <vector>

#include "airsusp/sim/simulation.hpp"

namespace airsusp::experiments {

/// One test of the thesis: a set-up shared by the active and the passive run, and the end
/// each run is expected to reach (a diagnosed limit is an expected end for some).
struct ThesisTest {
  std::string name;         ///< e.g. "test2_bump_5cm"
  std::string description;  ///< one line for tables
  sim::RunSetup setup;      ///< `system` is set per run
  sim::RunStatus expected_active = sim::RunStatus::kOk;
  sim::RunStatus expected_passive = sim::RunStatus::kOk;
};

/// Tests 1, 2, 3a (A = 0.0075 m², A = 0.021 m², A = 0.021 m² with V0 scaled) and 3b.
std::vector<ThesisTest> thesis_tests();

/// The set-up of one test for one system.
sim::RunSetup setup_for(const ThesisTest& test, sim::SuspensionSystem system);

}  // namespace airsusp::experiments
