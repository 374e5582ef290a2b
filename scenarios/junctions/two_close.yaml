# 40 UAVs through two + junctions 80 m apart (airspaces/junctions/two_close.yaml), with turns. Starts drawn on the arms (seeded), all in the air at t = 0; r_s 5, r_a 10, v_max 10 m/s.
name: two_close
airspace: ../../airspaces/junctions/two_close.yaml
seed: 1
time_limit: 1200
control: {r_s: 5, r_a: 10}
vehicle: {l: 5, v_max: 10}
uavs:
  - count: 10
    start: {x: [-304, -46], y: [-14, 14], around_tubes: 0.001, min_spacing: 11, edge_clearance: 6}
    route: [WA, AB, BE]
  - count: 5
    start: {x: [-304, -46], y: [-14, 14], around_tubes: 0.001, min_spacing: 11, edge_clearance: 6}
    route: [WA, AN1]
  - count: 10
    start: {x: [-14, 14], y: [-290, -60], around_tubes: 0.001, min_spacing: 11, edge_clearance: 6}
    route: [S1A, AN1]
  - count: 5
    start: {x: [-14, 14], y: [-290, -60], around_tubes: 0.001, min_spacing: 11, edge_clearance: 6}
    route: [S1A, AB, BE]
  - count: 10
    start: {x: [66, 94], y: [60, 290], around_tubes: 0.001, min_spacing: 11, edge_clearance: 6}
    route: [N2B, BS2]
