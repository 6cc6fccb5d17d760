"""Studies of many runs: sweeps (a grid of key values and random samples, shardable over any
executor), robustness (controllers on perturbed plants) and comparisons against the passive
car, each as its command does them."""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping
from typing import Any, Optional, Sequence, Union

from . import _core
from ._common import Overrides, ScenarioSource, _lists_controllers, _out_folder, _whole, load_scenario
from ._core import Scenario

# ---------------------------------------------------------------------------------------
# Sweeps.

SweepTable = _core.SweepTable
merge_sweep_tables = _core.merge_sweep_tables


def _axis_text(key: str, values: Any) -> str:
    if isinstance(values, str):
        return f"{key}={values}"
    texts = []
    for v in values:
        if isinstance(v, bool):
            texts.append("true" if v else "false")
        elif isinstance(v, float):
            texts.append(repr(v))  # shortest text that reads back to the same double
        else:
            texts.append(str(v))
    return f"{key}={','.join(texts)}"


def _value_text(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)  # shortest text that reads back to the same double
    return str(v)


def _case_list(cases: Any) -> list[str]:
    """{"name": {"key.path": value, ...}} or ["name:key.path=value,...", ...] as --case texts."""
    if cases is None:
        return []
    if isinstance(cases, str):
        return [cases]
    if isinstance(cases, Mapping):
        texts = []
        for name, sets in cases.items():
            if isinstance(sets, Mapping):
                body = ",".join(f"{k}={_value_text(v)}" for k, v in sets.items())
            elif isinstance(sets, (list, tuple)) and all(isinstance(x, str) for x in sets):
                body = ",".join(sets)
            else:
                raise ValueError(
                    f"cases[{name!r}]: expected a mapping {{'key.path': value}} or a list of "
                    f"'key.path=value' strings, not {type(sets).__name__}"
                )
            texts.append(f"{name}:{body}")
        return texts
    return [str(c) for c in cases]


def _spec_list(items: Any, what: str) -> list[str]:
    if items is None:
        return []
    if isinstance(items, str):
        return [items]
    if isinstance(items, Mapping):
        if what == "vary":
            return [_axis_text(str(k), v) for k, v in items.items()]
        return [f"{k}={v}" for k, v in items.items()]
    return [str(i) for i in items]


def _at_least(option: str, value: Any, lo: int, hi: Optional[int] = None) -> int:
    """A whole-number argument in [lo, hi] (hi None: no upper bound), else ValueError."""
    accepted = f"[{lo}, {'inf' if hi is None else hi}]"
    n = _whole(option, value, accepted)
    if n < lo or (hi is not None and n > hi):
        raise ValueError(f"{option}: value {value} is out of range; accepted {accepted}")
    return n


def _sweep_shard(spec: dict, index: int, count: int, threads: int) -> SweepTable:
    """Runs shard `index` of `count` of a sweep spec: what an executor's worker runs."""
    runs = _core._sweep_plan(spec)["run_count"]
    shard = _core.shard_range(runs, index, count)
    return _core._sweep_range(spec, shard.begin, shard.end, threads)


class SweepResult:
    """The table of a sweep: one row per system of each run, in run order.

    ``result["a_w_m_s2"]``-style access gives a column as a numpy array (float64 with NaN
    for empty cells, or an object array for text columns such as ``system`` and
    ``status``); ``csv()`` is the text ``airsusp sweep`` writes as sweep.csv (same bytes);
    ``table`` is the SweepTable itself.
    """

    def __init__(self, table: SweepTable):
        self.table = table
        self.columns: list[str] = list(table.columns)
        self.fingerprint: str = table.fingerprint
        self.run_count: int = table.run_count
        self._rows = table.rows

    def __len__(self) -> int:
        return len(self._rows)

    def __getitem__(self, column: str) -> Any:
        import numpy as np

        try:
            i = self.columns.index(column)
        except ValueError:
            raise KeyError(f"{column!r} is not a column; columns: {', '.join(self.columns)}")
        cells = [row[i] for row in self._rows]
        if all(c is None or isinstance(c, float) for c in cells):
            return np.array([np.nan if c is None else c for c in cells], dtype=np.float64)
        return np.array(cells, dtype=object)

    def rows(self) -> list[list[Any]]:
        """Every row as a list aligned with ``columns``."""
        return list(self._rows)

    def csv(self) -> str:
        """The table as CSV text, byte for byte what ``airsusp sweep`` writes."""
        return self.table.csv()

    def __repr__(self) -> str:
        return (
            f"SweepResult({self.run_count} runs, {len(self._rows)} rows, "
            f"fingerprint {self.fingerprint})"
        )


