# A small city: 4 x 4 intersections 300 m apart (columns a-d west to east, rows 1-4 south to
# north; node c2 is at x = 600 m, y = 300 m), joined by one-way streets whose direction
# alternates: rows 1 and 3 run east, rows 2 and 4 west; columns a and c run south, b and d
# north. The perimeter is therefore one anticlockwise loop and every intersection can reach
# every other. Each street block between two intersections is one tube, named after its
# ends (a1-b1 runs from a1 to b1). Bands of 40 m half-width overlap only at the
# intersections, where the tubes share a node.
name: city_grid
description: 4 x 4 grid of one-way streets, 300 m blocks, alternating directions.
defaults:
  half_width: 40
  max_speed: 15
nodes:
  - {id: a1, x: 0, y: 0}
  - {id: b1, x: 300, y: 0}
  - {id: c1, x: 600, y: 0}
  - {id: d1, x: 900, y: 0}
  - {id: a2, x: 0, y: 300}
  - {id: b2, x: 300, y: 300}
  - {id: c2, x: 600, y: 300}
  - {id: d2, x: 900, y: 300}
  - {id: a3, x: 0, y: 600}
  - {id: b3, x: 300, y: 600}
  - {id: c3, x: 600, y: 600}
  - {id: d3, x: 900, y: 600}
  - {id: a4, x: 0, y: 900}
  - {id: b4, x: 300, y: 900}
  - {id: c4, x: 600, y: 900}
  - {id: d4, x: 900, y: 900}
tubes:
  - {id: a1-b1, from: a1, to: b1}
  - {id: b1-c1, from: b1, to: c1}
  - {id: c1-d1, from: c1, to: d1}
  - {id: b2-a2, from: b2, to: a2}
  - {id: c2-b2, from: c2, to: b2}
  - {id: d2-c2, from: d2, to: c2}
  - {id: a3-b3, from: a3, to: b3}
  - {id: b3-c3, from: b3, to: c3}
  - {id: c3-d3, from: c3, to: d3}
  - {id: b4-a4, from: b4, to: a4}
  - {id: c4-b4, from: c4, to: b4}
  - {id: d4-c4, from: d4, to: c4}
  - {id: a2-a1, from: a2, to: a1}
  - {id: a3-a2, from: a3, to: a2}
  - {id: a4-a3, from: a4, to: a3}
  - {id: b1-b2, from: b1, to: b2}
  - {id: b2-b3, from: b2, to: b3}
  - {id: b3-b4, from: b3, to: b4}
  - {id: c2-c1, from: c2, to: c1}
  - {id: c3-c2, from: c3, to: c2}
  - {id: c4-c3, from: c4, to: c3}
  - {id: d1-d2, from: d1, to: d2}
  - {id: d2-d3, from: d2, to: d3}
  - {id: d3-d4, from: d3, to: d4}
