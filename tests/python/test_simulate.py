"""simulate(): the command line's engine and metrics, signals as numpy arrays over the
engine's own storage."""

from __future__ import annotations

import csv
import gc
import pathlib

import numpy as np
import pytest

import airsusp
from conftest import SCENARIOS, TEST2, load_summary, run_cli, without_provenance


@pytest.fixture(scope="module")
def cli_test2(tmp_path_factory) -> pathlib.Path:
    """`airsusp run` of test 2: its CSVs and summary.json."""
    out = tmp_path_factory.mktemp("cli_test2")
    run_cli("run", str(TEST2), "--out", str(out), "--no-figures", "--quiet")
    return out


@pytest.mark.parametrize("system", ["active", "passive"])
def test_metrics_are_summary_json_s(cli_test2: pathlib.Path, system: str):
    result = airsusp.simulate(airsusp.load_scenario(TEST2), system)
    assert result.key == f"test2_bump_5cm/{system}"
    assert result.metrics == load_summary(cli_test2)[result.key]


@pytest.mark.parametrize("system", ["active", "passive"])
def test_signals_are_the_cli_csv_columns(cli_test2: pathlib.Path, system: str):
    result = airsusp.simulate(airsusp.load_scenario(TEST2), system)
    with open(cli_test2 / f"test2_bump_5cm_{system}.csv", encoding="utf-8") as f:
        comments = [f.readline() for _ in range(4)]
        rows = list(csv.reader(f))
    assert comments[0] == f"# airsusp {airsusp.__version__}\n"
    assert comments[1].startswith("# command: airsusp run ")
    assert comments[2] == (
        "# scenario: test2_bump_5cm; preset: thesis; controller: "
        f"{'backstepping' if system == 'active' else 'passive'}; overrides: none\n"
    )
    assert comments[3].startswith(f"# airsusp {system} run of test2_bump_5cm: status ok")
    header, values = rows[0], np.array(rows[1:], dtype=float)
    assert result.columns == header
    assert result.rows == len(values) == 3001
    for i, name in enumerate(header):
        # The CSV prints 10 significant digits.
        np.testing.assert_allclose(result[name], values[:, i], rtol=1e-9, atol=1e-300, err_msg=name)


def test_signals_are_consistent_with_each_other():
    r = airsusp.simulate(airsusp.load_scenario(TEST2), "active")
    t = r["t_s"]
    assert t.dtype == np.float64 and t.shape == (3001,)
    assert np.array_equal(t, np.arange(3001) / 1000.0)
    # Travel is body minus wheel, computed from the same doubles.
    assert np.array_equal(r["travel_m"], r["body_m"] - r["wheel_m"])
    # The body starts and ends at rest at static equilibrium; the pressure starts at P0.
    s = airsusp.load_scenario(TEST2)
    assert r["pressure_Pa_abs"][0] == s.static_pressure_Pa
    assert r["body_m"][0] == 0.0 and abs(r["body_m"][-1]) < 1e-3
    # The peak the metrics report is the peak of the array.
    assert r.metrics["max_abs_body_accel_m_s2"] == np.max(np.abs(r["body_accel_m_s2"]))
    assert r.metrics["max_travel_m"] == np.max(r["travel_m"])


def test_arrays_are_read_only_views_that_outlive_the_result():
    r = airsusp.simulate(airsusp.load_scenario(TEST2), "passive")
    a = r["body_accel_m_s2"]
    b = r.signals["body_accel_m_s2"]
    assert np.shares_memory(a, b)  # two views of one buffer: no copy
    assert not a.flags.writeable and not a.flags.owndata
    with pytest.raises(ValueError):
        a[0] = 1.0
    expected = np.array(a)  # a copy, writable
    expected[0] = expected[0]
    del r, b
    gc.collect()
    assert np.array_equal(a, expected)


def test_status_and_reason_of_a_run_that_reaches_a_limit():
    s = airsusp.load_scenario(SCENARIOS / "test3a_bump_10cm.yaml")
    r = airsusp.simulate(s, "active")
    assert r.status == "actuator_limit" == r.expected_status
    assert r.as_expected
    assert r.reason.startswith("valve inversion singular at t = 0.58")
    assert 0.58 < r.t_end_s < 0.59
    assert r["t_s"][-1] == r.t_end_s  # the trace closes where the run ended
    assert r.metrics["status"] == "actuator_limit"
    assert r.metrics["reason"] == r.reason
    ok = airsusp.simulate(s, "passive")
    assert (ok.status, ok.reason, ok.t_end_s) == ("ok", "", 3.0)
    assert "reason" not in ok.metrics


