"""airsusp.sweep: the command line's sweep from Python, identical rows however it is spread:
serially, on the engine's threads, over a ThreadPoolExecutor, and over a Dask LocalCluster."""

from __future__ import annotations

import concurrent.futures
import pickle

import numpy as np
import pytest

import airsusp
from conftest import TEST2, cli_error, run_cli

# Six short runs of test 2 (active only), over Ka and Ca.
VARY = {"air_spring.stiffness_N_m": [15000.0, 25000.0], "vehicle.damping_N_s_m": "600:1400:3"}
SETS = {"systems": "active", "duration_s": 1.2}
CLI_ARGS = [
    "--vary", "air_spring.stiffness_N_m=15000,25000",
    "--vary", "vehicle.damping_N_s_m=600:1400:3",
    "--set", "systems=active", "--set", "duration_s=1.2",
]


def serial() -> airsusp.SweepResult:
    return airsusp.sweep(TEST2, VARY, overrides=SETS, threads=1)


def test_table_is_the_command_lines_sweep_csv(tmp_path):
    result = serial()
    run_cli("sweep", str(TEST2), *CLI_ARGS, "--out", str(tmp_path / "cli"), "--no-figures", "-q")
    cli_csv = (tmp_path / "cli" / "sweep.csv").read_text(encoding="utf-8")
    assert result.csv() == cli_csv
    assert result.run_count == 6 and len(result) == 6
    ka = result["air_spring.stiffness_N_m"]
    ca = result["vehicle.damping_N_s_m"]
    # Row-major grid, the first axis slowest.
    np.testing.assert_array_equal(ka, [15000, 15000, 15000, 25000, 25000, 25000])
    np.testing.assert_array_equal(ca, [600, 1000, 1400, 600, 1000, 1400])
    assert list(result["status"]) == ["ok"] * 6


def test_each_row_is_the_single_run_of_its_inputs():
    result = serial()
    i = 4  # Ka 25000, Ca 1000
    one = airsusp.simulate(
        airsusp.load_scenario(
            TEST2,
            {**SETS, "air_spring.stiffness_N_m": 25000.0, "vehicle.damping_N_s_m": 1000.0},
        ),
        "active",
    )
    peak = result["max_abs_body_accel_m_s2"][i]
    assert peak == one.metrics["max_abs_body_accel_m_s2"]
    # The keys varied are the plant's: the runs differ, the controller's design does not.
    travel = result["max_abs_travel_m"]
    assert travel[3] != travel[5]
    assert len(set(result["design_fingerprint"])) == 1


def test_threads_and_executors_give_identical_tables():
    reference = serial().csv()
    assert airsusp.sweep(TEST2, VARY, overrides=SETS, threads=2).csv() == reference
    with concurrent.futures.ThreadPoolExecutor(max_workers=3) as pool:
        for shards in (2, 5, 6):
            spread = airsusp.sweep(TEST2, VARY, overrides=SETS, executor=pool, shards=shards)
            assert spread.csv() == reference, shards


def test_dask_local_cluster_gives_the_identical_table():
    distributed = pytest.importorskip("distributed")
    reference = serial().csv()
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        spread = airsusp.sweep(
            TEST2, VARY, overrides=SETS, executor=client.get_executor(), shards=3
        )
    assert spread.csv() == reference


def test_shard_tables_pickle_and_merge_refuses_gaps():
    spec_result = serial()
    table = pickle.loads(pickle.dumps(spec_result.table))
    assert table.csv() == spec_result.csv()
    with pytest.raises(ValueError, match="run"):
        shard = airsusp._studies._sweep_shard(
            {**dict(airsusp._core._sweep_source(airsusp.load_scenario(TEST2))),
             "overrides": ["systems=active", "duration_s=1.2"],
             "vary": ["air_spring.stiffness_N_m=15000,25000", "vehicle.damping_N_s_m=600:1400:3"],
             "distributions": [], "samples": 1, "seed": 1},
            0, 2, 1,
        )
        airsusp.merge_sweep_tables([shard])  # half the runs: refused, naming them


def test_bad_sweep_raises_the_command_lines_message():
    with pytest.raises(ValueError) as error:
        airsusp.sweep(TEST2, ["vehicle.sprung_mas=1,2"], overrides=SETS)
    expected = cli_error("sweep", str(TEST2), "--vary", "vehicle.sprung_mas=1,2",
                         "--set", "systems=active", "--set", "duration_s=1.2", "--check")
    assert str(error.value) == expected
    with pytest.raises(ValueError, match="normal"):
        airsusp.sweep(TEST2, None, distributions={"vehicle.sprung_mass_kg": "normal(1)"},
                      samples=2, overrides=SETS)


@pytest.mark.parametrize(
    "argument, value, message",
    [
        ("seed", -1, r"seed: value -1 is out of range; accepted \[0, 18446744073709551615\]"),
        ("seed", 2**64, r"seed: value 18446744073709551616 is out of range"),
        ("seed", 1.5, r"seed: value 1.5 is not a whole number"),
        ("samples", 0, r"samples: value 0 is out of range; accepted \[1, 18446744073709551615\]"),
        ("threads", -1, r"threads: value -1 is out of range; accepted \[0, 4096\]"),
        ("shards", 0, r"shards: value 0 is out of range; accepted \[1, inf\]"),
        # Beyond 64 bits: it used to be "RuntimeError: Unable to cast Python instance".
        ("max_runs", 2**70, r"max_runs: value 1180591620717411303424 is out of range"),
        ("samples", 2**70, r"samples: value 1180591620717411303424 is out of range"),
    ],
)
def test_whole_number_arguments_out_of_range_are_value_errors(argument, value, message):
    # seed=-1 used to raise "RuntimeError: Unable to cast Python instance to C++ type";
    # threads=-1 and shards=0 were taken as they came.
    with pytest.raises(ValueError, match=message):
        airsusp.sweep(TEST2, ["vehicle.sprung_mass_kg=280,300"], overrides=SETS, **{argument: value})


