# 10 + 10 UAVs merge head-on at J (airspaces/junctions/t_head_on.yaml) and leave north.
name: t_head_on
airspace: ../../airspaces/junctions/t_head_on.yaml
seed: 1
time_limit: 900
control: {r_s: 5, r_a: 10}
vehicle: {l: 5, v_max: 10}
uavs:
  - count: 10
    start: {x: [-295, -40], y: [-14, 14], min_spacing: 11, edge_clearance: 5}
    route: [WJ, JN]
  - count: 10
    start: {x: [40, 295], y: [-14, 14], min_spacing: 11, edge_clearance: 5}
    route: [EJ, JN]
