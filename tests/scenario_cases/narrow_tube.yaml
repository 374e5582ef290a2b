# expect: :5:16: control.r_s: r_s = 200 m must be below the half-width r_t of every tube a UAV flies (a UAV's safety disc must fit in the tube), but 1 tube(s) of airspace 'single_tube' are not wider: 'tube' (r_t = 150 m)
airspace: ../../airspaces/single_tube.yaml
time_limit: 10
# used to say only "r_t must be > r_s=200.0", with no file, line or tube
control: {r_s: 200, r_a: 300}
vehicle: {l: 5, v_max: 10}
uavs:
  - {start: [-500, 0], route: [tube]}
