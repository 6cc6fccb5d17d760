#pragma once
/// The columns of a sweep's table.

#include <cstddef>

#include "airsusp/experiments/sweep_table.hpp"

namespace airsusp::experiments::sweep_detail {

/// The index of the `status` column in the rows of `plan`.
std::size_t status_column(const SweepPlan& plan);

}  // namespace airsusp::experiments::sweep_detail
