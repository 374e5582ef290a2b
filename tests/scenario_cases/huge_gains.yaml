# expect: :6:33: control.k1: must be between -1e+100 and 1e+100 (a larger value would overflow the law's arithmetic), got 1e+300
# expect: :6:48: control.r_sr: must be between -1e+07 and 1e+07
# k1 = 1e300 used to fly into numpy overflow warnings and "xi must be finite".
airspace: ../../airspaces/single_tube.yaml
time_limit: 10
control: {r_s: 20, r_a: 30, k1: 1.0e300, r_sr: 1.0e300}
vehicle: {l: 5, v_max: 10}
uavs:
  - {start: [-50, 0], route: [tube]}
