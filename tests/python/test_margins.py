"""`airsusp margins` against an independent computation in numpy and SciPy.

From the blocks the C++ exports (the continuous plant, the controller linearised by finite
differences and its valve inversion) this file recomputes, its own way:
 - the zero-order hold (scipy.signal.cont2discrete);
 - the loop broken at the valve command, assembled here with a delay line of its own (on
   the five measurements, where the C++ delays the one command), and
   its frequency response as the product of the controller's and the plant's transfer
   functions, L(z) = −(1/G̃) (Dc + Cc (zI − Ac)⁻¹ Bc) z^{−d} C (zI − Ad)⁻¹ Bd;
 - the closed-loop poles (numpy.linalg.eigvals) and every margin: crossings on a dense
   grid refined by scipy.optimize.brentq, the disk margin's peak by minimize_scalar;
 - for the thesis' constant-area spring, the linear plant written from SPEC §1 and the LQR
   gain from scipy.linalg.solve_discrete_are with the sampled cost built by Van Loan's
   formula.
The acceptance figures of the realistic preset are asserted on these numbers, not on the
C++'s. Conventions: include/airsusp/analysis/linear_loop.hpp and margins.hpp.
"""

from __future__ import annotations

import functools
import json
import math
from dataclasses import dataclass
from typing import Callable, Optional

import numpy as np
import pytest
import scipy.linalg
import scipy.optimize
import scipy.signal

import airsusp
from conftest import TEST2, cli_error, run_cli

SIDES = ("charging", "venting")
MEASURED = 5  # y = (x1, x2, x3, x4, P)

# The set-ups checked. Values as a scenario file would write them.
CASES = {
    # The realistic preset's default controller (LQR) at the nominal car.
    "lqr": {"preset": "realistic"},
    "skyhook": {"preset": "realistic", "controller.type": "skyhook"},
    "limited_backstepping": {"preset": "realistic", "controller.type": "limited_backstepping"},
    # The plant perturbed away from the design: two samples of delay the design does not
    # know, a heavier body, a slower spool.
    "perturbed": {
        "preset": "realistic",
        "ecu.delay_samples": 2,
        "vehicle.sprung_mass_kg": 450,
        "valve.spool_natural_frequency_Hz": 45,
    },
    # The thesis' plant (constant-area spring, no spool, no table) under a sampled LQR.
    "thesis_lqr": {"ecu.sampled": True, "controller.type": "lqr"},
}


@functools.lru_cache(maxsize=None)
def report(case: str) -> dict:
    return airsusp.margins(airsusp.load_scenario(TEST2, dict(CASES[case])))


# ---------------------------------------------------------------------------------------
# The loop, assembled here from the exported blocks.


@dataclass
class Blocks:
    T: float
    d: int
    a: np.ndarray  # continuous plant
    b: np.ndarray
    ad: np.ndarray  # held plant (as exported)
    bd: np.ndarray
    ac: np.ndarray  # controller
    bc: np.ndarray
    cc: np.ndarray
    dc: np.ndarray
    inversion: float  # 1/G̃ [V per kg/s]

    @property
    def n(self) -> int:
        return self.a.shape[0]

    @property
    def m(self) -> int:
        return self.ac.shape[0]


def blocks(loop: dict) -> Blocks:
    m = loop["controller_states"]
    return Blocks(
        T=loop["sample_period_s"],
        d=loop["delay_samples"],
        a=np.array(loop["plant_a"], dtype=float),
        b=np.array(loop["plant_b"], dtype=float),
        ad=np.array(loop["plant_ad"], dtype=float),
        bd=np.array(loop["plant_bd"], dtype=float),
        ac=np.array(loop["controller_a"], dtype=float).reshape(m, m),
        bc=np.array(loop["controller_b"], dtype=float).reshape(m, MEASURED),
        cc=np.array(loop["controller_c"], dtype=float).reshape(m),
        dc=np.array(loop["controller_d"], dtype=float),
        inversion=loop["controller_inversion_V_kg_s"],
    )


