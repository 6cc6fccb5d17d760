#!/usr/bin/env python3
"""Table 5.2 of the thesis (test 2, the 5 cm bump) from Python: the thesis' figures, ours,
and the improvement of the active suspension over the passive one.

    /usr/bin/python3 examples/table_5_2.py [--figures DIR]

The runs are those of `airsusp reproduce`; the figures are those of its summary.json.
"""

from __future__ import annotations

import argparse

import airsusp

# Table 5.2 of the thesis: (quantity, summary.json key, unit, thesis passive, thesis active).
THESIS = [
    ("max \\|body acceleration\\|", "max_abs_body_accel_m_s2", "m/s²", 4.05, 1.39),
    ("max travel (extension)", "max_travel_m", "m", 0.0386, 0.0139),
]


def improvement_percent(passive: float, active: float) -> float:
    """1 − |active| / |passive|, in percent (summary.md's definition)."""
    return 100.0 * (1.0 - abs(active) / abs(passive))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--figures", metavar="DIR", help="save Figs. 5.8 and 5.9 there (PNG)")
    args = parser.parse_args()

    test2 = next(s for s in airsusp.thesis_scenarios() if s.name == "test2_bump_5cm")
    report = airsusp.run(test2)
    passive = report["test2_bump_5cm/passive"]
    active = report["test2_bump_5cm/active"]

    print(f"Table 5.2 - {test2.description}")
    print()
    print(
        "| quantity | thesis passive | airsusp passive | thesis active | airsusp active "
        "| improvement |"
    )
    print("|---|---|---|---|---|---|")
    for name, key, unit, thesis_passive, thesis_active in THESIS:
        ours_passive, ours_active = passive[key], active[key]
        deviation = 100.0 * (ours_active / thesis_active - 1.0)
        print(
            f"| {name} [{unit}] | {thesis_passive:g} | {ours_passive:.5g} | {thesis_active:g} "
            f"| {ours_active:.5g} ({deviation:+.1f} %) "
            f"| {improvement_percent(ours_passive, ours_active):.1f} % |"
        )
    print()
    print(f"active: {active['status']} at t = {active['t_end_s']:.4f} s; "
          f"a_w {active['weighted_rms_body_accel_m_s2']:.3f} m/s² "
          f"(passive {passive['weighted_rms_body_accel_m_s2']:.3f})")

    if args.figures:
        figures = airsusp.plot(report, ["travel", "body_accel"], out_dir=args.figures, format="png")
        print(f"figures: {', '.join(figures)} in {args.figures}")


if __name__ == "__main__":
    main()
