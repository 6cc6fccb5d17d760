"""Simulations from a ThreadPoolExecutor: the GIL is released while the engine runs, and
runs in threads give exactly the results of the same runs one after the other."""

from __future__ import annotations

import concurrent.futures

import numpy as np

import airsusp
from conftest import TEST2


def jobs() -> list[tuple[airsusp.Scenario, str]]:
    """Twelve different runs: the thesis' tests and test 2 with realistic controllers."""
    out = [(s, system) for s in airsusp.thesis_scenarios()[:4] for system in s.systems]
    realistic = airsusp.load_scenario(TEST2, {"preset": "realistic"})
    for controller in ("lqr", "skyhook", "limited_backstepping"):
        out.append((realistic.with_overrides({"controller.type": controller}), "active"))
    rough = {"name": "iso_c", "duration_s": 2, "road": {"type": "iso8608", "road_class": "C"}}
    out.append((airsusp.load_scenario(rough), "active"))
    return out


def run_job(job: tuple[airsusp.Scenario, str]) -> airsusp.Result:
    return airsusp.simulate(*job)


def assert_identical(a: airsusp.Result, b: airsusp.Result) -> None:
    assert a.key == b.key
    assert (a.status, a.reason, a.t_end_s) == (b.status, b.reason, b.t_end_s)
    assert a.columns == b.columns
    for name in a.columns:
        assert np.array_equal(a[name], b[name]), f"{a.key}: {name}"
    assert np.array_equal(a.final_state, b.final_state)
    assert a.metrics == b.metrics
    assert a.mode_switches == b.mode_switches
    assert {k: v for k, v in a.solver_stats.items()} == b.solver_stats


def test_threads_give_the_serial_results():
    work = jobs()
    assert len(work) == 12
    serial = [run_job(j) for j in work]
    with concurrent.futures.ThreadPoolExecutor(max_workers=4) as pool:
        parallel = list(pool.map(run_job, work))
    for a, b in zip(serial, parallel):
        assert_identical(a, b)
    # The jobs differ, so this is no comparison of twelve equal runs: only the two passive
    # runs of test 3a (the same passive car; the variants change the air spring) coincide.
    assert len({r["body_accel_m_s2"].tobytes() for r in serial}) == 11


def test_the_same_run_in_many_threads_at_once():
    scenario = airsusp.load_scenario(TEST2, {"preset": "realistic"})
    reference = airsusp.simulate(scenario)
    with concurrent.futures.ThreadPoolExecutor(max_workers=4) as pool:
        results = list(pool.map(lambda _: airsusp.simulate(scenario), range(8)))
    for r in results:
        assert_identical(reference, r)


def test_reports_and_loading_in_threads():
    def report(_: int) -> airsusp.Report:
        other = airsusp.load_scenario(TEST2, {"name": "other", "road.height_m": 0.03})
        return airsusp.run([TEST2, other])

    serial = report(0)
    with concurrent.futures.ThreadPoolExecutor(max_workers=4) as pool:
        reports = list(pool.map(report, range(4)))
    for r in reports:
        assert dict(r) == dict(serial)
        for key in r.results:
            assert_identical(r.results[key], serial.results[key])
