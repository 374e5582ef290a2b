# 20 UAVs each way through the + junction of airspaces/junctions/plus.yaml, starts drawn on
# each arm (seeded), all in the air at t = 0.
name: plus
airspace: ../../airspaces/junctions/plus.yaml
seed: 1
time_limit: 900
control: {r_s: 5, r_a: 10}
vehicle: {l: 5, v_max: 10}
uavs:
  - count: 20
    start: {x: [-295, -60], y: [-14, 14], min_spacing: 11, edge_clearance: 6}
    route: [WC, CE]
  - count: 20
    start: {x: [-14, 14], y: [-295, -60], min_spacing: 11, edge_clearance: 6}
    route: [SC, CN]
