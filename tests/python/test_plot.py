"""plot(): the command line's figures drawn with matplotlib (Agg backend)."""

from __future__ import annotations

import os
import pathlib
import shutil

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest

import airsusp
from conftest import SCENARIOS, TEST2, run_cli

QUANTITIES = ["body_accel", "travel", "tyre_load", "road", "pressure", "command"]
SPECTRA = ["psd_body_accel", "psd_travel", "psd_tyre_load"]  # after the traces, as the CLI


@pytest.fixture(scope="module")
def test2_runs() -> list[airsusp.Result]:
    s = airsusp.load_scenario(TEST2)
    return [airsusp.simulate(s, "passive"), airsusp.simulate(s, "active")]


def test_a_scenario_s_figures_axes_and_lines(test2_runs):
    passive, active = test2_runs
    figures = airsusp.plot(test2_runs)
    assert list(figures) == [f"test2_bump_5cm_{q}" for q in QUANTITIES + SPECTRA]
    accel = figures["test2_bump_5cm_body_accel"].axes
    assert len(accel) == 1
    ax = accel[0]
    assert ax.get_title() == "Body acceleration — test2_bump_5cm"
    assert ax.get_xlabel() == "time [s]"
    assert ax.get_ylabel() == "body acceleration [m/s²]"
    lines = ax.get_lines()
    assert [line.get_label() for line in lines] == ["passive", "active"]
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["passive", "active"]
    assert np.array_equal(lines[0].get_xdata(), passive["t_s"])
    assert np.array_equal(lines[0].get_ydata(), passive["body_accel_m_s2"])
    assert np.array_equal(lines[1].get_ydata(), active["body_accel_m_s2"])
    # The road once; pressure (in bar) and command of the active run only.
    assert [l.get_label() for l in figures["test2_bump_5cm_road"].axes[0].get_lines()] == ["road"]
    pressure = figures["test2_bump_5cm_pressure"].axes[0]
    assert pressure.get_ylabel() == "air-spring pressure, absolute [bar]"
    (line,) = pressure.get_lines()
    assert np.allclose(line.get_ydata(), active["pressure_Pa_abs"] * 1e-5, rtol=1e-15, atol=0)
    assert "test2_bump_5cm_roll" not in figures  # no body force in test 2


def test_roll_figure_with_a_body_force_and_single_runs():
    roll = airsusp.load_scenario(SCENARIOS / "test1_roll.yaml")
    figures = airsusp.plot(airsusp.simulate(roll, "active"))
    assert list(figures) == [f"test1_roll_{q}" for q in QUANTITIES + ["roll"] + SPECTRA]
    (line,) = figures["test1_roll_roll"].axes[0].get_lines()
    assert line.get_label() == "active"
    passive_only = airsusp.plot(airsusp.simulate(roll, "passive"))
    passive_quantities = ["body_accel", "travel", "tyre_load", "road", "roll"]
    assert list(passive_only) == [f"test1_roll_{q}" for q in passive_quantities + SPECTRA]


def test_which_and_saving(test2_runs, tmp_path: pathlib.Path):
    figures = airsusp.plot(
        test2_runs, ["travel", "test2_bump_5cm_command"], out_dir=tmp_path, format="png"
    )
    assert list(figures) == ["test2_bump_5cm_travel", "test2_bump_5cm_command"]
    saved = sorted(os.listdir(tmp_path))
    assert saved == ["test2_bump_5cm_command.png", "test2_bump_5cm_travel.png"]
    assert (tmp_path / "test2_bump_5cm_travel.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(ValueError, match="no figure named speed"):
        airsusp.plot(test2_runs, ["speed"])
    with pytest.raises(ValueError, match="thesis figures: runs missing"):
        airsusp.plot(test2_runs, thesis=True)
    with pytest.raises(ValueError, match="two results are both test2_bump_5cm/active"):
        airsusp.plot([test2_runs[1], test2_runs[1]])


def test_reproduce_draws_the_cli_s_figures(tmp_path: pathlib.Path):
    report = airsusp.reproduce()
    figures = airsusp.plot(report)
    thesis = [n for n in figures if n.startswith("fig5_")]
    assert thesis == [
        "fig5_4_roll", "fig5_8_travel_5cm", "fig5_9_accel_5cm", "fig5_10a_command_5cm",
        "fig5_10b_pressure_5cm", "fig5_12_travel_10cm", "fig5_13_accel_10cm",
        "fig5_14_travel_rough", "fig5_15_accel_rough", "fig5_16a_command_10cm",
        "fig5_16b_command_rough",
    ]
    assert list(figures)[: len(thesis)] == thesis  # drawn first, as by the CLI
    travel = figures["fig5_14_travel_rough"].axes[0]
    labels = [l.get_label() for l in travel.get_lines()]
    assert labels == ["passive", "active", "m1 (road adaptation)", "-m1"]
    m1 = report.results["test3b_rough_road/active"]["m1_m"]
    assert np.array_equal(travel.get_lines()[3].get_ydata(), -m1)
    assert travel.get_lines()[3].get_linestyle() == "--"
    ten_cm = figures["fig5_13_accel_10cm"].axes[0].get_lines()
    assert len(ten_cm) == 4
    if shutil.which("gnuplot"):
        # The same figure names as the SVGs `airsusp reproduce` writes.
        run_cli("reproduce", "--out", str(tmp_path), "--quiet")
        svgs = sorted(p.stem for p in (tmp_path / "figures").glob("*.svg"))
        assert sorted(figures) == svgs


def test_cli_figures_of_a_run_have_the_same_names(test2_runs, tmp_path: pathlib.Path):
    if not shutil.which("gnuplot"):
        pytest.skip("gnuplot (scripts/install-deps installs it) draws the CLI's figures")
    run_cli("run", str(TEST2), "--out", str(tmp_path), "--quiet")
    svgs = sorted(p.stem for p in (tmp_path / "figures").glob("*.svg"))
    assert svgs == sorted(airsusp.plot(test2_runs))