def assemble(b: Blocks) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The open loop z_{k+1} = F z + g v, u_c = h z with z = (x, y_{k−1}, …, y_{k−d}, ξ):
    the plant held, a shift register of the measurement, the controller fed y_{k−d}."""
    n, m, d = b.n, b.m, b.d
    size = n + MEASURED * d + m
    x = slice(0, n)
    xi = slice(n + MEASURED * d, size)

    def delayed(i: int) -> slice:  # y_{k−i}, i = 1..d
        start = n + MEASURED * (i - 1)
        return slice(start, start + MEASURED)

    # The measurement the controller sees, y_{k−d}, as a row block on z.
    seen = np.zeros((MEASURED, size))
    if b.d == 0:
        seen[:, :MEASURED] = np.eye(MEASURED)
    else:
        seen[:, delayed(d)] = np.eye(MEASURED)
    f = np.zeros((size, size))
    f[x, x] = b.ad
    for i in range(1, d + 1):
        if i == 1:
            f[delayed(1), :MEASURED] = np.eye(MEASURED)  # y_k = (x1, x2, x3, x4, P)_k
        else:
            f[delayed(i), delayed(i - 1)] = np.eye(MEASURED)
    f[xi, :] += b.bc @ seen
    f[xi, xi] += b.ac
    g = np.zeros(size)
    g[x] = b.bd
    h = b.inversion * (b.dc @ seen)
    h[xi] += b.inversion * b.cc
    return f, g, h


def loop_response(b: Blocks, f_Hz: np.ndarray) -> np.ndarray:
    """L(e^{jωT}) as the product of transfer functions, without the assembled F:
    −(1/G̃) K(z) z^{−d} P(z), P = C (zI − Ad)⁻¹ Bd, K = Dc + Cc (zI − Ac)⁻¹ Bc."""
    f_Hz = np.atleast_1d(np.asarray(f_Hz, dtype=float))
    z = np.exp(2j * np.pi * f_Hz * b.T)
    shifted = z[:, None, None] * np.eye(b.n) - b.ad
    plant = np.linalg.solve(shifted, np.broadcast_to(b.bd, (len(z), b.n))[..., None])[..., 0]
    y = plant[:, :MEASURED]  # the measured states' response to the command
    k = np.broadcast_to(b.dc, (len(z), MEASURED)).astype(complex)
    if b.m > 0:
        shifted = z[:, None, None] * np.eye(b.m) - b.ac
        filt = np.linalg.solve(shifted, np.broadcast_to(b.bc, (len(z), b.m, MEASURED)))
        k = k + np.einsum("j,fjc->fc", b.cc, filt)
    return -b.inversion * np.einsum("fc,fc->f", k, y) * z ** (-b.d)


# ---------------------------------------------------------------------------------------
# Margins, found here.


@dataclass
class Margins:
    gain_up_dB: Optional[float]
    gain_up_Hz: Optional[float]
    gain_down_dB: Optional[float]
    gain_down_Hz: Optional[float]
    phase_deg: Optional[float]
    phase_Hz: Optional[float]
    delay_ms: Optional[float]
    delay_Hz: Optional[float]
    disk: float
    disk_gain_dB: Optional[float]
    disk_phase_deg: float
    disk_Hz: float
    gain_crossovers_Hz: list
    phase_crossovers_Hz: list


def crossings(fun: Callable[[float], float], f: np.ndarray, values: np.ndarray) -> list:
    """The roots of fun between the grid points where `values` (fun on f) changes sign."""
    out = []
    for i in np.nonzero(np.sign(values[1:]) != np.sign(values[:-1]))[0]:
        out.append(scipy.optimize.brentq(fun, f[i], f[i + 1], xtol=1e-14, rtol=1e-13))
    return out


def margins_of(b: Blocks) -> Margins:
    nyquist = 0.5 / b.T
    # Log-spaced below, linear above: 40000 points from 0.1 mHz to just short of Nyquist,
    # where L is real by symmetry and handled on its own.
    f = np.unique(
        np.concatenate(
            [np.geomspace(1e-4, nyquist, 30000), np.linspace(1.0, nyquist, 10000)]
        )
    )
    f = f[f < nyquist * (1 - 1e-7)]
    l = loop_response(b, f)

    def one(hz: float) -> complex:
        return complex(loop_response(b, np.array([hz]))[0])

    # Phase crossovers: L real and negative; the loop gain −1/L there puts a pole on the
    # unit circle.
    phase_crossovers = [
        hz for hz in crossings(lambda hz: one(hz).imag, f, l.imag) if one(hz).real < 0.0
    ]
    at_nyquist = one(nyquist)
    assert abs(at_nyquist.imag) <= 1e-9 * abs(at_nyquist)
    if at_nyquist.real < 0.0:
        phase_crossovers.append(nyquist)
    gains = [(-1.0 / one(hz).real, hz) for hz in phase_crossovers]
    up = [(20 * math.log10(k), hz) for k, hz in gains if k > 1.0]
    down = [(-20 * math.log10(k), hz) for k, hz in gains if k < 1.0]
    gain_up = min(up) if up else (None, None)
    gain_down = min(down) if down else (None, None)

    # Gain crossovers: |L| = 1; the phase margin nearest zero, the smallest delay margin.
    gain_crossovers = crossings(lambda hz: abs(one(hz)) - 1.0, f, np.abs(l) - 1.0)
    phase = (None, None)
    delay = (None, None)
    for hz in gain_crossovers:
        angle = np.angle(one(hz))  # (−π, π]
        pm = math.degrees(angle + math.pi)  # (0°, 360°]
        if pm > 180.0:
            pm -= 360.0
        if phase[0] is None or abs(pm) < abs(phase[0]):
            phase = (pm, hz)
        lag = (angle + math.pi) % (2 * math.pi)  # the extra phase lag that makes L = −1
        ms = 1e3 * lag / (2 * math.pi * hz)
        if delay[0] is None or ms < delay[0]:
            delay = (ms, hz)

    # Balanced disk margin: α = 2 / max |(1 − L)/(1 + L)|, the grid's peak refined.
    def balanced(hz: float) -> float:
        x = one(hz)
        return abs((1 - x) / (1 + x))

    values = np.abs((1 - l) / (1 + l))
    i = int(np.argmax(values))
    refined = scipy.optimize.minimize_scalar(
        lambda u: -balanced(math.exp(u)),
        bounds=(math.log(f[max(i - 1, 0)]), math.log(f[min(i + 1, len(f) - 1)])),
        method="bounded",
        options={"xatol": 1e-12},
    )
    peak, peak_Hz = values[i], f[i]
    if -refined.fun > peak:
        peak, peak_Hz = -refined.fun, math.exp(refined.x)
    if balanced(nyquist) > peak:
        peak, peak_Hz = balanced(nyquist), nyquist
    alpha = 2.0 / peak
    return Margins(
        gain_up_dB=gain_up[0],
        gain_up_Hz=gain_up[1],
        gain_down_dB=gain_down[0],
        gain_down_Hz=gain_down[1],
        phase_deg=phase[0],
        phase_Hz=phase[1],
        delay_ms=delay[0],
        delay_Hz=delay[1],
        disk=alpha,
        disk_gain_dB=20 * math.log10((2 + alpha) / (2 - alpha)) if alpha < 2 else None,
        disk_phase_deg=math.degrees(2 * math.atan(alpha / 2)),
        disk_Hz=peak_Hz,
        gain_crossovers_Hz=gain_crossovers,
        phase_crossovers_Hz=phase_crossovers,
    )


def worst_of(a: Margins, b: Margins) -> dict:
    """Per figure the smaller margin of the two sides; the phase margin nearest zero."""

    def smaller(x: Optional[float], y: Optional[float]) -> Optional[float]:
        return y if x is None else x if y is None else min(x, y)

    phases = [p for p in (a.phase_deg, b.phase_deg) if p is not None]
    return {
        "gain_margin_up_dB": smaller(a.gain_up_dB, b.gain_up_dB),
        "gain_margin_down_dB": smaller(a.gain_down_dB, b.gain_down_dB),
        "phase_margin_deg": min(phases, key=abs) if phases else None,
        "delay_margin_ms": smaller(a.delay_ms, b.delay_ms),
        "disk_margin": min(a.disk, b.disk),
        "disk_gain_margin_dB": smaller(a.disk_gain_dB, b.disk_gain_dB),
    }


@functools.lru_cache(maxsize=None)
def found(case: str, side: str) -> Margins:
    return margins_of(blocks(report(case)["loops"][side]))


def spectral_radius(f: np.ndarray, g: np.ndarray, h: np.ndarray, gain: float = 1.0) -> float:
    """max |z| of the loop closed with `gain` at the valve command: F + gain g h."""
    return float(np.max(np.abs(np.linalg.eigvals(f + gain * np.outer(g, h)))))


def assert_close(mine: Optional[float], cpp: Optional[float], tolerance: float, what: str):
    """Both none (unbounded), or both numbers within `tolerance`."""
    assert (mine is None) == (cpp is None), f"{what}: here {mine}, C++ {cpp}"
    if mine is not None:
        assert abs(mine - cpp) <= tolerance, f"{what}: here {mine}, C++ {cpp}"


# Scales of the plant's states for comparing matrices entry by entry: 1 cm, 0.1 m/s, 0.1 bar,
# 1 V of spool travel, 1000 V/s of its rate (ωn · 1 V at 60 Hz is 377 V/s).
STATE_SCALE = {
    "x1_m": 1e-2,
    "x2_m_s": 1e-1,
    "x3_m": 1e-2,
    "x4_m_s": 1e-1,
    "P_Pa": 1e4,
    "s_V": 1.0,
    "s_rate_V_s": 1e3,
}


def scaled(loop: dict, matrix: np.ndarray) -> np.ndarray:
    """D⁻¹ M D (a matrix) or D⁻¹ v (a vector, per V) in the state scales above."""
    s = np.array([STATE_SCALE[name] for name in loop["plant_states"]])
    return matrix / s[:, None] * s[None, :] if matrix.ndim == 2 else matrix / s


CASE_SIDES = [(case, side) for case in CASES for side in SIDES]


# ---------------------------------------------------------------------------------------
# 1. The zero-order hold.


@pytest.mark.parametrize("case,side", CASE_SIDES)
def test_the_hold_is_scipys_zero_order_hold(case: str, side: str):
    loop = report(case)["loops"][side]
    b = blocks(loop)
    assert loop["plant_states"][:MEASURED] == ["x1_m", "x2_m_s", "x3_m", "x4_m_s", "P_Pa"]
    assert b.T == 1e-3 and b.d == (2 if case == "perturbed" else 0)
    ad, bd, *_ = scipy.signal.cont2discrete(
        (b.a, b.b[:, None], np.eye(b.n), np.zeros((b.n, 1))), b.T, method="zoh"
    )
    # In the state scales, entries of O(1): measured ≤ 2e-15 apart (scipy's own error
    # against a 50-digit mpmath.expm is 8e-15). Eigen's exponential of the unbalanced matrix
    # was 1.5e-8 off here (e^{AT}'s ∂x2/∂P 9e-6 off relatively) before the analysis balanced it.
    np.testing.assert_allclose(scaled(loop, b.ad), scaled(loop, ad), rtol=0, atol=1e-12)
    np.testing.assert_allclose(scaled(loop, b.bd), scaled(loop, bd[:, 0]), rtol=0, atol=1e-12)


# ---------------------------------------------------------------------------------------
# 2. The loop assembled here, its response and its poles.


@pytest.mark.parametrize("case,side", CASE_SIDES)
def test_the_loop_assembled_here_is_the_cpps_and_its_response_the_product(case: str, side: str):
    loop = report(case)["loops"][side]
    b = blocks(loop)
    f, g, h = assemble(b)
    assert f.shape == (b.n + MEASURED * b.d + b.m,) * 2
    # The C++'s open loop is the undelayed one (its delay is the factor z^−d): the same
    # products of the same blocks as this assembly without the delay line, equal to rounding
    # (measured: equal bit for bit).
    f0, g0, h0 = assemble(Blocks(**{**b.__dict__, "d": 0}))
    np.testing.assert_allclose(np.array(loop["open_a"]), f0, rtol=1e-14, atol=0)
    np.testing.assert_allclose(np.array(loop["open_b"]), g0, rtol=1e-14, atol=0)
    np.testing.assert_allclose(np.array(loop["open_c"]), h0, rtol=1e-14, atol=0)
    # −h (zI − F)⁻¹ g against the transfer functions' product: measured ≤ 1.2e-12 apart.
    hz = np.array([1e-3, 0.1, 1.5, 9.0, 27.0, 85.0, 300.0, 499.0])
    state_space = np.array(
        [-(h @ np.linalg.solve(z * np.eye(len(f)) - f, g)) for z in np.exp(2j * np.pi * hz * b.T)]
    )
    np.testing.assert_allclose(loop_response(b, hz), state_space, rtol=1e-9)


@pytest.mark.parametrize("case,side", CASE_SIDES)
def test_closed_loop_poles_are_the_eigenvalues_of_the_loop_assembled_here(case: str, side: str):
    m = report(case)
    b = blocks(m["loops"][side])
    f, g, h = assemble(b)
    mine = np.linalg.eigvals(f + np.outer(g, h))
    cpp = m[side]
    assert cpp["spectral_radius"] == pytest.approx(np.max(np.abs(mine)), abs=1e-12)
    assert cpp["stable"] is bool(np.max(np.abs(mine)) < 1.0) is True
    # Poles at z ≈ 0 (the delay line's, defective) split by rounding into a ring of radius
    # ~ sqrt(eps): compared by count. The C++ lists one of each conjugate pair. Its closed
    # loop delays the one command, d states, where this one delays the five measurements.
    listed = [complex(p["z_real"], p["z_imag"]) for p in cpp["poles"]]
    near_origin = cpp["poles_at_origin"] + sum(
        2 if z.imag > 0 else 1 for z in listed if abs(z) <= 1e-3
    )
    assert near_origin == np.sum(np.abs(mine) <= 1e-3) - (MEASURED - 1) * b.d
    resolved = [z for z in listed if abs(z) > 1e-3]
    upper = mine[(np.abs(mine) > 1e-3) & (mine.imag >= 0)]
    assert len(resolved) == len(upper)
    for p in (p for p in cpp["poles"] if abs(complex(p["z_real"], p["z_imag"])) > 1e-3):
        z = complex(p["z_real"], p["z_imag"])
        nearest = upper[np.argmin(np.abs(upper - z))]
        # Measured ≤ 7e-13; Eigen's eigensolver on the unbalanced matrix was up to 5e-7 off
        # (the 0.03 Hz pole's frequency 0.4 % off) before the analysis balanced it.
        assert abs(z - nearest) <= 1e-10, (z, nearest)
        s = np.log(nearest) / b.T
        assert p["s_real_1_s"] + 1j * p["s_imag_rad_s"] == pytest.approx(s, rel=1e-8)
        assert p["frequency_Hz"] == pytest.approx(abs(s) / (2 * np.pi), rel=1e-8)
        assert p["damping"] == pytest.approx(-s.real / abs(s), abs=1e-9)


@pytest.mark.parametrize("case", ["lqr", "skyhook", "limited_backstepping", "thesis_lqr"])
def test_both_valve_sides_give_one_loop_when_the_design_is_the_plant(case: str):
    # The law inverts the design's valve, the plant's valve undoes it: on each side the flow
    # gain G and the inversion 1/G̃ cancel, and the two sides are one loop.
    loops = report(case)["loops"]
    poles = []
    for side in SIDES:
        assert loops[side]["controller_inversion_V_kg_s"] * loops[side][
            "plant_flow_gain_kg_sV"
        ] == pytest.approx(1.0, rel=1e-6)
        f, g, h = assemble(blocks(loops[side]))
        poles.append(np.sort_complex(np.linalg.eigvals(f + np.outer(g, h))))
    np.testing.assert_allclose(poles[0], poles[1], rtol=0, atol=1e-8)


# ---------------------------------------------------------------------------------------
# 3. The margins, found here.


@pytest.mark.parametrize("case,side", CASE_SIDES)
def test_margins_found_here_are_the_cpps(case: str, side: str):
    mine, cpp = found(case, side), report(case)[side]
    # Tolerances as the acceptance needs them; measured over these ten loops: gain margins
    # ≤ 3e-12 dB apart, disk gain margins ≤ 6e-12 dB, phase margins ≤ 6e-12°, disk phase
    # margins ≤ 2e-11°, delay margins and disk margins α ≤ 3e-13 relative, crossover
    # frequencies ≤ 2e-13 relative, the disk's peak frequency (a flat peak) ≤ 3e-6 relative.
    assert_close(mine.gain_up_dB, cpp["gain_margin_up_dB"], 0.5, "gain margin up")
    assert_close(mine.gain_down_dB, cpp["gain_margin_down_dB"], 0.5, "gain margin down")
    assert_close(mine.phase_deg, cpp["phase_margin_deg"], 2.0, "phase margin")
    assert_close(mine.delay_ms, cpp["delay_margin_ms"], 0.02 * (mine.delay_ms or 0), "delay")
    assert_close(mine.disk_gain_dB, cpp["disk_gain_margin_dB"], 0.5, "disk gain margin")
    assert mine.disk == pytest.approx(cpp["disk_margin"], rel=0.01)
    assert mine.disk_phase_deg == pytest.approx(cpp["disk_phase_margin_deg"], abs=2.0)
    for hz, key in [
        (mine.gain_up_Hz, "gain_margin_up_Hz"),
        (mine.gain_down_Hz, "gain_margin_down_Hz"),
        (mine.phase_Hz, "phase_margin_Hz"),
        (mine.delay_Hz, "delay_margin_Hz"),
        (mine.disk_Hz, "disk_margin_Hz"),
    ]:
        assert_close(hz, cpp[key], 0.01 * (hz or 0), key)
    # Every crossing, from 0.1 mHz (the C++ searches from 1 mHz) to the Nyquist frequency.
    for hz, key in [
        (mine.gain_crossovers_Hz, "gain_crossovers_Hz"),
        (mine.phase_crossovers_Hz, "phase_crossovers_Hz"),
    ]:
        assert len(hz) == len(cpp[key]), (key, hz, cpp[key])
        np.testing.assert_allclose(cpp[key], hz, rtol=0.01, err_msg=key)


@pytest.mark.parametrize("case", list(CASES))
def test_worst_of_both_sides_is_the_cpps(case: str):
    worst = worst_of(found(case, "charging"), found(case, "venting"))
    cpp = report(case)["worst"]
    for key in ("gain_margin_up_dB", "gain_margin_down_dB", "disk_gain_margin_dB"):
        assert_close(worst[key], cpp[key], 0.5, key)
    assert_close(worst["phase_margin_deg"], cpp["phase_margin_deg"], 2.0, "phase margin")
    delay = worst["delay_margin_ms"]
    assert_close(delay, cpp["delay_margin_ms"], 0.02 * delay, "delay margin")
    assert worst["disk_margin"] == pytest.approx(cpp["disk_margin"], rel=0.01)


@pytest.mark.parametrize("case,side", CASE_SIDES)
def test_the_margins_bound_the_gains_and_delays_that_keep_the_loop_stable(case: str, side: str):
    # What the margins mean, seen on the closed loop's eigenvalues: a loop gain 1 % inside
    # the gain margin is stable and 1 % beyond it is not; every whole number of samples of
    # extra delay below the delay margin is stable and the first beyond it is not.
    b = blocks(report(case)["loops"][side])
    mine = found(case, side)
    f, g, h = assemble(b)
    assert spectral_radius(f, g, h) < 1.0
    if mine.gain_up_dB is not None:
        k = 10 ** (mine.gain_up_dB / 20)
        assert spectral_radius(f, g, h, 0.99 * k) < 1.0 < spectral_radius(f, g, h, 1.01 * k)
    else:
        assert all(spectral_radius(f, g, h, k) < 1.0 for k in (2.0, 10.0, 100.0))
    if mine.gain_down_dB is not None:
        k = 10 ** (-mine.gain_down_dB / 20)
        assert spectral_radius(f, g, h, 1.01 * k) < 1.0 < spectral_radius(f, g, h, 0.99 * k)
    else:  # stable down to a thousandth of the gain
        assert all(spectral_radius(f, g, h, k) < 1.0 for k in (0.5, 0.1, 0.01, 0.001))
    inside = int(mine.delay_ms * 1e-3 / b.T)  # whole samples below the delay margin
    assert inside * b.T < mine.delay_ms * 1e-3 < (inside + 1) * b.T
    for extra, stable in ((inside, True), (inside + 1, False)):
        delayed = Blocks(**{**b.__dict__, "d": b.d + extra})
        assert (spectral_radius(*assemble(delayed)) < 1.0) is stable, extra


# ---------------------------------------------------------------------------------------
# 4. The thesis' plant linearised from SPEC §1, and its LQR.

# Table A.1 (SPEC §1).
MB_KG, MUS_KG, KA_N_M, CA_NS_M, KT_N_M = 290.0, 59.0, 20000.0, 1000.0, 190000.0
AMAX_M2, UMAX_V, KAPPA, R_J_KGK, T_K = 3e-5, 5.0, 1.4, 287.0, 290.0
PATM_PA, PS_PA, AREA_M2, V0_M3, G_M_S2 = 1e5, 10e5, 0.0075, 0.0011, 9.81


def thesis_plant() -> tuple[np.ndarray, np.ndarray, float]:
    """x' = A x + b ṁ about rest, x = (x1, x2, x3, x4, P), and P0 = Patm + Mb g / A:
    Mb x2' = −Ka ζ − Ca ζ' + A p,  Mus x4' = Ka ζ + Ca ζ' − Kt x3 − A p,
    p' = (k R T / V0) ṁ − (k P0 A / V0) ζ'."""
    p0 = PATM_PA + MB_KG * G_M_S2 / AREA_M2
    zeta = np.array([1.0, 0.0, -1.0, 0.0, 0.0])
    zeta_rate = np.array([0.0, 1.0, 0.0, -1.0, 0.0])
    pressure = np.array([0.0, 0.0, 0.0, 0.0, 1.0])
    a = np.zeros((5, 5))
    a[0, 1] = 1.0
    a[1] = (-KA_N_M * zeta - CA_NS_M * zeta_rate + AREA_M2 * pressure) / MB_KG
    a[2, 3] = 1.0
    a[3] = (KA_N_M * zeta + CA_NS_M * zeta_rate - AREA_M2 * pressure) / MUS_KG
    a[3, 2] -= KT_N_M / MUS_KG
    a[4] = -KAPPA * p0 * AREA_M2 / V0_M3 * zeta_rate
    b = np.zeros(5)
    b[4] = KAPPA * R_J_KGK * T_K / V0_M3
    return a, b, p0


def choked_flow_gain(upstream_Pa: float) -> float:
    """∂ṁ/∂u = Amax P_up C0 φ* / umax [kg/(s V)]."""
    c0 = math.sqrt(2 * KAPPA / (R_J_KGK * T_K * (KAPPA - 1)))
    phi = math.sqrt((KAPPA - 1) / 2) * (2 / (KAPPA + 1)) ** ((KAPPA + 1) / (2 * (KAPPA - 1)))
    return AMAX_M2 * upstream_Pa * c0 * phi / UMAX_V


def test_the_thesis_plant_is_the_linear_quarter_car_and_air_spring_of_spec():
    a, b, p0 = thesis_plant()
    assert p0 == pytest.approx(4.79e5, rel=1e-3)
    scenario = airsusp.load_scenario(TEST2, dict(CASES["thesis_lqr"]))
    assert scenario.static_pressure_Pa == pytest.approx(p0, rel=1e-12)
    m = report("thesis_lqr")
    # Both sides choked at rest: σ = P0/Ps = 0.48 charging, Patm/P0 = 0.21 venting.
    for side, upstream in (("charging", PS_PA), ("venting", p0)):
        loop = m["loops"][side]
        assert loop["plant_states"] == ["x1_m", "x2_m_s", "x3_m", "x4_m_s", "P_Pa"]
        gain = choked_flow_gain(upstream)
        assert loop["plant_flow_gain_kg_sV"] == pytest.approx(gain, rel=1e-12)
        # Entries up to 356 in the state scales; measured ≤ 1e-11 apart: the flow of the
        # ±1e-12 V command that picks the side, (k R T A / V0²) ṁ, left in ∂P'/∂ζ.
        np.testing.assert_allclose(
            scaled(loop, np.array(loop["plant_a"])), scaled(loop, a), rtol=0, atol=1e-9
        )
        np.testing.assert_allclose(np.array(loop["plant_b"]), b * gain, rtol=1e-12, atol=0)


def thesis_lqr_gain(a: np.ndarray, b: np.ndarray, T: float) -> np.ndarray:
    """The sampled LQR of include/airsusp/control/lqr.hpp, here: y = (x2', ζ, x3, x2) with
    W = diag(1, 1e4, 1e3, 0) and 30 on ṁ², sampled with the hold by Van Loan's formula
    (cross term included), solved by scipy's DARE; ṁ = −K x."""
    cy = np.vstack([a[1], [1, 0, -1, 0, 0], [0, 0, 1, 0, 0], [0, 1, 0, 0, 0]])
    weights = np.diag([1.0, 1e4, 1e3, 0.0])
    n = 5
    abar = np.zeros((n + 1, n + 1))
    abar[:n, :n], abar[:n, n] = a, b
    qbar = np.zeros((n + 1, n + 1))
    qbar[:n, :n], qbar[n, n] = cy.T @ weights @ cy, 30.0
    van_loan = scipy.linalg.expm(
        np.block([[-abar.T, qbar], [np.zeros((n + 1, n + 1)), abar]]) * T
    )
    f22 = van_loan[n + 1 :, n + 1 :]
    cost = f22.T @ van_loan[: n + 1, n + 1 :]
    cost = 0.5 * (cost + cost.T)
    ad, bd = f22[:n, :n], f22[:n, n:]
    qd, nd, rd = cost[:n, :n], cost[:n, n:], cost[n:, n:]
    p = scipy.linalg.solve_discrete_are(ad, bd, qd, rd, s=nd)
    k = np.linalg.solve(rd + bd.T @ p @ bd, bd.T @ p @ ad + nd.T)[0]
    assert np.max(np.abs(np.linalg.eigvals(ad - np.outer(bd, k)))) < 1.0
    return k


def test_the_thesis_lqr_is_the_gain_of_scipys_riccati_solution():
    a, b, _ = thesis_plant()
    k = thesis_lqr_gain(a, b, 1e-3)
    for side in SIDES:
        loop = report("thesis_lqr")["loops"][side]
        # Designed without spool or delay: the levelling state (the learned P0) alone.
        assert loop["controller_states"] == 1
        # Measured ≤ 8e-12 relative apart (the finite differences of a linear law).
        np.testing.assert_allclose(loop["controller_d"], -k, rtol=1e-8)
        assert loop["controller_c"][0] == pytest.approx(k[4], rel=1e-8)


# ---------------------------------------------------------------------------------------
# 5. The acceptance figures, on the margins found here.


def test_the_realistic_lqr_meets_the_acceptance_margins():
    worst = worst_of(found("lqr", "charging"), found("lqr", "venting"))
    for side in SIDES:
        f, g, h = assemble(blocks(report("lqr")["loops"][side]))
        assert spectral_radius(f, g, h) < 1.0
    # None: no bound that way (no phase crossover bounds the gain), which meets the figure.
    assert worst["gain_margin_up_dB"] is None or worst["gain_margin_up_dB"] >= 6.0  # 11.1 dB
    assert worst["gain_margin_down_dB"] is None or worst["gain_margin_down_dB"] >= 6.0  # none
    assert worst["phase_margin_deg"] >= 40.0  # 65.0°
    assert worst["delay_margin_ms"] >= 2.0  # 6.48 ms


# ---------------------------------------------------------------------------------------
# 6. The command line.


@pytest.mark.parametrize("case", ["lqr", "perturbed"])
def test_the_command_line_prints_what_python_returns(case: str):
    sets = []
    for key, value in CASES[case].items():
        sets += ["--set", f"{key}={value}"]
    done = run_cli("margins", str(TEST2), *sets, "--json")
    assert json.loads(done.stdout) == report(case)


def test_bad_input_is_named():
    message = cli_error("margins", str(TEST2))
    assert str(TEST2) in message and "continuous" in message and "ecu.sampled" in message
    with pytest.raises(ValueError, match=r"continuous.*ecu\.sampled"):
        airsusp.margins(airsusp.load_scenario(TEST2))
    missing = TEST2.parent / "no_such_scenario.yaml"
    message = cli_error("margins", str(missing))
    assert str(missing) in message and "no such file" in message
