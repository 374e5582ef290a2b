# expect: :7:5: uavs[0]: missing 'v_max' (give it here or under 'vehicle')
airspace: ../../airspaces/single_tube.yaml
time_limit: 10
control: {r_s: 20, r_a: 30}
vehicle: {l: 5}
uavs:
  - {start: [-100, 0], route: [tube]}
