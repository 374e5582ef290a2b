# expect: :4:10: control: r_a must be > r_s
airspace: ../../airspaces/single_tube.yaml
time_limit: 10
control: {r_s: 30, r_a: 20}
vehicle: {l: 5, v_max: 10}
uavs:
  - {start: [-100, 0], route: [tube]}
