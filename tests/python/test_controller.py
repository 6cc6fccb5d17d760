"""The sampled controllers on their own: stepping them on the states of a simulated run
gives exactly the commands the simulator's ECU held in that run."""

from __future__ import annotations

import numpy as np
import pytest

import airsusp
from conftest import TEST2

STATE = ["body_m", "body_vel_m_s", "wheel_m", "wheel_vel_m_s", "pressure_Pa_abs"]


def realistic(controller: str) -> airsusp.Scenario:
    # Sampled 1 kHz ECU, no delay, no noise: the ECU measures the trace's states exactly.
    return airsusp.load_scenario(TEST2, {"preset": "realistic", "controller.type": controller})


@pytest.mark.parametrize("controller", ["lqr", "skyhook", "limited_backstepping", "backstepping"])
def test_steps_on_the_runs_states_give_the_runs_commands(controller: str):
    scenario = realistic(controller)
    assert scenario.sampled and scenario.ecu_sample_rate_Hz == scenario.sample_rate_Hz
    result = airsusp.simulate(scenario, "active")
    c = airsusp.Controller(scenario)
    assert c.name == controller
    assert c.sample_period_s == 1e-3
    states = np.column_stack([result[name] for name in STATE])
    t = result["t_s"]
    # The ECU decides at every sample but the last (t = duration) before recording it.
    samples = result.rows - 1 if result.status == "ok" else result.rows
    decisions = [c.step(states[k], t_s=t[k]) for k in range(samples)]
    commands = np.array([d.command_V for d in decisions])
    # The trace records the request clipped to the inversion limit (controller.inversion_limit_V,
    # 1000 V by default), which only the unbounded thesis law reaches.
    request = result["u_request_V"]
    assert np.array_equal(np.clip(commands, -1000.0, 1000.0), request[:samples])
    if result.status == "ok":
        assert request[-1] == np.clip(commands[-1], -1000.0, 1000.0)  # held over the last period
    assert np.array_equal([d.road_mode for d in decisions], result["road_mode"][:samples])
    assert np.array_equal([d.comfort_band_m1_m for d in decisions], result["m1_m"][:samples])
    # The commands do something: the bump makes the law act within the valve's range.
    assert np.max(np.abs(commands)) > 0.5
    if controller != "backstepping":
        assert np.max(np.abs(commands)) <= 5.0


def test_reset_returns_to_rest_and_overloads_agree():
    scenario = realistic("limited_backstepping")
    result = airsusp.simulate(scenario)
    states = np.column_stack([result[name] for name in STATE])[:400]
    t = result["t_s"][:400]
    c = airsusp.Controller(scenario)
    first = [c.step(x, t_s=tk).command_V for x, tk in zip(states, t)]
    c.reset()
    again = [
        c.step(airsusp.Measurement(list(x), t_s=tk), 1e-3).command_V for x, tk in zip(states, t)
    ]
    assert first == again
    # At rest at static equilibrium the LQR asks for no flow, hence no command.
    lqr = airsusp.Controller(realistic("lqr"))
    at_rest = lqr.step([0.0, 0.0, 0.0, 0.0, scenario.static_pressure_Pa], t_s=0.0)
    assert at_rest.command_V == 0.0 and at_rest.desired_mass_flow_kg_s == 0.0
    assert not at_rest.saturated
    # A body above equilibrium makes it let air out (negative flow) and vice versa.
    high = lqr.step([0.02, 0.0, 0.0, 0.0, scenario.static_pressure_Pa], t_s=1e-3)
    lqr.reset()
    low = lqr.step([-0.02, 0.0, 0.0, 0.0, scenario.static_pressure_Pa], t_s=1e-3)
    assert high.desired_mass_flow_kg_s < 0.0 < low.desired_mass_flow_kg_s
    assert high.command_V < 0.0 < low.command_V


def test_bad_steps_raise():
    c = airsusp.Controller(realistic("skyhook"))
    with pytest.raises(ValueError, match=r"dt_s: value 0 is out of range"):
        c.step([0.0] * 5, t_s=0.0, dt_s=0.0)
    with pytest.raises(TypeError):
        c.step([0.0] * 4, t_s=0.0)  # the state has five components
    assert "skyhook" in repr(c) and "1000 Hz" in repr(c)


