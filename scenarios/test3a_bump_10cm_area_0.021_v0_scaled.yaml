# Test 3a with the enlarged spring and V0 scaled with the area, keeping the static height:
# V0 = 0.0011 * 0.021 / 0.0075 = 0.00308 m3.
name: test3a_bump_10cm_area_0.021_v0_scaled
description: single 10 cm bump, A = 0.021 m2, V0 = 0.00308 m3 (static height kept)
duration_s: 3
expected_status: {active: actuator_limit}
air_spring:
  effective_area_m2: 0.021
  static_volume_m3: 0.00308
road:
  type: bump
  start_s: 0.5
  height_m: 0.10
  frequency_Hz: 4
