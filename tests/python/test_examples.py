"""The scripts of examples/ run and say what the engine says."""

from __future__ import annotations

import re
import subprocess
import sys

import airsusp
from conftest import SOURCE_DIR, python_env

EXAMPLES = SOURCE_DIR / "examples"


def run_example(name: str, *args: str) -> str:
    done = subprocess.run(
        [sys.executable, str(EXAMPLES / name), *args],
        capture_output=True, text=True, env=python_env(), timeout=120,
    )
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_table_5_2_prints_summary_json_s_figures(tmp_path):
    out = run_example("table_5_2.py", "--figures", str(tmp_path))
    report = airsusp.reproduce()
    passive, active = report["test2_bump_5cm/passive"], report["test2_bump_5cm/active"]
    cells = [[c.strip() for c in re.split(r"(?<!\\)\|", line)[1:-1]]
             for line in out.splitlines() if line.startswith("| max")]
    rows = {c[0]: c[1:] for c in cells}
    accel = rows[r"max \|body acceleration\| [m/s²]"]
    assert accel[0] == "4.05" and accel[2] == "1.39"  # the thesis'
    assert accel[1] == f"{passive['max_abs_body_accel_m_s2']:.5g}" == "4.0747"
    assert accel[3].startswith(f"{active['max_abs_body_accel_m_s2']:.5g} (+0.5 %)")
    travel = rows["max travel (extension) [m]"]
    assert travel[1] == f"{passive['max_travel_m']:.5g}"
    assert travel[3].startswith(f"{active['max_travel_m']:.5g} (+1.7 %)")
    improvement = 100 * (1 - active["max_abs_body_accel_m_s2"] / passive["max_abs_body_accel_m_s2"])
    assert accel[4] == f"{improvement:.1f} %"
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "test2_bump_5cm_body_accel.png", "test2_bump_5cm_travel.png"]


def test_tune_gains_improves_on_its_start_within_its_budget():
    out = run_example("tune_gains.py", "--max-evaluations", "10", "--duration", "2")
    start = float(re.search(r"start gains: .* objective (\S+)", out).group(1))
    tuned = float(re.search(r"tuned gains: .* objective (\S+)", out).group(1))
    evaluations = int(re.search(r"; (\d+) objective evaluations", out).group(1))
    assert tuned <= start
    # The start, then the search's budget: Nelder-Mead checks it once an iteration, and an
    # iteration of a 2-parameter search evaluates at most 3 points.
    assert 1 + 10 <= evaluations <= 1 + 10 + 3
    # The tuned objective is the comfort figure of the tuned run (the penalty is zero or
    # counted), read back from the engine's metrics.
    a_w = float(re.search(r"tuned run:   a_w (\S+)", out).group(1))
    assert a_w <= tuned + 1e-4
