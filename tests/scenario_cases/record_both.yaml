# expect: :4:15: record_every: give record_rate_hz or record_every, not both
airspace: ../../airspaces/single_tube.yaml
time_limit: 10
record_every: 2
record_rate_hz: 5
control: {r_s: 20, r_a: 30}
vehicle: {l: 5, v_max: 10}
uavs:
  - {start: [-100, 0], route: [tube]}
