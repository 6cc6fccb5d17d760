"""airsusp.compare: the command line's comparison on the user's scenarios, from Python."""

from __future__ import annotations

import csv
import pathlib

import pytest

import airsusp
from conftest import SCENARIOS, run_cli

HEAVY = {
    "name": "heavy_c80",
    "preset": "realistic",
    "duration_s": 3,
    "vehicle": {"sprung_mass_kg": 450},
    "road": {"type": "iso8608", "road_class": "C", "speed_m_s": 22.2, "seed": 1},
}


def test_rows_carry_improvements_over_the_roads_passive_run() -> None:
    rows = airsusp.compare(HEAVY, ["skyhook", "lqr"])
    assert [r["controller"] for r in rows] == ["passive", "skyhook", "lqr"]
    passive = rows[0]
    assert passive["weighted_rms_body_accel_improvement_pct"] is None
    for row in rows[1:]:
        assert row["complete"] is True and row["status"] == "ok"
        for figure, improvement in [
            ("weighted_rms_body_accel_m_s2", "weighted_rms_body_accel_improvement_pct"),
            ("max_abs_body_accel_m_s2", "max_abs_body_accel_improvement_pct"),
            ("rms_tyre_force_N", "rms_tyre_force_improvement_pct"),
        ]:
            expected = 100.0 * (passive[figure] - row[figure]) / passive[figure]
            assert row[improvement] == pytest.approx(expected, rel=1e-12)
    assert rows.ended_early == []
    assert "| heavy_c80 | lqr | ok |" in rows.markdown


def test_rows_are_the_command_lines_csv(tmp_path: pathlib.Path) -> None:
    scenario = tmp_path / "heavy.yaml"
    scenario.write_text(airsusp.scenario_yaml(HEAVY))
    rows = airsusp.compare(scenario, ["lqr"], out_dir=tmp_path / "py", figures=False)
    run_cli("compare", str(scenario), "--controllers", "lqr", "--no-figures", "-q",
            "--out", str(tmp_path / "cli"))
    for name in ("compare.csv", "compare.md"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()
    with open(tmp_path / "cli" / "compare.csv", newline="", encoding="utf-8") as f:
        table = list(csv.DictReader(f))
    assert len(table) == len(rows) == 2
    for row, line in zip(rows, table):
        assert set(row) == set(line)
        for key, value in row.items():
            if value is None:
                assert line[key] == ""
            elif isinstance(value, bool):
                assert line[key] == ("true" if value else "false")
            elif isinstance(value, float):
                assert float(line[key]) == pytest.approx(value, rel=1e-9, abs=1e-12)
            else:
                assert line[key] == value


def test_a_run_that_ends_early_has_no_figures() -> None:
    rows = airsusp.compare(SCENARIOS / "test3a_bump_10cm.yaml", ["backstepping"])
    early = rows[1]
    assert early["status"] == "actuator_limit" and early["complete"] is False
    assert early["t_end_s"] == pytest.approx(0.581, abs=1e-3)
    assert early["weighted_rms_body_accel_m_s2"] is None
    assert early["weighted_rms_body_accel_improvement_pct"] is None
    assert len(rows.ended_early) == 1
    assert rows.ended_early[0].startswith("test3a_bump_10cm/backstepping ended actuator_limit")


def test_nothing_is_written_without_out_dir(tmp_path: pathlib.Path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    airsusp.compare(HEAVY, ["lqr"])
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    "controllers, message",
    [
        (["lqr", "fuzzy"], "--controllers: value 'fuzzy' is not a controller"),
        (["lqr", "lqr"], "--controllers: lqr is given twice"),
        (["lqr", ""], "--controllers: an empty name"),
        (["passive"], "--controllers: value 'passive' alone compares nothing"),
        ([], "controllers: give at least one controller"),
    ],
)
def test_bad_controllers_raise_value_error(controllers: list[str], message: str) -> None:
    with pytest.raises(ValueError, match=message.replace("-", r"\-")):
        airsusp.compare(HEAVY, controllers)
