# expect: :7:31: uavs[0].route: no route from node 'end' to node 'start'
airspace: ../../airspaces/single_tube.yaml
time_limit: 10
control: {r_s: 20, r_a: 30}
vehicle: {l: 5, v_max: 10}
uavs:
  - {start: [-100, 0], route: {origin: end, destination: start}}
