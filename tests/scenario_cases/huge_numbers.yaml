# expect: :14:14: uavs[0].start[0]: must be between -1e+07 and 1e+07 (a larger value would overflow lengths and areas), got 1e+308
# expect: :15:28: uavs[1].start.x[0]: must be between -1e+07 and 1e+07
# expect: :16:70: uavs[2].start.min_spacing: must be at least 0.001, got 1.0e-300
# expect: :17:70: uavs[3].start.min_spacing: must be between -1e+07 and 1e+07
# expect: :18:38: uavs[4].start.around_tubes: must be between -1e+07 and 1e+07
# expect: :19:13: uavs[5].count: must be at most 10,000,000 UAVs, got 100,000,000,000,000,000,000
# Each of these used to end in a traceback (ZeroDivisionError, GEOSException, OverflowError)
# or in shapely's RuntimeWarnings.
airspace: ../../airspaces/single_tube.yaml
time_limit: 10
control: {r_s: 20, r_a: 30}
vehicle: {l: 5, v_max: 10}
uavs:
  - {start: [1.0e308, 0], route: [tube]}
  - {count: 3, start: {x: [-1.0e308, 1.0e308], y: [-1, 1], min_spacing: 50}, route: [tube]}
  - {count: 9, start: {x: [-500, -100], y: [-100, 100], min_spacing: 1.0e-300}, route: [tube]}
  - {count: 2, start: {x: [-500, -100], y: [-100, 100], min_spacing: 1.0e308}, route: [tube]}
  - {count: 2, start: {around_tubes: 1.0e308, min_spacing: 50}, route: [tube]}
  - {count: 100000000000000000000, start: {x: [-500, -100], y: [-100, 100], min_spacing: 50}, route: [tube]}
