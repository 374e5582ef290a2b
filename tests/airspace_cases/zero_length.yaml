# expect: tubes[0]:10: tube 'AA' has zero length: 'from' and 'to' coincide
# expect: tubes[1].waypoints[1]:14: waypoint coincides with the point before it (zero-length tube)
# expect: tubes[2]:15: tube 'BC' has zero length: 'from' and 'to' coincide
defaults: {half_width: 5}
nodes:
  - {id: A, x: 0, y: 0}
  - {id: B, x: 100, y: 0}
  - {id: C, x: 100, y: 0.0000001}
tubes:
  - {id: AA, from: A, to: A}
  - id: AB
    from: A
    to: B
    waypoints: [{x: 50, y: 200}, {x: 50, y: 200}]
  - {id: BC, from: B, to: C}
