"""airsusp for Python: the C++ engine that simulates and controls active pneumatic
(air-spring) vehicle suspensions, for notebooks, scripts and optimisers.

Everything runs in the engine of the ``airsusp`` command line (``airsusp._core``): the same
scenario loader and its messages, the same CVODE closed loop, the same metrics as
summary.json. The GIL is released while a simulation runs, so simulations in threads run
in parallel.

    >>> import airsusp
    >>> s = airsusp.load_scenario("scenarios/test2_bump_5cm.yaml")
    >>> r = airsusp.simulate(s, "active")
    >>> r.status, r.metrics["max_abs_body_accel_m_s2"]        # ('ok', 1.396...)
    >>> r["body_accel_m_s2"]                                  # numpy array, 1 kHz
    >>> airsusp.reproduce()["test2_bump_5cm/active"]          # as in summary.json
    >>> airsusp.plot(r)                                       # the CLI's figures
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping
from typing import Any, Optional, Sequence, Union

from . import _core
from ._core import (
    Controller,
    Decision,
    Measurement,
    Result,
    Scenario,
    __version__,
    controller_types,
    defaults,
    key_paths,
    scenario_yaml,
    thesis_scenarios,
)


def _lists_controllers(function):
    """Fills the {controllers} and {bounded_controllers} of a docstring from the engine's
    controllers (controller_types()), so that no list of them is written here."""
    if function.__doc__ is None:  # python -OO
        return function
    types = controller_types()
    every = [t["name"] for t in types]
    bounded = [t["name"] for t in types if t["bounded_command"]]
    if len(bounded) > 1:
        bounded = [", ".join(bounded[:-1]) + " and " + bounded[-1]]
    text = function.__doc__.replace("{controllers}", ", ".join(every))
    function.__doc__ = text.replace("{bounded_controllers}", "".join(bounded))
    return function


__all__ = [
    "Controller",
    "Decision",
    "Measurement",
    "Report",
    "Result",
    "Scenario",
    "__version__",
    "controller_types",
    "defaults",
    "frequency",
    "describe",
    "key_paths",
    "load_scenario",
    "margins",
    "plot",
    "psd",
    "reproduce",
    "robustness",
    "run",
    "scenario_yaml",
    "simulate",
    "thesis_scenarios",
]

ScenarioSource = Union[Scenario, Mapping[str, Any], str, "os.PathLike[str]"]
Overrides = Union[Mapping[str, Any], Sequence[str], None]


def load_scenario(
    source: ScenarioSource,
    overrides: Overrides = None,
    *,
    base_dir: Union[str, "os.PathLike[str]", None] = None,
) -> Scenario:
    """Loads and validates a scenario, from whichever source it is given.

    Args:
        source: a path to a scenario file (str or os.PathLike); YAML text (a str with a
            line break; ``Scenario.from_yaml`` for one-line text); a nested dict with the
            keys of a scenario file; or a Scenario (then only the overrides are applied).
        overrides: {"key.path": value} or ["key.path=value", ...], applied in order after
            the source, as the command line's ``--set``.
        base_dir: folder that relative paths in YAML text or a dict start from (a file's
            paths start from its own folder); the working folder by default.

    Returns:
        The validated Scenario.

    Raises:
        ValueError: not a valid scenario, with the message ``airsusp check`` prints
            (``origin:line:column: key.path: what is wrong, the accepted range and unit``).
    """
    if isinstance(source, Scenario):
        return source.with_overrides(overrides) if overrides else source
    if isinstance(source, Mapping):
        return Scenario.from_dict(source, base_dir=_folder(base_dir), overrides=overrides)
    if isinstance(source, str) and ("\n" in source or "\r" in source):
        return Scenario.from_yaml(source, base_dir=_folder(base_dir), overrides=overrides)
    if isinstance(source, (str, os.PathLike)):
        return Scenario.from_file(os.fspath(source), overrides=overrides)
    raise TypeError(
        "load_scenario: expected a path, YAML text, a dict or a Scenario, not "
        f"{type(source).__name__}"
    )


def simulate(scenario: ScenarioSource, system: str = "active") -> Result:
    """Simulates one system of a scenario, as ``airsusp run`` does: the same engine, the same
    metrics. The GIL is released while the engine runs, so simulations in threads run in
    parallel (and give the same results as one after another).

    Args:
        scenario: a Scenario, or anything ``load_scenario`` takes (path, YAML text, dict).
        system: 'active' or 'passive'; the scenario must run it.

    Returns:
        A Result. A run that reaches a physical limit or fails numerically raises nothing:
        its ``status``, ``reason`` and ``t_end_s`` say what happened.

    Raises:
        ValueError: a bad scenario, or a system it does not run.
    """
    return _core.simulate(load_scenario(scenario), system)


def margins(scenario: ScenarioSource) -> dict[str, Any]:
    """The stability margins of a scenario's sampled loop, as ``airsusp margins --json``.

    The loop (plant, spool, zero-order hold, measurement delay and the controller designed
    from the design model) is linearised about the plant's static point, once with the
    valve's charging slope and once with its venting slope, and broken at the valve command.

    Args:
        scenario: a Scenario, or anything ``load_scenario`` takes; it must run the ECU
            sampled (``ecu.sampled: true``, as ``preset: realistic`` does).

    Returns:
        A dict: ``worst`` (and per side ``charging``, ``venting``) with ``stable``,
        ``gain_margin_up_dB`` and ``gain_margin_down_dB`` (None: unbounded),
        ``phase_margin_deg``, ``delay_margin_ms``, ``disk_margin`` (α) with
        ``disk_gain_margin_dB`` and ``disk_phase_margin_deg``, the frequencies of each, and
        ``poles`` (frequency_Hz, damping, s and z); ``loops`` holds each side's linearised
        blocks (plant_a, plant_b, plant_ad, plant_bd, controller_a/b/c/d, open_a/b/c) as
        lists of rows.

    Raises:
        ValueError: a bad scenario, a continuous loop, or a controller not at rest at the
            static point.
    """
    return _core._margins(load_scenario(scenario))


def frequency(
    scenario: ScenarioSource,
    controllers: Optional[Sequence[str]] = None,
    *,
    f_min: float = 0.5,
    f_max: float = 20.0,
    points: int = 40,
    method: str = "both",
    amplitude_m: float = 1e-3,
    threads: int = 0,
) -> dict[str, Any]:
    """Transmissibility over road height, as ``airsusp frequency`` computes it.

    The passive car and each controller (by default the scenario's own; each listed one
    designed from the scenario's design model), by the linearised loop and/or by stepped
    sines of the nonlinear model (docs/frequency.md).

    Args:
        scenario: a Scenario, or anything ``load_scenario`` takes.
        controllers: controller.type values; None: the scenario's own controller.
        f_min, f_max: the band [Hz], 0 < f_min < f_max.
        points: log-spaced frequencies, 2 to 2000 (1, 2, 5 and 10 Hz are added inside).
        method: "linear", "simulation" or "both".
        amplitude_m: road amplitude of the stepped sines [m].
        threads: worker threads for the runs; 0: every core.

    Returns:
        A dict: ``frequency_Hz`` (numpy array); ``curves`` by "<system>/<method>" (e.g.
        "passive/linear", "lqr/simulation"), each a dict of numpy arrays
        ``body_accel_gain`` [(m/s²)/m], ``travel_gain`` [m/m], ``tyre_load_gain`` [N/m] and
        their ``*_phase_deg``, ``status`` per frequency, and ``body_resonance`` and
        ``wheel_hop``: dicts with ``frequency_Hz`` (None unless a peak lies inside the grid),
        ``found``, ``largest_at_Hz``, ``gain`` and ``edge`` ("grid_lower_end",
        "grid_upper_end" or "split" when not found); ``split_Hz``: the frequency between
        the two bands; ``notes``: curves left out and why.

    Raises:
        ValueError: a bad scenario, option or controller name.
    """
    return _core._frequency(
        load_scenario(scenario),
        list(controllers or []),
        float(f_min),
        float(f_max),
        _whole("--points", points, "[2, 2000]"),
        method,
        float(amplitude_m),
        _whole("--threads", threads, "[0, inf), 0 = every core"),
    )


def _whole(option: str, value: Any, accepted: str) -> int:
    """A whole-number option as int, refused as the command line refuses it (2.5 is not 2)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not (
        isinstance(value, int) or float(value).is_integer()
    ):
        raise ValueError(f"{option}: value {value} is not a whole number in {accepted}")
    return int(value)


def psd(
    signal: Union[Result, Sequence[float], Any],
    column: Optional[str] = None,
    *,
    sample_rate_Hz: Optional[float] = None,
    segment_samples: int = 0,
) -> dict[str, Any]:
    """Welch's one-sided power spectral density (Hann window, 50 % overlap), as the PSD
    figures of ``airsusp run`` draw it.

    Args:
        signal: a Result (then ``column`` names the signal, e.g. "body_accel_m_s2", and the
            rate is the run's), or samples.
        column: the Result's column.
        sample_rate_Hz: the samples' rate [Hz] (a Result's own by default).
        segment_samples: a power of two; 0: the default (the largest power of two not above
            half the record nor 2 s of samples: 1024 at 1 kHz).

    Returns:
        A dict: ``frequency_Hz`` and ``density`` (numpy arrays; the signal's unit squared per
        Hz, e.g. (m/s²)²/Hz), ``segment_samples`` and ``segments``.

    Raises:
        ValueError: a record shorter than 8 samples, a bad rate or segment length.
    """
    if isinstance(signal, Result):
        if column is None:
            raise ValueError("psd: give the column of the Result, e.g. 'body_accel_m_s2'")
        t = signal["t_s"]
        if sample_rate_Hz is None:
            sample_rate_Hz = (len(t) - 1) / (t[-1] - t[0]) if len(t) > 1 else 0.0
        samples = [float(v) for v in signal[column]]
    else:
        if sample_rate_Hz is None:
            raise ValueError("psd: give sample_rate_Hz for plain samples")
        samples = [float(v) for v in signal]
    return _core._psd(samples, float(sample_rate_Hz), int(segment_samples))


def describe(scenario: ScenarioSource) -> dict[str, Any]:
    """The scenario's car described at rest, as ``airsusp check --json`` prints it; nothing
    is simulated.

    Args:
        scenario: a Scenario, or anything ``load_scenario`` takes.

    Returns:
        A dict: ``static`` (static pressure in bar absolute and gauge, its margins to the
        spring's working range and to the supply, area, volume and air), ``passive_closed_valve``
        and ``passive_reference`` (stiffness and the ``body`` and ``wheel`` modes: undamped,
        natural and damped frequencies in Hz, damping ratio), ``active`` (the linearised
        sampled loop's body-like and wheel-like poles, or ``linearised: False`` and a
        ``reason``), ``travel`` (stroke at rest, road heights and speed) and ``warnings``
        (sentences with their numbers).

    Raises:
        ValueError: a bad scenario.
    """
    return _core._describe(load_scenario(scenario))


class Report(dict):
    """The summary of a set of runs: a dict of summary.json's objects by run key
    ("<scenario>/<system>", e.g. "test2_bump_5cm/active"), equal to the runs the command
    line writes to summary.json (which adds a "provenance" object: the version and the
    command line), with the runs themselves besides.

    Attributes:
        results: the Result of each run by the same keys, in the order they ran (for each
            scenario the passive system first, as the thesis' tables).
        markdown: summary.md: one Table 5.2 per scenario.
        all_as_expected: whether every run ended as its scenario expected.
        simulation_seconds: wall time of the simulations [s].
    """

    results: dict[str, Result]
    markdown: str
    all_as_expected: bool
    simulation_seconds: float

    def __init__(
        self,
        summary: Mapping[str, Any],
        results: Iterable[Result],
        markdown: str,
        all_as_expected: bool,
        simulation_seconds: float,
    ) -> None:
        super().__init__(summary)
        self.results = {r.key: r for r in results}
        self.markdown = markdown
        self.all_as_expected = all_as_expected
        self.simulation_seconds = simulation_seconds

    def __repr__(self) -> str:
        return (
            f"<airsusp.Report of {len(self)} runs, "
            f"{'all' if self.all_as_expected else 'not all'} as expected>"
        )


def run(scenarios: Union[ScenarioSource, Iterable[ScenarioSource]]) -> Report:
    """Runs every system of every scenario, as ``airsusp run`` does, without writing files.

    Args:
        scenarios: one scenario or several (each anything ``load_scenario`` takes); their
            names must differ, as they key the runs.

    Returns:
        A Report: summary.json's objects by "<scenario>/<system>", with ``results``.
    """
    if isinstance(scenarios, (Scenario, Mapping, str, os.PathLike)):
        scenarios = [scenarios]
    loaded = [load_scenario(s) for s in scenarios]
    return Report(*_core._run(loaded))


def reproduce(
    out_dir: Union[str, "os.PathLike[str]", None] = None, *, figures: bool = True
) -> Report:
    """Runs the thesis' tests 1, 2, 3a and 3b, active and passive, as ``airsusp reproduce``.

    Args:
        out_dir: when given, writes there what the command line writes (one CSV per run,
            summary.json, summary.md, index.html and, with ``figures``, the SVG figures
            drawn by gnuplot); nothing is written when None.
        figures: draw the figures into out_dir/figures (needs gnuplot).

    Returns:
        A Report: ``reproduce()["test2_bump_5cm/active"]`` is that run's object of
        summary.json (status, t_end_s, max_abs_body_accel_m_s2, max_travel_m, ...).
    """
    folder = None if out_dir is None else os.fspath(out_dir)
    return Report(*_core._reproduce(folder, figures))


def plot(
    results: Any,
    which: Optional[Iterable[str]] = None,
    *,
    thesis: Optional[bool] = None,
    out_dir: Union[str, "os.PathLike[str]", None] = None,
    format: str = "svg",
    figsize: tuple[float, float] = (8.0, 4.5),
) -> "dict[str, Any]":
    """Draws, with matplotlib, the figures the command line draws of the same runs.

    For each scenario among the results: body acceleration, travel, dynamic tyre load and
    road height of every run, pressure and valve command of the active one, and the roll
    angle where a force acts on the body, passive and active in one plot (as
    ``airsusp run`` writes into figures/); for the thesis' runs (``reproduce()``) also the
    thesis' figures 5.4, 5.8-5.10 and 5.12-5.16. Titles, labels, scales and legends are the
    command line's.

    Args:
        results: a Result, several (a list, a Report, or a dict of Results).
        which: names of the figures to draw, as the CLI's file names without ".svg"
            (e.g. "test2_bump_5cm_travel", "fig5_9_accel_5cm") or by quantity ("travel",
            "body_accel", "tyre_load", "road", "pressure", "command", "roll"); all when None.
        thesis: draw the thesis' figures; None: when every run they need is among the
            results.
        out_dir: when given, saves each figure there as "<name>.<format>".
        format: file format of the saved figures ("svg", "png", "pdf", ...).
        figsize: size of each figure [inch].

    Returns:
        The matplotlib Figures by name, in the command line's order.

    Raises:
        ValueError: ``thesis=True`` without the thesis' runs, a name in ``which`` that is no
            figure, or two results with the same key.
    """
    from .plotting import plot as draw

    return draw(results, which, thesis=thesis, out_dir=out_dir, format=format, figsize=figsize)


def _folder(base_dir: Union[str, "os.PathLike[str]", None]) -> str:
    return "." if base_dir is None else os.fspath(base_dir)


# ---------------------------------------------------------------------------------------
# Sweeps.

SweepTable = _core.SweepTable
merge_sweep_tables = _core.merge_sweep_tables
__all__ += ["SweepResult", "SweepTable", "merge_sweep_tables", "sweep"]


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
    spec["samples"] = int(samples)
    spec["seed"] = int(seed)
    spec["max_runs"] = int(max_runs)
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
    for i, c in enumerate(chosen):
        if c in chosen[:i]:
            raise ValueError(f"controllers: {c} is given twice; give each controller once")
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

__all__ += ["CompareTable", "compare"]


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
    folder = None if out_dir is None else os.fspath(out_dir)
    return CompareTable(*_core._compare(loaded, chosen, folder, bool(figures)))