def sweep(
    scenario: ScenarioSource,
    vary: Any = None,
    *,
    distributions: Any = None,
    cases: Any = None,
    samples: int = 1,
    seed: int = 1,
    overrides: Overrides = None,
    threads: int = 0,
    executor: Any = None,
    shards: Optional[int] = None,
    max_runs: int = 1_000_000,
) -> SweepResult:
    """Runs a scenario over a grid of key values and random samples, as ``airsusp sweep``.

    Args:
        scenario: a path, YAML text, a dict or a Scenario (as ``load_scenario``).
        vary: the grid: {"key.path": [values]} or {"key.path": "START:STOP:N[:log]"}, or
            the command line's strings ["key.path=a,b,c", "key.path=START:STOP:N"]. The
            first key changes slowest.
        distributions: {"key.path": "normal(mu,sigma)" | "uniform(a,b)"} or
            ["key.path=normal(mu,sigma)", ...]: keys drawn per sample.
        cases: named sets of overrides, together one axis "case" that varies slowest:
            {"heavy": {"vehicle.sprung_mass_kg": 450, "ecu.delay_samples": 1}, ...} or the
            command line's ["heavy:vehicle.sprung_mass_kg=450,ecu.delay_samples=1", ...].
        samples: random samples per grid point (run r is grid point r // samples).
        seed: of the samples; a sample depends only on (seed, sample index, key).
        overrides: applied to the scenario before the sweep, as ``--set``.
        threads: threads of the engine's pool in this process (0: all cores); with an
            executor, the threads each shard uses (0 there means 1).
        executor: any concurrent.futures.Executor (a ThreadPoolExecutor, a
            ProcessPoolExecutor, or a Dask ``Client.get_executor()`` spreading the shards
            over a cluster); None runs here on the engine's own thread pool.
        shards: how many shards to send to the executor (default: 4 per worker where the
            executor says how many it has, else 8; never more than the runs).
        max_runs: the most runs the plan may have, as ``--max-runs``; a larger plan raises
            ValueError with the number of runs it would have, before anything runs.

    Returns:
        A SweepResult, identical for any thread count, executor and number of shards.

    Raises:
        ValueError: a bad scenario or sweep argument, with the command line's message.
    """
    # The loader converts and checks the overrides; the spec carries them as --set texts.
    spec = dict(_core._sweep_source(load_scenario(scenario, overrides)))
    spec["vary"] = _spec_list(vary, "vary")
    spec["distributions"] = _spec_list(distributions, "distributions")
    spec["cases"] = _case_list(cases)
    spec["samples"] = _at_least("samples", samples, 1, 2**64 - 1)
    spec["seed"] = _at_least("seed", seed, 0, 2**64 - 1)
    spec["max_runs"] = _at_least("max_runs", max_runs, 1, 2**64 - 1)
    threads = _at_least("threads", threads, 0, 4096)
    if shards is not None:
        shards = _at_least("shards", shards, 1)
    plan = _core._sweep_plan(spec)
    runs = plan["run_count"]
    if executor is None:
        return SweepResult(_core._sweep_range(spec, 0, runs, int(threads)))
    if shards is None:
        workers = getattr(executor, "_max_workers", None)
        shards = 4 * workers if isinstance(workers, int) and workers > 0 else 8
    count = max(1, min(int(shards), runs))
    per_shard = int(threads) if threads else 1
    futures = [executor.submit(_sweep_shard, spec, i, count, per_shard) for i in range(count)]
    return SweepResult(merge_sweep_tables([f.result() for f in futures]))


