# Test 3a of the thesis (section 5.3) with the spring of Table A.1: a 10 cm bump. The
# thesis' Simulink run stopped; the law's valve inversion becomes singular during the bump.
name: test3a_bump_10cm
description: single 10 cm bump, A = 0.0075 m2
duration_s: 3
expected_status: {active: actuator_limit}
road:
  type: bump
  start_s: 0.5
  height_m: 0.10
  frequency_Hz: 4
