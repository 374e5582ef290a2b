# expect: :8:12: uavs[0].start: cannot place 30 starts 50 m apart in this region
airspace: ../../airspaces/single_tube.yaml
time_limit: 10
control: {r_s: 20, r_a: 30}
vehicle: {l: 5, v_max: 10}
uavs:
  - count: 30
    start: {x: [0, 100], y: [0, 100], min_spacing: 50}
    route: [tube]
