"""Compares the peers' runs of test 2 with airsusp's: the summary figures within a relative
tolerance, the whole 1 kHz traces (maximum deviation, printed), and the wall times as
ratios to airsusp's Google Benchmark time measured in the same invocation of bench/peers/run.

Usage: compare.py --airsusp-dir DIR --bench BENCH_JSON --results R.json [R.json ...]
                  [--traces DIR] [--rel-tol 0.005] [--systems passive,active]
Exit status 1 when a peer disagrees with airsusp on a figure, when its trace leaves SPEC §4's
tolerances (0.05 m/s², 0.5 mm at every sample) or when it reaches the road adaptation's t_SR
that airsusp does not reach (the peers keep the smooth band throughout), 0 otherwise.
"""

import argparse
import csv
import json
import math
import os
import sys

SCENARIO = "test2_bump_5cm"
FIGURES = {
    "passive": ["max_abs_body_accel_m_s2", "rms_body_accel_m_s2", "max_travel_m"],
    "active": ["max_abs_body_accel_m_s2", "rms_body_accel_m_s2", "max_travel_m", "u_min_V",
               "u_max_V"],
}
SHORT = {
    "max_abs_body_accel_m_s2": "peak \\|a\\|", "rms_body_accel_m_s2": "RMS a",
    "max_travel_m": "max travel", "u_min_V": "u min", "u_max_V": "u max",
}
TRACE_COLUMNS = {
    "passive": [("body_accel_m_s2", "m/s²"), ("travel_m", "m")],
    "active": [("body_accel_m_s2", "m/s²"), ("travel_m", "m"), ("pressure_Pa_abs", "Pa"),
               ("u_V", "V")],
}
# Whole traces must also agree within SPEC §4's tolerances for the reference traces.
TRACE_TOL = {"body_accel_m_s2": 0.05, "travel_m": 5e-4}
TOOL_ORDER = {"airsusp": 0, "SciPy": 1, "Octave": 2}


def read_csv(path):
    """Columns of a CSV (airsusp's starts with one '#' comment line) as lists of floats."""
    with open(path) as f:
        rows = [line for line in f if not line.startswith("#")]
    reader = csv.reader(rows)
    names = next(reader)
    cols = {n: [] for n in names}
    for row in reader:
        for n, x in zip(names, row):
            cols[n].append(float(x))
    return cols


def bench_times_ms(path):
    """Median (real, CPU) time per benchmark name [ms], from Google Benchmark's JSON."""
    with open(path) as f:
        data = json.load(f)
    scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}
    out = {}
    for b in data["benchmarks"]:
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        name = b.get("run_name", b["name"])
        out[name] = (b["real_time"] * scale[b["time_unit"]], b["cpu_time"] * scale[b["time_unit"]])
    return out


def times(ratio):
    """A ratio as the table shows it: 2.6×, 20×, 10 600×."""
    if ratio < 10:
        return f"{ratio:.1f}×"
    if ratio < 1000:
        return f"{ratio:.0f}×"
    return f"{ratio:,.0f}×".replace(",", " ")


