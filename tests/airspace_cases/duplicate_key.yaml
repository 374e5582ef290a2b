# expect: tubes[0].to:9: duplicate key 'to' (first given on line 8)
nodes:
  - {id: A, x: 0, y: 0}
  - {id: B, x: 100, y: 0}
tubes:
  - id: AB
    from: A
    to: B
    to: A
    half_width: 5
