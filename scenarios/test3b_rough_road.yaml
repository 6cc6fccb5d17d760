# Test 3b of the thesis (section 5.3): a rough road of three 8 cm bumps in a row, one
# every 0.5 s (the thesis gives no spacing), with the enlarged spring and V0 scaled.
# The road adaptation goes smooth -> rough at the first bump and back after T_dwell.
name: test3b_rough_road
description: three 8 cm bumps at 4 Hz, one every 0.5 s
duration_s: 5
air_spring:
  effective_area_m2: 0.021
  static_volume_m3: 0.00308
road:
  type: bumps
  start_s: 0.5
  height_m: 0.08
  frequency_Hz: 4
  count: 3
  spacing_s: 0.5