def test_active_and_passive_signals_and_errors():
    s = airsusp.load_scenario(TEST2)
    passive = airsusp.simulate(s, "passive")
    assert "pressure_Pa_abs" not in passive and "travel_m" in passive
    with pytest.raises(KeyError, match="no signal 'pressure_Pa_abs' in the passive run"):
        passive["pressure_Pa_abs"]
    assert passive.metrics["u_min_V"] is None and passive.metrics["pressure_range"] is None
    active = airsusp.simulate(s)
    assert active.system == "active"
    assert {"pressure_Pa_abs", "u_V", "mass_flow_kg_s", "road_mode"} <= set(active.columns)
    assert active.final_state.shape == (6,)  # x1..x4, P, filter
    assert active.final_state[4] == pytest.approx(active["pressure_Pa_abs"][-1], rel=1e-12)
    assert active.solver_stats["steps"] > 0
    with pytest.raises(ValueError, match="neither 'active' nor 'passive'"):
        airsusp.simulate(s, "semi")
    only_passive = airsusp.load_scenario(TEST2, {"systems": "passive"})
    with pytest.raises(ValueError, match="does not run the active system"):
        airsusp.simulate(only_passive, "active")


def test_run_is_the_cli_run(tmp_path: pathlib.Path):
    files = [SCENARIOS / "test1_roll.yaml", TEST2]
    run_cli("run", *map(str, files), "--out", str(tmp_path), "--no-figures", "--quiet")
    report = airsusp.run(files)
    assert dict(report) == load_summary(tmp_path)
    assert list(report) == list(load_summary(tmp_path))  # same order
    assert report.markdown == without_provenance(
        (tmp_path / "summary.md").read_text(encoding="utf-8")
    )
    assert report.all_as_expected
    assert list(report.results) == list(report)
    assert report.results["test1_roll/active"].has_body_force
    with pytest.raises(ValueError, match="already the name of another scenario"):
        airsusp.run([TEST2, TEST2])


def test_simulate_takes_any_scenario_source():
    from_path = airsusp.simulate(TEST2, "passive")
    data = {
        "name": "test2_bump_5cm",
        "description": "single 5 cm cosine bump at 4 Hz from 0.5 s",
        "road": {"type": "bump", "start_s": 0.5, "height_m": 0.05, "frequency_Hz": 4},
    }
    from_dict = airsusp.simulate(data, "passive")
    assert np.array_equal(from_path["body_accel_m_s2"], from_dict["body_accel_m_s2"])
    assert from_path.metrics == from_dict.metrics


def test_a_wheel_dropped_off_a_step_flies_and_the_metrics_say_so():
    """The unilateral tyre through Python: a 5 cm step down leaves the wheel in the air;
    the contact force column is never negative, and summary.json's contact figures and
    warnings come with the metrics."""
    data = {
        "name": "step_down",
        "duration_s": 1.5,
        "road": {"type": "step", "start_s": 0.5, "height_m": -0.05, "rise_time_s": 0.0},
    }
    r = airsusp.simulate(data, "passive")
    contact = r["tyre_contact_force_N"]
    static = (290.0 + 59.0) * 9.81
    assert contact.min() == 0.0
    np.testing.assert_allclose(contact - static, r["tyre_force_N"], atol=1e-9 * static)
    m = r.metrics
    assert m["contact_losses"] >= 1
    assert m["first_contact_loss_s"] == 0.5
    assert 0.02 < m["time_lost_contact_s"] < 0.2
    assert m["warnings"] and m["warnings"][0].startswith("tyre off the road for ")
    assert m["final_window"]["window_s"] == 1.5
    active = airsusp.simulate(data, "active").metrics
    for key in ("air_mass_returned_kg", "command_reversals_per_s", "limit_cycle",
                "rms_body_accel_above_20Hz_m_s2"):
        assert key in active
