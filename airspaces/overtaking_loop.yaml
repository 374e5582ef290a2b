# A square loop of four one-way 400 m tubes, 50 m wide (r_t = 25 m), flown clockwise
# A -> B -> C -> D -> A: the city-scale loop of issue 9 on which fast UAVs must overtake slow
# ones (scenarios/overtaking_loop*.yaml, benchmarks/overtaking.py). No speed limit in the
# tubes: each UAV flies at its own v_max.
name: overtaking_loop
description: Square loop of four 400 m tubes, 50 m wide (overtaking at city scale).
defaults:
  half_width: 25
nodes:
  - {id: A, x: 0, y: 0}
  - {id: B, x: 0, y: 400}
  - {id: C, x: 400, y: 400}
  - {id: D, x: 400, y: 0}
tubes:
  - {id: AB, from: A, to: B}
  - {id: BC, from: B, to: C}
  - {id: CD, from: C, to: D}
  - {id: DA, from: D, to: A}
