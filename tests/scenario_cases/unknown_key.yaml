# expect: :9:1: sed: unknown key 'sed'; did you mean 'seed'?
airspace: ../../airspaces/single_tube.yaml
time_limit: 10
control: {r_s: 20, r_a: 30}
vehicle: {l: 5, v_max: 10}
uavs:
  - {start: [-100, 0], route: [tube]}
# a typo of seed must not be ignored
sed: 3
