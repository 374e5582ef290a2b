# 48 UAVs through the five-arm node of airspaces/junctions/five_arm.yaml: 8 from each of the three arms in to each of the two out. Starts drawn on the arms (seeded), all in the air at t = 0; r_s 5, r_a 10, v_max 10 m/s.
name: five_arm
airspace: ../../airspaces/junctions/five_arm.yaml
seed: 1
time_limit: 1200
control: {r_s: 5, r_a: 10}
vehicle: {l: 5, v_max: 10}
uavs:
  - count: 8
    start: {x: [-354, -96], y: [-14, 14], around_tubes: 0.001, min_spacing: 11, edge_clearance: 6}
    route: [AJ, JD]
  - count: 8
    start: {x: [-354, -96], y: [-14, 14], around_tubes: 0.001, min_spacing: 11, edge_clearance: 6}
    route: [AJ, JF]
  - count: 8
    start: {x: [75, 289], y: [-214, -51], around_tubes: 0.001, min_spacing: 11, edge_clearance: 6}
    route: [BJ, JD]
  - count: 8
    start: {x: [75, 289], y: [-214, -51], around_tubes: 0.001, min_spacing: 11, edge_clearance: 6}
    route: [BJ, JF]
  - count: 8
    start: {x: [-119, -20], y: [91, 337], around_tubes: 0.001, min_spacing: 11, edge_clearance: 6}
    route: [CJ, JD]
  - count: 8
    start: {x: [-119, -20], y: [91, 337], around_tubes: 0.001, min_spacing: 11, edge_clearance: 6}
    route: [CJ, JF]
