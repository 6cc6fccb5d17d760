# Test 3a with the enlarged spring of Table 5.3, as written: A = 0.021 m2 but V0 kept at
# 0.0011 m3, so V = V0 + A zeta vanishes at zeta = -5.24 cm (SPEC erratum 4).
name: test3a_bump_10cm_area_0.021
description: single 10 cm bump, A = 0.021 m2, V0 = 0.0011 m3 as in Table 5.3
duration_s: 3
expected_status: {active: non_physical_state}
air_spring:
  effective_area_m2: 0.021
  static_volume_m3: 0.0011
road:
  type: bump
  start_s: 0.5
  height_m: 0.10
  frequency_Hz: 4
