"""Loading scenarios from Python: files, YAML text and dicts through the command line's
loader, with its messages raised as ValueError."""

from __future__ import annotations

import pathlib
import pickle

import numpy as np
import pytest

import airsusp
from conftest import SCENARIOS, TEST2, cli_error

# scenarios/test2_bump_5cm.yaml as a dict.
TEST2_DICT = {
    "name": "test2_bump_5cm",
    "description": "single 5 cm cosine bump at 4 Hz from 0.5 s",
    "duration_s": 3,
    "road": {"type": "bump", "start_s": 0.5, "height_m": 0.05, "frequency_Hz": 4},
}


def assert_same_runs(a: airsusp.Result, b: airsusp.Result) -> None:
    assert a.columns == b.columns
    for name in a.columns:
        assert np.array_equal(a[name], b[name]), name
    assert a.metrics == b.metrics


def test_file_text_and_dict_give_identical_runs():
    from_file = airsusp.Scenario.from_file(TEST2)
    from_text = airsusp.Scenario.from_yaml(TEST2.read_text(), origin="test2")
    from_dict = airsusp.Scenario.from_dict(TEST2_DICT)
    assert from_file.source == str(TEST2)
    assert from_text.source == "test2"
    assert from_dict.source == "<dict>"
    for s in (from_text, from_dict):
        assert (s.name, s.description, s.duration_s, s.systems) == (
            from_file.name,
            from_file.description,
            from_file.duration_s,
            from_file.systems,
        )
    reference = airsusp.simulate(from_file, "active")
    assert_same_runs(reference, airsusp.simulate(from_text, "active"))
    assert_same_runs(reference, airsusp.simulate(from_dict, "active"))


def test_load_scenario_takes_every_kind_of_source():
    assert airsusp.load_scenario(str(TEST2)).source == str(TEST2)
    assert airsusp.load_scenario(TEST2).source == str(TEST2)  # os.PathLike
    assert airsusp.load_scenario(TEST2.read_text()).source == "<text>"
    assert airsusp.load_scenario(TEST2_DICT).source == "<dict>"
    s = airsusp.load_scenario(TEST2)
    assert airsusp.load_scenario(s) is s
    with pytest.raises(TypeError):
        airsusp.load_scenario(42)


def test_dict_yaml_is_the_text_the_loader_reads():
    text = airsusp.scenario_yaml({"vehicle": {"sprung_mass_kg": 320.5, "gravity_m_s2": 1e-3}})
    assert text == "vehicle:\n  sprung_mass_kg: 320.5\n  gravity_m_s2: 0.001\n"
    # Floats written in their shortest exact form read back to the same double.
    assert airsusp.scenario_yaml({"a": 0.1 + 0.2}) == "a: 0.30000000000000004\n"
    assert airsusp.scenario_yaml({"a": float("inf"), "b": None, "c": True, "d": [1, 2]}) == (
        "a: .inf\nb: ~\nc: true\nd:\n  - 1\n  - 2\n"
    )
    assert airsusp.scenario_yaml({"a": np.float64(2.5), "b": np.int32(7), "c": np.bool_(0)}) == (
        "a: 2.5\nb: 7\nc: false\n"
    )
    assert airsusp.scenario_yaml({"a": np.array([0.5, 1.0])}) == "a:\n  - 0.5\n  - 1\n"
    with pytest.raises(TypeError, match=r"^road\.height_m: .* not object$"):
        airsusp.scenario_yaml({"road": {"height_m": object()}})


@pytest.mark.parametrize(
    "data",
    [
        {"name": "bad", "vehicle": {"sprung_mass": 290}},  # unknown key, with a suggestion
        {"name": "bad", "vehicle": {"sprung_mass_kg": -1}},  # out of range
        {"name": "bad", "road": {"type": "bump", "height_m": "high"}},  # not a number
        {"name": "bad", "road": {"type": "washboard"}},  # not a choice
        {"name": "bad", "ecu": {"sampled": "maybe"}},  # not a bool
        {"name": "bad", "body_force": [{"type": "pulse", "amplitude": 1}]},  # key in a list
    ],
    ids=["unknown_key", "out_of_range", "not_a_number", "unknown_road", "not_a_bool", "in_list"],
)
def test_bad_scenario_raises_the_cli_message(tmp_path: pathlib.Path, data: dict):
    # The same text as a file: `airsusp check` on it, and the module on it.
    path = tmp_path / "bad.yaml"
    path.write_text(airsusp.scenario_yaml(data))
    expected = cli_error("check", str(path))
    with pytest.raises(ValueError) as from_file:
        airsusp.Scenario.from_file(path)
    assert str(from_file.value) == expected
    # From the dict the message names "<dict>" where the file's path stood, same position.
    with pytest.raises(ValueError) as from_dict:
        airsusp.load_scenario(data)
    assert str(from_dict.value) == expected.replace(str(path), "<dict>", 1)
    assert str(from_dict.value).startswith("<dict>:")


def test_malformed_yaml_raises_the_cli_message(tmp_path: pathlib.Path):
    text = "name: x\nvehicle: {sprung_mass_kg: 290\n"
    path = tmp_path / "broken.yaml"
    path.write_text(text)
    expected = cli_error("check", str(path))
    with pytest.raises(ValueError) as error:
        airsusp.Scenario.from_yaml(text, origin=str(path))
    assert str(error.value) == expected
    assert "malformed YAML" in expected


