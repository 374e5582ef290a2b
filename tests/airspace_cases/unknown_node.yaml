# expect: tubes[1].to:8: unknown node 'b'; did you mean 'B'?
# expect: tubes[2].from:9: unknown node 'Z'
nodes:
  - {id: A, x: 0, y: 0}
  - {id: B, x: 100, y: 0}
tubes:
  - {id: AB, from: A, to: B, half_width: 5}
  - {id: Ab, from: A, to: b, half_width: 5}
  - {id: ZA, from: Z, to: A, half_width: 5}
