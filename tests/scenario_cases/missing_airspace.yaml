# expect: :2:11: airspace: airspace file 'nowhere.yaml' not found
airspace: nowhere.yaml
time_limit: 10
control: {r_s: 20, r_a: 30}
vehicle: {l: 5, v_max: 10}
uavs:
  - {start: [-100, 0], route: [tube]}
