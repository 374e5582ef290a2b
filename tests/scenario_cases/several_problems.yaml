# expect: :5:13: time_limit: must be greater than 0, got -5
# expect: :7:24: vehicle.l: must be greater than 0, got 0
# expect: :9:12: uavs[0].start: must be [x, y] (2 numbers), got 3 values
airspace: ../../airspaces/single_tube.yaml
time_limit: -5
control: {r_s: 20, r_a: 30}
vehicle: {v_max: 5, l: 0}
uavs:
  - start: [1, 2, 3]
    route: [tube]
