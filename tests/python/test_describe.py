"""`airsusp.describe` against `airsusp check --json` and against the physics: the same dict
as the command line prints, the thesis car's static pressure from P0 = Patm + Mb g / A, and
its passive modes from numpy's eigenvalues of the 2-DOF quarter car."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import airsusp
from conftest import TEST2, cli_error, run_cli


def check_json(*args: str) -> dict:
    return json.loads(run_cli("check", str(TEST2), "--json", *args).stdout)


@pytest.mark.parametrize(
    "overrides",
    [{}, {"preset": "realistic"}, {"vehicle.sprung_mass_kg": 450, "preset": "realistic"}],
)
def test_describe_equals_check_json(overrides):
    sets = [f"--set={k}={v}" for k, v in overrides.items()]
    assert airsusp.describe(airsusp.load_scenario(str(TEST2), overrides)) == check_json(*sets)


def test_describe_thesis_car_against_numpy():
    d = airsusp.describe(str(TEST2))
    p0_bar = 1.0 + 290.0 * 9.81 / 0.0075 / 1e5
    assert d["static"]["pressure_bar_abs"] == pytest.approx(p0_bar, rel=1e-12)
    assert round(d["static"]["pressure_bar_abs"], 2) == 4.79
    # The passive reference (K_pas = 16812 N/m): M x'' + C x' + K x = 0 in first-order form.
    mb, mus, k, c, kt = 290.0, 59.0, 16812.0, 1000.0, 190000.0
    m = np.diag([mb, mus])
    stiffness = np.array([[k, -k], [-k, k + kt]])
    damping = np.array([[c, -c], [-c, c]])
    a = np.block([[np.zeros((2, 2)), np.eye(2)],
                  [-np.linalg.solve(m, stiffness), -np.linalg.solve(m, damping)]])
    upper = sorted((l for l in np.linalg.eigvals(a) if l.imag > 0), key=lambda l: l.imag)
    undamped = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(m, stiffness)).real))
    for mode, lam, omega in zip(("body", "wheel"), upper, undamped):
        got = d["passive_reference"][mode]
        assert got["undamped_frequency_Hz"] == pytest.approx(omega / (2 * math.pi), rel=1e-9)
        assert got["damped_frequency_Hz"] == pytest.approx(lam.imag / (2 * math.pi), rel=1e-9)
        assert got["damping_ratio"] == pytest.approx(-lam.real / abs(lam), rel=1e-9)
    assert d["active"]["linearised"] is False


def test_describe_bad_scenario_raises_the_check_message():
    message = cli_error("check", str(TEST2), "--set", "vehicle.sprung_mass_kg=-1")
    with pytest.raises(ValueError) as raised:
        airsusp.describe(airsusp.load_scenario(str(TEST2), {"vehicle.sprung_mass_kg": -1}))
    assert str(raised.value) == message


def test_undamped_realistic_lqr_grows_and_a_low_supply_is_vented():
    d = airsusp.describe(
        airsusp.load_scenario(str(TEST2), {"preset": "realistic", "vehicle.damping_N_s_m": 0})
    )
    wheel = d["active"]["wheel"]
    assert wheel["grows"] is True and d["active"]["stable"] is False
    assert wheel["doubling_time_s"] == pytest.approx(math.log(2) / wheel["eigenvalue_real_1_s"])
    assert any("is unstable: a wheel-like pole" in w for w in d["warnings"])
    # A supply under the static pressure is refused when the scenario loads, naming both.
    with pytest.raises(ValueError, match=r"valve.supply_pressure_bar: value 4 bar with .* "
                       r"puts the supply at or below the static pressure P0 .* = 4.793 bar"):
        airsusp.load_scenario(str(TEST2), {"preset": "realistic", "valve.supply_pressure_bar": 4})
