"""Test 2 of the thesis (the 5 cm bump) in NumPy/SciPy: the passive quarter car and the
active air-spring car under the thesis' backstepping law, integrated by solve_ivp (BDF,
Radau, LSODA) and by odeint (LSODA through SciPy's older interface).

The equations are those of docs/model.md, written afresh for this comparison:

  plant    Mb x2' = -Ka z - Ca z' + A (P - P0)          z = x1 - x3 (travel, + extension)
           Mus x4' = Ka z + Ca z' - Kt (x3 - r) - A (P - P0)
           P' = (k R T mdot - k P A z') / V,  V = V0 + A z
  valve    mdot = direction * (Amax |u| / umax) P_up C0 phi(P_down / P_up)
  law      backstepping [4.10-4.21] with its valve inversion, filter x3f' = -rho (x3f - x3)
  passive  Mb x2' = -Kpas z - Ca z', Mus x4' = Kpas z + Ca z' - Kt (x3 - r)

The run is integrated piecewise between the road's breakpoints (the bump's start and end),
as airsusp restarts CVODE there, and sampled on the same 1 kHz grid t_k = k / rate.

Usage (bench/peers/run calls it):
  quarter_car.py --params P.json [--models passive,active] [--methods BDF,Radau,LSODA,odeint]
                 [--repeats N] [--out results.json] [--traces DIR] [--no-restarts]
"""

import argparse
import json
import math
import statistics
import sys
import time

import numpy as np
from scipy.integrate import odeint, solve_ivp


# ---------------------------------------------------------------------------------------
# Parameters


