# expect: :4:9: period: must be at least 0.0001, got 1.0e-9
# A period of 1e-9 s used to make this 5 s run last for ever (5e9 steps).
airspace: ../../airspaces/single_tube.yaml
period: 1.0e-9
time_limit: 5
control: {r_s: 20, r_a: 30}
vehicle: {l: 5, v_max: 10}
uavs:
  - {start: [-50, 0], route: [tube]}
