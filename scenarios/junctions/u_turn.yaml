# 35 UAVs on the two halves of a street (airspaces/junctions/u_turn.yaml): 10 eastbound straight on, 10 eastbound making the U-turn, 15 westbound meeting the U-turners at X2. r_t 12 m; Starts drawn on the arms (seeded), all in the air at t = 0; r_s 5, r_a 10, v_max 10 m/s.
name: u_turn
airspace: ../../airspaces/junctions/u_turn.yaml
seed: 1
time_limit: 1200
control: {r_s: 5, r_a: 10}
vehicle: {l: 5, v_max: 10}
uavs:
  - count: 10
    start: {x: [-390, -60], y: [19, 31], around_tubes: 0.001, min_spacing: 11, edge_clearance: 6}
    route: [W1X1, X1E1]
  - count: 10
    start: {x: [-390, -60], y: [19, 31], around_tubes: 0.001, min_spacing: 11, edge_clearance: 6}
    route: [W1X1, X1X2, X2W2]
  - count: 15
    start: {x: [60, 290], y: [-31, -19], around_tubes: 0.001, min_spacing: 11, edge_clearance: 6}
    route: [E2X2, X2W2]