@_lists_controllers
def robustness(
    scenario: ScenarioSource,
    controllers: Optional[Sequence[str]] = None,
    *,
    cases: Any = None,
    vary: Any = None,
    overrides: Overrides = None,
    threads: int = 0,
) -> SweepResult:
    """A scenario's controllers, each designed once from its design model, on perturbed
    plants, as ``airsusp robustness`` runs them (without writing files).

    Args:
        scenario: a path, YAML text, a dict or a Scenario (as ``load_scenario``).
        controllers: controller.type values; None: {bounded_controllers}.
        cases: named perturbed plants as ``sweep``'s ``cases``; None: the command line's
            default cases (nominal, delay 1 and 2 samples, spool 45 and 40 Hz and damping
            0.5, body 200 and 450 kg, the three together, sensor noise, valve x0.7 and x1.5)
            unless ``vary`` is given.
        vary: a grid of perturbations as ``sweep``'s ``vary``.
        overrides: for every run, as ``--set``.

    Returns:
        The SweepResult: a row per run with ``case``, ``controller.type``, ``settled`` (1.0
        when over the last 1.5 s the RMS body acceleration is below 0.02 m/s² and no command
        sample is within 2 % of the limit), ``design_fingerprint`` (one per controller) and
        every metric of summary.json.
    """
    if overrides is None:
        sets: Overrides = ["systems=active"]
    elif isinstance(overrides, Mapping):
        sets = {**overrides, "systems": "active"}
    else:
        sets = [*overrides, "systems=active"]
    default_cases, default_controllers = _core._robustness_defaults(load_scenario(scenario, sets))
    if isinstance(controllers, str):
        controllers = [controllers]
    chosen = list(controllers) if controllers is not None else default_controllers
    if not chosen:
        raise ValueError("controllers: give at least one controller")
    # The command line's checks (io::checked_controllers): the passive car is the reference.
    chosen = _core._checked_controllers([str(c) for c in chosen], True, "controllers")
    if cases is not None and len(cases) == 0:
        raise ValueError("cases: give at least one case, or None for the default cases")
    if cases is None and vary is None:
        cases = default_cases
    if isinstance(vary, Mapping):
        vary_list: Any = {"controller.type": chosen, **vary}
    else:
        vary_list = [_axis_text("controller.type", chosen)] + _spec_list(vary, "vary")
    return sweep(scenario, vary_list, cases=cases, overrides=sets, threads=threads)


# ---------------------------------------------------------------------------------------
# Comparisons.


class CompareTable(list):
    """The rows of ``airsusp compare``: one dict per road and controller (the passive car
    first on each road), with the columns of compare.csv (None for an empty cell).

    Attributes:
        markdown: compare.md: the table, what a_w does not show, the margins.
        ended_early: one line per run that did not end ok at its duration (those rows have
            no figures); empty when every run did.
    """

    markdown: str
    ended_early: list[str]

    def __init__(self, rows: Iterable[dict[str, Any]], markdown: str, ended_early: Sequence[str]):
        super().__init__(rows)
        self.markdown = markdown
        self.ended_early = list(ended_early)

    def __repr__(self) -> str:
        return f"<airsusp.CompareTable of {len(self)} rows, {len(self.ended_early)} ended early>"


@_lists_controllers
def compare(
    files_or_scenarios: Union[ScenarioSource, Iterable[ScenarioSource], None],
    controllers: Optional[Sequence[str]] = None,
    *,
    out_dir: Union[str, "os.PathLike[str]", None] = None,
    figures: bool = True,
) -> CompareTable:
    """Controllers against the passive car on your own scenarios, as ``airsusp compare``.

    Each scenario is a road of the comparison, named by its scenario name: on it the passive
    car runs once and each controller, designed from the scenario's design model, once.

    Args:
        files_or_scenarios: one scenario or several (each anything ``load_scenario`` takes);
            None: the command line's built-in roads under the realistic preset.
        controllers: controller.type values; None: every controller ({controllers}).
            "passive" may be listed; it runs anyway.
        out_dir: when given, writes there what the command line writes (compare.md,
            compare.csv, every run's CSV, summary.json, index.html and, with ``figures``,
            the overlaid traces and the comfort-against-travel scatter); nothing when None.
        figures: draw the figures into out_dir/figures (needs gnuplot).

    Returns:
        A CompareTable: e.g. ``rows[1]["weighted_rms_body_accel_improvement_pct"]``, the
        a_w improvement over passive in % (positive = better). A run that ended early has
        its status and ``t_end_s`` and None for every figure.

    Raises:
        ValueError: a bad scenario, an unknown controller or one given twice, two scenarios
            with the same name.
    """
    if files_or_scenarios is None:
        loaded = None
    else:
        if isinstance(files_or_scenarios, (Scenario, Mapping, str, os.PathLike)):
            files_or_scenarios = [files_or_scenarios]
        loaded = [load_scenario(s) for s in files_or_scenarios]
    if isinstance(controllers, str):
        controllers = [controllers]
    chosen = [] if controllers is None else [str(c) for c in controllers]
    if controllers is not None and not chosen:
        raise ValueError("controllers: give at least one controller, or None for every one")
    folder = _out_folder(out_dir)
    return CompareTable(*_core._compare(loaded, chosen, folder, bool(figures)))
