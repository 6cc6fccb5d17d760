#pragma once
/// `airsusp sweep`: one scenario run over a grid of key values and, optionally, over random
/// samples of other keys; one row of inputs and figures of merit per run and system.
///
/// Runs are numbered 0 … run_count − 1. Run r is grid point g = r / samples and sample
/// s = r % samples: the samples of one grid point are neighbours. The grid is row-major in
/// the order the axes were given: the first `--vary` changes slowest, the last fastest.
/// Each sampled value depends only on (seed, sample index s, key): every grid point sees the
/// same samples (common random numbers), and a run's inputs depend on nothing but the plan
/// and its index, so any thread count, order or split into shards gives the same rows.
///
/// The table is CSV: a comment line "# airsusp sweep fingerprint=<16 hex> runs=<N>
/// range=<begin>:<end>", a header of column names, then the rows in run order. Numbers are
/// written in their shortest round-trip form, so the same plan writes the same bytes.
///
/// The pieces: the plan (sweep_plan.hpp), the table and its CSV (sweep_table.hpp), the run
/// (sweep_run.hpp) and the report (sweep_report.hpp).

#include "airsusp/experiments/sweep_plan.hpp"
#include "airsusp/experiments/sweep_report.hpp"
#include "airsusp/experiments/sweep_run.hpp"
#include "airsusp/experiments/sweep_table.hpp"
