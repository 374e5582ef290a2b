# Overtaking at city scale (issue 9), twice the traffic of overtaking_loop.yaml: 24 UAVs, half
# at 7.5 m/s and half at 15 m/s, fly two clockwise laps of the square loop of
# airspaces/overtaking_loop.yaml (four 400 m tubes, 50 m wide), r_s = 2 m, r_a = 5 m. Starts
# are drawn from `seed` inside the bands, 20 m apart and clear of the band edges by r_s.
# Gains: the scale-aware defaults of ControlParams.for_scale at this period
# (benchmarks/overtaking.py flies it beside the defaults before the period-aware gain).
name: overtaking_loop_24
description: 24 UAVs at 7.5 and 15 m/s fly two laps of a 4 x 400 m loop, 50 m wide (overtaking).
airspace: ../airspaces/overtaking_loop.yaml
seed: 1
period: 0.05
time_limit: 900
control: {r_s: 2, r_a: 5}
vehicle: {l: 5}
uavs:
  - count: 24
    start: {around_tubes: 1, min_spacing: 20, edge_clearance: 2}
    v_max: [7.5, 15, 7.5, 15, 7.5, 15, 7.5, 15, 7.5, 15, 7.5, 15,
            7.5, 15, 7.5, 15, 7.5, 15, 7.5, 15, 7.5, 15, 7.5, 15]
    route: {loop: [AB, BC, CD, DA], laps: 2}
