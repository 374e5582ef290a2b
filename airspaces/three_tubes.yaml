# A loop of three one-way tubes, passed clockwise A -> B -> C -> A, at the laboratory scale of
# the paper's second flight experiment (Section VI-B). The paper does not give the tubes'
# geometry: this triangle is OURS. It fits a motion-capture room of about 6 m x 5 m
# (x in [-3, 3], y in [-2.5, 2.5]; every band stays inside: x in [-2.73, 2.73],
# y in [-2.35, 2.15]) for the experiment's UAVs (r_s = 0.16 m, r_a = 0.4 m). The half-width
# is that of flight experiment 1, 0.85 m > 2 r_a: two lanes side by side in each tube.
# The bands overlap near the corners, where the tubes share a node; that is allowed.
# The speed limit is the fastest UAVs' v_m in the experiments.
name: three_tubes
description: Clockwise loop of three tubes at flight-experiment-2 scale (geometry ours).
defaults:
  half_width: 0.85
  max_speed: 0.2
nodes:
  - {id: A, x: -2.0, y: -1.5}
  - {id: B, x: 0.0, y: 1.7}
  - {id: C, x: 2.0, y: -1.5}
tubes:
  - {id: AB, from: A, to: B}
  - {id: BC, from: B, to: C}
  - {id: CA, from: C, to: A}
