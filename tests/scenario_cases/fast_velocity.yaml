# expect: :9:31: uavs[0].velocity: initial speed 1e+06 m/s is above its v_max (10 m/s): a UAV cannot start faster than it can fly
# expect: :11:15: uavs[1].velocity: initial speed 7 m/s is above the v_max of 2 UAV(s) of the group (5 m/s)
airspace: ../../airspaces/single_tube.yaml
time_limit: 10
control: {r_s: 20, r_a: 30}
vehicle: {l: 5, v_max: 10}
uavs:
  # used to be accepted: the UAV flew 126 km in 0.2 s
  - {start: [0, 0], velocity: [1.0e6, 0], route: [tube]}
  - count: 3
    velocity: [7, 0]
    v_max: [5, 8, 6]
    start: {x: [-500, -100], y: [-100, 100], min_spacing: 50}
    route: [tube]
