# expect: nodes[1].x:8: must be between -1e+07 and 1e+07 m (a larger value would overflow lengths and areas), got 1e+308
# expect: nodes[2].y:9: must be between -1e+07 and 1e+07 m
# expect: tubes[0].half_width:11: must be between -1e+07 and 1e+07 m
# expect: tubes[1].waypoints[0].x:12: must be between -1e+07 and 1e+07 m (a larger value would overflow lengths and areas), got -2e+07
# ±1e308 used to validate as ok and fail later, deep in the simulation, with numpy warnings.
nodes:
  - {id: A, x: 0, y: 0}
  - {id: B, x: 1.0e308, y: 0}
  - {id: C, x: 0, y: -1.0e308}
tubes:
  - {id: AB, from: A, to: B, half_width: 1.0e8}
  - {id: AC, from: A, to: C, half_width: 5, waypoints: [{x: -2.0e7, y: 0}]}