class Model:
    """Plain parameters in SI (pressures in Pa, absolute), from the JSON written by
    bench/peers/params.py out of `airsusp defaults` and the scenario file."""

    def __init__(self, p):
        self.mb = p["sprung_mass_kg"]
        self.mus = p["unsprung_mass_kg"]
        self.ca = p["damping_N_s_m"]
        self.kt = p["tyre_stiffness_N_m"]
        self.g = p["gravity_m_s2"]
        self.ka = p["air_spring_stiffness_N_m"]
        self.area = p["effective_area_m2"]
        self.v0 = p["static_volume_m3"]
        self.kpas = p["passive_stiffness_N_m"]
        self.k = p["polytropic_exponent"]
        self.r_gas = p["gas_constant_J_kgK"]
        self.temp = p["temperature_K"]
        self.patm = p["atmospheric_pressure_Pa"]
        self.ps = p["supply_pressure_Pa"]
        self.amax = p["max_area_m2"]
        self.umax = p["max_command_V"]
        self.c1 = p["c1_1_s"]
        self.c2 = p["c2_1_s"]
        self.c3 = p["c3_1_s"]
        self.b3 = p["b3_m2_s_Pa2"]
        self.eps0 = p["epsilon0_1_s"]
        self.kappa1 = p["kappa1_1_s"]
        self.m1 = p["smooth_m1_m"]
        self.m2 = p["smooth_m2_m"]
        self.t_sr = p["smooth_to_rough_travel_m"]
        self.bump_start = p["bump_start_s"]
        self.bump_a = p["bump_height_m"] / 2.0
        self.bump_f = p["bump_frequency_Hz"]
        self.duration = p["duration_s"]
        self.rate = p["sample_rate_Hz"]
        self.rtol = p["rel_tol"]
        self.atol_pos = p["abs_tol_position_m"]
        self.atol_vel = p["abs_tol_velocity_m_s"]
        self.atol_p = p["abs_tol_pressure_Pa"]
        # Derived constants.
        self.p0 = self.patm + self.mb * self.g / self.area  # static pressure [Pa]
        k = self.k
        self.b_crit = (2.0 / (k + 1.0)) ** (k / (k - 1.0))
        self.phi_choked = math.sqrt((k - 1.0) / 2.0) * (2.0 / (k + 1.0)) ** (
            (k + 1.0) / (2.0 * (k - 1.0)))
        self.c0 = math.sqrt(2.0 * k / (self.r_gas * self.temp * (k - 1.0)))
        self.krt = k * self.r_gas * self.temp
        self.bump_end = self.bump_start + 1.0 / self.bump_f

    # -- road -----------------------------------------------------------------------------

    def breakpoints(self):
        return [t for t in (self.bump_start, self.bump_end) if 0.0 < t < self.duration]

    def road_in_segment(self, t_a, t_b):
        """r(t) as seen inside the segment [t_a, t_b]: the bump where the segment lies in
        it, else 0 (the value from inside the segment, also at its ends)."""
        if t_a >= self.bump_start and t_b <= self.bump_end:
            a, w, t0 = self.bump_a, 2.0 * math.pi * self.bump_f, self.bump_start
            return lambda t: a * (1.0 - math.cos(w * (t - t0)))
        return lambda t: 0.0

    def road(self, t):
        if self.bump_start <= t <= self.bump_end:
            w = 2.0 * math.pi * self.bump_f
            return self.bump_a * (1.0 - math.cos(w * (t - self.bump_start)))
        return 0.0

    # -- valve ----------------------------------------------------------------------------

    def phi(self, sigma):
        """Flow function [3.15]: choked below the critical ratio, 0 at sigma >= 1."""
        if sigma <= self.b_crit:
            return self.phi_choked
        if sigma >= 1.0:
            return 0.0
        k = self.k
        return math.sqrt(max(sigma ** (2.0 / k) - sigma ** ((k + 1.0) / k), 0.0))

    def valve_gain(self, sign, p):
        """Mass flow per volt [kg/(s V)] for a command of sign `sign` at spring pressure p,
        and whether the path has a pressure drop in the direction of `sign`."""
        other = self.ps if sign >= 0.0 else self.patm
        if other > p:
            p_up, p_down, direction = other, p, 1.0
        elif other < p:
            p_up, p_down, direction = p, other, -1.0
        else:
            return 0.0, False
        gain = (direction * sign * self.amax / self.umax * p_up * self.c0 *
                self.phi(p_down / p_up))
        return gain, direction == sign

    def valve_flow(self, u, p):
        if u == 0.0:
            return 0.0
        gain, _ = self.valve_gain(1.0 if u >= 0.0 else -1.0, p)
        return gain * u

    # -- backstepping law -----------------------------------------------------------------

    def law(self, x1, x2, x3, x4, p, xf):
        """The thesis' law at one state: (command u [V], filter rate [m/s]).
        u is NaN where the valve inversion has no command (no pressure drop)."""
        mb, area, ka, ca, kt, mus = self.mb, self.area, self.ka, self.ca, self.kt, self.mus
        c1, c2, c3 = self.c1, self.c2, self.c3
        zeta = x1 - x3
        v = x2 - x4
        gauge = p - self.p0
        # rho = eps0 + kappa1 phi_m(zeta) [4.4, 4.5] and its zeta-derivatives.
        mag = abs(zeta)
        if mag <= self.m1:
            w0 = w1 = w2 = 0.0
        else:
            s = (mag - self.m1) / self.m2
            s2 = s * s
            w0 = s2 * s2
            w1 = (4.0 if zeta > 0.0 else -4.0) * s2 * s / self.m2
            w2 = 12.0 * s2 / (self.m2 * self.m2)
        rho = self.eps0 + self.kappa1 * w0
        rho1 = self.kappa1 * w1
        rho2 = self.kappa1 * w2
        filter_rate = -rho * (xf - x3)
        # Step 1 [4.10-4.13].
        e1 = x1 - xf
        e1_rate = x2 + rho * (zeta - e1)
        alpha1 = -c1 * e1 - rho * zeta
        e2 = x2 - alpha1
        alpha1_rate = -c1 * e1_rate - (rho1 * zeta + rho) * v
        # Step 2 [4.14, 4.15], alpha2 in gauge pressure.
        kk = mb / area
        alpha2 = kk * (-c2 * e2 - e1 + (ka * zeta + ca * v) / mb + alpha1_rate)
        e3 = gauge - alpha2
        # Partial derivatives of alpha1_rate and alpha2 in (zeta, e1, x2, v).
        g_zeta = -c1 * (rho1 * (zeta - e1) + rho) - (rho2 * zeta + 2.0 * rho1) * v
        a_zeta = kk * (-c2 * (rho1 * zeta + rho) + ka / mb + g_zeta)
        a_e1 = kk * (-c2 * c1 - 1.0 + c1 * rho)
        a_x2 = kk * (-c2 - c1)
        a_v = kk * (ca / mb - (rho1 * zeta + rho))
        # Accelerations of the model with r = 0.
        susp = -ka * zeta - ca * v + area * gauge
        body_acc = susp / mb
        wheel_acc0 = (-susp - kt * x3) / mus
        alpha2_rate = a_zeta * v + a_e1 * e1_rate + a_x2 * body_acc + a_v * (body_acc - wheel_acc0)
        h3 = -a_v * kt / mus
        # Step 3 [4.20]: desired pressure rate; valve inversion [4.21].
        p_rate = -c3 * e3 - (area / mb) * e2 - self.b3 * h3 * h3 * e3 + alpha2_rate
        volume = self.v0 + area * zeta
        mdot = (volume * p_rate + self.k * p * area * v) / self.krt
        if mdot == 0.0:
            return 0.0, filter_rate
        gain, feasible = self.valve_gain(1.0 if mdot > 0.0 else -1.0, p)
        if not feasible or gain == 0.0:
            return math.nan, filter_rate
        return mdot / gain, filter_rate

    # -- right-hand sides -----------------------------------------------------------------

    def active_rhs(self, road):
        mb, mus, ka, ca, kt, area, p0, krt, kk = (self.mb, self.mus, self.ka, self.ca, self.kt,
                                                 self.area, self.p0, self.krt, self.k)
        v0, law, valve_flow = self.v0, self.law, self.valve_flow

        def rhs(t, y):
            x1, x2, x3, x4, p, xf = y.tolist()
            u, filter_rate = law(x1, x2, x3, x4, p, xf)
            zeta = x1 - x3
            v = x2 - x4
            susp = -ka * zeta - ca * v + area * (p - p0)
            mdot = valve_flow(u, p)
            return [x2, susp / mb, x4, (-susp - kt * (x3 - road(t))) / mus,
                    (krt * mdot - kk * p * area * v) / (v0 + area * zeta), filter_rate]

        return rhs

    def passive_rhs(self, road):
        mb, mus, kp, ca, kt = self.mb, self.mus, self.kpas, self.ca, self.kt

        def rhs(t, y):
            x1, x2, x3, x4 = y.tolist()
            susp = -kp * (x1 - x3) - ca * (x2 - x4)
            return [x2, susp / mb, x4, (-susp - kt * (x3 - road(t))) / mus]

        return rhs

    def initial_state(self, system):
        return [0.0, 0.0, 0.0, 0.0] if system == "passive" else [0.0, 0.0, 0.0, 0.0, self.p0, 0.0]

    def abs_tol(self, system):
        tol = [self.atol_pos, self.atol_vel, self.atol_pos, self.atol_vel]
        if system == "active":
            tol += [self.atol_p, self.atol_pos]
        return tol


