# Two UAVs fly head-on into node C (head_on_airspace.yaml) and stop short of it, each held by
# the other's barrier: a gridlock that would otherwise sit out the (huge) time limit.
name: head_on_gridlock
airspace: head_on_airspace.yaml
time_limit: 1.0e9
control: {r_s: 5, r_a: 10}
vehicle: {l: 5, v_max: 10}
uavs:
  - {start: [150, 0], route: [WC]}
  - {start: [250, 0], route: [EC]}
