# expect: :9:12: uavs[0].v_max: must list 3 values (one per UAV of the group), got 2
airspace: ../../airspaces/single_tube.yaml
time_limit: 10
control: {r_s: 20, r_a: 30}
vehicle: {l: 5}
uavs:
  - count: 3
    start: {x: [-400, 400], y: [-100, 100], min_spacing: 50}
    v_max: [5, 6]
    route: [tube]
