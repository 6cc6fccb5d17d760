"""The command line's figures drawn with matplotlib (``airsusp.plot``).

Which signal of which run goes into which figure, and the titles, axis labels, scales and
legends, come from the engine (``io::scenario_figures``, ``experiments::thesis_figures``),
the same lists the command line hands to gnuplot.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping
from typing import Any, Optional, Union

from matplotlib.figure import Figure

from . import _core
from ._core import Result


def plot(
    results: Any,
    which: Optional[Iterable[str]] = None,
    *,
    thesis: Optional[bool] = None,
    out_dir: Union[str, "os.PathLike[str]", None] = None,
    format: str = "svg",
    figsize: tuple[float, float] = (8.0, 4.5),
) -> dict[str, Figure]:
    """See ``airsusp.plot``."""
    runs = _runs_by_key(results)
    specs = []
    thesis_specs = _core._thesis_figures()
    needed = {s["run"] for f in thesis_specs for s in f["series"]}
    if thesis is None:
        thesis = needed <= runs.keys()
    if thesis:
        missing = sorted(needed - runs.keys())
        if missing:
            raise ValueError(f"thesis figures: runs missing: {', '.join(missing)}")
        specs.extend(thesis_specs)  # drawn first, as by `airsusp reproduce`
    for scenario, group in _by_scenario(runs.values()).items():
        systems = [r.system for r in group]
        body_force = any(r.has_body_force for r in group)
        specs.extend(_core._scenario_figures(scenario, systems, body_force))

    if which is not None:
        wanted = list(which)
        specs = [f for f in specs if any(_matches(f["name"], w) for w in wanted)]
        unknown = [w for w in wanted if not any(_matches(f["name"], w) for f in specs)]
        if unknown:
            raise ValueError(f"which: no figure named {', '.join(unknown)}")

    figures: dict[str, Figure] = {}
    for spec in specs:
        figures[spec["name"]] = _draw(spec, runs, figsize)
    if out_dir is not None:
        os.makedirs(out_dir, exist_ok=True)
        for name, figure in figures.items():
            figure.savefig(os.path.join(out_dir, f"{name}.{format}"))
    return figures


def _runs_by_key(results: Any) -> dict[str, Result]:
    if isinstance(results, Result):
        items: Iterable[Any] = [results]
    elif hasattr(results, "results") and isinstance(results.results, Mapping):
        items = results.results.values()  # a Report
    elif isinstance(results, Mapping):
        items = results.values()
    else:
        items = results
    runs: dict[str, Result] = {}
    for r in items:
        if not isinstance(r, Result):
            raise TypeError(f"plot: expected airsusp.Result, not {type(r).__name__}")
        if r.key in runs:
            raise ValueError(f"plot: two results are both {r.key}")
        runs[r.key] = r
    return runs


def _by_scenario(results: Iterable[Result]) -> dict[str, list[Result]]:
    groups: dict[str, list[Result]] = {}
    for r in results:
        groups.setdefault(r.scenario, []).append(r)
    return groups


def _matches(name: str, wanted: str) -> bool:
    return name == wanted or name.endswith("_" + wanted)


def _draw(spec: Mapping[str, Any], runs: Mapping[str, Result], figsize: tuple[float, float]):
    figure = Figure(figsize=figsize)
    axes = figure.add_subplot()
    for series in spec["series"]:
        run = runs[series["run"]]
        x = run[series["x"]]
        y = run[series["y"]] * series["scale"]
        style: dict[str, Any] = {"label": series["label"]}
        if series["points"]:
            style.update(marker="o", linestyle="none", markersize=3)
        elif series["dashed"]:
            style.update(linestyle="--")
        axes.plot(x, y, **style)
    axes.set_title(spec["title"])
    axes.set_xlabel(spec["x_label"])
    axes.set_ylabel(spec["y_label"])
    if spec["log_x"]:
        axes.set_xscale("log")
    axes.grid(True, alpha=0.3)
    axes.legend()
    figure.tight_layout()
    return figure