def test_missing_file_raises_the_cli_message(tmp_path: pathlib.Path):
    path = tmp_path / "none.yaml"
    expected = cli_error("check", str(path))
    with pytest.raises(ValueError) as error:
        airsusp.load_scenario(str(path))
    assert str(error.value) == expected
    assert expected.endswith("no such file")


def test_overrides_as_dict_or_set_strings_and_their_messages():
    as_dict = airsusp.load_scenario(
        TEST2, {"vehicle.sprung_mass_kg": 320, "road.height_m": 0.04, "name": "heavy"}
    )
    as_sets = airsusp.load_scenario(
        TEST2, ["vehicle.sprung_mass_kg=320", "road.height_m=0.04", "name=heavy"]
    )
    assert as_dict.name == as_sets.name == "heavy"
    assert as_dict.overrides == ["vehicle.sprung_mass_kg=320", "road.height_m=0.04", "name=heavy"]
    assert_same_runs(airsusp.simulate(as_dict), airsusp.simulate(as_sets))
    # Heavier body, lower bump: a different run from the file's.
    plain = airsusp.simulate(airsusp.load_scenario(TEST2))
    assert not np.array_equal(plain["body_m"], airsusp.simulate(as_dict)["body_m"])

    expected = cli_error("check", str(TEST2), "--set", "vehicle.sprung_mass_kg=-5")
    with pytest.raises(ValueError) as error:
        airsusp.load_scenario(TEST2, {"vehicle.sprung_mass_kg": -5})
    assert str(error.value) == expected
    assert expected.startswith("--set vehicle.sprung_mass_kg=-5: ")
    with pytest.raises(ValueError) as error:
        airsusp.load_scenario(TEST2, ["no_equals_sign"])
    assert str(error.value) == cli_error("check", str(TEST2), "--set", "no_equals_sign")


def test_with_overrides_loads_the_source_again():
    base = airsusp.load_scenario(TEST2)
    realistic = base.with_overrides({"preset": "realistic", "controller.type": "skyhook"})
    assert (base.preset, base.sampled) == ("thesis", False)
    assert (realistic.preset, realistic.sampled, realistic.controller) == (
        "realistic",
        True,
        "skyhook",
    )
    again = realistic.with_overrides({"controller.type": "lqr"})
    assert again.overrides == ["preset=realistic", "controller.type=skyhook", "controller.type=lqr"]
    assert again.controller == "lqr"
    with pytest.raises(ValueError, match=r"^--set controller\.type=pid: "):
        base.with_overrides({"controller.type": "pid"})


def test_scenario_properties_say_what_the_file_says():
    s = airsusp.load_scenario(SCENARIOS / "test3a_bump_10cm.yaml")
    assert s.name == "test3a_bump_10cm"
    assert s.systems == ["active", "passive"]
    assert s.expected_status == {"active": "actuator_limit", "passive": "ok"}
    assert s.sample_rate_Hz == 1000.0
    roll = airsusp.load_scenario(SCENARIOS / "test1_roll.yaml")
    assert roll.has_body_force and not s.has_body_force
    # P0 = Patm + Mb g / A with Table A.1: 1 bar + 290 kg * 9.81 m/s² / 0.0075 m².
    assert s.static_pressure_Pa == pytest.approx(1.0e5 + 290.0 * 9.81 / 0.0075, rel=1e-12)
    bigger = airsusp.load_scenario(SCENARIOS / "test3a_bump_10cm_area_0.021.yaml")
    assert bigger.static_pressure_Pa == pytest.approx(1.0e5 + 290.0 * 9.81 / 0.021, rel=1e-12)


def test_thesis_scenarios_are_the_files_of_scenarios():
    names = [s.name for s in airsusp.thesis_scenarios()]
    assert names == [
        "test1_roll",
        "test2_bump_5cm",
        "test3a_bump_10cm",
        "test3a_bump_10cm_area_0.021",
        "test3a_bump_10cm_area_0.021_v0_scaled",
        "test3b_rough_road",
    ]
    for s in airsusp.thesis_scenarios():
        assert_same_runs(
            airsusp.simulate(s, "passive"),
            airsusp.simulate(airsusp.load_scenario(SCENARIOS / f"{s.name}.yaml"), "passive"),
        )


def test_scenario_pickles_by_its_source():
    s = airsusp.load_scenario(TEST2, {"road.height_m": 0.03})
    copy = pickle.loads(pickle.dumps(s))
    assert (copy.name, copy.source, copy.overrides) == (s.name, s.source, s.overrides)
    assert_same_runs(airsusp.simulate(copy, "passive"), airsusp.simulate(s, "passive"))


def test_defaults_and_key_paths_are_the_cli_s():
    from conftest import run_cli

    assert airsusp.defaults() == run_cli("defaults").stdout
    paths = airsusp.key_paths()
    assert "vehicle.sprung_mass_kg" in paths and "controller.lqr.travel" in paths
    assert airsusp.load_scenario(airsusp.defaults()).name == "test2_bump_5cm"