# ---------------------------------------------------------------------------------------
# One run: piecewise integration, 1 kHz samples


def simulate(model, system, method, restarts=True):
    """Integrates one run and returns (grid times, states on the grid [n x samples], stats).
    Restarts at every road breakpoint; each segment starts from the previous one's end.
    restarts=False integrates 0..duration in one call (to show what that does: from rest,
    the solver's steps grow until they stride over the whole bump)."""
    samples = int(math.floor(model.duration * model.rate + 1e-9)) + 1
    grid = [k / model.rate for k in range(samples)]
    edges = [0.0] + (model.breakpoints() if restarts else []) + [model.duration]
    y0 = model.initial_state(system)
    atol = model.abs_tol(system)
    times, states = [], []
    nfev = njev = 0
    for i in range(len(edges) - 1):
        t_a, t_b = edges[i], edges[i + 1]
        road = model.road_in_segment(t_a, t_b) if restarts else model.road
        fun = model.active_rhs(road) if system == "active" else model.passive_rhs(road)
        # The segment's samples; its first one was recorded by the previous segment.
        lo = 0 if i == 0 else 1
        t_eval = [t for t in grid if t_a <= t <= t_b]
        t_eval = t_eval[lo:] if t_eval and t_eval[0] == t_a else t_eval
        # Also ask for t_b, to carry the state on when t_b is not a sample.
        ask = t_eval + ([t_b] if not t_eval or t_eval[-1] != t_b else [])
        n_keep = len(t_eval)
        if method == "odeint":
            # ODEPACK's LSODA behind SciPy's older interface: the output loop runs in
            # Fortran. Its first output time must be the initial one.
            first = 0 if ask[0] == t_a else 1
            y, info = odeint(fun, y0, ([] if first == 0 else [t_a]) + ask, rtol=model.rtol,
                             atol=atol, tfirst=True, full_output=True, mxstep=10**7)
            if info["message"] != "Integration successful.":
                raise RuntimeError(f"odeint {system}: {info['message']} in [{t_a}, {t_b}]")
            nfev += int(info["nfe"][-1])
            njev += int(info["nje"][-1])
            times.extend(t_eval)
            states.append(y[first:first + n_keep].T)
            y0 = y[-1].tolist()
            continue
        sol = solve_ivp(fun, (t_a, t_b), y0, method=method, t_eval=ask, rtol=model.rtol,
                        atol=atol)
        if sol.status != 0:
            raise RuntimeError(f"{method} {system}: {sol.message} in [{t_a}, {t_b}]")
        nfev += int(sol.nfev)
        njev += int(sol.njev)
        times.extend(sol.t[:n_keep].tolist())
        states.append(sol.y[:, :n_keep])
        y0 = sol.y[:, -1].tolist()
    return np.array(times), np.hstack(states), {"nfev": nfev, "njev": njev}


