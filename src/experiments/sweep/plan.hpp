#pragma once
/// Where a run sits in the plan: its grid point.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "airsusp/experiments/sweep_plan.hpp"

namespace airsusp::experiments::sweep_detail {

/// The grid point of a run, one value index per axis (row-major, the last axis fastest).
std::vector<std::size_t> grid_indices(const SweepPlan& plan, std::uint64_t run);

}  // namespace airsusp::experiments::sweep_detail
