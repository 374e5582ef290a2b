# 20 + 20 UAVs merge at the Y junction of airspaces/junctions/y_merge.yaml. Starts drawn on the arms (seeded), all in the air at t = 0; r_s 5, r_a 10, v_max 10 m/s.
name: y_merge
airspace: ../../airspaces/junctions/y_merge.yaml
seed: 1
time_limit: 1200
control: {r_s: 5, r_a: 10}
vehicle: {l: 5, v_max: 10}
uavs:
  - count: 20
    start: {x: [-352, -81], y: [41, 209], around_tubes: 0.001, min_spacing: 11, edge_clearance: 6}
    route: [AJ, JE]
  - count: 20
    start: {x: [-352, -81], y: [-209, -41], around_tubes: 0.001, min_spacing: 11, edge_clearance: 6}
    route: [BJ, JE]