@pytest.mark.parametrize("controller", ["lqr", "skyhook", "limited_backstepping", "backstepping"])
def test_an_unusable_measurement_is_refused_and_leaves_the_controller_as_it_was(controller: str):
    s = realistic(controller)
    p0 = s.static_pressure_Pa
    used, fresh = airsusp.Controller(s), airsusp.Controller(s)
    good = [0.02, 0.0, 0.0, 0.0, p0]
    assert used.step(good, t_s=0.001).command_V == fresh.step(good, t_s=0.001).command_V
    nan = float("nan")
    bad = [
        ([nan] * 5, 0.002, r"x\[0\] x1 \(body position\): value nan m is not finite"),
        ([0.02, 0.0, 0.0, float("inf"), p0], 0.002, r"x\[3\] .* is not finite"),
        ([0.02, 0.0, 0.0, 0.0, 0.0], 0.002, r"x\[4\] P \(spring pressure\): value 0 Pa is not positive"),
        ([0.02, 0.0, 0.0, 0.0, -1.0], 0.002, r"value -1 Pa is not positive; accepted \(0, 1e8\]"),
        # Finite but beyond any sensor: a 1e6 m reading used to hold lqr at -5 V for good.
        ([1e6, 0.0, 0.0, 0.0, p0], 0.002, r"x\[0\] x1 \(body position\): value 1000000 m is out of range; accepted \[-10, 10\] m"),
        ([0.0, 0.0, 0.0, 1e154, p0], 0.002, r"x\[3\] .* is out of range; accepted \[-100, 100\] m/s"),
        ([0.0, 0.0, 0.0, 0.0, 1e9], 0.002, r"x\[4\] .* is out of range; accepted \(0, 1e8\] Pa"),
        (good, nan, r"t_s: value nan s is not finite"),
    ]
    for x, t, message in bad:
        with pytest.raises(ValueError, match="^measured: .*" + message):
            used.step(x, t_s=t)
    with pytest.raises(ValueError, match=r"supply_pressure_Pa: value -5 Pa is out of range"):
        used.step(good, t_s=0.002, supply_pressure_Pa=-5.0)
    # Nothing of the refused samples stayed in the law's filters and integrators.
    for k in range(2, 6):
        a = used.step(good, t_s=k * 1e-3)
        b = fresh.step(good, t_s=k * 1e-3)
        assert np.isfinite(a.command_V)
        assert (a.command_V, a.desired_mass_flow_kg_s) == (b.command_V, b.desired_mass_flow_kg_s)


def test_with_a_reservoir_the_controller_inverts_at_the_measured_supply():
    # docs/scenarios.md's small tank under test 2's bump: the valve draws the tank down.
    s = airsusp.load_scenario(
        {
            "name": "small_tank",
            "systems": "active",
            "preset": "realistic",
            "supply": {
                "reservoir": True,
                "volume_m3": 0.002,
                "initial_pressure_bar": 10,
                "compressor_flow_g_s": 2,
                "cut_in_bar": 9.9,
                "cut_out_bar": 10,
            },
            "road": {"type": "bump", "start_s": 0.5, "height_m": 0.05, "frequency_Hz": 4},
        }
    )
    r = airsusp.simulate(s)
    assert r.status == "ok"
    supply = r["supply_Pa_abs"]
    assert supply[0] == 10e5 and supply.min() < 9.9e5
    # The compressor switches on at the cut-in pressure, as the trace's flag shows.
    switches = r.compressor_switches
    assert switches and switches[0]["on"] is True
    assert switches[0]["supply_pressure_Pa"] == pytest.approx(9.9e5, rel=1e-6)
    on = r["compressor_on"]
    first_on = r["t_s"][np.argmax(on > 0.5)]
    assert switches[0]["t_s"] <= first_on < switches[0]["t_s"] + 1e-3

    states = np.column_stack([r[name] for name in STATE])
    samples = r.rows - 1
    c = airsusp.Controller(s)
    measured = [
        c.step(states[k], t_s=r["t_s"][k], supply_pressure_Pa=supply[k]).command_V
        for k in range(samples)
    ]
    assert np.array_equal(measured, r["u_request_V"][:samples])
    c.reset()
    fixed = [c.step(states[k], t_s=r["t_s"][k]).command_V for k in range(samples)]
    assert not np.array_equal(fixed, measured)  # at the model's 10 bar the inversion differs
