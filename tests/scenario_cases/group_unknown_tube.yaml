# expect: :8:24: uavs[0].route.loop[1]: unknown tube 'XY'
airspace: ../../airspaces/three_tubes.yaml
time_limit: 10
control: {r_s: 0.16, r_a: 0.4}
vehicle: {l: 5, v_max: 0.2}
uavs:
  - count: 4
    route: {loop: [AB, XY, CA]}
    start: {around_tubes: 0.5, min_spacing: 0.4}
