# expect: nodes[2].id:7: duplicate node id 'A' (first given on line 5)
# expect: tubes[1].id:11: duplicate tube id 'AB' (first given on line 10)
defaults: {half_width: 5}
nodes:
  - {id: A, x: 0, y: 0}
  - {id: B, x: 100, y: 0}
  - {id: A, x: 0, y: 50}
tubes:
  # Parallel tubes between the same nodes are fine; the same id twice is not.
  - {id: AB, from: A, to: B}
  - {id: AB, from: A, to: B}