def signals(model, system, t, y):
    """The trace columns airsusp writes that the comparison uses, on the grid."""
    travel = y[0] - y[2]
    v = y[1] - y[3]
    out = {"t_s": t, "travel_m": travel}
    if system == "passive":
        out["body_accel_m_s2"] = (-model.kpas * travel - model.ca * v) / model.mb
        return out
    p = y[4]
    out["body_accel_m_s2"] = (-model.ka * travel - model.ca * v +
                              model.area * (p - model.p0)) / model.mb
    out["pressure_Pa_abs"] = p
    out["u_V"] = np.array([model.law(*col)[0] for col in y.T.tolist()])
    return out


def trapezoid_rms(t, x):
    integral = float(np.sum(0.5 * (x[1:] ** 2 + x[:-1] ** 2) * np.diff(t)))
    return math.sqrt(integral / (t[-1] - t[0]))


def metrics(system, s):
    """The figures of airsusp's summary.json, computed the same way from the 1 kHz grid."""
    a = s["body_accel_m_s2"]
    m = {
        "max_abs_body_accel_m_s2": float(np.max(np.abs(a))),
        "rms_body_accel_m_s2": trapezoid_rms(s["t_s"], a),
        "max_travel_m": float(np.max(s["travel_m"])),
    }
    if system == "active":
        m["u_min_V"] = float(np.min(s["u_V"]))
        m["u_max_V"] = float(np.max(s["u_V"]))
    return m


def run_once(model, system, method, restarts=True):
    """One timed run: integration plus the trace signals (as airsusp's run records them).
    Returns (wall time [s], CPU time of the process [s], signals, solver counters)."""
    start, start_cpu = time.perf_counter(), time.process_time()
    t, y, stats = simulate(model, system, method, restarts)
    s = signals(model, system, t, y)
    return time.perf_counter() - start, time.process_time() - start_cpu, s, stats


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", required=True)
    ap.add_argument("--models", default="passive,active")
    ap.add_argument("--methods", default="BDF,Radau,LSODA,odeint",
                    help="solve_ivp methods, and odeint (LSODA through scipy.integrate.odeint)")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--out", help="results JSON")
    ap.add_argument("--traces", help="directory for scipy_<system>_<method>.csv traces")
    ap.add_argument("--no-restarts", action="store_true",
                    help="one solve_ivp call over the whole run (not airsusp's way; see README)")
    args = ap.parse_args(argv)
    with open(args.params) as f:
        model = Model(json.load(f))
    results = []
    for system in args.models.split(","):
        for method in args.methods.split(","):
            times, cpu_times = [], []
            for _ in range(max(args.repeats, 1)):
                elapsed, cpu, s, stats = run_once(model, system, method, not args.no_restarts)
                times.append(elapsed)
                cpu_times.append(cpu)
            entry = {
                "tool": "SciPy", "system": system, "method": method,
                "times_s": times, "median_s": statistics.median(times),
                "cpu_times_s": cpu_times, "median_cpu_s": statistics.median(cpu_times),
                "metrics": metrics(system, s), "stats": stats,
                "max_abs_travel_m": float(np.max(np.abs(s["travel_m"]))),
            }
            results.append(entry)
            if args.traces:
                cols = list(s.keys())
                np.savetxt(f"{args.traces}/scipy_{system}_{method}.csv",
                           np.column_stack([s[c] for c in cols]), delimiter=",",
                           header=",".join(cols), comments="", fmt="%.17g")
            print(f"  SciPy {method:6s} {system:8s} median {entry['median_s']:.3f} s "
                  f"of {len(times)} ({stats['nfev']} f-evaluations, {stats['njev']} Jacobians)",
                  file=sys.stderr)
    if args.out:
        with open(args.out, "w") as f:
            json.dump({"results": results}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
