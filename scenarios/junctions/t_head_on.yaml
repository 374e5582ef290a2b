# 30 + 30 UAVs merge head-on at J (airspaces/junctions/t_head_on.yaml: W -> J and E -> J on one
# line, then J -> N) with the paper's gains k1 = k2 = k3 = 1. Without the junction rule
# (utm sim --no-junction-rule) it gridlocks with most UAVs at J (issue 8: 0 of 60 completed).
# Starts drawn on the two arms (seeded), all in the air at t = 0; r_s 5, r_a 10, v_max 10 m/s.
name: t_head_on
airspace: ../../airspaces/junctions/t_head_on.yaml
seed: 1
time_limit: 1200
control: {r_s: 5, r_a: 10, k1: 1, k2: 1, k3: 1}
vehicle: {l: 5, v_max: 10}
uavs:
  - count: 30
    start: {x: [-395, -60], y: [-14, 14], min_spacing: 11, edge_clearance: 6}
    route: [WJ, JN]
  - count: 30
    start: {x: [60, 395], y: [-14, 14], min_spacing: 11, edge_clearance: 6}
    route: [EJ, JN]
