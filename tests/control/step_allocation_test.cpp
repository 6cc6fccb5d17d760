// Every sampled controller of control::make_controller (backstepping, limited_backstepping,
// skyhook, lqr) allocates nothing in step(): shown with a counting global allocator, on the
// measured states of a test-2 run, for the thesis' and the realistic plant, with and
// without a measured supply pressure.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "../support/counting_allocator.hpp"
#include "airsusp/control/controller_choice.hpp"
#include "airsusp/control/controller_registry.hpp"
#include "airsusp/experiments/thesis_tests.hpp"
#include "airsusp/io/scenario_file.hpp"
#include "airsusp/sim/simulation.hpp"

namespace airsusp {
namespace {

std::string test2_text() {
  for (const auto& t : experiments::thesis_scenario_texts()) {
    if (std::string(t.file_name) == "test2_bump_5cm.yaml") return t.text;
  }
  return "";
}

/// The states (x1..x4, P) of a run at its 1 kHz output samples: what an ECU would measure.
std::vector<physics::ActiveState> trace_states(const sim::RunResult& run) {
  const auto& columns = run.trace;
  const char* names[5] = {"body_m", "body_vel_m_s", "wheel_m", "wheel_vel_m_s", "pressure_Pa_abs"};
  std::vector<physics::ActiveState> states(columns.rows());
  for (std::size_t c = 0; c < 5; ++c) {
    const auto& column = columns.column(names[c]);
    for (std::size_t k = 0; k < states.size(); ++k) states[k][c] = column[k];
  }
  return states;
}

TEST(ControllerStep, NoControllerAllocatesInStep) {
  for (const char* preset : {"thesis", "realistic"}) {
    // The thesis preset runs its law in continuous time, the realistic one the LQR at 1 kHz.
    const io::Scenario s =
        io::load_scenario_text(test2_text(), "test2", ".", {{"preset", preset}});
    const sim::RunResult run = sim::simulate(s.setup_for(sim::SuspensionSystem::kActive));
    const std::vector<physics::ActiveState> states = trace_states(run);
    ASSERT_GT(states.size(), 2000u) << preset << ": " << run.reason;
    for (const std::string& type : control::controller_type_names()) {
      control::ControllerChoice choice = s.setup.controller;
      choice.type = type;
      const double rate = s.setup.ecu.sample_rate_Hz;
      // The design as loaded, and one that assumes two samples of delay (the LQR's
      // predictor then runs through its memory of past flows).
      control::DesignModel delayed = sim::design_model_of(s.setup);
      delayed.delay_samples = 2;
      for (const control::DesignModel& design : {sim::design_model_of(s.setup), delayed}) {
        const std::unique_ptr<control::Controller> controller =
            control::make_controller(choice, design, s.setup.gains, s.setup.adaptation);
        for (bool supply_measured : {false, true}) {
          controller->reset();
          double sum = 0.0;
          const long before = g_allocations.load();
          for (std::size_t k = 0; k < states.size(); ++k) {
            control::Measurement m{static_cast<double>(k) / rate, states[k]};
            if (supply_measured) m.supply_pressure_Pa = 9.5e5 - 10.0 * static_cast<double>(k);
            const control::ControlDecision d = controller->step(m, 1.0 / rate);
            sum += std::isfinite(d.command_V) ? d.command_V : 0.0;
          }
          EXPECT_EQ(g_allocations.load(), before)
              << preset << ", " << type << ", supply measured " << supply_measured;
          EXPECT_TRUE(std::isfinite(sum));
          EXPECT_NE(sum, 0.0);  // the law acted on the bump
        }
      }
    }
  }
}

// Found by AddressSanitizer: the counting allocator replaced only operator new(size_t) and
// its deletes, so under ASan a `new (std::nothrow)` (the dense LU solver's) went to ASan's own
// operator new, uncounted, and was freed by the replaced delete: an alloc-dealloc mismatch
// that aborted the run. Every form of new is counted and pairs with its delete.
void* volatile kept = nullptr;  // so that no new-delete pair below is optimised away

TEST(CountingAllocator, CountsEveryFormOfNewAndPairsItWithItsDelete) {
  const long before = g_allocations.load();
  int* one = new (std::nothrow) int(1);
  kept = one;
  delete one;
  int* three = new int[3];
  kept = three;
  delete[] three;
  int* more = new (std::nothrow) int[3];
  kept = more;
  delete[] more;
  struct alignas(64) Wide {
    double lanes[8];
  };
  Wide* wide = new Wide;
  kept = wide;
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(wide) % 64, 0u);
  delete wide;
  Wide* wide_nothrow = new (std::nothrow) Wide;
  kept = wide_nothrow;
  delete wide_nothrow;
  EXPECT_EQ(g_allocations.load() - before, 5);
}

}  // namespace
}  // namespace airsusp