def test_numpy_integers_are_whole_numbers():
    # np.int64(2) used to be "not a whole number".
    import numpy as np

    a = airsusp.sweep(TEST2, ["vehicle.sprung_mass_kg=280"], overrides=SETS, samples=np.int64(1),
                      seed=np.uint32(3), threads=np.int8(1))
    b = airsusp.sweep(TEST2, ["vehicle.sprung_mass_kg=280"], overrides=SETS, samples=1, seed=3,
                      threads=1)
    assert a.csv() == b.csv()


def test_robustness_checks_its_controllers_as_the_command_line_does():
    with pytest.raises(ValueError, match="controllers: value 'passive' is the reference"):
        airsusp.robustness(TEST2, ["passive"], overrides=SETS)
    with pytest.raises(ValueError, match=r"controllers: an empty name \(item 1 of 1\)"):
        airsusp.robustness(TEST2, [""], overrides=SETS)
    # One string is one name, as compare and frequency take it.
    with pytest.raises(ValueError, match="value 'lqr,skyhook' is not a controller"):
        airsusp.robustness(TEST2, "lqr,skyhook", overrides=SETS)


def test_a_huge_plan_is_refused_before_it_is_expanded():
    with pytest.raises(ValueError, match=r"the plan has 1e\+12 runs .* more than --max-runs 1000000"):
        airsusp.sweep(TEST2, {"vehicle.sprung_mass_kg": "200:300:1000000",
                              "vehicle.damping_N_s_m": "500:1500:1000000"}, overrides=SETS)
    with pytest.raises(ValueError, match="the plan has 3 runs .* more than --max-runs 2"):
        airsusp.sweep(TEST2, {"vehicle.damping_N_s_m": [800, 900, 1000]}, overrides=SETS,
                      max_runs=2)


def test_cases_are_the_command_lines_case_axis(tmp_path):
    cases = {"nominal": {}, "heavy": {"vehicle.sprung_mass_kg": 400.0}}
    result = airsusp.sweep(TEST2, cases=cases, overrides=SETS, threads=1)
    assert list(result["case"]) == ["nominal", "heavy"]
    run_cli(
        "sweep", str(TEST2), "--case", "nominal:", "--case", "heavy:vehicle.sprung_mass_kg=400.0",
        "--set", "systems=active", "--set", "duration_s=1.2",
        "--out", str(tmp_path / "cli"), "--no-figures", "-q",
    )
    assert result.csv() == (tmp_path / "cli" / "sweep.csv").read_text(encoding="utf-8")
    with pytest.raises(ValueError, match="--case heavy: no ':' after the name"):
        airsusp.sweep(TEST2, cases=["heavy"], overrides=SETS)


def test_robustness_is_the_command_lines_study(tmp_path):
    sets = {"preset": "realistic", "duration_s": 5.0}
    cases = {"nominal": {}, "delay_2": {"ecu.delay_samples": 2}}
    result = airsusp.robustness(TEST2, ["lqr", "skyhook"], cases=cases, overrides=sets)
    assert list(result["case"]) == ["nominal", "nominal", "delay_2", "delay_2"]
    assert list(result["controller.type"]) == ["lqr", "skyhook", "lqr", "skyhook"]
    assert list(result["settled"]) == [1.0] * 4
    fingerprints = result["design_fingerprint"]
    assert fingerprints[0] == fingerprints[2] and fingerprints[1] == fingerprints[3]
    assert fingerprints[0] != fingerprints[1]
    run_cli(
        "robustness", str(TEST2), "--set", "preset=realistic", "--set", "duration_s=5.0",
        "--controllers", "lqr,skyhook", "--case", "nominal:", "--case", "delay_2:ecu.delay_samples=2",
        "--out", str(tmp_path / "cli"), "--no-figures", "-q",
    )
    cli = (tmp_path / "cli" / "robustness.csv").read_text(encoding="utf-8")
    # The same runs and figures; the plans differ only in how the overrides were spelled.
    assert cli.splitlines()[1:] == result.csv().splitlines()[1:]


def test_robustness_takes_one_controller_as_a_string_and_refuses_odd_cases():
    sets = {"preset": "realistic", "duration_s": 0.5}
    one = airsusp.robustness(TEST2, "lqr", cases={"nominal": {}}, overrides=sets)
    assert list(one["controller.type"]) == ["lqr"]
    with pytest.raises(ValueError, match="cases: give at least one case"):
        airsusp.robustness(TEST2, "lqr", cases={}, overrides=sets)
    with pytest.raises(ValueError, match=r"cases\['x'\]: expected a mapping"):
        airsusp.robustness(TEST2, "lqr", cases={"x": 5}, overrides=sets)
    with pytest.raises(ValueError, match="controllers: lqr is given twice"):
        airsusp.robustness(TEST2, ["lqr", "lqr"], cases={"nominal": {}}, overrides=sets)
    # The default cases follow the scenario's car: 200/290 of a 580 kg body is 400 kg (on a
    # spring of 0.015 m^2 and 2.5 l, which carries it and its 900 kg case within 8 bar).
    big = {"air_spring.effective_area_m2": 0.015, "air_spring.static_volume_m3": 0.0025}
    heavy = airsusp.robustness(
        TEST2, "lqr", overrides={**sets, **big, "vehicle.sprung_mass_kg": 580.0}
    )
    assert "body_400kg" in list(heavy["case"])
