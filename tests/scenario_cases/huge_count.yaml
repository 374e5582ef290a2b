# expect: :9:12: uavs[0].start: cannot place 1000000 starts 50 m apart in this region: at most 546 fit
# A count the region cannot hold is refused up front (it never answered before).
airspace: ../../airspaces/single_tube.yaml
time_limit: 10
control: {r_s: 20, r_a: 30}
vehicle: {l: 5, v_max: 10}
uavs:
  - count: 1000000
    start: {x: [-550, 650], y: [-420, 420], min_spacing: 50}
    route: [tube]
