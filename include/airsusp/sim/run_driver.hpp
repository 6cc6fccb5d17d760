#pragma once
/// The driver of a run, knowing nothing of suspensions: it integrates a closed loop in
/// segments between the inputs' breakpoints, the blocks' deadlines and their discrete
/// samples, restarts across each discontinuity (SPEC §5), hands the blocks their roots and
/// the observers a fixed output grid and the events, and keeps the run's budget.

#include <span>
#include <string>
#include <vector>

#include "airsusp/sim/closed_loop.hpp"
#include "airsusp/sim/integrator.hpp"
#include "airsusp/sim/observer.hpp"

namespace airsusp::sim {

struct DriveSettings {
  double duration_s = 3.0;
  double sample_rate_Hz = 1000.0;  ///< the output grid
  long max_steps = 2'000'000;      ///< over the whole run
  double max_wall_time_s = 60.0;   ///< backstop on the whole run
};

/// How a run ended.
struct DriveOutcome {
  RunStatus status = RunStatus::kOk;
  std::string reason;               ///< empty when ok
  double t_end_s = 0.0;             ///< time reached
  std::vector<double> final_state;  ///< the loop's state at t_end
  IntegratorStats solver_stats;
  double wall_time_s = 0.0;
};

/// Runs `loop` from its initial state with `integrator` (built on the same loop). Never
/// throws on a physical limit or a numerical failure: the outcome says what happened.
DriveOutcome drive(ClosedLoop& loop, Integrator& integrator, const DriveSettings& settings,
                   std::span<RunObserver* const> observers);

}  // namespace airsusp::sim
