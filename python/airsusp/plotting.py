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
        specs.extend(_spectrum_specs(scenario, group))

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
    # "travel" is every scenario's travel figure, not its PSD ("psd_travel" is that).
    if name.endswith("_psd_" + wanted) and not wanted.startswith("psd_"):
        return False
    return name == wanted or name.endswith("_" + wanted)


# The PSD figures `airsusp run` draws beside the traces (io/spectrum_figures.cpp): file
# suffix, title, column, unit.
_SPECTRA = [
    ("psd_body_accel", "PSD of the body acceleration", "body_accel_m_s2", "(m/s²)²/Hz"),
    ("psd_travel", "PSD of the suspension travel", "travel_m", "m²/Hz"),
    ("psd_tyre_load", "PSD of the dynamic tyre load", "tyre_force_N", "N²/Hz"),
]


def _spectrum_specs(scenario: str, group: list[Result]) -> list[dict[str, Any]]:
    """The PSD figures of a scenario's runs: a run whose signal never moved is left out."""
    from . import psd

    specs = []
    for suffix, title, column, unit in _SPECTRA:
        series = []
        for run in group:
            if len(run["t_s"]) < 16:
                continue
            spectrum = psd(run, column)
            density = spectrum["density"][1:]
            if not (density > 0).any():
                continue
            label = run.system if run.status == "ok" else (
                f"{run.system} (to {run.t_end_s:.3f} s: {run.status})")
            series.append({"label": label, "frequency_Hz": spectrum["frequency_Hz"][1:],
                           "density": density})
        if series:
            specs.append({"name": f"{scenario}_{suffix}",
                          "title": f"{scenario} - {title} (Welch, Hann, 50 % overlap)",
                          "x_label": "frequency [Hz]", "y_label": f"PSD [dB re 1 {unit}]",
                          "log_x": True, "spectra": series, "series": []})
    return specs


def _draw(spec: Mapping[str, Any], runs: Mapping[str, Result], figsize: tuple[float, float]):
    figure = Figure(figsize=figsize)
    axes = figure.add_subplot()
    for spectrum in spec.get("spectra", []):
        import numpy as np

        density = spectrum["density"]
        db = np.full(len(density), np.nan)
        db[density > 0] = 10.0 * np.log10(density[density > 0])
        axes.plot(spectrum["frequency_Hz"], db, label=spectrum["label"])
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