def rel_diff(peer, ref):
    return abs(peer - ref) / abs(ref) if ref != 0.0 else abs(peer)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--airsusp-dir", required=True)
    ap.add_argument("--bench")
    ap.add_argument("--results", nargs="+", required=True)
    ap.add_argument("--traces")
    ap.add_argument("--rel-tol", type=float, default=0.005)
    ap.add_argument("--systems", default="passive,active")
    ap.add_argument("--t-sr", type=float, default=None, help="road adaptation's t_SR [m]")
    args = ap.parse_args(argv)

    with open(os.path.join(args.airsusp_dir, "summary.json")) as f:
        summary = json.load(f)
    bench = bench_times_ms(args.bench) if args.bench else {}
    peers = []
    for path in args.results:
        with open(path) as f:
            peers.extend(json.load(f)["results"])

    ok = True
    rows = []
    notes = []
    systems = args.systems.split(",")
    for system in systems:
        ref = summary[f"{SCENARIO}/{system}"]
        if ref["status"] != "ok":
            print(f"airsusp {system}: status {ref['status']}: {ref.get('reason')}")
            ok = False
            continue
        ref_ms, ref_cpu_ms = bench.get(f"run/{SCENARIO}/{system}", (None, None))
        ref_trace = read_csv(os.path.join(args.airsusp_dir, f"{SCENARIO}_{system}.csv"))
        smooth = system == "passive" or not ref.get("mode_switches")
        if system == "active" and not smooth:
            notes.append(f"airsusp {system} switched road mode: {ref['mode_switches']}")
        one = "1" if ref_ms else "–"
        rows.append([system, "airsusp", "CVODE BDF",
                     f"{ref_ms:.2f}" if ref_ms else "–", one, one, "reference", "–"])
        runs = [p for p in peers if p["system"] == system]
        runs.sort(key=lambda p: (TOOL_ORDER.get(p["tool"], 9), p["median_s"]))
        for p in runs:
            worst, worst_name = 0.0, ""
            for name in FIGURES[system]:
                d = rel_diff(p["metrics"][name], ref[name])
                if d > worst or not worst_name:
                    worst, worst_name = d, name
            agree = worst <= args.rel_tol
            note = ""
            if system == "active" and args.t_sr is not None and smooth and \
                    p["max_abs_travel_m"] >= args.t_sr:
                agree = False
                note = " (travel reaches t_SR: airsusp would switch the road mode)"
            if not agree:
                ok = False
            verdict = f"{'yes' if agree else 'NO'} ({100 * worst:.3g} %, {SHORT[worst_name]}){note}"
            ms = 1e3 * p["median_s"]
            ratio = times(ms / ref_ms) if ref_ms else "–"
            cpu_ms = 1e3 * p.get("median_cpu_s", math.nan)
            cpu_ratio = times(cpu_ms / ref_cpu_ms) if ref_cpu_ms and cpu_ms > 0 else "–"
            dev = "–"
            if args.traces:
                path = os.path.join(args.traces,
                                    f"{p['tool'].lower()}_{system}_{p['method']}.csv")
                if os.path.exists(path):
                    tr = read_csv(path)
                    parts = []
                    if len(tr["t_s"]) != len(ref_trace["t_s"]) or max(
                            abs(a - b) for a, b in zip(tr["t_s"], ref_trace["t_s"])) > 1e-12:
                        parts.append("grids differ")
                        ok = False
                    else:
                        for col, unit in TRACE_COLUMNS[system]:
                            d = max(abs(a - b) for a, b in zip(tr[col], ref_trace[col]))
                            parts.append(f"{d:.1e} {unit}")
                            if col in TRACE_TOL and d > TRACE_TOL[col]:
                                ok = False
                                verdict += f"; NO: {col} trace off by {d:.3g} {unit}"
                    dev = ", ".join(parts)
            rows.append([system, p["tool"], p["method"], f"{ms:.1f}", ratio, cpu_ratio, verdict,
                         dev])

    header = ["model", "tool", "method", "wall time [ms]", "× airsusp (wall)", "× airsusp (CPU)",
              f"figures agree (worst rel. diff; tol {100 * args.rel_tol:g} %)",
              "max trace deviation at 1 kHz (a, travel[, P, u])"]
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    for r in rows:
        print("| " + " | ".join(r) + " |")
    for n in notes:
        print(n)
    if bench:
        reps = {b.get("repetitions", 1) for b in json.load(open(args.bench))["benchmarks"]}
        print(f"\nairsusp: Google Benchmark run/{SCENARIO}/<model> (airsusp_bench), median "
              f"real and CPU time of {max(reps)} repetitions; peers: median of their timed "
              "runs, in-process (start-up, imports and parameter loading excluded).")
        for tool, target in (("SciPy", 100), ("Octave", 30)):
            runs = [p for p in peers if p["tool"] == tool and p["system"] == "active"]
            ref_ms = bench.get(f"run/{SCENARIO}/active", (None, None))[0]
            if runs and ref_ms:
                best = min(runs, key=lambda p: p["median_s"])
                r = 1e3 * best["median_s"] / ref_ms
                verdict = "met" if r >= target else "not met"
                print(f"active test 2: airsusp {times(r)} faster than the fastest {tool} "
                      f"({best['method']}); target ≥ {target}×: {verdict}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
