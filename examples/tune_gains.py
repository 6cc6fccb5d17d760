#!/usr/bin/env python3
"""Tunes the two gains of the skyhook controller, its sky damping c_sky and the bandwidth λ
of its pressure loop, for ride comfort with scipy.optimize.

    /usr/bin/python3 examples/tune_gains.py [--max-evaluations N] [--road-class C]

The car is the `realistic` preset (±5 V valve with a 60 Hz spool, 1 kHz ECU) on an ISO 8608
road at 50 km/h. The objective is the ISO 2631-1 weighted RMS body acceleration a_w, with a
penalty where the travel uses more of the stroke than the passive car does on the same road
(comfort bought with the bump stops is no comfort). Nelder-Mead searches log(c_sky, λ).
"""

from __future__ import annotations

import argparse
import math

import numpy as np
from scipy import optimize

import airsusp

START = {"sky_damping_N_s_m": 10000.0, "pressure_loop_1_s": 60.0}  # SkyhookParams defaults
PENALTY = 10.0  # [m/s² per unit of stroke fraction above the passive car's]


def road(road_class: str, duration_s: float) -> airsusp.Scenario:
    return airsusp.load_scenario(
        {
            "name": f"iso8608_{road_class}_50kmh",
            "description": f"ISO 8608 class {road_class} road at 50 km/h",
            "preset": "realistic",
            "duration_s": duration_s,
            "controller": {"type": "skyhook"},
            "road": {"type": "iso8608", "road_class": road_class, "speed_m_s": 50 / 3.6, "seed": 1},
        }
    )


def stroke_used(metrics: dict) -> float:
    return max(metrics["stroke_used_extension"], metrics["stroke_used_compression"])


class Objective:
    """a_w of the active car with gains exp(z), plus the stroke penalty; counts its calls."""

    def __init__(self, scenario: airsusp.Scenario) -> None:
        self.scenario = scenario
        self.passive_stroke = stroke_used(airsusp.simulate(scenario, "passive").metrics)
        self.evaluations = 0

    def gains(self, z: np.ndarray) -> dict[str, float]:
        return {key: float(math.exp(v)) for key, v in zip(START, z)}

    def metrics(self, z: np.ndarray) -> dict:
        overrides = {f"controller.skyhook.{k}": v for k, v in self.gains(z).items()}
        return airsusp.simulate(self.scenario.with_overrides(overrides), "active").metrics

    def __call__(self, z: np.ndarray) -> float:
        self.evaluations += 1
        m = self.metrics(z)
        if m["status"] != "ok":
            return 1e3  # a run that cannot finish is the worst possible
        excess = max(0.0, stroke_used(m) - self.passive_stroke)
        return m["weighted_rms_body_accel_m_s2"] + PENALTY * excess


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--max-evaluations", type=int, default=60, help="simulations at most")
    parser.add_argument("--road-class", default="C", help="ISO 8608 class A-H")
    parser.add_argument("--duration", type=float, default=4.0, help="simulated time [s]")
    args = parser.parse_args()

    scenario = road(args.road_class, args.duration)
    objective = Objective(scenario)
    passive = airsusp.simulate(scenario, "passive").metrics
    z0 = np.log(list(START.values()))
    start = objective(z0)
    found = optimize.minimize(
        objective,
        z0,
        method="Nelder-Mead",
        options={"maxfev": args.max_evaluations, "xatol": 1e-3, "fatol": 1e-5,
                 "initial_simplex": [z0, z0 + [0.7, 0.0], z0 + [0.0, 0.7]]},
    )
    best = objective.gains(found.x)
    m = objective.metrics(found.x)

    def gains_text(g: dict[str, float]) -> str:
        return f"c_sky {g['sky_damping_N_s_m']:.0f} N s/m, lambda {g['pressure_loop_1_s']:.1f} 1/s"

    def run_text(r: dict) -> str:
        a_w = r["weighted_rms_body_accel_m_s2"]
        return f"a_w {a_w:.4f} m/s², stroke used {stroke_used(r):.3f}"

    print(f"{scenario.description}, realistic preset, skyhook; {objective.evaluations} objective evaluations")
    print(f"passive:     {run_text(passive)}")
    print(f"start gains: {gains_text(START)} -> objective {start:.4f}")
    print(f"tuned gains: {gains_text(best)} -> objective {found.fun:.4f}")
    peak = m["max_abs_body_accel_m_s2"]
    print(f"tuned run:   {run_text(m)}, peak {peak:.3f} m/s², {m['status']}")


if __name__ == "__main__":
    main()
