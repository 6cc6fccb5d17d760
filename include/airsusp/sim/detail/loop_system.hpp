#pragma once
/// A test and benchmark hook: the ODE system `simulate` integrates for a run set-up, to
/// probe its right-hand side and Jacobian at chosen states. Not part of the interface.

#include <memory>

#include "airsusp/sim/ode_system.hpp"
#include "airsusp/sim/simulation.hpp"

namespace airsusp::sim::detail {

/// What the run holds between integration segments, and which `simulate` sets itself.
struct LoopConditions {
  double held_command_V = 0.0;  ///< the sampled ECU's command [V] (before saturation, dead band)
  bool compressor_on = false;   ///< the reservoir's compressor runs
};

/// The system of `setup.system` as simulate builds it — active: (x1, x2, x3, x4, P, x̄3) with
/// the continuous law, or (x1, x2, x3, x4, P[, s, s']) sampled, and P_r last with a
/// reservoir; passive: (x1, x2, x3, x4) — with its road adaptation at rest, the inputs of
/// the segment from t = 0 on, and `conditions`. `setup` must outlive the result.
std::unique_ptr<OdeSystem> make_loop_system(const RunSetup& setup,
                                            const LoopConditions& conditions = {});

}  // namespace airsusp::sim::detail
