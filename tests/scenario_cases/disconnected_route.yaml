# expect: :7:28: uavs[0].route: route is not connected: tube 'AB' ends at node 'B' but the next tube 'CA' starts at node 'C'
airspace: ../../airspaces/three_tubes.yaml
time_limit: 10
control: {r_s: 0.16, r_a: 0.4}
vehicle: {l: 5, v_max: 0.2}
uavs:
  - {start: [0, 0], route: [AB, CA]}
