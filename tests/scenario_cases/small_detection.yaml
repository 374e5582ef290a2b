# expect: :4:6: r_d: detection radius 40 m is below r_s + r_a + 2 r_v = 54 m
airspace: ../../airspaces/single_tube.yaml
time_limit: 10
r_d: 40
control: {r_s: 20, r_a: 30}
vehicle: {l: 5, v_max: 10}
uavs:
  - {start: [-100, 0], route: [tube]}
