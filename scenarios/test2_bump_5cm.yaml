# Test 2 of the thesis (section 5.2, Table 5.2): a single 5 cm cosine bump [5.3].
name: test2_bump_5cm
description: single 5 cm cosine bump at 4 Hz from 0.5 s
duration_s: 3
road:
  type: bump
  start_s: 0.5
  height_m: 0.05
  frequency_Hz: 4
