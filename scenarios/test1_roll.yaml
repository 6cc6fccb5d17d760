# Test 1 of the thesis (section 5.1): roll in a bend. The load transfer of the outer
# corner is a force of -1920 N on the body for 3 s; the road is flat.
name: test1_roll
description: "roll in a bend: -1920 N on the body from 1 s to 4 s"
duration_s: 6
road:
  type: flat
body_force:
  - {type: pulse, start_s: 1, end_s: 4, force_N: -1920}
