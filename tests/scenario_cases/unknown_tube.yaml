# expect: :7:38: uavs[0].route[1]: unknown tube 'tubee' (known: tube)
airspace: ../../airspaces/single_tube.yaml
time_limit: 10
control: {r_s: 20, r_a: 30}
vehicle: {l: 5, v_max: 10}
uavs:
  - {start: [-100, 0], route: [tube, tubee]}
