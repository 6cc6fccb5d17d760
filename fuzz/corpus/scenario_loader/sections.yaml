road_adaptation:
  smooth: {m1_m: 0.04, m2_m: 0.01}
solver: {rel_tol: 1e-6, max_order: 3}
valve: {supply_pressure_bar: 12}
