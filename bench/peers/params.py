"""Writes the parameters of one scenario as the flat JSON that quarter_car.py and
quarter_car.m read, from what airsusp itself says: `airsusp defaults` (every key with the
thesis' value) overlaid with the scenario file's keys.

Usage: params.py DEFAULTS_YAML SCENARIO_YAML > params.json

Only the model the peers implement is accepted: the thesis preset, a single cosine bump,
the constant-area air spring, the orifice valve without saturation, dead band or spool,
the backstepping law in continuous time, the infinite supply, no body force and no bump
stops. Anything else
is an error, so the peers never silently run a different model.
"""

import json
import sys

try:
    import yaml
except ImportError:  # python3-yaml comes with python3-distributed (scripts/install-deps)
    sys.exit("params.py: needs PyYAML for /usr/bin/python3 (Debian package python3-yaml)")


def merge(base, over):
    for key, value in over.items():
        if isinstance(value, dict) and isinstance(base.get(key), dict):
            merge(base[key], value)
        else:
            base[key] = value
    return base


def require(cond, what):
    if not cond:
        sys.exit(f"params.py: the peers implement only the thesis model; {what}")


def main(argv):
    if len(argv) != 2:
        sys.exit(__doc__)
    with open(argv[0]) as f:
        s = yaml.safe_load(f)
    with open(argv[1]) as f:
        merge(s, yaml.safe_load(f))

    v, a, g, valve, c = s["vehicle"], s["air_spring"], s["gas"], s["valve"], s["controller"]
    ra, road, solver = s["road_adaptation"], s["road"], s["solver"]
    require(s.get("preset", "thesis") == "thesis", "preset must be thesis")
    require(road["type"] == "bump", f"road.type is {road['type']}, not bump")
    require(a.get("characteristic", "constant") == "constant", "air_spring.characteristic")
    require(valve.get("flow_model", "orifice") == "orifice", "valve.flow_model")
    require(not valve.get("saturate", False), "valve.saturate")
    require(float(valve.get("dead_band_V", 0.0)) == 0.0, "valve.dead_band_V")
    require(not valve.get("spool_dynamics", False), "valve.spool_dynamics")
    require(c.get("type", "backstepping") == "backstepping", "controller.type")
    require(not s.get("ecu", {}).get("sampled", False), "ecu.sampled")
    require(not s.get("bump_stops", {}).get("enabled", False), "bump_stops.enabled")
    require(not s.get("body_force"), "body_force")
    require(not s.get("supply", {}).get("reservoir", False), "supply.reservoir")

    bar = 1.0e5
    out = {
        "sprung_mass_kg": v["sprung_mass_kg"],
        "unsprung_mass_kg": v["unsprung_mass_kg"],
        "damping_N_s_m": v["damping_N_s_m"],
        "tyre_stiffness_N_m": v["tyre_stiffness_N_m"],
        "gravity_m_s2": v["gravity_m_s2"],
        "air_spring_stiffness_N_m": a["stiffness_N_m"],
        "effective_area_m2": a["effective_area_m2"],
        "static_volume_m3": a["static_volume_m3"],
        "passive_stiffness_N_m": s["passive"]["spring_stiffness_N_m"],
        "polytropic_exponent": g["polytropic_exponent"],
        "gas_constant_J_kgK": g["gas_constant_J_kgK"],
        "temperature_K": g["temperature_K"],
        "atmospheric_pressure_Pa": g["atmospheric_pressure_bar"] * bar,
        "supply_pressure_Pa": valve["supply_pressure_bar"] * bar,
        "max_area_m2": valve["max_area_m2"],
        "max_command_V": valve["max_command_V"],
        "c1_1_s": c["c1_1_s"],
        "c2_1_s": c["c2_1_s"],
        "c3_1_s": c["c3_1_s"],
        "b3_m2_s_Pa2": c["b3_m2_s_Pa2"],
        "epsilon0_1_s": c["epsilon0_1_s"],
        "kappa1_1_s": c["kappa1_1_s"],
        "road_adaptation_enabled": bool(ra["enabled"]),
        "smooth_m1_m": ra["smooth"]["m1_m"],
        "smooth_m2_m": ra["smooth"]["m2_m"],
        "smooth_to_rough_travel_m": ra["smooth_to_rough_travel_m"],
        "bump_start_s": road["start_s"],
        "bump_height_m": road["height_m"],
        "bump_frequency_Hz": road["frequency_Hz"],
        "duration_s": s["duration_s"],
        "sample_rate_Hz": s["output"]["sample_rate_Hz"],
        "rel_tol": solver["rel_tol"],
        "abs_tol_position_m": solver["abs_tol_position_m"],
        "abs_tol_velocity_m_s": solver["abs_tol_velocity_m_s"],
        "abs_tol_pressure_Pa": solver["abs_tol_pressure_Pa"],
        "max_order": solver["max_order"],
    }
    for key, value in out.items():
        if not isinstance(value, bool):
            out[key] = float(value)
    json.dump(out, sys.stdout, indent=1)
    print()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
