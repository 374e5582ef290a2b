# expect: tubes[0]:6: missing required key 'half_width' (and no defaults.half_width)
nodes:
  - {id: A, x: 0, y: 0}
  - {id: B, x: 100, y: 0}
tubes:
  - {id: AB, from: A, to: B}
