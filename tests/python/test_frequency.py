"""airsusp.frequency and airsusp.psd: the passive thesis car against the 2-DOF quarter
car's transfer functions, and Welch's PSD keeping a signal's variance."""

import cmath
import math
import os

import numpy as np
import pytest

import airsusp

SCENARIO = os.path.join(
    os.path.dirname(__file__), "..", "..", "scenarios", "test2_bump_5cm.yaml"
)


def closed_form(f, mb=290.0, mus=59.0, k=16812.0, c=1000.0, kt=190000.0):
    s = 2j * math.pi * f
    ks = k + c * s
    x3 = kt / (mus * s * s + ks + kt - ks * ks / (mb * s * s + ks))
    x1 = ks * x3 / (mb * s * s + ks)
    return s * s * x1, x1 - x3, kt * (1 - x3)


def test_passive_linear_matches_the_closed_form_and_the_thesis_law_gets_a_note():
    out = airsusp.frequency(SCENARIO, method="linear", points=6)
    f = out["frequency_Hz"]
    assert isinstance(f, np.ndarray) and f[0] == 0.5 and f[-1] == 20.0
    curve = out["curves"]["passive/linear"]
    for i, hz in enumerate(f):
        a, z, t = closed_form(hz)
        assert curve["body_accel_gain"][i] == pytest.approx(abs(a), rel=1e-9)
        assert curve["travel_gain"][i] == pytest.approx(abs(z), rel=1e-9)
        assert curve["tyre_load_gain"][i] == pytest.approx(abs(t), rel=1e-9)
        assert curve["body_accel_phase_deg"][i] == pytest.approx(
            math.degrees(cmath.phase(a)), abs=1e-6
        )
    assert "backstepping/linear" not in out["curves"]
    assert "the loop is continuous" in out["notes"][0]


def test_bad_options_and_controllers_are_value_errors():
    with pytest.raises(ValueError, match="--f-min: value 0 Hz is not positive"):
        airsusp.frequency(SCENARIO, f_min=0.0)
    with pytest.raises(ValueError, match="--points: value 1 is out of range"):
        airsusp.frequency(SCENARIO, points=1)
    with pytest.raises(ValueError, match="value 'foo' is not a controller; accepted passive"):
        airsusp.frequency(SCENARIO, controllers=["foo"])


def test_one_controller_as_a_string_is_that_controller_not_its_letters():
    realistic = airsusp.load_scenario(SCENARIO, {"preset": "realistic"})
    out = airsusp.frequency(realistic, controllers="lqr", points=4, method="linear")
    assert set(out["curves"]) == {"passive/linear", "lqr/linear"}


def test_numbers_that_are_not_numbers_name_their_option():
    with pytest.raises(ValueError, match=r"--f-min: value 'abc' is not a number \[Hz\]"):
        airsusp.frequency(SCENARIO, f_min="abc")
    with pytest.raises(ValueError, match=r"--amplitude-m: value None is not a number \[m\]"):
        airsusp.frequency(SCENARIO, amplitude_m=None)
    import numpy as np

    out = airsusp.frequency(SCENARIO, points=np.int64(3), f_max=np.float32(10.0), method="linear")
    assert out["frequency_Hz"][0] == 0.5 and out["frequency_Hz"][-1] == 10.0


def test_a_negative_segment_length_is_a_short_value_error():
    # It used to be a TypeError whose message listed every sample of the record.
    with pytest.raises(ValueError) as error:
        airsusp.psd([0.0, 1.0] * 1500, sample_rate_Hz=1000.0, segment_samples=-1)
    assert str(error.value).startswith("segment_samples: value -1 is negative")
    assert len(str(error.value)) < 200


def test_psd_of_a_run_and_of_samples_keeps_the_variance():
    rng = np.random.default_rng(3)
    x = rng.normal(0.0, 0.5, 1 << 17)
    p = airsusp.psd(x, sample_rate_Hz=1000.0)
    assert p["segment_samples"] == 1024
    df = p["frequency_Hz"][1] - p["frequency_Hz"][0]
    assert np.sum(p["density"]) * df == pytest.approx(np.var(x), rel=0.01)
    r = airsusp.simulate(airsusp.load_scenario(SCENARIO), "passive")
    q = airsusp.psd(r, "body_accel_m_s2")
    assert q["segment_samples"] == 1024  # 3 s at 1 kHz
    assert q["frequency_Hz"][1] == pytest.approx(1000.0 / 1024)
    with pytest.raises(ValueError, match="column"):
        airsusp.psd(r)


def test_a_peak_at_the_grids_end_is_none_not_a_resonance():
    # Skyhook on the realistic car: its body displacement is largest at the grid's first
    # point, a bound rather than a resonance; the passive car peaks inside the grid.
    scenario = airsusp.load_scenario(SCENARIO, {"preset": "realistic"})
    out = airsusp.frequency(scenario, controllers=["skyhook"], method="linear")
    f = out["frequency_Hz"]
    sky = out["curves"]["skyhook/linear"]["body_resonance"]
    assert sky["found"] is False and sky["frequency_Hz"] is None
    assert sky["edge"] == "grid_lower_end" and sky["largest_at_Hz"] == f[0] == 0.5
    body = out["curves"]["passive/linear"]["body_resonance"]
    below = f < out["split_Hz"]
    x1 = out["curves"]["passive/linear"]["body_accel_gain"] / (2 * math.pi * f) ** 2
    i = int(np.argmax(np.where(below, x1, -1.0)))
    assert 0 < i and body["found"] is True and body["edge"] is None
    assert body["frequency_Hz"] == f[i]


def test_non_whole_points_are_refused_not_truncated():
    with pytest.raises(ValueError, match=r"--points: value 2.5 is not a whole number in \[2, 2000\]"):
        airsusp.frequency(SCENARIO, points=2.5, method="linear")
    with pytest.raises(ValueError, match="--f-max: value inf Hz is not a finite number"):
        airsusp.frequency(SCENARIO, f_max=math.inf, method="linear")
