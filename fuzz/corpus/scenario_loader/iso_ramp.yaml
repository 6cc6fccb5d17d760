road: {type: iso8608, road_class: D, seed: 3}
body_force:
  - {type: ramp, start_s: 1, end_s: 2, from_N: 0, to_N: 500}
