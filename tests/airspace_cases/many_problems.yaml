# Every problem of a file is reported at once, not only the first.
# expect: nodes[1].y:11: must be a number, got a string
# expect: nodes[2].id:12: duplicate node id 'A' (first given on line 10)
# expect: tubes[0].color:15: unknown key 'color'; expected one of from, half_width, id, max_speed, to, waypoints
# expect: tubes[1].half_width:16: must be greater than 0, got -2
# expect: tubes[2].to:17: unknown node 'Q'
name: many
defaults: {half_width: 5, max_speed: 10}
nodes:
  - {id: A, x: 0, y: 0}
  - {id: B, x: 100, y: north}
  - {id: A, x: 5, y: 5}
  - {id: C, x: 100, y: 100}
tubes:
  - {id: AC, from: A, to: C, color: red}
  - {id: CA, from: C, to: A, half_width: -2}
  - {id: CQ, from: C, to: Q}
